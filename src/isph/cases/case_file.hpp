#pragma once
// Reading a case from TOML into the model (src/isph/model/): sections [domain], [boundaries], [fluid],
// [physical], [forcing], [initial], [[bodies]], [numerics], [output]; every key is listed once in
// case_keys.cpp, which serves the parser, the checks' messages and `isph --help` (describe_keys).
// Any failure throws InputError with a message naming the dotted key and, where known, the file and line.
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "isph/model/model.hpp"

namespace isph {

// A case of either dimension, as domain.dimension (default 2) says.
using AnyModel = std::variant<Model<2>, Model<3>>;

// Parses the file, applies the "key=value" overrides (--set), validates. Model::name is the file's stem.
// A case of another dimension than D is an InputError naming domain.dimension.
template <int D = 2>
Model<D> read_case_file(const std::filesystem::path& path, const std::vector<std::string>& overrides = {});
// The same for a case of either dimension.
AnyModel read_any_case_file(const std::filesystem::path& path, const std::vector<std::string>& overrides = {});

// The same from TOML text; `name` becomes Model::name and stands for the file in messages.
template <int D = 2>
Model<D> read_case_string(std::string_view toml_text, const std::vector<std::string>& overrides = {},
                          std::string name = "case");
AnyModel read_any_case_string(std::string_view toml_text, const std::vector<std::string>& overrides = {},
                              std::string name = "case");

// The checks of case_checks.hpp: every key in its allowed range, sides that pair and walls that move along
// themselves, bodies inside the box with one particle spacing to spare from every wall, no two bodies
// overlapping, initial-velocity expressions that parse. Throws InputError naming the key.
template <int D>
void validate(const Model<D>& c);

// Every key with its meaning, units, allowed values and default: the text of `isph --help` (the 2D keys,
// then those of a 3D case alone).
std::string describe_keys();

// The dotted name of every key, bodies written "bodies.N.<key>", in the order describe_keys lists them.
std::vector<std::string> key_names();
// Whether "section.name" is a key isph no longer reads (numerics.ppe_ranks): a case that sets it is refused
// with what replaced it, and a checkpoint that lists it resumes without it.
bool is_retired_key(std::string_view key);
// Every key with the value the model holds, as the case file would write it ("numerics.cfl", "0.25"), in
// the order of describe_keys, each body's keys as "bodies.<b>.<key>": what a checkpoint records of its case.
template <int D>
std::vector<std::pair<std::string, std::string>> model_listing(const Model<D>& c);

}  // namespace isph
