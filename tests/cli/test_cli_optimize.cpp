// biped7-cli optimize as a user runs it: the optimized YAML, confirmed by `biped7-cli walk` on
// it (its own summary of the margin and the knee torques); the before/after table; exit status
// 4 with the best margin for an impossible margin, and no file left behind; every bad option
// of the shared table with status 3 and one line.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/bad_inputs.hpp"
#include "support/cli_run.hpp"

namespace biped7 {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using testing::CliRun;
using testing::expect_one_error_line;

using testing::read_file;

const testing::ScratchCli cli("biped7_test_cli_optimize_");

double number_after(const std::string& text, const std::string& pattern) {
  std::smatch m;
  const std::regex re(pattern + R"(\s*(-?[0-9.]+))");
  if (!std::regex_search(text, m, re)) {
    ADD_FAILURE() << "no '" << pattern << "' in: " << text;
    return 0;
  }
  return std::stod(m[1].str());
}

const std::string level = std::string(BIPED7_SOURCE_DIR) + "/scenarios/level.yaml";

// The default objective (knee peak) on the level scenario at its configured 1 ms sampling, with
// the margin no worse than Table 1's -0.2967 m and without the bundled ankle limits that Table 1
// itself exceeds; then `walk` on the written YAML.
TEST(CliOptimize, WritesAYamlThatWalkConfirms) {
  const fs::path yaml = cli.dir() / "opt.yaml", input = cli.dir() / "level-with-control.yaml";
  // A control: section in the input goes along to the optimum's YAML.
  testing::write_file(input, read_file(level) + "control:\n  controller: computed-torque\n");
  const CliRun run = cli("optimize --config '" + input.string() +
                         "' --min-margin -0.2967 --no-joint-limits --output '" + yaml.string() + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_THAT(read_file(yaml), HasSubstr("\ncontrol:\n  controller: computed-torque\n"));
  // The table: every objective, the margin and the peak torque of every joint, before and after.
  for (const char* row : {"knee-peak [N m]", "knee-rms [N m]", "energy [J]", "min margin [m]", "x_ed [m]",
                          "hip_height_max [m]", "peak |tau| left_hip [N m]", "peak |tau| right_ankle [N m]"})
    EXPECT_THAT(run.out, HasSubstr(row));
  std::smatch m;
  ASSERT_TRUE(std::regex_search(run.out, m, std::regex(R"(knee-peak \[N m\]\s+([0-9.]+)\s+([0-9.]+))")));
  const double before = std::stod(m[1].str()), after = std::stod(m[2].str());
  EXPECT_LT(after, 0.9 * before);
  ASSERT_TRUE(std::regex_search(run.out, m, std::regex(R"(min margin \[m\]\s+(-?[0-9.]+)\s+(-?[0-9.]+))")));
  const double margin_after = std::stod(m[2].str());

  const CliRun walk = cli("walk --config '" + yaml.string() + "' --output '" + (cli.dir() / "opt.csv").string() + "'");
  ASSERT_EQ(walk.status, 0) << walk.err;
  const double margin = number_after(walk.err, "stability margin");
  const double left = number_after(walk.err, "left_knee"), right = number_after(walk.err, "right_knee");
  EXPECT_GE(margin, -0.2967);
  EXPECT_NEAR(margin, margin_after, 1e-4);
  EXPECT_NEAR(std::max(left, right), after, 0.01);
  const CliRun table1 = cli("walk --config '" + level + "' --output '" + (cli.dir() / "t1.csv").string() + "'");
  EXPECT_NEAR(std::max(number_after(table1.err, "left_knee"), number_after(table1.err, "right_knee")), before, 0.01);
}

// `optimize` with no configuration: Table 1's level walk on the default balanced hip, the
// default algorithm, the bundled URDF's limits. It ends feasible (status 0) with a stability
// margin of at least 0.02 m and a lower knee peak than the balanced Table 1 walk; `walk` on the
// written YAML confirms both, and the walk with no configuration is the "before".
TEST(CliOptimize, TheDefaultRunIsFeasibleAndWalkConfirmsIt) {
  const fs::path yaml = cli.dir() / "default-opt.yaml";
  const CliRun run = cli("optimize --output '" + yaml.string() + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(run.out, m, std::regex(R"(knee-peak \[N m\]\s+([0-9.]+)\s+([0-9.]+))")));
  const double before = std::stod(m[1].str()), after = std::stod(m[2].str());
  EXPECT_LT(after, before);
  ASSERT_TRUE(std::regex_search(run.out, m, std::regex(R"(min margin \[m\]\s+(-?[0-9.]+)\s+(-?[0-9.]+))")));
  const double margin_after = std::stod(m[2].str());
  EXPECT_GE(margin_after, 0.02);
  EXPECT_THAT(read_file(yaml), HasSubstr("\nhip_motion: balanced\n"));

  const CliRun walk = cli("walk --config '" + yaml.string() + "' --output '" + (cli.dir() / "dopt.csv").string() + "'");
  ASSERT_EQ(walk.status, 0) << walk.err;
  EXPECT_THAT(walk.err, HasSubstr(": balanced\n"));
  EXPECT_NEAR(number_after(walk.err, "stability margin"), margin_after, 1e-4);
  EXPECT_NEAR(std::max(number_after(walk.err, "left_knee"), number_after(walk.err, "right_knee")), after, 0.01);
  const CliRun table1 = cli("walk --output '" + (cli.dir() / "dt1.csv").string() + "'");
  ASSERT_EQ(table1.status, 0) << table1.err;
  EXPECT_THAT(table1.err, HasSubstr(": balanced\n"));
  EXPECT_NEAR(std::max(number_after(table1.err, "left_knee"), number_after(table1.err, "right_knee")), before, 0.01);
}

TEST(CliOptimize, TheDefaultRunWithAnImpossibleMarginExitsWith4InOneLine) {
  const fs::path fresh = cli.dir() / "never-default.yaml";
  fs::remove(fresh);
  const CliRun run = cli("optimize --min-margin 0.2 --output '" + fresh.string() + "'");
  EXPECT_EQ(run.status, 4);
  expect_one_error_line(run, "optimize: min_margin = 0.2 m is infeasible: the largest minimum stability margin found "
                             "within the bounds is 0.0");
  EXPECT_FALSE(fs::exists(fresh));
}

TEST(CliOptimize, ImpossibleMarginExitsWith4NamingTheBestMarginAndWritesNothing) {
  const fs::path fresh = cli.dir() / "never.yaml", existing = cli.dir() / "existing.yaml";
  fs::remove(fresh);
  const CliRun first = cli("optimize --config '" + level + "' --min-margin 0.2 --no-joint-limits --search-period 0.05 "
                           "--output '" + fresh.string() + "'");
  EXPECT_EQ(first.status, 4);
  expect_one_error_line(first, "optimize: min_margin = 0.2 m is infeasible: the largest minimum stability margin found "
                               "within the bounds is -0.0");
  EXPECT_FALSE(fs::exists(fresh));
  std::ofstream(existing) << "x_ed: 0.2\n";
  const CliRun second = cli("optimize --config '" + level + "' --min-margin 0.2 --no-joint-limits --search-period 0.05 "
                            "--output '" + existing.string() + "'");
  EXPECT_EQ(second.status, 4);
  EXPECT_EQ(read_file(existing), "x_ed: 0.2\n");
  for (const auto& entry : fs::directory_iterator(cli.dir()))
    EXPECT_EQ(entry.path().filename().string().find(".tmp."), std::string::npos) << entry.path();
}

// With the ankles limited to ±0.8 rad, which Table 1's gait exceeds (the bundled URDF assumes ±1.2).
TEST(CliOptimize, NarrowAnkleLimitsExitWith4SayingWhichJoint) {
  std::ifstream in(std::string(BIPED7_SOURCE_DIR) + "/urdf/biped7.urdf");
  std::stringstream text;
  text << in.rdbuf();
  const std::string narrow = std::regex_replace(text.str(), std::regex("lower=\"-1.2\" upper=\"1.2\""),
                                                "lower=\"-0.8\" upper=\"0.8\"");
  ASSERT_NE(narrow, text.str());
  const fs::path urdf = cli.dir() / "narrow_ankles.urdf";
  std::ofstream(urdf) << narrow;
  const CliRun run = cli("optimize --urdf '" + urdf.string() + "' --config '" + level +
                         "' --min-margin -1 --search-period 0.02 --output '" + (cli.dir() / "limits.yaml").string() + "'");
  EXPECT_EQ(run.status, 4);
  expect_one_error_line(run, "rad beyond its URDF limit");
}

TEST(CliOptimize, HelpNamesEveryOption) {
  const CliRun help = cli("optimize --help");
  EXPECT_EQ(help.status, 0);
  for (const char* option : {"--objective", "--min-margin", "--algorithm", "--bounds", "--torso-pitch",
                             "--no-joint-limits", "--search-period", "--output", "--config", "--urdf"})
    EXPECT_THAT(help.out, HasSubstr(option));
}

class CliOptimizeBadArgs : public ::testing::TestWithParam<testing::BadOptimizeArgs> {};

TEST_P(CliOptimizeBadArgs, ExitWithStatus3AndOneLine) {
  const fs::path out = cli.dir() / "bad.yaml";
  fs::remove(out);
  const CliRun run = cli(std::string("optimize ") + GetParam().args + " --output '" + out.string() + "'");
  EXPECT_EQ(run.status, 3);
  expect_one_error_line(run, GetParam().message);
  EXPECT_FALSE(fs::exists(out));
}

INSTANTIATE_TEST_SUITE_P(BadArgs, CliOptimizeBadArgs, ::testing::ValuesIn(testing::bad_optimize_args()));

}  // namespace
}  // namespace biped7
