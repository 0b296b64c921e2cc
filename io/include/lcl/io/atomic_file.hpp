#pragma once
/// @file atomic_file.hpp
/// Writing a file so that readers never see it half-written: the content goes to
/// `<path>.tmp` in the same directory, is flushed and checked, and only then renamed onto
/// `path` (rename within one directory is atomic on POSIX). On any failure, including an
/// exception thrown by the caller's writer, the temporary file is removed and an existing
/// file at `path` is left untouched.
///
/// A symbolic link is followed: the file it points to is replaced and the link stays. A
/// device, FIFO or socket (`--json /dev/stdout`, a named pipe) is written into directly, since
/// renaming onto it would replace the node itself.

#include <functional>
#include <ostream>
#include <string>

namespace lcl::io {

/// Where writing `path` goes: `path` itself, the file a symbolic link at `path` points to,
/// or, with `stream` set, a device, FIFO or socket to write into directly.
struct OutputTarget {
  std::string path;
  bool stream = false;
};
OutputTarget resolveOutputTarget(const std::string& path);

/// Calls `write` on a stream to `<path>.tmp`, then renames it to `path` (a stream target of
/// resolveOutputTarget is written directly). Throws lcl::Error
/// naming the path and the system's reason if the file cannot be created, written or renamed;
/// rethrows whatever `write` throws. Either way nothing is left at `<path>.tmp`.
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

}  // namespace lcl::io
