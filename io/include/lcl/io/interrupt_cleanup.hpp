#pragma once
/// @file interrupt_cleanup.hpp
/// Files lcl is writing (the `.tmp` of writeFileAtomically, the staged files of OutputFiles)
/// are removed when the process ends normally or by an exception. removeTemporaryFilesOnSignal()
/// extends that to SIGINT, SIGTERM, SIGHUP and SIGPIPE (a closed output pipe): their handler
/// removes the files being written, then ends the process by the signal as its default action
/// would. The commit of OutputFiles
/// holds these signals back until its renames are done (in every thread), so that the outputs
/// are either all the previous ones or all the new ones. A library does not take over signals by
/// itself: the `lcl` tool calls this at start, an application may.

#include <string>

namespace lcl::io {

/// Installs the handlers (once; a signal whose disposition is "ignore" stays ignored).
void removeTemporaryFilesOnSignal();

namespace internal {

/// While alive, `path` (a file, or an empty directory with `directory`) is removed if one of
/// the signals above ends the process. Paths longer than 4095 bytes, or beyond 64 at once,
/// are not tracked (they are still removed on a normal exit).
class RemovedOnSignal {
 public:
  explicit RemovedOnSignal(const std::string& path, bool directory = false);
  ~RemovedOnSignal();
  RemovedOnSignal(RemovedOnSignal&& other) noexcept : slot_(other.slot_) { other.slot_ = -1; }
  RemovedOnSignal& operator=(RemovedOnSignal&&) = delete;
  RemovedOnSignal(const RemovedOnSignal&) = delete;
  RemovedOnSignal& operator=(const RemovedOnSignal&) = delete;

 private:
  int slot_ = -1;
};

}  // namespace internal
}  // namespace lcl::io
