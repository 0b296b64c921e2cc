#include "lcl/io/output_files.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "lcl/core/exceptions.hpp"
#include "temp_dir.hpp"

namespace lcl::io {
namespace {

namespace fs = std::filesystem;
using testing::readText;
using testing::TempDir;

void writeText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

std::size_t entryCount(const std::string& dir) {
  return static_cast<std::size_t>(
      std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

TEST(OutputFiles, CommitReplacesEveryTargetAndLeavesNothingElse) {
  const TempDir dir;
  const std::string a = dir.write("a.txt", "old a\n");
  const std::string b = dir.file("b.png");
  OutputFiles out;
  const std::string staged_b = out.stage(b);
  EXPECT_EQ(fs::path(staged_b).extension(), ".png");  // writers that go by extension still work
  EXPECT_EQ(fs::path(staged_b).parent_path(), fs::path(b).parent_path());
  writeText(out.stage(a), "new a\n");
  writeText(staged_b, "new b\n");
  out.commit();
  EXPECT_EQ(readText(a), "new a\n");
  EXPECT_EQ(readText(b), "new b\n");
  EXPECT_EQ(entryCount(dir.file("")), 2u);
}

TEST(OutputFiles, ATargetThatIsADirectoryReplacesNone) {
  const TempDir dir;
  const std::string a = dir.write("a.txt", "old a\n");
  fs::create_directories(dir.file("b.json"));
  {
    OutputFiles out;
    writeText(out.stage(a), "new a\n");
    writeText(out.stage(dir.file("b.json")), "new b\n");
    try {
      out.commit();
      FAIL() << "expected lcl::Error";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("b.json': it is a directory"), std::string::npos)
          << e.what();
    }
  }
  EXPECT_EQ(readText(a), "old a\n");
  EXPECT_EQ(entryCount(dir.file("")), 2u);  // a.txt and the directory: no staged file left
}

TEST(OutputFiles, AFileNotWrittenReplacesNone) {
  const TempDir dir;
  const std::string a = dir.write("a.txt", "old a\n");
  {
    OutputFiles out;
    writeText(out.stage(a), "new a\n");
    out.stage(dir.file("b.txt"));  // its writer failed before creating it
    EXPECT_THROW(out.commit(), Error);
  }
  EXPECT_EQ(readText(a), "old a\n");
  EXPECT_FALSE(fs::exists(dir.file("b.txt")));
  EXPECT_EQ(entryCount(dir.file("")), 1u);
}

TEST(OutputFiles, OneTargetGivenForTwoOutputsIsAnErrorBeforeAnyWrite) {
  const TempDir dir;
  const std::string a = dir.write("r.json", "old\n");
  OutputFiles out;
  writeText(out.stage(a), "first\n");
  EXPECT_THROW(out.stage(dir.file("./r.json")), Error);  // the same file by another name
  EXPECT_EQ(readText(a), "old\n");
}

TEST(OutputFiles, WithoutCommitTheStagedFilesAreRemoved) {
  const TempDir dir;
  const std::string a = dir.write("a.txt", "old a\n");
  try {
    OutputFiles out;
    writeText(out.stage(a), "half of it");
    throw std::runtime_error("the run failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(readText(a), "old a\n");
  EXPECT_EQ(entryCount(dir.file("")), 1u);
}

TEST(OutputFiles, PrepareOutputDirectoryCreatesItAndRejectsAFile) {
  const TempDir dir;
  prepareOutputDirectory(dir.file("new/nested"));
  EXPECT_TRUE(fs::is_directory(dir.file("new/nested")));
  const std::string file = dir.write("plain.txt", "x");
  try {
    prepareOutputDirectory(file);
    FAIL() << "expected lcl::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("plain.txt"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lcl::io
