#pragma once
/// @file atomic_file.hpp
/// Writing a file so that readers never see it half-written: the content goes to
/// `<path>.tmp` in the same directory, is flushed and checked, and only then renamed onto
/// `path` (rename within one directory is atomic on POSIX). On any failure, including an
/// exception thrown by the caller's writer, the temporary file is removed and an existing
/// file at `path` is left untouched.
///
/// A symbolic link is followed, hop by hop: the file it points to is replaced (or created, for a
/// dangling link) and the link stays. /dev/stdout, /dev/stderr, /dev/fd/N and /proc/self/fd/N
/// are this process's open descriptors and are written into as they are (a redirection to a
/// file, `>> log`, keeps its position). Another device or a FIFO (a named pipe) is opened and
/// written into, since renaming onto it would replace the node itself; a socket cannot be opened.

#include <functional>
#include <ostream>
#include <string>

namespace lcl::io {

/// Where writing `path` goes: `path` itself or the file its symbolic links lead to, or, with
/// `stream` set, something to write into directly: an open descriptor of this process
/// (`descriptor` >= 0) or a device or FIFO at `path`.
struct OutputTarget {
  std::string path;
  bool stream = false;
  int descriptor = -1;
};
OutputTarget resolveOutputTarget(const std::string& path);

/// Whether writing `a` and writing `b` replace one file, however each is spelled (relative or
/// absolute, through symbolic links, existing or to be created). Two stream targets never do:
/// two outputs into one terminal, pipe or open descriptor are written one after the other.
bool sameOutputFile(const std::string& a, const std::string& b);

/// Throws lcl::Error naming `path` unless an output can go there: a stream target, or a file
/// (not a directory) in a directory this process may write into. For a command to check its
/// output paths before a long run rather than after it.
void checkOutputPath(const std::string& path);

/// What writeFileAtomically appends to the path of the file it writes first.
inline constexpr const char* kTemporarySuffix = ".tmp";

/// Calls `write` on a stream to `<path>.tmp`, then renames it to `path` (a stream target of
/// resolveOutputTarget is written directly). Throws lcl::Error
/// naming the path and the system's reason if the file cannot be created, written or renamed;
/// rethrows whatever `write` throws. Either way nothing is left at `<path>.tmp`.
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

}  // namespace lcl::io
