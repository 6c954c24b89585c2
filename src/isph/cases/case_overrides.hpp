#pragma once
// Command-line overrides "dotted.key=value" (--set), applied to a case's TOML tree before it is read, so
// that they pass the same strict checks as the file. Internal to the case reader (case_file.cpp).
#include <toml++/toml.h>

#include <string>
#include <string_view>

namespace isph {

// The source name that values set by an override carry, so that messages can say "(from --set)".
inline constexpr std::string_view kFromSet = "--set";

// Where an override wrote its value: `key` of `table`, in the top-level section `section`.
struct OverrideTarget {
  toml::table* table = nullptr;
  std::string section;  // "numerics", "bodies", ...
  std::string key;      // the last name of the path
};

// Sets one value: `numerics.resolution=10`, `bodies.0.center=[3.0, 16.0]`, `numerics.kernel=cubic` (a word
// that is not TOML is a string). Missing sections are created, and index N of a list of N tables appends
// one (a new body). Throws InputError for a missing '=', an empty name or an index out of range.
OverrideTarget apply_override(toml::table& root, std::string_view assignment);

}  // namespace isph
