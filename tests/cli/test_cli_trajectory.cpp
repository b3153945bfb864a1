// biped7-cli trajectory as a user runs it: the CSV (header, full precision, one row per sample,
// breakpoints visible in the rows), exit status 4 with the one-line reach message for an
// unreachable step or riser, and no output file left behind by a refused run.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/cli_run.hpp"
#include "support/csv_fields.hpp"

namespace {

namespace fs = std::filesystem;

using biped7::testing::CliRun;

const biped7::testing::ScratchCli cli("biped7_cli_trajectory_");

using biped7::testing::split_csv_line;

TEST(CliTrajectory, WritesTheCsv) {
  const fs::path out = cli.dir() / "trajectory.csv";
  const CliRun r = cli("trajectory --output " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(out);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  const std::vector<std::string> head = split_csv_line(line);
  ASSERT_EQ(head.size(), 4u + 18u + 6u + 3u + 18u);
  EXPECT_EQ(head[0], "t");
  EXPECT_EQ(head[3], "support");
  EXPECT_EQ(head[4], "left_ankle_x");
  EXPECT_EQ(head[22], "hip_x");
  EXPECT_EQ(head[28], "torso_pitch");
  EXPECT_EQ(head.back(), "qdd_right_ankle");
  int rows = 0;
  double last_t = -1;
  bool saw_single = false;
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = split_csv_line(line);
    ASSERT_EQ(cells.size(), head.size()) << line;
    const double t = std::stod(cells[0]);
    EXPECT_GT(t, last_t);
    last_t = t;
    saw_single = saw_single || cells[2] == "single";
    if (rows == 0) {
      // Standing start: the right foot (first support) at the origin, the hip at rest.
      EXPECT_EQ(cells[2], "double");
      EXPECT_EQ(cells[3], "right");
      EXPECT_NEAR(std::stod(cells[13]), 0.0, 1e-15);   // right ankle x
      EXPECT_NEAR(std::stod(cells[24]), 0.0, 1e-15);   // hip xd
    }
    ++rows;
  }
  EXPECT_TRUE(saw_single);
  EXPECT_NEAR(last_t, (0.9 - 0.18) + 4 * 0.9 + 0.18, 1e-12);  // t_start + N T_c + T_d
  EXPECT_EQ(rows, 4501);                                      // every 1 ms, both ends
}

TEST(CliTrajectory, TheFixedZmpTorsoPitchMovesAndStartsAndEndsAtRest) {
  const fs::path out = cli.dir() / "fixed.csv";
  const CliRun r = cli(std::string("trajectory --config ") + BIPED7_SOURCE_DIR +
                       "/scenarios/level-fixed-zmp.yaml --output " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(out);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  ASSERT_EQ(split_csv_line(line)[28], "torso_pitch");
  double lo = 1e300, hi = -1e300;
  std::vector<std::string> cells;
  bool first = true;
  while (std::getline(in, line)) {
    cells = split_csv_line(line);
    const double pitch = std::stod(cells[28]);
    lo = std::min(lo, pitch);
    hi = std::max(hi, pitch);
    if (first) {
      EXPECT_NEAR(std::stod(cells[29]), 0.0, 1e-12);  // at rest: torso_pitchd
    }
    first = false;
  }
  EXPECT_NEAR(std::stod(cells[29]), 0.0, 1e-12);
  EXPECT_GT(hi - lo, 0.05);
}

TEST(CliTrajectory, UnreachableStepExitsWithStatus4AndTheReach) {
  const fs::path config = cli.dir() / "long_step.yaml";
  std::ofstream(config) << "step_length: 1.2\n";
  const fs::path out = cli.dir() / "refused.csv";
  fs::remove(out);
  const CliRun r = cli("trajectory --config " + config.string() + " --output " + out.string());
  EXPECT_EQ(r.status, 4);
  EXPECT_EQ(r.err.rfind("biped7-cli: error: step_length = 1.2 m is out of reach: at t = ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(" m beyond its reach of 0.6"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("; shorten step_length or lower hip_height_max = 0.62 m\n"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliTrajectory, UnreachableRiserExitsWithStatus4) {
  const fs::path config = cli.dir() / "high_riser.yaml";
  std::ofstream(config) << "terrain:\n  - {type: stairs, riser: 0.5, clearance: 0.15, steps: 4}\n";
  const CliRun r = cli("trajectory --config " + config.string() + " --output -");
  EXPECT_EQ(r.status, 4);
  EXPECT_EQ(r.err.rfind("biped7-cli: error: terrain[0].riser = 0.5 m is out of reach: at t = ", 0), 0u) << r.err;
}

}  // namespace
