// Tests of gait_params.hpp: the defaults are Table 1's (docs/conventions.md, gait
// configuration, lists them with the two assumed foot angles), and validate() refuses each
// rule's first invalid value, on both sides of each bound, with an Error whose parameter is the
// key, whose value is format_value's text of it, and whose message is the one documented line
// "key = value unit rule", prefixed by the source when there is one. Values on the bounds are
// the ones that tell < from <=.
#include <cmath>
#include <functional>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "biped7/core/error.hpp"
#include "biped7/model/gait_params.hpp"
#include "support/motion_fixtures.hpp"

namespace biped7 {
namespace {

using testing::level;
using testing::slope;
using testing::stairs;
using testing::walk_on;

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double inf = std::numeric_limits<double>::infinity();
const double pi = std::acos(-1.0);

TEST(GaitParams, DefaultsAreTable1) {
  const GaitParams p;
  EXPECT_EQ(p.step_length, 0.5);           // D_s [m]
  EXPECT_EQ(p.cycle_time, 0.9);            // T_c [s]
  EXPECT_EQ(p.double_support_time, 0.18);  // T_d [s]
  EXPECT_EQ(p.ankle_peak_time, 0.4);       // T_m [s]
  EXPECT_EQ(p.ankle_peak_height, 0.16);    // H_ao [m]
  EXPECT_EQ(p.ankle_peak_distance, 0.4);   // L_ao [m]
  EXPECT_EQ(p.x_ed, 0.23);
  EXPECT_EQ(p.x_sd, 0.23);
  EXPECT_EQ(p.hip_height_min, 0.6);  // H_min [m]
  EXPECT_EQ(p.hip_height_max, 0.62);  // H_max [m]
  EXPECT_EQ(p.lift_off_angle, 0.2);   // q_b, assumed (not in Table 1)
  EXPECT_EQ(p.strike_angle, 0.2);     // q_f, assumed (not in Table 1)
  EXPECT_EQ(p.torso_pitch, 0.0);
  EXPECT_EQ(p.interpolation, Interpolation::spline);
  EXPECT_EQ(p.zmp_mode, ZmpMode::moving);
  EXPECT_TRUE(p.zmp_region.automatic);
  EXPECT_EQ(p.sample_period, 0.001);
  EXPECT_EQ(p.gravity, 9.81);
  ASSERT_EQ(p.terrain.size(), 1u);  // [{type: level, steps: 4}]
  EXPECT_EQ(p.terrain[0].type, TerrainType::level);
  EXPECT_EQ(p.terrain[0].steps, 4);
  // Table 1 stairs: h_s = 0.1 m, H_s = 0.15 m.
  EXPECT_EQ(default_stair_riser, 0.1);
  EXPECT_EQ(default_stair_clearance, 0.15);
  EXPECT_NO_THROW(validate(p));
}

TEST(GaitParams, SegmentAngleIsTheSlopesInRadians) {
  EXPECT_NEAR(slope(10, 1).angle(), 10 * pi / 180, 1e-17);
  EXPECT_NEAR(slope(-6, 1).angle(), -6 * pi / 180, 1e-17);
  EXPECT_EQ(slope(0, 1).angle(), 0.0);
  // Only a slope has an angle: a level or stairs segment is flat whatever angle_deg holds.
  TerrainSegment flat = level(1);
  flat.angle_deg = 20;
  EXPECT_EQ(flat.angle(), 0.0);
  flat.type = TerrainType::stairs;
  EXPECT_EQ(flat.angle(), 0.0);
}

TEST(GaitParams, EnumNamesAreTheYamlWords) {
  EXPECT_STREQ(to_string(Interpolation::spline), "spline");
  EXPECT_STREQ(to_string(Interpolation::vandermonde), "vandermonde");
  EXPECT_STREQ(to_string(ZmpMode::moving), "moving");
  EXPECT_STREQ(to_string(ZmpMode::fixed), "fixed");
  EXPECT_STREQ(to_string(TerrainType::level), "level");
  EXPECT_STREQ(to_string(TerrainType::slope), "slope");
  EXPECT_STREQ(to_string(TerrainType::stairs), "stairs");
}

// One invalid change to the defaults and the Error it must raise.
struct BadParams {
  const char* name;
  std::function<void(GaitParams&)> change;
  const char* parameter;
  const char* value;
  const char* message;  // without the source prefix
};

void PrintTo(const BadParams& bad, std::ostream* os) { *os << bad.name; }

const std::vector<BadParams>& bad_params() {
  static const std::vector<BadParams> cases = {
      {"StepLengthNegative", [](GaitParams& p) { p.step_length = -0.5; }, "step_length", "-0.5",
       "step_length = -0.5 m must be positive"},
      {"StepLengthZero", [](GaitParams& p) { p.step_length = 0; }, "step_length", "0",
       "step_length = 0 m must be positive"},
      {"StepLengthNan", [](GaitParams& p) { p.step_length = nan; }, "step_length", "nan",
       "step_length = nan m must be a finite number"},
      {"CycleTimeInfinite", [](GaitParams& p) { p.cycle_time = inf; }, "cycle_time", "inf",
       "cycle_time = inf s must be a finite number"},
      {"CycleTimeNegative", [](GaitParams& p) { p.cycle_time = -2; }, "cycle_time", "-2",
       "cycle_time = -2 s must be positive"},
      {"DoubleSupportZero", [](GaitParams& p) { p.double_support_time = 0; }, "double_support_time", "0",
       "double_support_time = 0 s must be positive"},
      {"DoubleSupportBeyondCycle", [](GaitParams& p) { p.double_support_time = 1; }, "double_support_time", "1",
       "double_support_time = 1 s must be less than cycle_time = 0.9 s"},
      {"DoubleSupportIsCycle", [](GaitParams& p) { p.double_support_time = 0.9; }, "double_support_time", "0.9",
       "double_support_time = 0.9 s must be less than cycle_time = 0.9 s"},
      {"DoubleSupportAgainstAnotherCycle",
       [](GaitParams& p) {
         p.cycle_time = 0.8;
         p.double_support_time = 0.85;
       },
       "double_support_time", "0.85", "double_support_time = 0.85 s must be less than cycle_time = 0.8 s"},
      {"AnklePeakBeforeSwing", [](GaitParams& p) { p.ankle_peak_time = 0.1; }, "ankle_peak_time", "0.1",
       "ankle_peak_time = 0.1 s must lie strictly between 0.18 and 0.9 s (the swing runs from "
       "double_support_time to cycle_time)"},
      {"AnklePeakAtDoubleSupportEnd", [](GaitParams& p) { p.ankle_peak_time = 0.18; }, "ankle_peak_time", "0.18",
       "ankle_peak_time = 0.18 s must lie strictly between 0.18 and 0.9 s (the swing runs from "
       "double_support_time to cycle_time)"},
      {"AnklePeakAtCycleEnd", [](GaitParams& p) { p.ankle_peak_time = 0.9; }, "ankle_peak_time", "0.9",
       "ankle_peak_time = 0.9 s must lie strictly between 0.18 and 0.9 s (the swing runs from "
       "double_support_time to cycle_time)"},
      {"AnklePeakHeightNegative", [](GaitParams& p) { p.ankle_peak_height = -0.1; }, "ankle_peak_height", "-0.1",
       "ankle_peak_height = -0.1 m must be positive"},
      {"AnklePeakDistanceBeyondTravel", [](GaitParams& p) { p.ankle_peak_distance = 1.2; }, "ankle_peak_distance",
       "1.2",
       "ankle_peak_distance = 1.2 m must lie strictly between 0 and 1 m (the swing ankle travels twice "
       "step_length)"},
      {"AnklePeakDistanceIsTravel", [](GaitParams& p) { p.ankle_peak_distance = 1; }, "ankle_peak_distance", "1",
       "ankle_peak_distance = 1 m must lie strictly between 0 and 1 m (the swing ankle travels twice "
       "step_length)"},
      {"AnklePeakDistanceZero", [](GaitParams& p) { p.ankle_peak_distance = 0; }, "ankle_peak_distance", "0",
       "ankle_peak_distance = 0 m must lie strictly between 0 and 1 m (the swing ankle travels twice "
       "step_length)"},
      {"AnklePeakDistanceOfAShorterStep",
       [](GaitParams& p) {
         p.step_length = 0.45;
         p.x_ed = p.x_sd = 0.2;
         p.ankle_peak_distance = 0.95;
       },
       "ankle_peak_distance", "0.95",
       "ankle_peak_distance = 0.95 m must lie strictly between 0 and 0.9 m (the swing ankle travels twice "
       "step_length)"},
      {"XedNegative", [](GaitParams& p) { p.x_ed = -0.1; }, "x_ed", "-0.1", "x_ed = -0.1 m must be zero or positive"},
      {"XsdNegative", [](GaitParams& p) { p.x_sd = -0.01; }, "x_sd", "-0.01", "x_sd = -0.01 m must be zero or positive"},
      {"HipMovesBackwards", [](GaitParams& p) { p.x_sd = 0.3; }, "x_sd", "0.3",
       "x_sd = 0.3 m with x_ed = 0.23 m must keep x_ed + x_sd below step_length = 0.5 m, or the hip moves "
       "backwards in double support"},
      {"HipStandsStill",
       [](GaitParams& p) {
         p.x_ed = 0.25;
         p.x_sd = 0.25;
       },
       "x_sd", "0.25",
       "x_sd = 0.25 m with x_ed = 0.25 m must keep x_ed + x_sd below step_length = 0.5 m, or the hip moves "
       "backwards in double support"},
      {"HipMinZero", [](GaitParams& p) { p.hip_height_min = 0; }, "hip_height_min", "0",
       "hip_height_min = 0 m must be positive"},
      {"HipMaxNegative", [](GaitParams& p) { p.hip_height_max = -1; }, "hip_height_max", "-1",
       "hip_height_max = -1 m must be positive"},
      {"HipMinAboveMax", [](GaitParams& p) { p.hip_height_min = 0.7; }, "hip_height_min", "0.7",
       "hip_height_min = 0.7 m must not exceed hip_height_max = 0.62 m"},
      {"LiftOffBeyondQuarterTurn", [](GaitParams& p) { p.lift_off_angle = 2; }, "lift_off_angle", "2",
       "lift_off_angle = 2 rad must lie in [0, pi/2)"},
      {"LiftOffQuarterTurn", [](GaitParams& p) { p.lift_off_angle = pi / 2; }, "lift_off_angle",
       "1.5707963267948966", "lift_off_angle = 1.5707963267948966 rad must lie in [0, pi/2)"},
      {"LiftOffNegative", [](GaitParams& p) { p.lift_off_angle = -0.1; }, "lift_off_angle", "-0.1",
       "lift_off_angle = -0.1 rad must lie in [0, pi/2)"},
      {"LiftOffNan", [](GaitParams& p) { p.lift_off_angle = nan; }, "lift_off_angle", "nan",
       "lift_off_angle = nan rad must be a finite number"},
      {"StrikeNegative", [](GaitParams& p) { p.strike_angle = -0.1; }, "strike_angle", "-0.1",
       "strike_angle = -0.1 rad must lie in [0, pi/2)"},
      {"StrikeQuarterTurn", [](GaitParams& p) { p.strike_angle = pi / 2; }, "strike_angle", "1.5707963267948966",
       "strike_angle = 1.5707963267948966 rad must lie in [0, pi/2)"},
      {"StrikeInfinite", [](GaitParams& p) { p.strike_angle = -inf; }, "strike_angle", "-inf",
       "strike_angle = -inf rad must be a finite number"},
      {"TorsoPitchBeyondQuarterTurn", [](GaitParams& p) { p.torso_pitch = 2; }, "torso_pitch", "2",
       "torso_pitch = 2 rad must lie strictly between -1.5707963267948966 and 1.5707963267948966 rad"},
      {"TorsoPitchBackQuarterTurn", [](GaitParams& p) { p.torso_pitch = -pi / 2; }, "torso_pitch",
       "-1.5707963267948966",
       "torso_pitch = -1.5707963267948966 rad must lie strictly between -1.5707963267948966 and "
       "1.5707963267948966 rad"},
      {"SamplePeriodZero", [](GaitParams& p) { p.sample_period = 0; }, "sample_period", "0",
       "sample_period = 0 s must be positive"},
      {"SamplePeriodBeyondDoubleSupport", [](GaitParams& p) { p.sample_period = 0.5; }, "sample_period", "0.5",
       "sample_period = 0.5 s must not exceed double_support_time = 0.18 s, or double support is never sampled"},
      {"GravityZero", [](GaitParams& p) { p.gravity = 0; }, "gravity", "0",
       "gravity = 0 m/s^2 must lie strictly between 0 and 1000 m/s^2"},
      {"GravityBeyondAnyPlanet", [](GaitParams& p) { p.gravity = 1e308; }, "gravity", "1e+308",
       "gravity = 1e+308 m/s^2 must lie strictly between 0 and 1000 m/s^2"},
      {"ZmpRegionCheckedWhereNothingReadsIt",
       [](GaitParams& p) {
         p.hip_motion = HipMotion::huang;  // with the moving ZMP: no pass reads the region
         p.zmp_region = ZmpRegion{false, 0.1, nan};
       },
       "zmp_region.max", "nan", "zmp_region.max = nan m must be a finite number"},
      {"WalkLargerThanMaxSamples", [](GaitParams& p) { p.sample_period = 1e-7; }, "max_samples", "1000000",
       "the walk would have 45000001 samples (4 steps, 4.5 s every sample_period = 1e-07 s; about 36 GB of gait "
       "CSV), more than max_samples = 1000000: walk fewer steps, sample less often or raise max_samples"},
      {"ZmpRegionReversed",
       [](GaitParams& p) {
         p.zmp_mode = ZmpMode::fixed;
         p.zmp_region = ZmpRegion{false, 0.1, 0.0};
       },
       "zmp_region.min", "0.1", "zmp_region.min = 0.1 m must be less than zmp_region.max = 0 m"},
      {"ZmpRegionEmpty",
       [](GaitParams& p) {
         p.zmp_mode = ZmpMode::fixed;
         p.zmp_region = ZmpRegion{false, 0.05, 0.05};
       },
       "zmp_region.min", "0.05", "zmp_region.min = 0.05 m must be less than zmp_region.max = 0.05 m"},
      {"ZmpRegionMinNan",
       [](GaitParams& p) {
         p.zmp_mode = ZmpMode::fixed;
         p.zmp_region = ZmpRegion{false, nan, 0.1};
       },
       "zmp_region.min", "nan", "zmp_region.min = nan m must be a finite number"},
      {"ZmpRegionMaxInfinite",
       [](GaitParams& p) {
         p.zmp_mode = ZmpMode::fixed;
         p.zmp_region = ZmpRegion{false, -0.05, inf};
       },
       "zmp_region.max", "inf", "zmp_region.max = inf m must be a finite number"},
      {"TerrainEmpty", [](GaitParams& p) { p.terrain.clear(); }, "terrain", "[]",
       "terrain = [] must list at least one segment, e.g. [{type: level, steps: 4}]"},
      {"SegmentWithoutSteps", [](GaitParams& p) { p.terrain = {level(2), level(0)}; }, "terrain[1].steps", "0",
       "terrain[1].steps = 0 must be a whole number of at least 1"},
      {"SegmentWithNegativeSteps", [](GaitParams& p) { p.terrain = {slope(5, -3)}; }, "terrain[0].steps", "-3",
       "terrain[0].steps = -3 must be a whole number of at least 1"},
      {"SlopeTooSteep", [](GaitParams& p) { p.terrain = {slope(60, 2)}; }, "terrain[0].angle_deg", "60",
       "terrain[0].angle_deg = 60 deg must lie strictly between -45 and 45 deg"},
      {"SlopeDownAtTheBound", [](GaitParams& p) { p.terrain = {level(1), slope(-45, 2)}; }, "terrain[1].angle_deg",
       "-45", "terrain[1].angle_deg = -45 deg must lie strictly between -45 and 45 deg"},
      {"SlopeNan", [](GaitParams& p) { p.terrain = {slope(nan, 2)}; }, "terrain[0].angle_deg", "nan",
       "terrain[0].angle_deg = nan deg must be a finite number"},
      {"StairRiserNan", [](GaitParams& p) { p.terrain = {stairs(nan, 2)}; }, "terrain[0].riser", "nan",
       "terrain[0].riser = nan m must be a finite number"},
      {"StairClearanceNegative", [](GaitParams& p) { p.terrain = {level(2), stairs(0.1, 2, -0.1)}; },
       "terrain[1].clearance", "-0.1", "terrain[1].clearance = -0.1 m must be positive"},
      {"StairClearanceZero", [](GaitParams& p) { p.terrain = {stairs(-0.1, 2, 0)}; }, "terrain[0].clearance", "0",
       "terrain[0].clearance = 0 m must be positive"},
  };
  return cases;
}

class GaitParamsErrors : public ::testing::TestWithParam<BadParams> {};

TEST_P(GaitParamsErrors, NameTheKeyItsValueAndTheRule) {
  GaitParams p;
  GetParam().change(p);
  for (const std::string source : {"", "gait.yaml"}) {
    try {
      validate(p, source);
      ADD_FAILURE() << "accepted, source '" << source << "'";
    } catch (const Error& e) {
      EXPECT_EQ(e.parameter(), GetParam().parameter);
      EXPECT_EQ(e.value(), GetParam().value);
      EXPECT_EQ(e.kind(), ErrorKind::invalid_input);
      EXPECT_EQ(e.what(), (source.empty() ? "" : source + ": ") + GetParam().message);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Rules, GaitParamsErrors, ::testing::ValuesIn(bad_params()),
                         [](const auto& test_case) { return std::string(test_case.param.name); });

TEST(GaitParamsValidate, ErrorCarriesKeyAndValue) {
  GaitParams p;
  p.cycle_time = -2;
  try {
    validate(p, "gait.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.parameter(), "cycle_time");
    EXPECT_EQ(e.value(), "-2");
  }
}

TEST(GaitParamsValidate, AcceptsTheBoundsThatAreValid) {
  // The inclusive side of each rule, and the values that only some modes or segments check.
  const std::vector<std::pair<const char*, std::function<void(GaitParams&)>>> valid = {
      {"x_ed = x_sd = 0", [](GaitParams& p) { p.x_ed = p.x_sd = 0; }},
      {"x_ed + x_sd below D_s",
       [](GaitParams& p) {
         p.x_ed = 0.25;
         p.x_sd = 0.2499;
       }},
      {"H_min = H_max", [](GaitParams& p) { p.hip_height_min = p.hip_height_max; }},
      {"q_b = q_f = 0", [](GaitParams& p) { p.lift_off_angle = p.strike_angle = 0; }},
      {"q_b just below pi/2", [](GaitParams& p) { p.lift_off_angle = std::nextafter(pi / 2, 0.0); }},
      {"torso pitch just inside", [](GaitParams& p) { p.torso_pitch = std::nextafter(-pi / 2, 0.0); }},
      {"sample_period = T_d", [](GaitParams& p) { p.sample_period = p.double_support_time; }},
      {"T_m just after T_d", [](GaitParams& p) { p.ankle_peak_time = std::nextafter(0.18, 1.0); }},
      {"L_ao just below 2 D_s", [](GaitParams& p) { p.ankle_peak_distance = std::nextafter(1.0, 0.0); }},
      {"automatic region ignores min and max",
       [](GaitParams& p) {
         p.zmp_mode = ZmpMode::fixed;
         p.zmp_region = ZmpRegion{true, 0.1, -0.1};
       }},
      {"fixed region min < max",
       [](GaitParams& p) {
         p.zmp_mode = ZmpMode::fixed;
         p.zmp_region = ZmpRegion{false, -0.05, 0.08};
       }},
      {"slopes just inside 45 deg", [](GaitParams& p) { p.terrain = {slope(44.9, 1), slope(-44.9, 1)}; }},
      {"level and stairs ignore angle_deg",
       [](GaitParams& p) {
         p.terrain = {level(1), stairs(0.1, 1)};
         p.terrain[0].angle_deg = p.terrain[1].angle_deg = 90;
       }},
      {"level and slope ignore riser and clearance",
       [](GaitParams& p) {
         p.terrain = {level(1), slope(5, 1)};
         p.terrain[0].riser = p.terrain[1].riser = nan;
         p.terrain[0].clearance = p.terrain[1].clearance = -1;
       }},
      {"stairs of any finite riser", [](GaitParams& p) { p.terrain = {stairs(-3, 1), stairs(0, 1)}; }},
  };
  for (const auto& [name, change] : valid) {
    GaitParams p;
    change(p);
    EXPECT_NO_THROW(validate(p)) << name;
  }
}

TEST(GaitParamsValidate, ReportsTheFirstRuleBroken) {
  // In the order of the table of keys: step_length before cycle_time before the terrain.
  GaitParams p = walk_on({level(0)});
  p.cycle_time = -1;
  p.step_length = 0;
  try {
    validate(p);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.parameter(), "step_length");
  }
}

}  // namespace
}  // namespace biped7
