// Atomic output (atomic_file.hpp): a committed file appears whole; an uncommitted one leaves no
// trace and never clobbers the file already there.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "biped7/io/atomic_file.hpp"
#include "biped7/core/error.hpp"

namespace biped7 {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

fs::path scratch_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("biped7_test_atomic_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::size_t entries(const fs::path& dir) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

TEST(AtomicFile, CommitWritesTheWholeFile) {
  const fs::path dir = scratch_dir("commit");
  const fs::path target = dir / "out.csv";
  {
    AtomicFile file(target.string());
    EXPECT_FALSE(fs::exists(target));  // nothing visible until commit
    for (int i = 0; i < 10000; ++i) std::fprintf(file.stream(), "%d\n", i);
    file.commit();
  }
  const std::string text = read(target);
  EXPECT_EQ(text.substr(0, 4), "0\n1\n");
  EXPECT_EQ(text.substr(text.size() - 5), "9999\n");
  EXPECT_EQ(entries(dir), 1u);  // the temporary is gone
}

TEST(AtomicFile, AbandonedWriteKeepsTheOldFileAndLeavesNoTemporary) {
  const fs::path dir = scratch_dir("abandon");
  const fs::path target = dir / "out.csv";
  { std::ofstream(target) << "old contents\n"; }
  try {
    AtomicFile file(target.string());
    file.write("half a new fi");
    EXPECT_TRUE(fs::exists(file.temporary_path()));
    throw Error("step_length", "1.2", "step_length = 1.2 m is out of reach", ErrorKind::infeasible);
  } catch (const Error&) {
  }
  EXPECT_EQ(read(target), "old contents\n");
  EXPECT_EQ(entries(dir), 1u);
}

TEST(AtomicFile, AbandonedWriteCreatesNoFile) {
  const fs::path dir = scratch_dir("none");
  { AtomicFile file((dir / "new.csv").string()); file.write("partial"); }
  EXPECT_EQ(entries(dir), 0u);
}

TEST(AtomicFile, UnwritableDirectoryIsAnErrorNamingTheParameter) {
  try {
    AtomicFile file("/nonexistent-dir/out.csv", "--output");
    FAIL() << "opened a file in a missing directory";
  } catch (const Error& e) {
    EXPECT_EQ(e.parameter(), "--output");
    EXPECT_THAT(e.what(), ::testing::HasSubstr("--output = /nonexistent-dir/out.csv: cannot write in directory /nonexistent-dir"));
  }
}

// A named pipe stands for /dev/null and other devices (testing /dev/null itself would, if this
// broke, replace the machine's /dev/null by a file when run as root): it is written in place and
// stays a pipe, with no temporary beside it. The test holds the pipe's reading end open (without
// blocking), so the write does not wait, and a broken version ends with nothing read, not a hang.
TEST(AtomicFile, ANamedPipeIsWrittenInPlaceAndStaysAPipe) {
  const fs::path dir = scratch_dir("fifo");
  const fs::path fifo = dir / "out.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const int reader = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(reader, 0);
  {
    AtomicFile file(fifo.string());
    EXPECT_TRUE(file.temporary_path().empty());
    file.write("t,step\n0,0\n");
    file.commit();
  }
  char buffer[64] = {};
  const ssize_t n = ::read(reader, buffer, sizeof buffer);
  ::close(reader);
  EXPECT_EQ(std::string(buffer, n > 0 ? static_cast<std::size_t>(n) : 0), "t,step\n0,0\n");
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_EQ(entries(dir), 1u);
}

// Through a symbolic link: the file it names gets the new content, the link stays a link.
TEST(AtomicFile, ASymbolicLinkStaysALinkAndItsFileIsReplaced) {
  const fs::path dir = scratch_dir("link");
  const fs::path real = dir / "real.csv", link = dir / "link.csv";
  {
    std::ofstream(real) << "old\n";
  }
  fs::create_symlink(real.filename(), link);  // relative, as `ln -s real.csv link.csv`
  write_file_atomically(link.string(), "new\n");
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(read(real), "new\n");
  EXPECT_EQ(entries(dir), 2u);  // no temporary left
}

TEST(AtomicFile, DirectoryAsTargetIsAnError) {
  const fs::path dir = scratch_dir("dir");
  EXPECT_THROW(AtomicFile file(dir.string()), Error);
}

}  // namespace
}  // namespace biped7
