#pragma once
// Tests on ../shared/data: skipped when the checkout has no shared data beside it, failed when
// it has (LCL_SHARED_DATA_PRESENT, set at configure time) but the file is missing, so that a
// wrong path cannot turn a test into a silent skip.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#define LCL_SKIP_UNLESS_SHARED_FILE(path)                                                    \
  do {                                                                                       \
    if (!std::filesystem::exists(path)) {                                                    \
      if (LCL_SHARED_DATA_PRESENT) FAIL() << "shared data file " << (path) << " is missing"; \
      GTEST_SKIP() << "shared data file " << (path) << " is missing (no ../shared/data)";    \
    }                                                                                        \
  } while (false)
