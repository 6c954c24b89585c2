#pragma once
// Variants chosen by name: one small table per choice, shared by the case reader, --help and the docs.
#include <algorithm>
#include <array>
#include <string>
#include <string_view>

#include "isph/core/errors.hpp"

namespace isph {

template <class E>
struct Named {
  std::string_view name;
  E value;
  std::string_view meaning;
};

template <class E, std::size_t N>
std::string names_of(const std::array<Named<E>, N>& table) {
  std::string out;
  for (const auto& entry : table) {
    if (!out.empty()) out += ", ";
    out += '"';
    out += entry.name;
    out += '"';
  }
  return out;
}

template <class E, std::size_t N>
E parse_variant(const std::array<Named<E>, N>& table, std::string_view name, std::string_view key) {
  const auto it = std::find_if(table.begin(), table.end(), [&](const auto& e) { return e.name == name; });
  if (it == table.end())
    throw InputError("unknown value \"" + std::string(name) + "\" for " + std::string(key) + " (expected one of " +
                     names_of(table) + ")");
  return it->value;
}

template <class E, std::size_t N>
std::string_view name_of(const std::array<Named<E>, N>& table, E value) {
  for (const auto& e : table)
    if (e.value == value) return e.name;
  return "?";
}

}  // namespace isph
