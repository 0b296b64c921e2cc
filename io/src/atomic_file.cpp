#include "lcl/io/atomic_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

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

void writeStream(const std::string& path, const std::function<void(std::ostream&)>& write) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throwIoError("open", path, errno);
  write(out);
  out.flush();
  if (!out) throwIoError("write", path, errno);
  out.close();
  if (out.fail()) throwIoError("close", path, errno);
}

}  // namespace

OutputTarget resolveOutputTarget(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::file_status status = fs::status(path, error);  // through symbolic links
  if (fs::exists(status) && !fs::is_regular_file(status) && !fs::is_directory(status)) {
    return {path, true};
  }
  if (fs::is_symlink(fs::symlink_status(path, error))) {
    const fs::path resolved = fs::weakly_canonical(path, error);
    if (!error) return {resolved.string(), false};
  }
  return {path, false};
}

void writeFileAtomically(const std::string& target,
                         const std::function<void(std::ostream&)>& write) {
  const auto [path, stream] = resolveOutputTarget(target);
  if (stream) {
    writeStream(path, write);
    return;
  }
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
