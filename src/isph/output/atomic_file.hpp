#pragma once
// Files written whole or not at all: the summary, the snapshots and their series.
#include <filesystem>
#include <string_view>

namespace isph {

// Write to PATH.tmp, flush it to disk, then rename it over PATH, so that a reader never sees a half-written
// file; std::runtime_error naming the file and the reason where that fails, PATH.tmp removed.
void write_file_atomically(const std::filesystem::path& path, std::string_view contents);

}  // namespace isph
