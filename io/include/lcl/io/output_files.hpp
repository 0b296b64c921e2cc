#pragma once
/// @file output_files.hpp
/// Several output files replaced together, all or none: each is first written completely to a
/// staged path beside its target (same directory, same extension, so writers that pick a format
/// by extension still work), and commit() moves them into place only once every one exists.
/// A target replaced before a later move fails gets its previous content back. A symbolic
/// link is followed (the file it points to is replaced); an open descriptor, device or FIFO is
/// staged in a private temporary directory and written into first at commit() (what it
/// received cannot be taken back if a later move fails).
///
///     OutputFiles out;
///     out.write("run/fused.tum", [&](const std::string& path) {
///       writeTrajectory(path, fused, TrajectoryFormat::kTum);
///     });
///     writeJsonFile(out.stage("run/metrics.json"), json);  // errors name the staged path
///     out.commit();  // without it (an exception on the way) the staged files are removed

#include <functional>
#include <string>
#include <vector>

#include "lcl/io/interrupt_cleanup.hpp"

namespace lcl::io {

class OutputFiles {
 public:
  OutputFiles() = default;
  ~OutputFiles();
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;

  /// The path to write `target`'s new content to: `<dir>/.lcl-staged-<name>` (beside the file
  /// a symbolic link points to; for a device, FIFO or socket, in a private temporary directory).
  std::string stage(const std::string& target);

  /// stage(target), then `write(staged)`. An lcl::Error it throws is rethrown (as lcl::Error)
  /// with the staged path, and the temporary file beside it, named as `target`: the user gave
  /// that name, and the staged one is gone once this object is.
  void write(const std::string& target, const std::function<void(const std::string&)>& write);

  /// Moves every staged file onto its target. Throws lcl::Error naming the path and the
  /// reason, with every target as before the call, if a staged file is missing, a target is a
  /// directory, or a move fails.
  void commit();

 private:
  struct Entry {
    std::string target;  // resolved: symbolic links followed
    std::string staged;
    std::string backup;       // the previous target during commit()
    std::string private_dir;  // a stream target's staging directory (else empty)
  };
  void removeStaged();
  std::vector<Entry> entries_;
  std::vector<internal::RemovedOnSignal> removed_on_signal_;  // the staged files and dirs
  bool committed_ = false;
};

/// Creates `path` (and its parents) if needed and checks that it is a directory this process
/// can write to, so that a long run fails before it starts. Throws lcl::Error otherwise.
void prepareOutputDirectory(const std::string& path);

/// prepareOutputDirectory for one run: unless keep() is called (once its outputs are
/// committed), the directories it created are removed again on destruction if still empty,
/// so that a failed run leaves no empty directory behind.
class OutputDirectory {
 public:
  explicit OutputDirectory(const std::string& path);
  ~OutputDirectory();
  OutputDirectory(const OutputDirectory&) = delete;
  OutputDirectory& operator=(const OutputDirectory&) = delete;

  void keep() { kept_ = true; }

 private:
  void removeCreated() const;
  std::vector<std::string> created_;  // deepest first
  bool kept_ = false;
};

}  // namespace lcl::io
