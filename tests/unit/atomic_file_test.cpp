#include "mathchan/atomic_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mathchan/error.hpp"
#include "support/test_paths.hpp"

using mathchan::OutputError;
using mathchan::write_file_atomically;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {
std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
std::size_t entries(const std::string& dir) {
  return static_cast<std::size_t>(
      std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}
}  // namespace

TEST(AtomicFile, WritesWholeFile) {
  const auto dir = mathchan::test::make_temp_dir();
  write_file_atomically(dir + "/out.txt", [](std::ostream& out) { out << "hello\n"; });
  EXPECT_EQ(read(dir + "/out.txt"), "hello\n");
  EXPECT_EQ(entries(dir), 1u);
  fs::remove_all(dir);
}

TEST(AtomicFile, FailedWriterLeavesOldFileAndNoTemporary) {
  const auto dir = mathchan::test::make_temp_dir();
  const auto path = dir + "/out.txt";
  write_file_atomically(path, [](std::ostream& out) { out << "old"; });
  EXPECT_THROW(write_file_atomically(path,
                                     [](std::ostream& out) {
                                       out << "partial";
                                       throw OutputError("disk on fire");
                                     }),
               OutputError);
  EXPECT_EQ(read(path), "old");
  EXPECT_EQ(entries(dir), 1u);
  fs::remove_all(dir);
}

TEST(AtomicFile, RefusesToOverwriteAnInput) {
  const auto dir = mathchan::test::make_temp_dir();
  const auto path = dir + "/in.vbo";
  write_file_atomically(path, [](std::ostream& out) { out << "data"; });
  try {
    write_file_atomically(dir + "/./in.vbo", [](std::ostream& out) { out << "x"; }, {path});
    FAIL() << "expected an error";
  } catch (const OutputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("it is one of the inputs"));
  }
  EXPECT_EQ(read(path), "data");
  fs::remove_all(dir);
}

TEST(AtomicFile, MissingFolderIsAClearError) {
  try {
    write_file_atomically("/nonexistent-folder/x.csv", [](std::ostream& out) { out << "x"; });
    FAIL() << "expected an error";
  } catch (const OutputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot write '/nonexistent-folder/x.csv'"));
    EXPECT_THAT(e.what(), HasSubstr("nothing was written"));
  }
}

TEST(AtomicFile, ReadOnlyFolderIsAClearError) {
  if (::geteuid() == 0) {
    // root ignores permission bits; /proc/self is never writable, even for root
    EXPECT_THROW(write_file_atomically("/proc/self/x.csv", [](std::ostream& out) { out << "x"; }),
                 OutputError);
    return;
  }
  const auto dir = mathchan::test::make_temp_dir();
  ::chmod(dir.c_str(), 0555);
  EXPECT_THROW(write_file_atomically(dir + "/x.csv", [](std::ostream& out) { out << "x"; }),
               OutputError);
  ::chmod(dir.c_str(), 0755);
  EXPECT_EQ(entries(dir), 0u);
  fs::remove_all(dir);
}

TEST(AtomicFile, FailedStreamIsAClearError) {
  const auto dir = mathchan::test::make_temp_dir();
  EXPECT_THROW(write_file_atomically(dir + "/x.csv",
                                     [](std::ostream& out) { out.setstate(std::ios::badbit); }),
               OutputError);
  EXPECT_EQ(entries(dir), 0u);
  fs::remove_all(dir);
}
