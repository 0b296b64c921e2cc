#pragma once
// Helpers of the trajectory I/O tests: temporary files and pose comparison.

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "lcl/core/se3.hpp"
#include "temp_dir.hpp"

namespace lcl::io::testing_util {

/// This process's scratch directory, removed with its files when the process exits (each
/// test runs in its own process under ctest, so runs side by side do not share files).
inline const testing::TempDir& processTempDir() {
  static const testing::TempDir dir;
  return dir;
}

/// Writes `content` to a file named `name` in the scratch directory and returns its path.
inline std::string writeTempFile(const std::string& name, const std::string& content) {
  return processTempDir().write(name, content);
}

/// A path in the scratch directory (the file is not created).
inline std::string tempPath(const std::string& name) { return processTempDir().file(name); }

inline bool fileExists(const std::string& path) { return std::ifstream(path).good(); }

/// A reproducible, non-trivial pose.
inline SE3 samplePose(int k) {
  const double a = 0.37 * k;
  return SE3(SO3::Exp(Vector3(0.3 * std::sin(a), -0.2 + 0.1 * k, 1.1 * std::cos(a))),
             Vector3(10.0 * k + 0.123456789012345, -3.0 * k, 0.5 * k));
}

}  // namespace lcl::io::testing_util
