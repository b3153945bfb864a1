// The gait YAML (gait_config.hpp, gait_params.hpp): Table 1 defaults from an empty file, every
// key read, the YAML round trip, and each bad input named by key, value and valid range.
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "biped7/core/error.hpp"
#include "biped7/io/gait_config.hpp"
#include "support/bad_inputs.hpp"

namespace biped7 {
namespace {

using ::testing::HasSubstr;

std::string config_error(const std::string& yaml) {
  try {
    parse_gait_config(yaml, "gait.yaml");
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::invalid_input);
    return e.what();
  }
  ADD_FAILURE() << "accepted: " << yaml;
  return "";
}

bool same(const GaitParams& a, const GaitParams& b) {
  if (a.terrain.size() != b.terrain.size()) return false;
  for (std::size_t i = 0; i < a.terrain.size(); ++i) {
    const TerrainSegment &s = a.terrain[i], &t = b.terrain[i];
    if (s.type != t.type || s.steps != t.steps || s.angle_deg != t.angle_deg || s.riser != t.riser ||
        s.clearance != t.clearance)
      return false;
  }
  return a.step_length == b.step_length && a.cycle_time == b.cycle_time &&
         a.double_support_time == b.double_support_time && a.ankle_peak_time == b.ankle_peak_time &&
         a.ankle_peak_height == b.ankle_peak_height && a.ankle_peak_distance == b.ankle_peak_distance &&
         a.x_ed == b.x_ed && a.x_sd == b.x_sd && a.hip_height_min == b.hip_height_min &&
         a.hip_height_max == b.hip_height_max && a.lift_off_angle == b.lift_off_angle &&
         a.strike_angle == b.strike_angle && a.torso_pitch == b.torso_pitch &&
         a.interpolation == b.interpolation && a.zmp_mode == b.zmp_mode &&
         a.zmp_region.automatic == b.zmp_region.automatic && a.zmp_region.min == b.zmp_region.min &&
         a.zmp_region.max == b.zmp_region.max && a.sample_period == b.sample_period &&
         a.gravity == b.gravity;
}

TEST(GaitConfig, EmptyFileIsTable1) {
  for (const char* empty : {"", "# nothing\n", "---\n"}) {
    const GaitParams p = parse_gait_config(empty, "empty.yaml");
    EXPECT_DOUBLE_EQ(p.step_length, 0.5);
    EXPECT_DOUBLE_EQ(p.cycle_time, 0.9);
    EXPECT_DOUBLE_EQ(p.double_support_time, 0.18);
    EXPECT_DOUBLE_EQ(p.ankle_peak_time, 0.4);
    EXPECT_DOUBLE_EQ(p.ankle_peak_height, 0.16);
    EXPECT_DOUBLE_EQ(p.ankle_peak_distance, 0.4);
    EXPECT_DOUBLE_EQ(p.x_ed, 0.23);
    EXPECT_DOUBLE_EQ(p.x_sd, 0.23);
    EXPECT_DOUBLE_EQ(p.hip_height_min, 0.60);
    EXPECT_DOUBLE_EQ(p.hip_height_max, 0.62);
    EXPECT_DOUBLE_EQ(p.torso_pitch, 0.0);
    EXPECT_EQ(p.interpolation, Interpolation::spline);
    EXPECT_EQ(p.zmp_mode, ZmpMode::moving);
    EXPECT_DOUBLE_EQ(p.sample_period, 0.001);
    ASSERT_EQ(p.terrain.size(), 1u);
    EXPECT_EQ(p.terrain[0].type, TerrainType::level);
    EXPECT_EQ(p.terrain[0].steps, 4);
  }
}

TEST(GaitConfig, ReadsEveryKey) {
  const GaitParams p = parse_gait_config(R"(
step_length: 0.45
cycle_time: 1.0
double_support_time: 0.2
ankle_peak_time: 0.5
ankle_peak_height: 0.12
ankle_peak_distance: 0.5
x_ed: 0.2
x_sd: 0.21
hip_height_min: 0.5
hip_height_max: 0.52
lift_off_angle: 0.1
strike_angle: 0.15
torso_pitch: 0.05
interpolation: vandermonde
zmp_mode: fixed
zmp_region: {min: -0.05, max: 0.08}
sample_period: 0.002
gravity: 9.8
terrain:
  - {type: level, steps: 2}
  - {type: slope, angle_deg: -8, steps: 3}
  - {type: stairs, riser: -0.1, clearance: 0.12, steps: 4}
  - {type: stairs}
)", "all.yaml");
  EXPECT_DOUBLE_EQ(p.step_length, 0.45);
  EXPECT_DOUBLE_EQ(p.cycle_time, 1.0);
  EXPECT_DOUBLE_EQ(p.double_support_time, 0.2);
  EXPECT_DOUBLE_EQ(p.ankle_peak_time, 0.5);
  EXPECT_DOUBLE_EQ(p.ankle_peak_height, 0.12);
  EXPECT_DOUBLE_EQ(p.ankle_peak_distance, 0.5);
  EXPECT_DOUBLE_EQ(p.x_ed, 0.2);
  EXPECT_DOUBLE_EQ(p.x_sd, 0.21);
  EXPECT_DOUBLE_EQ(p.hip_height_min, 0.5);
  EXPECT_DOUBLE_EQ(p.hip_height_max, 0.52);
  EXPECT_DOUBLE_EQ(p.lift_off_angle, 0.1);
  EXPECT_DOUBLE_EQ(p.strike_angle, 0.15);
  EXPECT_DOUBLE_EQ(p.torso_pitch, 0.05);
  EXPECT_EQ(p.interpolation, Interpolation::vandermonde);
  EXPECT_EQ(p.zmp_mode, ZmpMode::fixed);
  EXPECT_FALSE(p.zmp_region.automatic);
  EXPECT_DOUBLE_EQ(p.zmp_region.min, -0.05);
  EXPECT_DOUBLE_EQ(p.zmp_region.max, 0.08);
  EXPECT_DOUBLE_EQ(p.sample_period, 0.002);
  EXPECT_DOUBLE_EQ(p.gravity, 9.8);
  ASSERT_EQ(p.terrain.size(), 4u);
  EXPECT_EQ(p.terrain[0].steps, 2);
  EXPECT_EQ(p.terrain[1].type, TerrainType::slope);
  EXPECT_DOUBLE_EQ(p.terrain[1].angle_deg, -8);
  EXPECT_NEAR(p.terrain[1].angle(), -8 * 3.14159265358979323846 / 180, 1e-15);
  EXPECT_EQ(p.terrain[2].type, TerrainType::stairs);
  EXPECT_DOUBLE_EQ(p.terrain[2].riser, -0.1);
  EXPECT_DOUBLE_EQ(p.terrain[2].clearance, 0.12);
  // Stairs without riser and clearance take Table 1's h_s = 0.1 m and H_s = 0.15 m.
  EXPECT_DOUBLE_EQ(p.terrain[3].riser, 0.1);
  EXPECT_DOUBLE_EQ(p.terrain[3].clearance, 0.15);
  EXPECT_EQ(p.terrain[3].steps, 4);
}

TEST(GaitConfig, YamlRoundTripIsExact) {
  const GaitParams p = parse_gait_config(R"(
step_length: 0.4567890123456
x_ed: 0.1
x_sd: 0.30000000000000004
torso_pitch: -0.0123
zmp_mode: fixed
zmp_region: {min: -0.03, max: 0.07}
terrain:
  - {type: slope, angle_deg: 10.5, steps: 2}
  - {type: stairs, riser: 0.08, clearance: 0.1, steps: 1}
)", "round.yaml");
  const std::string text = to_yaml(p);
  const GaitParams q = parse_gait_config(text, "written.yaml");
  EXPECT_TRUE(same(p, q));
  EXPECT_EQ(to_yaml(q), text);
  EXPECT_TRUE(same(parse_gait_config(to_yaml(GaitParams{}), "defaults.yaml"), GaitParams{}));
}

class GaitConfigErrors : public ::testing::TestWithParam<testing::BadYaml> {};

TEST_P(GaitConfigErrors, NamesKeyValueAndValidRange) {
  const std::string message = config_error(GetParam().yaml);
  EXPECT_THAT(message, HasSubstr("gait.yaml: "));
  EXPECT_THAT(message, HasSubstr(GetParam().message));
  EXPECT_EQ(message.find('\n'), std::string::npos) << "one line";
}

INSTANTIATE_TEST_SUITE_P(BadInputs, GaitConfigErrors, ::testing::ValuesIn(testing::bad_yamls()));

TEST(GaitConfig, UnreadableFile) {
  try {
    load_gait_config("/nonexistent/gait.yaml");
    FAIL() << "a missing file was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.parameter(), "--config");
    EXPECT_THAT(e.what(), HasSubstr("--config = /nonexistent/gait.yaml: cannot open"));
  }
}

}  // namespace
}  // namespace biped7
