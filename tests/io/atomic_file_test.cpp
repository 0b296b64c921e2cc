#include "lcl/io/atomic_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

#include "lcl/core/exceptions.hpp"
#include "temp_dir.hpp"

namespace lcl::io {
namespace {

using testing::readText;
using testing::TempDir;

TEST(AtomicFile, WritesContentAndLeavesNoTemporary) {
  const TempDir dir;
  const std::string path = dir.file("out.txt");
  writeFileAtomically(path, [](std::ostream& out) { out << "hello\n"; });
  EXPECT_EQ(readText(path), "hello\n");
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
}

TEST(AtomicFile, MissingDirectoryThrowsAndCreatesNothing) {
  const TempDir dir;
  const std::string path = dir.file("no_such_dir/out.txt");
  try {
    writeFileAtomically(path, [](std::ostream& out) { out << "x"; });
    FAIL() << "expected lcl::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_dir/out.txt.tmp"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(AtomicFile, WriterThatThrowsLeavesOldFileUntouched) {
  const TempDir dir;
  const std::string path = dir.write("out.txt", "old content\n");
  EXPECT_THROW(writeFileAtomically(path,
                                   [](std::ostream& out) {
                                     out << "half of the new content";
                                     throw std::runtime_error("writer failed");
                                   }),
               std::runtime_error);
  EXPECT_EQ(readText(path), "old content\n");
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
}

TEST(AtomicFile, ReplacesExistingFile) {
  const TempDir dir;
  const std::string path = dir.write("out.txt", "old\n");
  writeFileAtomically(path, [](std::ostream& out) { out << "new\n"; });
  EXPECT_EQ(readText(path), "new\n");
}

}  // namespace
}  // namespace lcl::io
