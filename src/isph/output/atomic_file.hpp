#pragma once
#include <filesystem>
#include <string_view>

namespace isph {

// Write to PATH.tmp, then rename over PATH, so that a reader never sees a half-written file.
void write_file_atomically(const std::filesystem::path& path, std::string_view contents);

}  // namespace isph
