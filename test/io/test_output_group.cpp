/// \file test_output_group.cpp
/// \brief OutputGroup: the files written while it is open appear together on commit, or not at
/// all; removeTemporaryFiles() (what the CLI's signal handler calls) removes every temporary
/// file in flight. The CLI suite sends real signals (test/apps/test_cli_interrupts.py).

#include "sfgmp/io/atomic_file.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace sfgmp::io {
namespace {

using test::TempDir;

std::string contents(const std::string& path) { return readFile(path); }

int temporaries(const TempDir& dir) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) ++n;
  return n;
}

TEST(OutputGroup, FilesAppearTogetherOnCommit) {
  TempDir dir;
  writeFileAtomic(dir.file("a"), std::string_view("old a"));
  {
    OutputGroup group;
    writeFileAtomic(dir.file("a"), std::string_view("new a"));
    writeFileAtomic(dir.file("b"), std::string_view("new b"));
    EXPECT_EQ(contents(dir.file("a")), "old a");  // deferred until the group commits
    EXPECT_FALSE(std::filesystem::exists(dir.file("b")));
    EXPECT_EQ(temporaries(dir), 2);
    group.commit();
  }
  EXPECT_EQ(contents(dir.file("a")), "new a");
  EXPECT_EQ(contents(dir.file("b")), "new b");
  EXPECT_EQ(temporaries(dir), 0);
}

TEST(OutputGroup, AnUncommittedGroupChangesNothing) {
  TempDir dir;
  writeFileAtomic(dir.file("a"), std::string_view("old a"));
  {
    OutputGroup group;
    writeFileAtomic(dir.file("a"), std::string_view("new a"));
    writeFileAtomic(dir.file("b"), std::string_view("new b"));
    EXPECT_THROW(OutputGroup(), std::logic_error);  // one per process
  }
  EXPECT_EQ(contents(dir.file("a")), "old a");
  EXPECT_FALSE(std::filesystem::exists(dir.file("b")));
  EXPECT_EQ(temporaries(dir), 0);
  // Without a group, writes are immediate again.
  writeFileAtomic(dir.file("b"), std::string_view("b"));
  EXPECT_EQ(contents(dir.file("b")), "b");
}

TEST(OutputGroup, RemoveTemporaryFilesTakesEveryFileInFlight) {
  TempDir dir;
  OutputGroup group;
  writeFileAtomic(dir.file("done"), std::string_view("completed, rename deferred"));
  AtomicFileWriter writing(dir.file("open"));
  writing.write(std::string_view("half"));
  EXPECT_EQ(temporaries(dir), 2);
  removeTemporaryFiles();
  EXPECT_EQ(temporaries(dir), 0);
  EXPECT_FALSE(std::filesystem::exists(dir.file("done")));
  EXPECT_FALSE(std::filesystem::exists(dir.file("open")));
}

}  // namespace
}  // namespace sfgmp::io
