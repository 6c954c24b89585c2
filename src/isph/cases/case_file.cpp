// Case files: the TOML tree, with the --set overrides applied first (case_overrides.hpp), read into the model
// through the key table (case_keys.hpp), converted from physical units where the case has [physical], and
// checked (case_checks.hpp).
#include "isph/cases/case_file.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <sstream>

#include "isph/cases/case_checks.hpp"
#include "isph/cases/case_keys.hpp"
#include "isph/cases/case_overrides.hpp"
#include "isph/cases/toml_values.hpp"

namespace isph {
namespace {

// ---- From the TOML tree to a Model.

template <int D>
void read_key(const KeySpec<D>& spec, const toml::node& node, Model<D>& c, std::size_t body, const std::string& key,
              Origins& origins) {
  const Origin origin = origin_of(node.source());
  try {
    spec.read(c, body, node, key);
  } catch (const InputError& e) {
    throw InputError(located(origin, e.what()));
  }
  origins[key] = origin;
}

// Keys isph no longer reads, and what took their place.
struct RetiredKey {
  std::string_view section, name, instead;
};
constexpr std::array<RetiredKey, 1> retired_keys{{
    {"numerics", "ppe_ranks",
     "the helper ranks of the pressure solve are gone: a run on N processes, every phase distributed, is "
     "started as `mpirun -np N isph run CASE` (README, \"On several MPI ranks\"); remove the key"},
}};

}  // namespace

bool is_retired_key(std::string_view key) {
  return std::any_of(retired_keys.begin(), retired_keys.end(), [&](const RetiredKey& k) {
    return key.size() == k.section.size() + 1 + k.name.size() && key.starts_with(k.section) &&
           key[k.section.size()] == '.' && key.ends_with(k.name);
  });
}

namespace {

// A key of the other dimension's cases alone (domain.depth in 2D): the message says which dimension takes it.
// A retired key says what replaced it.
template <int D>
std::string unknown_key_message(std::string_view section, const std::string& prefix, std::string_view name) {
  for (const RetiredKey& key : retired_keys)
    if (key.section == section && key.name == name)
      return fmt::format("\"{}.{}\" is retired: {}", prefix, name, key.instead);
  constexpr int other = 5 - D;
  const bool of_other = other == 3 ? find_key<3>(section, name) != nullptr : find_key<2>(section, name) != nullptr;
  if (of_other)
    return fmt::format("\"{}.{}\" is a key of a {}D case: this case has domain.dimension = {}{}", prefix, name, other,
                       D, other == 3 ? " (set domain.dimension = 3 for a box in space)" : "");
  return fmt::format("unknown key \"{}.{}\"{}", prefix, name, suggestion<D>(section, name));
}

template <int D>
void read_table(const toml::table& table, std::string_view section, const std::string& prefix, Model<D>& c,
                std::size_t body, Origins& origins) {
  for (const auto& [name, node] : table)
    if (find_key<D>(section, name.str()) == nullptr)
      throw InputError(located(origin_of(name.source()), unknown_key_message<D>(section, prefix, name.str())));
  for (const KeySpec<D>& spec : keys<D>()) {
    if (spec.section != section) continue;
    if (const toml::node* node = table.get(spec.name))
      read_key(spec, *node, c, body, fmt::format("{}.{}", prefix, spec.name), origins);
  }
}

template <int D>
void read_bodies(const toml::node& node, Model<D>& c, Origins& origins) {
  const toml::array* list = node.as_array();
  if (list == nullptr || !list->is_array_of_tables())
    throw InputError(located(origin_of(node.source()), "bodies must be a list of tables: write [[bodies]]"));
  c.bodies.resize(list->size());
  for (std::size_t i = 0; i < list->size(); ++i)
    read_table(*list->get(i)->as_table(), "bodies", fmt::format("bodies.{}", i), c, i, origins);
}

template <int D>
Model<D> convert(const toml::table& root, Origins& origins) {
  Model<D> c;
  for (const auto& [name, node] : root) {
    const std::string section(name.str());
    const bool known = std::find(kSections.begin(), kSections.end(), section) != kSections.end();
    if (section == "bodies") {
      read_bodies(node, c, origins);
    } else if (known && node.is_table()) {
      read_table(*node.as_table(), section, section, c, std::size_t{0}, origins);
    } else {
      const std::string what = known ? fmt::format("{} must be a section [{}]", section, section)
                               : node.is_table()
                                   ? fmt::format("unknown section \"[{}]\"", section)
                                   : fmt::format("unknown key \"{}\" outside any section", section);
      throw InputError(located(origin_of(name.source()), what));
    }
  }
  return c;
}

// Applies one --set override and removes the keys it replaces (numerics.blending: both blendings).
void apply_set(toml::table& root, std::string_view assignment) {
  const OverrideTarget target = apply_override(root, assignment);
  if (const KeySpec<2>* spec = find_key<2>(target.section, target.key))  // the same in 3D
    for (std::string_view covered : spec->covers) target.table->erase(covered);
}

// ---- A case in physical units ([physical]): Re from the fluid's properties, every key that has a dimension
// and was written in the file divided by its scale (L, U, L/U, rho_f U^2 / L; docs/case-file.md). The
// resolution is a number of particles per L in either units.

double factor(Dimension d, const PhysicalScales& s) {
  const double L = s.length, U = s.velocity_scale();
  switch (d) {
    case Dimension::length:
      return 1.0 / L;
    case Dimension::time:
      return U / L;
    case Dimension::rate:
      return L / U;
    case Dimension::velocity:
      return 1.0 / U;
    case Dimension::force_density:
      return L / (s.density * U * U);
    case Dimension::none:
      break;
  }
  return 1.0;
}

template <int D>
void to_case_units(Model<D>& c, const Origins& origins) {
  const PhysicalScales& s = *c.physical;
  if (origins.count("fluid.reynolds"))
    throw InputError(located(origins, "fluid.reynolds",
                             "fluid.reynolds cannot be given with [physical], which sets Re = rho U L / mu"));
  if (!(s.velocity_scale() > 0.0))
    throw InputError("physical: give gravity (U = sqrt(g L)) or a reference velocity");
  if (s.gravity == 0.0) {
    if (origins.count("forcing.gravity") && norm2(c.forcing.gravity) != 0.0)
      throw InputError(located(origins, "forcing.gravity",
                               fmt::format("forcing.gravity must be {} when [physical] gives no gravity",
                                           D == 2 ? "[0, 0]" : "[0, 0, 0]")));
    c.forcing.gravity = {};
  }
  c.fluid.reynolds = s.reynolds();
  for (const KeySpec<D>& spec : keys<D>()) {
    if (!spec.rescale) continue;
    const std::size_t count = spec.section == "bodies" ? c.bodies.size() : 1;
    for (std::size_t body = 0; body < count; ++body)
      if (origins.count(key_path(spec, std::to_string(body))))
        spec.rescale(c, body, factor(spec.dimension, s));
  }
}

toml::table parse_document(std::string_view text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw InputError(located(origin_of(e.source()), fmt::format("malformed TOML: {}", e.description())));
  }
}

// domain.dimension, which chooses the model the rest is read into: 2 unless the case says 3.
int case_dimension(const toml::table& root) {
  const toml::node* node = root.at_path("domain.dimension").node();
  if (node == nullptr) return 2;
  int d = 0;
  try {
    read_into(d, *node, "domain.dimension");
  } catch (const InputError& e) {
    throw InputError(located(origin_of(node->source()), e.what()));
  }
  if (d != 2 && d != 3)
    throw InputError(located(origin_of(node->source()),
                             fmt::format("domain.dimension = {} is out of range: it must be 2 or 3", d)));
  return d;
}

toml::table parsed_case(std::string_view text, const std::string& source, const std::vector<std::string>& overrides) {
  toml::table root = parse_document(text, source);
  for (const std::string& assignment : overrides) apply_set(root, assignment);
  return root;
}

template <int D>
Model<D> model_of(const toml::table& root, std::string name) {
  if (const int d = case_dimension(root); d != D)
    throw InputError(fmt::format("domain.dimension = {}: this command reads cases of dimension {} alone", d, D));
  Origins origins;
  Model<D> c = convert<D>(root, origins);
  c.name = std::move(name);
  if constexpr (D == 3)
    if (!origins.count("domain.depth"))
      throw InputError("domain.depth: a 3D case (domain.dimension = 3) gives the depth of its box, along z");
  if (c.physical) to_case_units(c, origins);
  check_model(c, origins);
  return c;
}

AnyModel any_model_of(const toml::table& root, std::string name) {
  if (case_dimension(root) == 3) return model_of<3>(root, std::move(name));
  return model_of<2>(root, std::move(name));
}

std::string file_text(const std::filesystem::path& path) {
  std::error_code error;
  std::ifstream in(path, std::ios::binary);
  if (!std::filesystem::is_regular_file(path, error) || !in)
    throw InputError(fmt::format("cannot open case file \"{}\"", path.string()));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

template <int D>
Model<D> read_case_file(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  return model_of<D>(parsed_case(file_text(path), path.string(), overrides), path.stem().string());
}

AnyModel read_any_case_file(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  return any_model_of(parsed_case(file_text(path), path.string(), overrides), path.stem().string());
}

template <int D>
Model<D> read_case_string(std::string_view toml_text, const std::vector<std::string>& overrides, std::string name) {
  return model_of<D>(parsed_case(toml_text, name, overrides), name);
}

AnyModel read_any_case_string(std::string_view toml_text, const std::vector<std::string>& overrides,
                              std::string name) {
  return any_model_of(parsed_case(toml_text, name, overrides), name);
}

template <int D>
void validate(const Model<D>& c) {
  check_model(c, Origins{});
}

#define ISPH_CASE_FILE(D)                                                                                \
  template Model<D> read_case_file<D>(const std::filesystem::path&, const std::vector<std::string>&);    \
  template Model<D> read_case_string<D>(std::string_view, const std::vector<std::string>&, std::string); \
  template void validate(const Model<D>&);
ISPH_CASE_FILE(2)
ISPH_CASE_FILE(3)
#undef ISPH_CASE_FILE

}  // namespace isph
