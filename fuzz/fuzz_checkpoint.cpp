// Fuzz target: a checkpoint file (restart/checkpoint_file.hpp), read back as `isph resume` reads one.
// Refusing it with an InputError is the reader's job; any other exception, a crash, a leak or a hang is a
// finding. The first byte chooses what is fuzzed: even, the file as it comes (the seal of its user block
// must hold, so damaged bytes are refused before HDF5 sees them); odd, the rest sealed anew first, so that
// the mutations reach HDF5's reading and isph's checks of what it holds.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "isph/core/errors.hpp"
#include "isph/restart/checkpoint_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  if (data[0] % 2 == 1) isph::seal_checkpoint(bytes);
  const auto file = std::filesystem::temp_directory_path() /
                    ("isph_fuzz_checkpoint_" + std::to_string(::getpid()) + ".h5");
  std::ofstream(file, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  try {
    isph::read_checkpoint(file);
  } catch (const isph::InputError&) {
  }
  std::filesystem::remove(file);
  return 0;
}
