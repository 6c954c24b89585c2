#pragma once
// The output directory of a run, made and tried before the set-up, so that a path that cannot be written is
// refused at once with its reason, not after the set-up or at the first output.
#include <filesystem>

namespace isph {

// Makes the directory (and its parents) and writes and removes a file in it; InputError naming the path and
// the reason where either fails.
void prepare_output_directory(const std::filesystem::path& dir);

}  // namespace isph
