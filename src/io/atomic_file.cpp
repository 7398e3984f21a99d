// SPDX-License-Identifier: MIT
// atomic_file.cpp — write_file_atomic: a temporary file next to the target,
// every write and the close checked, then rename(2) over the target. A reader
// of `path` sees the old file or the complete new one, never a partial file.
#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <string>

#include "nmc/io.h"

namespace nmc {
namespace {

Status write_error(const std::string& path, int error_number) {
  return io_error("cannot write " + path + ": " + std::strerror(error_number));
}

// Writes all of `bytes`, retrying short writes and EINTR. Returns 0 or errno.
int write_all(int fd, std::span<const std::uint8_t> bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    done += static_cast<std::size_t>(n);
  }
  return 0;
}

}  // namespace

Status write_file_atomic(const std::string& path, std::span<const std::uint8_t> bytes) {
  // Unique per process and per call, so concurrent writers (threads or
  // processes) to the same target never share a temporary.
  static std::atomic<unsigned long long> counter{0};
  const std::string temp = path + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);

  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) return write_error(path, errno);

  int error_number = write_all(fd, bytes);
  // fsync before rename: otherwise a crash soon after can leave an empty file
  // under the new name on some file systems.
  if (error_number == 0 && ::fsync(fd) != 0 && errno != EINVAL && errno != EROFS) error_number = errno;
  if (::close(fd) != 0 && error_number == 0) error_number = errno;
  if (error_number == 0 && ::rename(temp.c_str(), path.c_str()) != 0) error_number = errno;
  if (error_number != 0) {
    ::unlink(temp.c_str());
    return write_error(path, error_number);
  }
  return ok_status();
}

}  // namespace nmc
