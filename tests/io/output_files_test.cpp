#include "lcl/io/output_files.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "lcl/core/exceptions.hpp"
#include "lcl/io/atomic_file.hpp"
#include "lcl/io/interrupt_cleanup.hpp"
#include "special_files.hpp"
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

TEST(OutputFiles, AWriteThatFailsNamesTheTargetNotTheStagedFile) {
  // The staged file's temporary cannot be created (a directory is in its place): the error
  // names the file the user asked for, and the earlier output and the target stay as they were.
  const TempDir dir;
  const std::string a = dir.write("a.txt", "old a\n");
  const std::string b = dir.write("b.txt", "old b\n");
  fs::create_directories(dir.file(".lcl-staged-b.txt.tmp/inside"));
  {
    OutputFiles out;
    out.write(a, [](const std::string& path) {
      writeFileAtomically(path, [](std::ostream& os) { os << "new a\n"; });
    });
    try {
      out.write(b, [](const std::string& path) {
        writeFileAtomically(path, [](std::ostream& os) { os << "new b\n"; });
      });
      FAIL() << "expected lcl::Error";
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()).rfind("cannot create '" + b + "': ", 0), 0u) << e.what();
      EXPECT_EQ(std::string(e.what()).find(".lcl-staged"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(readText(a), "old a\n");
  EXPECT_EQ(readText(b), "old b\n");
  fs::remove_all(dir.file(".lcl-staged-b.txt.tmp"));
  EXPECT_EQ(entryCount(dir.file("")), 2u);
}

TEST(OutputFiles, AWriterErrorNamingTheStagedPathTwiceNamesTheTargetTwice) {
  const TempDir dir;
  const std::string a = dir.file("a.g2o");
  OutputFiles out;
  try {
    out.write(a, [](const std::string& path) {
      throw Error("cannot write '" + path + "': full; '" + path + "' removed");
    });
    FAIL() << "expected lcl::Error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write '" + a + "': full; '" + a + "' removed");
  }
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

// Relative names the way a user types them into a shell: "r.json" and "./r.json" (neither
// exists yet, so only an absolute comparison sees that they are one file), and a symbolic link.
TEST(OutputFiles, OneTargetSpelledRelativelyTwiceIsAnError) {
  const TempDir dir;
  const fs::path previous = fs::current_path();
  fs::current_path(dir.file(""));
  fs::create_symlink("r.json", "link.json");
  OutputFiles out;
  EXPECT_NO_THROW(out.stage("r.json"));
  EXPECT_THROW(out.stage("./r.json"), Error);
  EXPECT_THROW(out.stage("sub/../r.json"), Error);
  EXPECT_THROW(out.stage("link.json"), Error);
  EXPECT_NO_THROW(out.stage("r2.json"));
  fs::current_path(previous);
  EXPECT_TRUE(sameOutputFile(dir.file("r.json"), dir.file("./r.json")));
  EXPECT_FALSE(sameOutputFile(dir.file("r.json"), dir.file("r2.json")));
  EXPECT_FALSE(sameOutputFile("/dev/stdout", "/dev/stdout"));  // written one after the other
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

// Ctrl-C while the outputs are written (lcl installs the handler at start): the staged file and
// its .tmp go, the previous output stays, and the process ends by the signal.
TEST(OutputFiles, AnInterruptWhileWritingLeavesThePreviousOutputsAlone) {
  const TempDir dir;
  const std::string a = dir.write("a.txt", "old a\n");
  const std::string b = dir.file("b.txt");
  const std::string stream_target = "/dev/stdout";
  EXPECT_EXIT(
      {
        removeTemporaryFilesOnSignal();
        OutputFiles out;
        out.write(b, [](const std::string& path) { writeText(path, "all of b\n"); });
        out.write(stream_target, [](const std::string& path) { writeText(path, "to stdout\n"); });
        out.write(a, [](const std::string& path) {
          writeFileAtomically(path, [](std::ostream& os) {
            os << "half of a" << std::flush;
            std::raise(SIGINT);
          });
        });
        out.commit();
      },
      ::testing::KilledBySignal(SIGINT), "");
  EXPECT_EQ(readText(a), "old a\n");
  EXPECT_FALSE(fs::exists(b));
  EXPECT_EQ(entryCount(dir.file("")), 1u) << "staged files left behind";
}

TEST(OutputFiles, ASymbolicLinkTargetStaysAndTheFileItPointsToIsReplaced) {
  const TempDir dir;
  const std::string real = dir.write("real.tum", "old\n");
  const std::string link = dir.file("link.tum");
  fs::create_symlink("real.tum", link);
  OutputFiles out;
  const std::string staged = out.stage(link);
  EXPECT_EQ(fs::path(staged).extension(), ".tum");
  writeText(staged, "new\n");
  out.commit();
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(readText(real), "new\n");
  EXPECT_EQ(entryCount(dir.file("")), 2u);
}

TEST(OutputFiles, AFifoTargetReceivesTheContentAndStaysAFifo) {
  const TempDir dir;
  const std::string fifo = dir.file("metrics.json");
  const testing::FifoReader reader(fifo);
  ASSERT_TRUE(reader.ok());
  const std::string file = dir.file("fused.tum");
  OutputFiles out;
  const std::string link = dir.file("metrics-link.json");
  fs::create_symlink(fifo, link);
  const std::string staged_fifo = out.stage(link);
  EXPECT_NE(fs::path(staged_fifo).parent_path(), fs::path(fifo).parent_path());
  EXPECT_EQ(fs::path(staged_fifo).filename(), "metrics-link.json");
  writeText(staged_fifo, "{}\n");
  writeText(out.stage(file), "poses\n");
  out.commit();
  EXPECT_EQ(reader.received(), "{}\n");
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_EQ(readText(file), "poses\n");
  EXPECT_FALSE(fs::exists(fs::path(staged_fifo).parent_path()));  // the staging dir is gone
  EXPECT_EQ(entryCount(dir.file("")), 3u);  // the FIFO, its link and fused.tum
}

TEST(OutputFiles, AFullDeviceTargetFailsBeforeAnyFileIsReplaced) {
  const TempDir dir;
  const std::string device = dir.file("full");
  if (!testing::makeFullDevice(device)) GTEST_SKIP() << "mknod needs root";
  const std::string a = dir.write("a.txt", "old a\n");
  std::string staged_device;
  try {
    OutputFiles out;
    writeText(out.stage(a), "new a\n");
    staged_device = out.stage(device);
    writeText(staged_device, std::string(1 << 16, 'x'));
    out.commit();
    FAIL() << "expected lcl::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(device), std::string::npos) << e.what();
  }
  EXPECT_EQ(readText(a), "old a\n");
  EXPECT_EQ(entryCount(dir.file("")), 2u);  // a.txt and the device
  EXPECT_FALSE(fs::exists(fs::path(staged_device).parent_path()));
  EXPECT_TRUE(fs::is_character_file(device));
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

TEST(OutputDirectory, RemovesTheEmptyDirectoriesItMadeUnlessKept) {
  const TempDir dir;
  { const OutputDirectory out(dir.file("a/b/c")); }
  EXPECT_FALSE(fs::exists(dir.file("a")));
  {
    OutputDirectory out(dir.file("a/b/c"));
    out.keep();
  }
  EXPECT_TRUE(fs::is_directory(dir.file("a/b/c")));
  { const OutputDirectory out(dir.file("a/b/c")); }  // existed before: stays
  EXPECT_TRUE(fs::is_directory(dir.file("a/b/c")));
  {
    const OutputDirectory out(dir.file("d/e"));
    writeText(dir.file("d/e/partial.txt"), "x");  // not empty: stays, with its parent
  }
  EXPECT_TRUE(fs::exists(dir.file("d/e/partial.txt")));
  { const OutputDirectory out(dir.file("f/g/../h")); }  // create_directories makes f/g too
  EXPECT_FALSE(fs::exists(dir.file("f")));
  const std::string file = dir.write("plain", "x");
  EXPECT_THROW(OutputDirectory(dir.file("i/j/../../plain/k")), Error);  // through a file
  EXPECT_FALSE(fs::exists(dir.file("i")));
}

TEST(OutputFiles, TwoOutputsIntoOnePipeAreWrittenInOrder) {
  const TempDir dir;
  const std::string fifo = dir.file("pipe");
  const testing::FifoReader reader(fifo);
  ASSERT_TRUE(reader.ok());
  OutputFiles out;
  writeText(out.stage(fifo), "first\n");
  writeText(out.stage(fifo), "second\n");
  out.commit();
  EXPECT_EQ(reader.received(), "first\nsecond\n");
}

}  // namespace
}  // namespace lcl::io
