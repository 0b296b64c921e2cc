#include "lcl/io/atomic_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "lcl/core/exceptions.hpp"
#include "lcl/io/interrupt_cleanup.hpp"

namespace lcl::io {
namespace {

/// Removes the temporary file unless released: at scope exit, and on a signal
/// (removeTemporaryFilesOnSignal).
class TemporaryFileGuard {
 public:
  explicit TemporaryFileGuard(std::string path) : path_(std::move(path)), on_signal_(path_) {}
  ~TemporaryFileGuard() {
    if (!released_) std::remove(path_.c_str());
  }
  TemporaryFileGuard(const TemporaryFileGuard&) = delete;
  TemporaryFileGuard& operator=(const TemporaryFileGuard&) = delete;
  void release() { released_ = true; }

 private:
  std::string path_;
  internal::RemovedOnSignal on_signal_;
  bool released_ = false;
};

[[noreturn]] void throwIoError(const std::string& what, const std::string& path, int error) {
  throw Error("cannot " + what + " '" + path + "': " + std::strerror(error));
}

/// Calls `write` on the opened `out` (the file at `path`), then flushes and closes it.
void writeAndClose(std::ofstream& out, const std::string& path,
                   const std::function<void(std::ostream&)>& write) {
  write(out);
  out.flush();
  if (!out) throwIoError("write", path, errno);
  out.close();
  if (out.fail()) throwIoError("close", path, errno);
}

/// N for /dev/stdout (1), /dev/stderr (2), /dev/fd/N and /proc/self/fd/N; else -1.
int inheritedDescriptor(const std::string& path) {
  if (path == "/dev/stdout") return 1;
  if (path == "/dev/stderr") return 2;
  for (const char* prefix : {"/dev/fd/", "/proc/self/fd/"}) {
    const std::size_t n = std::strlen(prefix);
    if (path.size() <= n || path.compare(0, n, prefix) != 0) continue;
    int descriptor = 0;
    const char* end = path.data() + path.size();
    const auto [rest, failure] = std::from_chars(path.data() + n, end, descriptor);
    if (failure == std::errc() && rest == end) return descriptor;
  }
  return -1;
}

/// The whole content, then one write loop into the open `descriptor` (named `path`).
void writeDescriptor(int descriptor, const std::string& path,
                     const std::function<void(std::ostream&)>& write) {
  std::ostringstream buffer;
  write(buffer);
  const std::string text = buffer.str();
  std::fflush(nullptr);  // what the program printed before comes first (std::cout included)
  for (std::size_t done = 0; done < text.size();) {
    const ssize_t n = ::write(descriptor, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throwIoError("write", path, errno);
    done += static_cast<std::size_t>(n);
  }
}

}  // namespace

OutputTarget resolveOutputTarget(const std::string& path) {
  namespace fs = std::filesystem;
  // Follows the links one at a time: /dev/stdout -> /proc/self/fd/1 is an open descriptor of
  // this process (written as it is, not reopened, so `>> log` keeps appending), and a dangling
  // link names the file to create.
  fs::path current(path);
  for (int hop = 0; hop < 40; ++hop) {
    if (const int descriptor = inheritedDescriptor(current.string()); descriptor >= 0) {
      return {path, true, descriptor};
    }
    std::error_code error;
    if (!fs::is_symlink(fs::symlink_status(current, error))) break;
    const fs::path next = fs::read_symlink(current, error);
    if (error) break;
    current = next.is_absolute() ? next : current.parent_path() / next;
  }
  std::error_code error;
  const fs::file_status status = fs::status(current, error);
  if (fs::exists(status) && !fs::is_regular_file(status) && !fs::is_directory(status)) {
    return {current.string(), true};
  }
  return {current.string(), false};
}

bool sameOutputFile(const std::string& a, const std::string& b) {
  namespace fs = std::filesystem;
  const OutputTarget target_a = resolveOutputTarget(a);
  const OutputTarget target_b = resolveOutputTarget(b);
  if (target_a.stream || target_b.stream) return false;
  if (target_a.path == target_b.path) return true;
  // absolute() first: weakly_canonical leaves a relative path that does not exist relative,
  // and "x" and "./x" would then differ.
  auto comparable = [](const std::string& path) {
    std::error_code error;
    fs::path absolute = fs::absolute(path, error);
    if (error) return fs::path(path).lexically_normal();
    fs::path canonical = fs::weakly_canonical(absolute, error);
    return (error ? absolute : canonical).lexically_normal();
  };
  return comparable(target_a.path) == comparable(target_b.path);
}

void checkOutputPath(const std::string& path) {
  namespace fs = std::filesystem;
  const OutputTarget resolved = resolveOutputTarget(path);
  if (resolved.stream) return;
  const fs::path file(resolved.path);
  std::error_code ignored;
  if (fs::is_directory(file, ignored)) throw Error("cannot write '" + path + "': a directory");
  const fs::path dir = file.has_parent_path() ? file.parent_path() : fs::path(".");
  if (::access(dir.c_str(), W_OK | X_OK) != 0) {
    throw Error("cannot write '" + path + "': " + std::strerror(errno) + " (its directory '" +
                dir.string() + "')");
  }
}

void writeFileAtomically(const std::string& target,
                         const std::function<void(std::ostream&)>& write) {
  const OutputTarget resolved = resolveOutputTarget(target);
  const std::string& path = resolved.path;
  if (resolved.descriptor >= 0) {
    writeDescriptor(resolved.descriptor, path, write);
    return;
  }
  if (resolved.stream) {
    std::ofstream out(path, std::ios::binary);
    if (!out) throwIoError("open", path, errno);
    writeAndClose(out, path, write);
    return;
  }
  const std::string tmp_path = path + kTemporarySuffix;
  std::ofstream out(tmp_path, std::ios::binary | std::ios::trunc);
  if (!out) throwIoError("create", tmp_path, errno);
  TemporaryFileGuard guard(tmp_path);
  writeAndClose(out, tmp_path, write);

  if (std::rename(tmp_path.c_str(), path.c_str()) != 0) throwIoError("rename onto", path, errno);
  guard.release();
}

}  // namespace lcl::io
