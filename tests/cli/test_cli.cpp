// biped7-cli as a user runs it: exit statuses (0, 2, 3), one-line errors on standard error, the
// config round trip, and every bad URDF and YAML of the shared table through the CLI.
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <thread>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include <algorithm>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/scenario_test_name.hpp"
#include "support/bad_inputs.hpp"
#include "support/cli_run.hpp"

namespace biped7 {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

using testing::CliRun;
using testing::expect_invalid_input;
using testing::expect_one_error_line;

using testing::read_file;
using testing::write_file;

const testing::ScratchCli cli("biped7_test_cli_");

TEST(Cli, VersionAndHelp) {
  const CliRun version = cli("--version");
  EXPECT_EQ(version.status, 0);
  EXPECT_THAT(version.out, StartsWith("biped7-cli 0."));
  const CliRun help = cli("--help");
  EXPECT_EQ(help.status, 0);
  EXPECT_THAT(help.out, HasSubstr("model"));
  EXPECT_THAT(help.out, HasSubstr("config"));
  for (const char* sub : {"model", "config", "walk"}) {
    const CliRun sub_help = cli(std::string(sub) + " --help");
    EXPECT_EQ(sub_help.status, 0) << sub;
    EXPECT_THAT(sub_help.out, HasSubstr("--output")) << sub;
  }
}

TEST(Cli, UsageErrorsExitWithStatus2) {
  expect_one_error_line(cli(""), "A subcommand is required");
  EXPECT_EQ(cli("").status, 2);
  EXPECT_EQ(cli("fly").status, 2);
  const CliRun unknown = cli("model --wings 2");
  EXPECT_EQ(unknown.status, 2);
  expect_one_error_line(unknown, "--wings");
}

TEST(Cli, BadOptionValuesAreInvalidInputLikeEveryOtherBadValue) {
  // Outside the parser's choices or range, or not a number: 3, as for --objective or the YAML.
  const CliRun stance =
      cli("dynamics --q 0 0.6 0 0 0 0 0 0 0 --qd 0 0 0 0 0 0 0 0 0 --qdd 0 0 0 0 0 0 0 0 0 --stance middle");
  expect_invalid_input(stance, "--stance: middle not in {left,right}");
  const CliRun leg = cli("plot gait.csv --output figures --leg middle");
  expect_invalid_input(leg, "--leg: middle not in {left,right}");
  const CliRun heavy = cli("simulate --mass-error heavy");
  expect_invalid_input(heavy, "--mass-error");
}

TEST(Cli, ModelPrintsTheRobot) {
  const CliRun run = cli("model");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("total mass 81 kg"));
  EXPECT_THAT(run.out, HasSubstr("left_shank"));
  EXPECT_THAT(run.out, HasSubstr("left foot profile: l_an 0.1 m, l_ab 0.1 m, l_af 0.13 m"));
  EXPECT_TRUE(run.err.empty());
}

TEST(Cli, ModelWritesAnOutputFile) {
  const fs::path path = cli.dir() / "model.txt";
  fs::remove(path);
  const CliRun run = cli("model --output '" + path.string() + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_TRUE(run.out.empty());
  EXPECT_THAT(read_file(path), HasSubstr("total mass 81 kg"));
}

TEST(Cli, ConfigRoundTripPrintsTheSameText) {
  const fs::path a = cli.dir() / "a.yaml";
  const CliRun first = cli("config --output '" + a.string() + "'");
  ASSERT_EQ(first.status, 0) << first.err;
  const CliRun second = cli("config --config '" + a.string() + "'");
  ASSERT_EQ(second.status, 0) << second.err;
  EXPECT_EQ(second.out, read_file(a));
  // and for a configuration that is not the default
  const fs::path b = cli.dir() / "b.yaml", c = cli.dir() / "c.yaml";
  write_file(b, "x_ed: 0.2\nterrain: [{type: slope, angle_deg: -8, steps: 3}, {type: stairs, riser: 0.1}]\n");
  ASSERT_EQ(cli("config --config '" + b.string() + "' -o '" + c.string() + "'").status, 0);
  EXPECT_EQ(cli("config --config '" + c.string() + "'").out, read_file(c));
  EXPECT_THAT(read_file(c), HasSubstr("angle_deg: -8"));
}

TEST(Cli, MissingFilesAreInvalidInput) {
  const CliRun urdf = cli("model --urdf /nonexistent.urdf");
  expect_invalid_input(urdf, "--urdf = /nonexistent.urdf: cannot open");
  const CliRun config = cli("config --config /nonexistent.yaml");
  expect_invalid_input(config, "--config = /nonexistent.yaml: cannot open");
}

TEST(Cli, FailedRunLeavesAnExistingOutputUntouched) {
  const fs::path bad = cli.dir() / "bad.yaml", out = cli.dir() / "keep.yaml";
  write_file(bad, "step_length: -1\n");
  write_file(out, "precious\n");
  const CliRun run = cli("config --config '" + bad.string() + "' --output '" + out.string() + "'");
  EXPECT_EQ(run.status, 3);
  EXPECT_EQ(read_file(out), "precious\n");
  for (const auto& entry : fs::directory_iterator(cli.dir()))
    EXPECT_EQ(entry.path().filename().string().find(".tmp."), std::string::npos) << entry.path();
}

// Starts biped7-cli with `args` (its output `target`) in a child with `setup` applied and its
// streams on /dev/null (standard error on `err` when given).
pid_t start_cli(const std::vector<std::string>& args, const std::function<void()>& setup,
                const fs::path& err = "/dev/null") {
  std::vector<std::string> words{BIPED7_CLI};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  const std::string err_text = err.string();
  const pid_t pid = ::fork();
  if (pid == 0) {
    const rlimit no_core{0, 0};  // SIGQUIT would dump core
    ::setrlimit(RLIMIT_CORE, &no_core);
    setup();
    const int null = ::open("/dev/null", O_RDWR);
    const int error = ::open(err_text.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(null, STDIN_FILENO);
    ::dup2(null, STDOUT_FILENO);
    ::dup2(error, STDERR_FILENO);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

bool holds_a_temporary(const fs::path& dir) {
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().filename().string().find(".tmp.") != std::string::npos) return true;
  return false;
}

// Runs biped7-cli with `args` and sends `signal_number` once it is under way: for a command
// that streams its output (walk, simulate) once its temporary file beside `target` exists, for
// one that writes at its end (optimize) after `delay`. Returns the wait status.
int interrupted(const std::vector<std::string>& args, const fs::path& target, int signal_number,
                std::chrono::milliseconds delay) {
  const pid_t pid = start_cli(args, [] {});
  if (delay.count() > 0) {
    std::this_thread::sleep_for(delay);
  } else {
    for (int i = 0; i < 20000 && !holds_a_temporary(target.parent_path()); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    EXPECT_TRUE(holds_a_temporary(target.parent_path())) << "no temporary file appeared";
  }
  int status = 0;
  EXPECT_EQ(::waitpid(pid, &status, WNOHANG), 0) << "finished before the signal: make it longer";
  ::kill(pid, signal_number);
  ::waitpid(pid, &status, 0);
  return status;
}

// `dir` holds the old `target`, unchanged, with mode 0640, and `inputs` other files, no
// temporary and nothing else.
void expect_old_file_alone(const fs::path& dir, const fs::path& target, std::size_t inputs, const std::string& what) {
  EXPECT_EQ(read_file(target), "old\n") << what;
  struct stat st {};
  ASSERT_EQ(::stat(target.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0640u) << what;
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp."), std::string::npos) << entry.path() << ", " << what;
    ++files;
  }
  EXPECT_EQ(files, inputs + 1) << what;
}

// One long run of each subcommand that writes a file as it works or at its end: walk and
// simulate stream their CSV, optimize writes its YAML when done.
struct LongRun {
  const char* name;
  std::vector<std::string> args;  // after the subcommand, before --config and --output
  const char* config;
  std::chrono::milliseconds delay;  // 0: signal once the temporary exists
};

const std::vector<LongRun>& long_runs() {
  using std::chrono::milliseconds;
  static const std::vector<LongRun> runs = {
      {"walk", {"walk", "--quiet"}, "hip_motion: huang\nterrain: [{type: level, steps: 400}]\n", milliseconds(0)},
      {"simulate", {"simulate", "--quiet"}, "hip_motion: huang\nterrain: [{type: level, steps: 200}]\n",
       milliseconds(0)},
      {"optimize", {"optimize", "--quiet"}, "", milliseconds(700)},
  };
  return runs;
}

TEST(Cli, RunsInterruptedBySignalLeaveTheOldFileWithItsModeAndNoTemporary) {
  for (const LongRun& run : long_runs()) {
    for (int signal_number : {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGPIPE}) {
      const std::string what = std::string(run.name) + ", signal " + std::to_string(signal_number);
      const fs::path dir = cli.dir() / ("signal_" + std::string(run.name) + std::to_string(signal_number));
      fs::create_directories(dir);
      const fs::path config = dir / "long.yaml", target = dir / "out";
      write_file(config, run.config);
      write_file(target, "old\n");
      ::chmod(target.c_str(), 0640);
      std::vector<std::string> args = run.args;
      args.insert(args.end(), {"--config", config.string(), "--output", target.string()});
      const int status = interrupted(args, target, signal_number, run.delay);
      EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == signal_number) << what;
      expect_old_file_alone(dir, target, 1, what);
    }
  }
}

TEST(Cli, RunsOnAFullDiskFailInOneLineAndLeaveTheOldFile) {
  // A file size limit (ulimit -f) as the full disk: 64 KiB, which each CSV passes, and 600 bytes
  // for optimize's YAML of about 1.2 KB (the error line on standard error, a file here too, fits).
  for (const LongRun& run : long_runs()) {
#ifdef BIPED7_SANITIZER_BUILD
    // Under the sanitizers optimize takes minutes to reach its write; its output goes through
    // the same AtomicFile as walk's and simulate's, run here, and the release pass runs it.
    if (std::string(run.name) == "optimize") continue;
#endif
    const fs::path dir = cli.dir() / ("full_disk_" + std::string(run.name));
    fs::create_directories(dir);
    const fs::path config = dir / "long.yaml", target = dir / "out", err = cli.dir() / "full_disk.err";
    write_file(config, run.config);
    write_file(target, "old\n");
    ::chmod(target.c_str(), 0640);
    std::vector<std::string> args = run.args;
    args.insert(args.end(), {"--config", config.string(), "--output", target.string()});
    const rlim_t limit = std::string(run.name) == "optimize" ? 600 : 64 << 10;
    const pid_t pid = start_cli(args, [limit] {
      const rlimit small{limit, limit};
      ::setrlimit(RLIMIT_FSIZE, &small);
    }, err);
    int status = 0;
    ::waitpid(pid, &status, 0);
    CliRun result;
    result.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    result.err = read_file(err);
    expect_invalid_input(result, "--output = " + target.string() + ": write failed: File too large");
    expect_old_file_alone(dir, target, 1, run.name);
  }
}

TEST(Cli, RunsToAFullStandardOutputFailInOneLine) {
  // The shell's own redirection, so that standard output itself is /dev/full.
  for (const char* args : {"walk --quiet", "simulate --quiet", "trajectory", "config", "model"}) {
    const fs::path err = cli.dir() / "full.err";
    const std::string command = std::string("'") + BIPED7_CLI + "' " + args + " >/dev/full 2>'" + err.string() + "'";
    const int raw = std::system(command.c_str());
    ASSERT_TRUE(WIFEXITED(raw));
    CliRun run;
    run.status = WEXITSTATUS(raw);
    run.err = read_file(err);
    SCOPED_TRACE(args);
    expect_invalid_input(run, "--output = -: write to standard output failed: No space left on device");
  }
}

TEST(Cli, AnOutputThatIsAnInputIsRefusedAndTheInputKept) {
  const fs::path config = cli.dir() / "in.yaml";
  write_file(config, "steps: 2\n");
  for (const char* command : {"walk", "config", "optimize", "trajectory", "simulate"}) {
    const CliRun run =
        cli(std::string(command) + " --config '" + config.string() + "' --output '" + config.string() + "'");
    EXPECT_EQ(run.status, 3) << command;
    expect_one_error_line(run, "is the --config file: writing it would destroy the input");
    EXPECT_EQ(read_file(config), "steps: 2\n") << command;
  }
}

TEST(Cli, InputsThatAreNoFilesOrTooLargeAreRefusedInOneLine) {
  const CliRun empty = cli("model --urdf ''");
  expect_invalid_input(empty, "--urdf = '' must name a file (leave --urdf out for the bundled robot)");
  const CliRun empty_config = cli("walk --config '' --quiet");
  expect_invalid_input(empty_config, "--config = '' must name a file (leave --config out for Table 1's gait)");
  const CliRun directory = cli("walk --quiet --config '" + cli.dir().string() + "'");
  expect_invalid_input(directory, "is a directory, must name a file");
  EXPECT_TRUE(directory.out.empty());
  const CliRun endless = cli("model --urdf /dev/zero");
  expect_invalid_input(endless, "--urdf = /dev/zero is larger than an input may be (16 MiB)");
  // Nested far deeper than a robot description: refused before the XML parser recurses.
  std::string deep = "<robot name='deep'>";
  for (int i = 0; i < 100000; ++i) deep += "<link>";
  for (int i = 0; i < 100000; ++i) deep += "</link>";
  deep += "</robot>";
  const fs::path path = cli.dir() / "deep.urdf";
  write_file(path, deep);
  const CliRun nested = cli("model --urdf '" + path.string() + "'");
  expect_invalid_input(nested,
                        "not a robot description: its elements nest 100001 deep, more than the 64 a URDF may have");
}

TEST(Cli, NonFiniteNumbersOnTheCommandLineAreRefusedNamingTheOption) {
  const CliRun q = cli("dynamics --q 0 0.6 nan 0 0 0 0 0 0 --qd 0 0 0 0 0 0 0 0 0");
  expect_invalid_input(q, "--q = nan (value 3 of 9) must be a finite number");
  const CliRun qd = cli("dynamics --q 0 0.6 0 0 0 0 0 0 0 --qd 0 0 0 0 0 inf 0 0 0");
  expect_invalid_input(qd, "--qd = inf (value 6 of 9) must be a finite number");
  const CliRun mass = cli("simulate --mass-error nan --quiet");
  expect_invalid_input(mass, "--mass-error = nan must be a finite number greater than -1");
  EXPECT_TRUE(mass.out.empty());
}

class CliBadUrdf : public ::testing::TestWithParam<testing::BadUrdf> {};

TEST_P(CliBadUrdf, ExitsWithStatus3AndOneLine) {
  bool found = false;
  const std::string text = testing::apply(GetParam(), found);
  ASSERT_TRUE(found);
  const fs::path path = cli.dir() / (std::string(GetParam().name) + ".urdf");
  write_file(path, text);
  const CliRun run = cli("model --urdf '" + path.string() + "'");
  expect_invalid_input(run, GetParam().message);
  EXPECT_THAT(run.err, HasSubstr(path.string()));
  EXPECT_TRUE(run.out.empty());
}

INSTANTIATE_TEST_SUITE_P(BadUrdfs, CliBadUrdf, ::testing::ValuesIn(testing::bad_urdfs()),
                         [](const auto& test_case) { return std::string(test_case.param.name); });

class CliBadYaml : public ::testing::TestWithParam<testing::BadYaml> {};

TEST_P(CliBadYaml, ExitsWithStatus3AndOneLine) {
  const fs::path path = cli.dir() / "bad_case.yaml";
  write_file(path, GetParam().yaml);
  const CliRun run = cli("config --config '" + path.string() + "'");
  expect_invalid_input(run, GetParam().message);
  EXPECT_TRUE(run.out.empty());
}

INSTANTIATE_TEST_SUITE_P(BadYamls, CliBadYaml, ::testing::ValuesIn(testing::bad_yamls()));

}  // namespace
}  // namespace biped7

namespace biped7 {
namespace {

std::vector<std::string> csv_header(const std::string& text) {
  std::vector<std::string> names;
  std::stringstream line(text.substr(0, text.find('\n')));
  std::string name;
  while (std::getline(line, name, ',')) names.push_back(name);
  return names;
}

class CliWalkScenario : public ::testing::TestWithParam<const char*> {};

TEST_P(CliWalkScenario, WritesEveryRequiredColumnInOrder) {
  const fs::path out = cli.dir() / (std::string(GetParam()) + ".csv");
  const CliRun run = cli(std::string("walk --config '") + BIPED7_SOURCE_DIR + "/scenarios/" + GetParam() +
                         ".yaml' --output '" + out.string() + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  // docs/conventions.md, "Gait CSV", typed out independently of the library's list: the required
  // columns, then the centres of pressure's heights that every biped7 file carries.
  std::vector<std::string> expected = {"t", "step", "phase", "support", "base_x", "base_z", "base_pitch",
                                       "base_xd", "base_zd", "base_pitchd", "base_xdd", "base_zdd", "base_pitchdd"};
  for (const char* j : {"left_hip", "left_knee", "left_ankle", "right_hip", "right_knee", "right_ankle"})
    for (const char* p : {"q_", "qd_", "qdd_", "tau_"}) expected.push_back(std::string(p) + j);
  for (const char* c : {"zmp_x", "zmp_z", "zmp_margin", "grf_left_x", "grf_left_z", "cop_left_x", "grf_right_x",
                        "grf_right_z", "cop_right_x", "cop_left_z", "cop_right_z"})
    expected.emplace_back(c);
  const std::string text = read_file(out);
  EXPECT_EQ(csv_header(text), expected);
  // time strictly increasing, every row complete
  std::stringstream in(text);
  std::string line;
  std::getline(in, line);
  double last = -1;
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    const double t = std::strtod(line.c_str(), nullptr);
    ASSERT_GT(t, last);
    last = t;
    ASSERT_EQ(std::count(line.begin(), line.end(), ','), 47) << line;
    ++rows;
  }
  EXPECT_GT(rows, 1000u);
  // the summary on standard error
  EXPECT_THAT(run.err, HasSubstr("stability margin"));
  EXPECT_THAT(run.err, HasSubstr("peak |tau| [N m]: left_hip"));
  EXPECT_THAT(run.err, HasSubstr("heel strikes:"));
}

INSTANTIATE_TEST_SUITE_P(Scenarios, CliWalkScenario,
                         ::testing::Values("level", "level-low-hip", "slope-up-10", "slope-up-10-low-hip",
                                           "slope-down-8", "slope-down-8-low-hip", "stairs-up", "stairs-down",
                                           "combined", "level-fixed-zmp", "slope-up-10-fixed-zmp",
                                           "slope-down-8-fixed-zmp"),
                         testing::ScenarioTestName());

TEST(CliWalk, FixedZmpSaysTheRegionWasHeldAndTheTorsoMoves) {
  const fs::path out = cli.dir() / "fixed.csv";
  const CliRun run = cli(std::string("walk --config '") + BIPED7_SOURCE_DIR +
                         "/scenarios/level-fixed-zmp.yaml' --output '" + out.string() + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_THAT(run.err, HasSubstr("fixed ZMP: held zmp_region = auto (the central 80 % of the stance sole) at all "));
  // base_pitch (column 7) and the hip joint angle q_left_hip (column 14) follow the torso.
  std::stringstream in(read_file(out));
  std::string line;
  std::getline(in, line);
  double pitch_min = 1e300, pitch_max = -1e300;
  while (std::getline(in, line)) {
    std::stringstream cells(line);
    std::string cell;
    for (int c = 0; c < 7; ++c) std::getline(cells, cell, ',');
    const double pitch = std::strtod(cell.c_str(), nullptr);
    pitch_min = std::min(pitch_min, pitch);
    pitch_max = std::max(pitch_max, pitch);
  }
  EXPECT_GT(pitch_max - pitch_min, 0.05);
}

TEST(CliWalk, DetailAddsTheLinkQuantities) {
  const CliRun run = cli("walk --detail --quiet");
  ASSERT_EQ(run.status, 0) << run.err;
  const std::vector<std::string> header = csv_header(run.out);
  ASSERT_EQ(header.size(), 48u + 7u * 8u);
  EXPECT_EQ(header[48], "torso_com_vx");
  EXPECT_EQ(header.back(), "right_foot_inertial_fz");
  EXPECT_TRUE(run.err.empty());
}

struct InfeasibleWalk {
  const char* yaml;
  const char* message;
};

class CliInfeasibleWalk : public ::testing::TestWithParam<InfeasibleWalk> {};

TEST_P(CliInfeasibleWalk, ExitsWith4AndLeavesNoFile) {
  const fs::path config = cli.dir() / "infeasible.yaml", fresh = cli.dir() / "fresh.csv",
                 existing = cli.dir() / "existing.csv";
  write_file(config, GetParam().yaml);
  fs::remove(fresh);
  const CliRun first = cli("walk --config '" + config.string() + "' --output '" + fresh.string() + "'");
  EXPECT_EQ(first.status, 4);
  expect_one_error_line(first, GetParam().message);
  EXPECT_FALSE(fs::exists(fresh));
  write_file(existing, "t,step\n0,0\n");
  const CliRun second = cli("walk --config '" + config.string() + "' --output '" + existing.string() + "'");
  EXPECT_EQ(second.status, 4);
  EXPECT_EQ(read_file(existing), "t,step\n0,0\n");
  for (const auto& entry : fs::directory_iterator(cli.dir()))
    EXPECT_EQ(entry.path().filename().string().find(".tmp."), std::string::npos) << entry.path();
}

INSTANTIATE_TEST_SUITE_P(
    OutOfReach, CliInfeasibleWalk,
    ::testing::Values(InfeasibleWalk{"step_length: 1.2\nankle_peak_distance: 1.0\n",
                                     "step_length = 1.2 m is out of reach: at t = "},
                      InfeasibleWalk{"terrain: [{type: stairs, riser: 0.5, steps: 2}]\n",
                                     "terrain[0].riser = 0.5 m is out of reach: at t = "},
                      // the fixed ZMP: Table 1's hip, a region narrower than the torso can hold
                      InfeasibleWalk{"zmp_mode: fixed\nhip_motion: huang\n", "zmp_mode = fixed: no torso motion within"},
                      InfeasibleWalk{"zmp_mode: fixed\nx_ed: 0.2\nx_sd: 0.2\nzmp_region: {min: 0, max: 0.005}\n",
                                     "holds the ZMP in zmp_region = {min: 0, max: 0.005} m: at t = "}));

}  // namespace
}  // namespace biped7
