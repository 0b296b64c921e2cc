#include "lcl/io/output_files.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "lcl/core/exceptions.hpp"
#include "lcl/io/atomic_file.hpp"
#include "signals_held.hpp"

namespace lcl::io {
namespace fs = std::filesystem;
namespace {

std::string besideWithPrefix(const std::string& target, const char* prefix) {
  const fs::path path(target);
  return (path.parent_path() / (prefix + path.filename().string())).string();
}

[[noreturn]] void throwIoError(const std::string& what, const std::string& path, int error,
                               const std::string& note = "") {
  throw Error("cannot " + what + " '" + path + "': " + std::strerror(error) + note);
}

/// A new directory only this process's user can write into, for staging a stream target.
std::string privateDirectory(const std::string& target) {
  std::string pattern = (fs::temp_directory_path() / "lcl-staged-XXXXXX").string();
  if (::mkdtemp(pattern.data()) == nullptr) {
    throwIoError("create a staging directory for", target, errno);
  }
  return pattern;
}

}  // namespace

void OutputFiles::removeStaged() {
  for (const Entry& entry : entries_) {
    std::remove(entry.staged.c_str());
    if (!entry.private_dir.empty()) ::rmdir(entry.private_dir.c_str());
  }
}

OutputFiles::~OutputFiles() {
  if (!committed_) removeStaged();
}

std::string OutputFiles::stage(const std::string& requested) {
  const OutputTarget resolved = resolveOutputTarget(requested);
  const std::string& target = resolved.path;
  for (const Entry& other : entries_) {
    if (sameOutputFile(other.target, target)) {
      throw Error("'" + requested + "' is given for two outputs");
    }
  }
  Entry entry;
  entry.target = target;
  if (resolved.stream) {
    entry.private_dir = privateDirectory(requested);
    removed_on_signal_.emplace_back(entry.private_dir, true);
    // Named as requested: a writer that picks the format by extension sees the one asked for.
    entry.staged = (fs::path(entry.private_dir) / fs::path(requested).filename()).string();
  } else {
    entry.staged = besideWithPrefix(target, ".lcl-staged-");
    entry.backup = besideWithPrefix(target, ".lcl-previous-");
  }
  removed_on_signal_.emplace_back(entry.staged);
  entries_.push_back(entry);
  return entry.staged;
}

void OutputFiles::write(const std::string& target,
                        const std::function<void(const std::string&)>& write) {
  const std::string staged = stage(target);
  try {
    write(staged);
  } catch (const Error& error) {
    std::string message = error.what();
    for (const std::string& internal : {staged + kTemporarySuffix, staged}) {
      const std::string quoted = "'" + internal + "'";
      for (std::size_t at = message.find(quoted); at != std::string::npos;
           at = message.find(quoted, at + target.size() + 2)) {
        message.replace(at, quoted.size(), "'" + target + "'");
      }
    }
    throw Error(message);
  }
}

void OutputFiles::commit() {
  for (const Entry& entry : entries_) {
    std::error_code error;
    if (!fs::is_regular_file(entry.staged, error)) {
      throw Error("cannot replace '" + entry.target + "': its new content was not written");
    }
    if (fs::is_directory(entry.target, error)) {
      throw Error("cannot replace '" + entry.target + "': it is a directory");
    }
  }
  // Open descriptors, devices and FIFOs first: writing into them cannot be undone, and a failure
  // there (a full device) leaves every file as it was.
  for (const Entry& entry : entries_) {
    if (entry.private_dir.empty()) continue;
    std::ifstream in(entry.staged, std::ios::binary);
    if (!in) throwIoError("read", entry.staged, errno);
    writeFileAtomically(entry.target, [&](std::ostream& os) {
      if (in.peek() != std::ifstream::traits_type::eof()) os << in.rdbuf();
    });
  }
  // Each file target is moved aside, then the staged file onto it; a failure undoes the moves
  // made. A signal waits until they are done or undone (removeTemporaryFilesOnSignal).
  const internal::SignalsHeld held;
  std::vector<bool> had_previous(entries_.size(), false);
  std::size_t done = 0;
  // Returns what it could not put back, for the error message (nothing is lost: a previous
  // content that cannot be moved back stays at its backup path).
  auto undo = [&]() {
    std::string unrestored;
    for (std::size_t k = done + 1; k-- > 0;) {
      const Entry& entry = entries_[k];
      if (!entry.private_dir.empty()) continue;
      if (k < done) std::rename(entry.target.c_str(), entry.staged.c_str());
      if (had_previous[k] && std::rename(entry.backup.c_str(), entry.target.c_str()) != 0) {
        unrestored += "; the previous '" + entry.target + "' is kept as '" + entry.backup + "'";
      }
    }
    return unrestored;
  };
  for (; done < entries_.size(); ++done) {
    const Entry& entry = entries_[done];
    if (!entry.private_dir.empty()) continue;
    std::error_code error;
    if (fs::exists(entry.target, error)) {
      if (std::rename(entry.target.c_str(), entry.backup.c_str()) != 0) {
        const int code = errno;
        throwIoError("move aside", entry.target, code, undo());
      }
      had_previous[done] = true;
    }
    if (std::rename(entry.staged.c_str(), entry.target.c_str()) != 0) {
      const int code = errno;
      throwIoError("rename onto", entry.target, code, undo());
    }
  }
  committed_ = true;
  for (std::size_t k = 0; k < entries_.size(); ++k) {
    if (had_previous[k]) std::remove(entries_[k].backup.c_str());
  }
  removeStaged();  // the stream targets' staged copies (the others were moved)
  removed_on_signal_.clear();
}

void prepareOutputDirectory(const std::string& path) {
  std::error_code error;
  fs::create_directories(path, error);
  std::error_code ignored;
  if (!fs::is_directory(path, ignored)) {
    throw Error("cannot use '" + path + "' as the output directory: " +
                (error ? error.message() : std::string("it is not a directory")));
  }
  if (::access(path.c_str(), W_OK | X_OK) != 0) throwIoError("write into", path, errno);
}

OutputDirectory::OutputDirectory(const std::string& path) {
  // Every prefix of the path as given that does not exist yet is made by create_directories.
  fs::path prefix;
  for (const fs::path& component : fs::path(path)) {
    prefix /= component;
    std::error_code error;
    if (component == "." || component == ".." || fs::exists(prefix, error)) continue;
    created_.insert(created_.begin(), prefix.string());  // deepest first
  }
  try {
    prepareOutputDirectory(path);
  } catch (...) {
    removeCreated();
    throw;
  }
}

OutputDirectory::~OutputDirectory() {
  if (!kept_) removeCreated();
}

void OutputDirectory::removeCreated() const {
  for (const std::string& dir : created_) ::rmdir(dir.c_str());  // only directories, if empty
}

}  // namespace lcl::io
