#include "lcl/io/atomic_file.hpp"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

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

TEST(AtomicFile, ADanglingLinkStaysAndTheFileItNamesIsCreated) {
  const TempDir dir;
  const std::string link = dir.file("link.json");
  std::filesystem::create_symlink("missing.json", link);
  writeFileAtomically(link, [](std::ostream& out) { out << "made\n"; });
  EXPECT_TRUE(std::filesystem::is_symlink(link));
  EXPECT_EQ(readText(dir.file("missing.json")), "made\n");
}

// `--json /dev/stdout >> log`: the descriptor is written as it is, appending; the log stays.
TEST(AtomicFile, AnOpenDescriptorIsWrittenWhereItStands) {
  const TempDir dir;
  const std::string log = dir.write("log.txt", "before\n");
  const int fd = ::open(log.c_str(), O_WRONLY | O_APPEND);
  ASSERT_GE(fd, 0);
  const std::string through_proc = "/proc/self/fd/" + std::to_string(fd);
  const std::string link = dir.file("stdout-like");
  std::filesystem::create_symlink(through_proc, link);
  const auto inode = [&] {
    struct stat st {};
    return ::stat(log.c_str(), &st) == 0 ? st.st_ino : 0;
  };
  const auto inode_before = inode();
  writeFileAtomically(link, [](std::ostream& out) { out << "json\n"; });
  writeFileAtomically("/dev/fd/" + std::to_string(fd), [](std::ostream& out) { out << "more\n"; });
  ASSERT_EQ(::write(fd, "after\n", 6), 6);
  ::close(fd);
  EXPECT_EQ(readText(log), "before\njson\nmore\nafter\n");
  EXPECT_EQ(inode(), inode_before);  // the same file, not a new one renamed onto it
  EXPECT_TRUE(std::filesystem::is_symlink(link));
  EXPECT_EQ(resolveOutputTarget("/dev/stdout").descriptor, 1);
  EXPECT_EQ(resolveOutputTarget("/dev/stderr").descriptor, 2);
  EXPECT_EQ(resolveOutputTarget(log).descriptor, -1);
}

}  // namespace
}  // namespace lcl::io
