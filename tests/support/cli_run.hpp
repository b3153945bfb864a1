#pragma once
// Running biped7-cli from a test as a user would: its exit status and both streams, in a
// scratch directory of the test process (ctest runs the cases of a file in parallel processes).
// Shared by the test_cli*.cpp files, each through its own ScratchCli.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace biped7::testing {

/// What one run of the CLI left: its exit status (−1 if it did not exit) and its streams.
struct CliRun {
  int status = -1;
  std::string out, err;
};

inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

inline void write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path) << text;
}

/// Removes `dir` and all it holds when the test process exits, whether its tests passed or
/// failed (the suite's test_tmp_litter counts what is left).
inline void remove_at_exit(const std::filesystem::path& dir) {
  struct Removals {
    std::vector<std::filesystem::path> dirs;
    ~Removals() {
      for (const auto& d : dirs) {
        std::error_code ignored;  // nothing to do at exit about a directory that will not go
        std::filesystem::remove_all(d, ignored);
      }
    }
  };
  static Removals removals;
  if (std::find(removals.dirs.begin(), removals.dirs.end(), dir) == removals.dirs.end()) removals.dirs.push_back(dir);
}

/// A fresh directory for this process, `<temp>/<prefix><pid>`, emptied on first use and
/// removed at exit.
inline std::filesystem::path scratch_dir(const std::string& prefix) {
  namespace fs = std::filesystem;
  const fs::path d = fs::temp_directory_path() / (prefix + std::to_string(::getpid()));
  static fs::path emptied;  // one prefix per test file, so one directory per process
  if (emptied != d) {
    fs::remove_all(d);
    fs::create_directories(d);
    remove_at_exit(d);
    emptied = d;
  }
  return d;
}

/// Runs `cli` with `args` (shell words), standard input empty, capturing both streams through
/// files in `dir`.
inline CliRun run_cli(const std::string& cli, const std::string& args, const std::filesystem::path& dir) {
  const std::filesystem::path out = dir / "stdout", err = dir / "stderr";
  const std::string command =
      "'" + cli + "' " + args + " >'" + out.string() + "' 2>'" + err.string() + "' </dev/null";
  const int raw = std::system(command.c_str());
  CliRun run;
  run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  run.out = read_file(out);
  run.err = read_file(err);
  return run;
}

#ifdef BIPED7_CLI
/// This build's biped7-cli as one test file runs it: `cli(args)` is run_cli in the file's
/// scratch directory `cli.dir()`, scratch_dir(prefix).
class ScratchCli {
 public:
  explicit ScratchCli(std::string prefix) : prefix_(std::move(prefix)) {}
  std::filesystem::path dir() const { return scratch_dir(prefix_); }
  CliRun operator()(const std::string& args) const { return run_cli(BIPED7_CLI, args, dir()); }

 private:
  std::string prefix_;
};
#endif

/// docs/conventions.md: one line on standard error, "biped7-cli: error: ...", holding `text`.
inline void expect_one_error_line(const CliRun& run, const std::string& text) {
  EXPECT_THAT(run.err, ::testing::StartsWith("biped7-cli: error: "));
  EXPECT_THAT(run.err, ::testing::HasSubstr(text));
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
}

/// Status 3, invalid input, with expect_one_error_line's one line holding `text`.
inline void expect_invalid_input(const CliRun& run, const std::string& text) {
  EXPECT_EQ(run.status, 3) << run.err;
  expect_one_error_line(run, text);
}

}  // namespace biped7::testing
