// A file replaced whole or not at all (atomic_file.hpp).
#include "isph/output/atomic_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace isph {

void write_file_atomically(const std::filesystem::path& path, std::string_view contents) {
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  int fd = open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  // What fails (a full disk, a file-size limit) takes the part written with it: PATH stays as it was.
  auto fail = [&](const std::string& action) {
    const int error = errno != 0 ? errno : EIO;
    if (fd >= 0) close(fd);
    unlink(tmp.c_str());
    throw std::runtime_error(fmt::format("cannot {}: {}", action, std::strerror(error)));
  };
  const std::string writing = fmt::format("write '{}'", path.string());
  if (fd < 0) fail(writing);
  for (std::size_t written = 0; written < contents.size();) {
    errno = 0;
    const ssize_t n = write(fd, contents.data() + written, contents.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail(writing);
    written += static_cast<std::size_t>(n);
  }
  if (fsync(fd) != 0) fail(writing);  // on disk before it replaces PATH: after a crash, one or the other
  const int closed = close(fd);
  fd = -1;
  if (closed != 0) fail(writing);
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    fail(fmt::format("rename '{}' to '{}'", tmp.string(), path.string()));
}

}  // namespace isph
