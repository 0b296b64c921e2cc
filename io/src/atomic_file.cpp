#include "lcl/io/atomic_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "lcl/core/exceptions.hpp"

namespace lcl::io {
namespace {

// Removes the temporary file unless released: the cleanup for every early exit.
class TemporaryFileGuard {
 public:
  explicit TemporaryFileGuard(std::string path) : path_(std::move(path)) {}
  ~TemporaryFileGuard() {
    if (!released_) std::remove(path_.c_str());
  }
  TemporaryFileGuard(const TemporaryFileGuard&) = delete;
  TemporaryFileGuard& operator=(const TemporaryFileGuard&) = delete;
  void release() { released_ = true; }

 private:
  std::string path_;
  bool released_ = false;
};

[[noreturn]] void throwIoError(const std::string& what, const std::string& path, int error) {
  throw Error("cannot " + what + " '" + path + "': " + std::strerror(error));
}

}  // namespace

void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  const std::string tmp_path = path + ".tmp";
  std::ofstream out(tmp_path, std::ios::binary | std::ios::trunc);
  if (!out) throwIoError("create", tmp_path, errno);
  TemporaryFileGuard guard(tmp_path);

  write(out);
  out.flush();
  if (!out) throwIoError("write", tmp_path, errno);
  out.close();
  if (out.fail()) throwIoError("close", tmp_path, errno);

  if (std::rename(tmp_path.c_str(), path.c_str()) != 0) throwIoError("rename onto", path, errno);
  guard.release();
}

}  // namespace lcl::io
