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
#include "support/cli_run.hpp"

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
  biped7::testing::remove_at_exit(dir);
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

TEST(AtomicFile, AReplacedFileKeepsItsPermissions) {
  const fs::path dir = scratch_dir("mode");
  const fs::path target = dir / "private.csv";
  { std::ofstream(target) << "old\n"; }
  ::chmod(target.c_str(), 0600);
  write_file_atomically(target.string(), "new\n");
  struct stat st {};
  ASSERT_EQ(::stat(target.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0600u);
  EXPECT_EQ(read(target), "new\n");
}

TEST(AtomicFile, ADanglingSymbolicLinkIsFollowedAndStaysALink) {
  const fs::path dir = scratch_dir("dangling");
  const fs::path link = dir / "link.csv";
  fs::create_symlink("made.csv", link);  // names a file not yet there
  write_file_atomically(link.string(), "new\n");
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(read(dir / "made.csv"), "new\n");
  EXPECT_EQ(entries(dir), 2u);
}

TEST(AtomicFile, AFileNameOfTheLongestLengthIsWritten) {
  // 255 bytes, the most a name may have: the temporary's longer name is cut to fit.
  const fs::path dir = scratch_dir("long");
  const fs::path target = dir / (std::string(251, 'a') + ".csv");
  write_file_atomically(target.string(), "new\n");
  EXPECT_EQ(read(target), "new\n");
  EXPECT_EQ(entries(dir), 1u);
}

TEST(AtomicFile, AnOutputThatIsAnInputIsRefusedNamingBoth) {
  const fs::path dir = scratch_dir("input");
  const fs::path config = dir / "gait.yaml", alias = dir / "alias.yaml";
  { std::ofstream(config) << "steps: 4\n"; }
  fs::create_symlink(config.filename(), alias);
  try {
    refuse_output_onto_inputs(alias.string(), {{"--urdf", ""}, {"--config", config.string()}});
    ADD_FAILURE() << "not refused";
  } catch (const Error& e) {
    EXPECT_EQ(e.parameter(), "--output");
    EXPECT_THAT(e.what(), ::testing::HasSubstr("is the --config file"));
  }
  EXPECT_EQ(read(config), "steps: 4\n");
  // Another file, standard output and a file not yet there pass.
  EXPECT_NO_THROW(refuse_output_onto_inputs((dir / "out.yaml").string(), {{"--config", config.string()}}));
  EXPECT_NO_THROW(refuse_output_onto_inputs("-", {{"--config", config.string()}}));
}

TEST(AtomicFile, AFailedWriteToStandardOutputIsAnError) {
  // Standard output on /dev/full: every write fails with ENOSPC, however small.
  const int saved = ::dup(STDOUT_FILENO);
  const int full = ::open("/dev/full", O_WRONLY);
  ASSERT_GE(full, 0);
  std::fflush(stdout);
  ::dup2(full, STDOUT_FILENO);
  bool threw = false;
  try {
    AtomicFile file("-");
    // More than the buffer, written as the walk's writer does: the failed fwrite leaves nothing
    // to flush, and commit must still see the error.
    const std::string text(1 << 17, 'x');
    if (std::fwrite(text.data(), 1, text.size(), file.stream()) == text.size()) ADD_FAILURE() << "wrote to /dev/full";
    file.commit();
  } catch (const Error&) {
    threw = true;
  }
  std::clearerr(stdout);
  ::dup2(saved, STDOUT_FILENO);
  ::close(saved);
  ::close(full);
  EXPECT_TRUE(threw);
}

TEST(AtomicFile, DirectoryAsTargetIsAnError) {
  const fs::path dir = scratch_dir("dir");
  EXPECT_THROW(AtomicFile file(dir.string()), Error);
}

}  // namespace
}  // namespace biped7
