// biped7-cli simulate as a user runs it: the CSV (columns in order, one row per control instant,
// full precision, the true parameters beside the estimates), the per-step summary on standard
// error, the YAML's control: section and the flags that override it, and the bad inputs of the
// shared table (exit 3, one line, no output file; an existing file is not clobbered).
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/bad_inputs.hpp"
#include "support/cli_run.hpp"
#include "support/csv_fields.hpp"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

using biped7::testing::CliRun;

using biped7::testing::write_file;

const biped7::testing::ScratchCli cli("biped7_cli_simulate_");

using biped7::testing::split_csv_line;

std::vector<std::vector<std::string>> read_csv(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) rows.push_back(split_csv_line(line));
  return rows;
}

std::size_t column(const std::vector<std::string>& head, const std::string& name) {
  for (std::size_t i = 0; i < head.size(); ++i)
    if (head[i] == name) return i;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

TEST(CliSimulate, WritesTheCsvAndASummaryPerStep) {
  const fs::path cfg = cli.dir() / "two_steps.yaml";
  // The held plant: with a 30 % mass error real feet would lose the robot in step 0.
  write_file(cfg, "terrain: [{type: level, steps: 2}]\ncontrol: {controller: computed-torque, plant: held}\n");
  const fs::path out = cli.dir() / "sim.csv";
  // The flags override the YAML's controller and mass error.
  const CliRun r = cli("simulate --config " + cfg.string() + " --controller adaptive --mass-error 0.3 --output " +
                       out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = read_csv(out);
  ASSERT_GT(rows.size(), 2u);
  const std::vector<std::string>& head = rows[0];
  ASSERT_EQ(head.size(), 4u + 6 + 6 * 4 + 22 * 2 + 10);
  const std::pair<std::size_t, const char*> columns[] = {
      {0, "t"},           {3, "support"},           {4, "base_x"},           {9, "base_pitchd"},
      {10, "q_left_hip"}, {11, "qd_left_hip"},      {12, "q_left_hip_ref"},  {13, "tau_left_hip"},
      {33, "tau_right_ankle"}, {34, "theta_total_mass"}, {35, "theta_total_mass_true"},
      {77, "theta_right_foot_inertia_true"}, {78, "lyapunov"}};
  for (const auto& [index, name] : columns) EXPECT_EQ(head[index], name) << "column " << index;
  // The base starts where the plan does: the hip above the feet at the plan's height.
  EXPECT_EQ(std::stod(rows[1][column(head, "base_pitch")]), 0.0);
  EXPECT_GT(std::stod(rows[1][column(head, "base_z")]), 0.5);
  // The designed start (T_c − T_d) and 2 T_c + T_d: 2.7 s at 1 kHz, 2701 instants.
  EXPECT_EQ(rows.size(), 1 + 2701u);
  for (std::size_t i = 1; i < rows.size(); ++i) ASSERT_EQ(rows[i].size(), head.size()) << "row " << i;
  const std::size_t m = column(head, "theta_total_mass"), mt = column(head, "theta_total_mass_true");
  EXPECT_DOUBLE_EQ(std::stod(rows[1][mt]), 81.0);
  EXPECT_NEAR(std::stod(rows[1][m]), 1.3 * 81.0, 1e-9);               // the wrong model at the start
  EXPECT_NE(std::stod(rows.back()[m]), std::stod(rows[1][m]));        // adapted
  EXPECT_EQ(rows[1][2], "double");
  EXPECT_EQ(rows[1201][2], "single");
  EXPECT_EQ(std::stod(rows.back()[0]), 2.7);
  // Full precision: the reference of the first row is the plan's angle, not a rounded one.
  EXPECT_GT(rows[1][column(head, "q_left_knee_ref")].size(), 10u);
  EXPECT_THAT(r.err, HasSubstr("simulate: adaptive controller, held plant, 2 steps"));
  EXPECT_THAT(r.err, HasSubstr("step  0: rms error"));
  EXPECT_THAT(r.err, HasSubstr("step  2: rms error"));
  EXPECT_THAT(r.err, HasSubstr("left heel strike"));
}

// plant: contact: the robot on real feet. The balanced gait walks: the CSV's contact columns
// follow the feet (both flat at the start, the rear foot on its toe in double support), the
// summary compares the contacts with the plan's. Table 1's unbalanced gait falls: status 0, the
// fall on standard error, and the CSV up to it.
TEST(CliSimulate, ContactPlantWalksTheBalancedGaitAndReportsTheUnbalancedOnesFall) {
  const fs::path cfg = cli.dir() / "contact.yaml";
  write_file(cfg, "terrain: [{type: level, steps: 2}]\ncontrol: {controller: computed-torque, plant: contact}\n");
  const fs::path out = cli.dir() / "contact.csv";
  const CliRun r = cli("simulate --config " + cfg.string() + " --output " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = read_csv(out);
  const std::vector<std::string>& head = rows[0];
  const std::size_t left = column(head, "contact_left"), right = column(head, "contact_right");
  EXPECT_EQ(rows[1][left], "flat");
  EXPECT_EQ(rows[1][right], "flat");
  EXPECT_EQ(rows[801][left], "toe");  // t = 0.8 s: step 0's double support, the rear (left) foot turning
  EXPECT_GT(std::stod(rows[1][column(head, "fn_left")]), 100.0);
  EXPECT_EQ(std::stod(rows.back()[0]), 2.7);
  EXPECT_THAT(r.err, HasSubstr("computed-torque controller, contact plant"));
  EXPECT_THAT(r.err, HasSubstr("contacts against the plan: heel strike"));
  EXPECT_THAT(r.err, Not(HasSubstr("fell")));

  write_file(cfg, "hip_motion: huang\nterrain: [{type: level, steps: 2}]\n"
                  "control: {controller: computed-torque, plant: contact}\n");
  const CliRun fall = cli("simulate --config " + cfg.string() + " --output " + out.string());
  ASSERT_EQ(fall.status, 0) << fall.err;
  EXPECT_THAT(fall.err, HasSubstr("fell at t = 0.90"));
  EXPECT_THAT(fall.err, HasSubstr("in step 0"));
  const auto fallen = read_csv(out);
  EXPECT_LT(std::stod(fallen.back()[0]), 1.0);
  EXPECT_GT(std::stod(fallen.back()[0]), 0.9);
}

TEST(CliSimulate, ComputedTorqueFromTheYaml) {
  const fs::path cfg = cli.dir() / "ct.yaml";
  write_file(cfg, "terrain: [{type: level, steps: 1}]\ncontrol: {controller: computed-torque, kp: 900, kv: 60}\n");
  const fs::path out = cli.dir() / "ct.csv";
  const CliRun r = cli("simulate --config " + cfg.string() + " --quiet --output " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const auto rows = read_csv(out);
  const std::size_t lyap = column(rows[0], "lyapunov");
  EXPECT_EQ(rows[5][lyap], "");  // no Lyapunov function for computed torque
}

class CliSimulateBadYaml : public ::testing::TestWithParam<biped7::testing::BadYaml> {};

TEST_P(CliSimulateBadYaml, ExitsWithStatus3AndLeavesNoFile) {
  const fs::path cfg = cli.dir() / "bad.yaml";
  write_file(cfg, GetParam().yaml);
  const fs::path out = cli.dir() / "bad.csv";
  fs::remove(out);
  const CliRun r = cli("simulate --config " + cfg.string() + " --output " + out.string());
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_THAT(r.err, HasSubstr(GetParam().message));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

std::vector<biped7::testing::BadYaml> control_cases() {
  std::vector<biped7::testing::BadYaml> c;
  for (const auto& b : biped7::testing::bad_yamls())
    if (std::string(b.yaml).rfind("control:", 0) == 0) c.push_back(b);
  return c;
}

INSTANTIATE_TEST_SUITE_P(BadYamls, CliSimulateBadYaml, ::testing::ValuesIn(control_cases()));

TEST(CliSimulate, BadFlags) {
  const fs::path out = cli.dir() / "keep.csv";
  write_file(out, "precious\n");
  CliRun r = cli("simulate --controller pid --output " + out.string());
  EXPECT_EQ(r.status, 3) << r.err;  // a bad value, like every other
  EXPECT_THAT(r.err, HasSubstr("--controller: pid not in {adaptive,computed-torque,feedforward-pd}"));
  r = cli("simulate --mass-error -1.5 --output " + out.string());
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_THAT(r.err, HasSubstr("--mass-error = -1.5 must be a finite number greater than -1"));
  r = cli("simulate --mass-error heavy --output " + out.string());
  EXPECT_EQ(r.status, 3) << r.err;
  std::ifstream in(out);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "precious\n");  // not clobbered
}

}  // namespace
