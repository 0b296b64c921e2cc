#include "lcl/io/atomic_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "lcl/core/exceptions.hpp"
#include "special_files.hpp"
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

TEST(AtomicFile, ASymbolicLinkIsFollowedAndStays) {
  const TempDir dir;
  const std::string real = dir.write("real.json", "old\n");
  const std::string link = dir.file("link.json");
  std::filesystem::create_symlink("real.json", link);
  writeFileAtomically(link, [](std::ostream& out) { out << "new\n"; });
  EXPECT_TRUE(std::filesystem::is_symlink(link));
  EXPECT_EQ(readText(real), "new\n");
  EXPECT_FALSE(std::filesystem::exists(real + ".tmp"));
}

TEST(AtomicFile, AFifoIsWrittenIntoAndStaysAFifo) {
  const TempDir dir;
  const std::string fifo = dir.file("out.json");
  const testing::FifoReader reader(fifo);
  ASSERT_TRUE(reader.ok());
  writeFileAtomically(fifo, [](std::ostream& out) { out << "through the pipe\n"; });
  EXPECT_EQ(reader.received(), "through the pipe\n");
  EXPECT_TRUE(std::filesystem::is_fifo(fifo));
  EXPECT_FALSE(std::filesystem::exists(fifo + ".tmp"));
}

TEST(AtomicFile, AFullDeviceIsAnErrorNamingItAndStaysADevice) {
  const TempDir dir;
  const std::string device = dir.file("full");
  if (!testing::makeFullDevice(device)) GTEST_SKIP() << "mknod needs root";
  try {
    writeFileAtomically(device, [](std::ostream& out) { out << std::string(1 << 16, 'x'); });
    FAIL() << "expected lcl::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(device), std::string::npos) << e.what();
  }
  EXPECT_TRUE(std::filesystem::is_character_file(device));
  EXPECT_FALSE(std::filesystem::exists(device + ".tmp"));
}

}  // namespace
}  // namespace lcl::io
