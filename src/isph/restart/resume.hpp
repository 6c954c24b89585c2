#pragma once
// Where a stopped run continues: the case of its folder (the case.toml the run wrote, with the run's --set
// and the new ones) and its latest checkpoint that passes every check, the file's own
// (restart/checkpoint_file.hpp) and that it was written by this very case.
#include <filesystem>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "isph/model/model.hpp"
#include "isph/restart/checkpoint_file.hpp"

namespace isph {

template <int D>
struct ResumePoint {
  Model<D> model;
  Checkpoint<D> checkpoint;  // its overrides: the run's, then the new ones
  std::filesystem::path file;
  std::vector<std::string> refused;  // the later checkpoints passed over, each with why
};
// The resume point of a run of either dimension, as its checkpoint says.
using AnyResumePoint = std::variant<ResumePoint<2>, ResumePoint<3>>;

// The keys a resumed run may set anew; every other key must be what the checkpoint's case had.
bool may_change_on_resume(std::string_view key);

// The checkpoint `chosen`, or else the newest of the folder's that can be taken, its particles this
// process's share (restart/checkpoint_file.hpp). InputError where the folder has no case.toml or no
// checkpoint, or where none can be taken, with every refusal's reason.
AnyResumePoint find_resume_point(const std::filesystem::path& run_directory, const std::vector<std::string>& overrides,
                              const std::optional<std::filesystem::path>& chosen = std::nullopt,
                              CheckpointShare share = {});

}  // namespace isph
