#pragma once
// Special files for the output tests: a named pipe opened for reading without blocking before
// anything writes to it (a writer can open it, and a test never hangs when none does), and a
// private copy of /dev/full.

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <string>

namespace lcl::io::testing {

class FifoReader {
 public:
  /// Makes the FIFO at `path` and opens it; `ok()` tells whether both worked.
  explicit FifoReader(const std::string& path) {
    if (::mkfifo(path.c_str(), 0600) == 0) fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK);
  }
  ~FifoReader() {
    if (fd_ >= 0) ::close(fd_);
  }
  FifoReader(const FifoReader&) = delete;
  FifoReader& operator=(const FifoReader&) = delete;

  bool ok() const { return fd_ >= 0; }

  /// What has been written into the pipe so far (it holds up to 64 KiB).
  std::string received() const {
    std::string text;
    char buffer[4096];
    ssize_t n = 0;
    while ((n = ::read(fd_, buffer, sizeof(buffer))) > 0)
      text.append(buffer, static_cast<std::size_t>(n));
    return text;
  }

 private:
  int fd_ = -1;
};

/// Makes at `path` a character device like /dev/full (every write fails with ENOSPC), so that
/// a test never touches the system's own; returns false where this process may not (not root).
inline bool makeFullDevice(const std::string& path) {
  return ::mknod(path.c_str(), S_IFCHR | 0600, makedev(1, 7)) == 0;
}

}  // namespace lcl::io::testing
