// Making and trying a run's output directory (output_directory.hpp).
#include "isph/output/output_directory.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "isph/core/errors.hpp"

namespace isph {

void prepare_output_directory(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    throw InputError(fmt::format("cannot create the output directory '{}': {}", dir.string(), ec.message()));
  if (!std::filesystem::is_directory(dir, ec))
    throw InputError(fmt::format("the output directory '{}' is not a directory", dir.string()));
  // Permissions alone do not tell (root writes anywhere, a read-only file system refuses everyone): try.
  const std::filesystem::path probe = dir / ".isph-write-test";
  const int fd = open(probe.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0)
    throw InputError(
        fmt::format("cannot write in the output directory '{}': {}", dir.string(), std::strerror(errno)));
  close(fd);
  unlink(probe.c_str());
}

}  // namespace isph
