#include "isph/restart/resume.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <iterator>
#include <map>

#include "isph/cases/case_file.hpp"
#include "isph/core/errors.hpp"

namespace isph {

namespace {

// The checkpoint taken with the case it came from, or InputError saying why not.
template <int D>
ResumePoint<D> take(const std::filesystem::path& file, const std::filesystem::path& case_file,
                    const std::vector<std::string>& overrides, CheckpointShare share) {
  ResumePoint<D> point;
  point.file = file;
  point.checkpoint = read_checkpoint<D>(file, share);
  Checkpoint<D>& k = point.checkpoint;
  std::erase_if(k.case_of.overrides, [](const std::string& o) {  // a retired key's --set, of the run's isph
    const std::string_view key = std::string_view(o).substr(0, o.find('='));
    return is_retired_key(key.substr(0, key.find_last_not_of(' ') + 1));
  });
  k.case_of.overrides.insert(k.case_of.overrides.end(), overrides.begin(), overrides.end());
  point.model = read_case_file<D>(case_file, k.case_of.overrides);
  point.model.name = k.case_of.name;
  std::map<std::string, std::string> here;
  for (auto& [key, value] : model_listing(point.model)) here.emplace(std::move(key), std::move(value));
  for (const auto& [key, there] : k.case_of.listing) {
    const auto found = here.find(key);
    if (found == here.end() && is_retired_key(key)) continue;  // a key the run's isph read, retired since
    if (found == here.end())
      throw InputError(fmt::format("checkpoint '{}' refused: it is from another case: its key {} is not in {}",
                                   file.string(), key, case_file.string()));
    if (found->second != there && !may_change_on_resume(key))
      throw InputError(fmt::format("checkpoint '{}' refused: it is from another case: {} is {} there and {} in {}",
                                   file.string(), key, there, found->second, case_file.string()));
    here.erase(found);
  }
  // A key the checkpoint does not list, at its default, is one added to isph after the checkpoint was
  // written (domain.dimension, numerics.projection): the run it continues had that default.
  const auto listing = model_listing(Model<D>{});
  const std::map<std::string, std::string> defaults(listing.begin(), listing.end());
  std::erase_if(here, [&](const auto& entry) {
    const auto d = defaults.find(entry.first);
    return d != defaults.end() && d->second == entry.second;
  });
  if (!here.empty())
    throw InputError(fmt::format("checkpoint '{}' refused: it is from another case: {} has {}, which it has not",
                                 file.string(), case_file.string(), here.begin()->first));
  return point;
}

// The same for a run of the dimension its checkpoint says.
AnyResumePoint take_any(const std::filesystem::path& file, const std::filesystem::path& case_file,
                        const std::vector<std::string>& overrides, CheckpointShare share) {
  if (checkpoint_dimension(file) == 3) return take<3>(file, case_file, overrides, share);
  return take<2>(file, case_file, overrides, share);
}

}  // namespace

bool may_change_on_resume(std::string_view key) {
  constexpr std::array<std::string_view, 7> free{"numerics.end_time",       "numerics.max_steps",
                                                 "output.plots",            "output.progress_interval",
                                                 "output.checkpoints",      "output.checkpoint_interval",
                                                 "output.checkpoint_wall_interval"};
  return std::find(free.begin(), free.end(), key) != free.end();
}

AnyResumePoint find_resume_point(const std::filesystem::path& dir, const std::vector<std::string>& overrides,
                              const std::optional<std::filesystem::path>& chosen, CheckpointShare share) {
  const auto case_file = dir / "case.toml";
  if (!std::filesystem::is_regular_file(case_file))
    throw InputError(fmt::format("'{}' is not a run folder: it has no case.toml", dir.string()));
  if (chosen) return take_any(*chosen, case_file, overrides, share);

  std::vector<std::filesystem::path> files;
  const auto folder = checkpoint_folder(dir);
  if (std::filesystem::is_directory(folder))
    for (const auto& entry : std::filesystem::directory_iterator(folder))
      if (entry.path().extension() == ".h5") files.push_back(entry.path());
  if (files.empty()) throw InputError(fmt::format("'{}' has no checkpoint to resume from", folder.string()));
  std::sort(files.rbegin(), files.rend());  // newest first: the names sort by step
  std::vector<std::string> refused;
  for (const auto& file : files) {
    try {
      AnyResumePoint point = take_any(file, case_file, overrides, share);
      std::visit([&](auto& p) { p.refused = std::move(refused); }, point);
      return point;
    } catch (const InputError& e) {
      refused.emplace_back(e.what());
    }
  }
  std::string why;
  for (const auto& r : refused) why += "\n  " + r;
  throw InputError(fmt::format("no checkpoint in '{}' can be resumed from:{}", folder.string(), why));
}

}  // namespace isph
