#pragma once
/// @file atomic_file.hpp
/// Writing a file so that readers never see it half-written: the content goes to
/// `<path>.tmp` in the same directory, is flushed and checked, and only then renamed onto
/// `path` (rename within one directory is atomic on POSIX). On any failure, including an
/// exception thrown by the caller's writer, the temporary file is removed and an existing
/// file at `path` is left untouched.

#include <functional>
#include <ostream>
#include <string>

namespace lcl::io {

/// Calls `write` on a stream to `<path>.tmp`, then renames it to `path`. Throws lcl::Error
/// naming the path and the system's reason if the file cannot be created, written or renamed;
/// rethrows whatever `write` throws. Either way nothing is left at `<path>.tmp`.
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

}  // namespace lcl::io
