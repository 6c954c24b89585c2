// --set overrides on a TOML tree; see case_overrides.hpp.
#include "isph/cases/case_overrides.hpp"

#include <fmt/format.h>

#include <charconv>
#include <optional>
#include <vector>

#include "isph/core/errors.hpp"

namespace isph {
namespace {

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  return first == std::string_view::npos ? "" : s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

struct Assignment {
  std::string text;               // as given
  std::vector<std::string> path;  // "bodies.0.center" -> {"bodies", "0", "center"}
  std::string value;
};

InputError bad_override(const Assignment& a, std::string_view why) {
  return InputError(fmt::format("bad --set \"{}\": {}", a.text, why));
}

Assignment split_assignment(std::string_view text) {
  Assignment a{std::string(text), {}, {}};
  const auto equals = text.find('=');
  if (equals == std::string_view::npos)
    throw bad_override(a, "expected key=value, e.g. numerics.resolution=12");
  a.value = trim(text.substr(equals + 1));
  const std::string_view key = trim(text.substr(0, equals));
  for (std::size_t start = 0, dot = 0; dot != std::string_view::npos; start = dot + 1) {
    dot = key.find('.', start);
    a.path.emplace_back(trim(key.substr(start, dot == std::string_view::npos ? dot : dot - start)));
    if (a.path.back().empty()) throw bad_override(a, "empty name in the key");
  }
  return a;
}

std::optional<std::size_t> index_of(std::string_view segment) {
  std::size_t index = 0;
  const auto [end, error] = std::from_chars(segment.data(), segment.data() + segment.size(), index);
  if (error != std::errc{} || end != segment.data() + segment.size()) return std::nullopt;
  return index;
}

// The child a.path[k] of `parent`, created when missing; index size() of a list appends a table (a body).
toml::node& step_into(toml::node& parent, const Assignment& a, std::size_t k) {
  const std::string& segment = a.path[k];
  if (toml::table* table = parent.as_table()) {
    if (!table->contains(segment)) {
      if (index_of(a.path[k + 1]))
        table->insert(segment, toml::array{});
      else
        table->insert(segment, toml::table{});
    }
    return *table->get(segment);
  }
  const std::optional<std::size_t> index = index_of(segment);
  toml::array* list = parent.as_array();
  if (list == nullptr || !index) throw bad_override(a, fmt::format("\"{}\" is not a section", a.path[k - 1]));
  if (*index == list->size()) list->push_back(toml::table{});
  if (*index > list->size())
    throw bad_override(a, fmt::format("index {} is out of range: {} has {} (index {} appends one)", *index,
                                      a.path[k - 1], list->size(), list->size()));
  return *list->get(*index);
}

// The value as TOML ("v = <value>"), or as a string where it is not TOML: numerics.kernel=cubic.
toml::table parse_value(const std::string& value) {
  try {
    toml::table holder = toml::parse("v = " + value, kFromSet);
    if (holder.size() == 1 && holder.contains("v")) return holder;
  } catch (const toml::parse_error&) {
  }
  toml::table holder;
  holder.insert("v", value);
  return holder;
}

}  // namespace

OverrideTarget apply_override(toml::table& root, std::string_view assignment) {
  const Assignment a = split_assignment(assignment);
  toml::node* parent = &root;
  for (std::size_t k = 0; k + 1 < a.path.size(); ++k) parent = &step_into(*parent, a, k);
  toml::table* table = parent->as_table();
  if (table == nullptr) throw bad_override(a, "give the whole array, e.g. bodies.0.center=[3, 16]");
  toml::table holder = parse_value(a.value);
  table->insert_or_assign(a.path.back(), std::move(*holder.get("v")));  // a move keeps the "--set" source
  return {table, a.path.front(), a.path.back()};
}

}  // namespace isph
