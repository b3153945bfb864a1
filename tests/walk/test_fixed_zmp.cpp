// The fixed-ZMP pass (fixed_zmp.hpp) on the fixed-ZMP scenarios, as make_walk applies it, against
// what the walk reports at every sample:
// - the ZMP of eq. (30) from every link inside the target region worked out here from the
//   polygon, the phase and the time, and inside the support polygon;
// - the torso profile's derivatives against central differences, at rest at both ends, C² at its
//   breaks and inside the torso's range;
// - a given interval on the stance sole held away from the hand-overs;
// - the impossible requests end with InfeasibleError saying where and by how much, and hips off
//   the torso frame's origin with an Error naming the joint.
// The whole-body equation of motion on these walks is tested with the other scenarios in
// test_walk_evaluator.cpp; the solver itself in test_torso_balance.cpp.
#include "biped7/walk/fixed_zmp.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "biped7/walk/walk.hpp"
#include "support/scenario_test_name.hpp"
#include "support/motion_fixtures.hpp"

namespace biped7 {
namespace {

using testing::scenario;
using testing::table1_model;

// The auto region of a sample, computed here from what walk.hpp reports (the polygon, the
// plan's phase and time): in single support the central 80 % of the stance sole, widening to the
// heel over the first and to the toe over the last handover_time; in double support the
// polygon. Returns the interval along the polygon from its rear end.
// Single support of step k runs from t_start + k T_c + T_d to t_start + (k + 1) T_c, with
// t_start = T_c − T_d (the designed first double support lasts T_c; breakpoints.hpp).
double single_support_since(const GaitParams& p, const WalkSample<double>& s) {
  return s.plan.time - (p.cycle_time - p.double_support_time) - s.plan.step * p.cycle_time - p.double_support_time;
}
double single_support_until(const GaitParams& p, const WalkSample<double>& s) {
  return (p.cycle_time - p.double_support_time) + (s.plan.step + 1) * p.cycle_time - s.plan.time;
}

std::pair<double, double> auto_region(const GaitParams& p, const WalkSample<double>& s) {
  const double length = s.polygon.length();
  if (s.plan.phase == Phase::double_support) return {0.0, length};
  const double since = single_support_since(p, s);
  const double until = single_support_until(p, s);
  const double handover = p.handover_time;
  return {0.1 * length * std::min(1.0, since / handover), length - 0.1 * length * std::min(1.0, until / handover)};
}

class FixedZmpScenario : public ::testing::TestWithParam<const char*> {};

TEST_P(FixedZmpScenario, TheZmpOfTheWalkStaysInTheRegionAtEverySample) {
  const GaitParams params = scenario(GetParam());
  ASSERT_EQ(params.zmp_mode, ZmpMode::fixed);
  const WalkEvaluator<double> walk = make_walk(table1_model(), params);
  ASSERT_TRUE(walk.torso_balance().has_value());
  EXPECT_TRUE(walk.torso_balance()->held);
  std::size_t samples = 0, held_central = 0;
  double worst = 1e300, pitch_min = 1e300, pitch_max = -1e300;
  const WalkSummary summary = run_walk(walk, [&](const WalkSample<double>& s) {
    ++samples;
    const auto [lo, hi] = auto_region(params, s);
    const double along = along_polygon(s.polygon, s.zmp.point);
    worst = std::min(worst, std::min(along - lo, hi - along));
    if (s.plan.phase == Phase::single_support && lo > 0.02 && hi < s.polygon.length() - 0.02) ++held_central;
    pitch_min = std::min(pitch_min, s.plan.base.pitch);
    pitch_max = std::max(pitch_max, s.plan.base.pitch);
  });
  EXPECT_GE(worst, 0.0) << GetParam();
  EXPECT_GE(summary.min_margin, 0.0) << GetParam();  // inside the support polygon throughout
  EXPECT_GT(held_central, samples / 3) << "single support away from the hand-overs";
  // the torso moves, within its range
  EXPECT_GT(pitch_max - pitch_min, 0.05);
  EXPECT_GE(pitch_min, -torso_pitch_limit - 1e-12);
  EXPECT_LE(pitch_max, torso_pitch_limit + 1e-12);
}

TEST_P(FixedZmpScenario, TheTorsoProfileIsSmoothAtRestAtBothEndsAndItsDerivativesMatchCentralDifferences) {
  const WalkEvaluator<double> walk = make_walk(table1_model(), scenario(GetParam()));
  const GaitPlan<double>& plan = walk.plan();
  ASSERT_FALSE(plan.torso_pitch().empty());
  GaitSample<double> s, plus, minus;
  for (double t : {0.0, static_cast<double>(plan.duration())}) {
    plan.evaluate(t, s);
    EXPECT_NEAR(s.base.pitch_d, 0.0, 1e-12);
    EXPECT_NEAR(s.base.pitch_dd, 0.0, 1e-9);
  }
  const double h = 1e-6;
  double worst_d = 0, worst_dd = 0;
  for (double t = 0.0105; t < plan.duration() - 0.01; t += 0.0173) {
    plan.evaluate(t, s);
    plan.evaluate(t + h, plus);
    plan.evaluate(t - h, minus);
    worst_d = std::max(worst_d, std::abs(s.base.pitch_d - (plus.base.pitch - minus.base.pitch) / (2 * h)));
    worst_dd = std::max(worst_dd, std::abs(s.base.pitch_dd - (plus.base.pitch_d - minus.base.pitch_d) / (2 * h)));
  }
  EXPECT_LT(worst_d, 1e-6);
  EXPECT_LT(worst_dd, 1e-4);
  // C² at every break of the profile
  const PiecewisePolynomial<double>& c = plan.torso_pitch();
  for (std::size_t i = 1; i < c.piece_count(); ++i) {
    const CurvePoint<double> a = c.evaluate_piece(i - 1, c.breaks()[i]), b = c.evaluate_piece(i, c.breaks()[i]);
    EXPECT_NEAR(a.value, b.value, 1e-12);
    EXPECT_NEAR(a.first, b.first, 1e-9);
    EXPECT_NEAR(a.second, b.second, 1e-6);
  }
}

INSTANTIATE_TEST_SUITE_P(Surfaces, FixedZmpScenario,
                         ::testing::Values("level-fixed-zmp", "slope-up-10-fixed-zmp", "slope-down-8-fixed-zmp"),
                         testing::ScenarioTestName());

TEST(FixedZmp, AGivenIntervalOnTheStanceSoleIsHeld) {
  GaitParams params = scenario("level-fixed-zmp");
  params.zmp_region = ZmpRegion{false, -0.075, 0.105};  // 25 mm inside the heel and toe
  const WalkEvaluator<double> walk = make_walk(table1_model(), params);
  const double handover = params.handover_time;
  std::size_t checked = 0;
  run_walk(walk, [&](const WalkSample<double>& s) {
    if (s.plan.phase != Phase::single_support) return;
    const double since = single_support_since(params, s);
    const double until = single_support_until(params, s);
    if (since < handover || until < handover) return;
    const auto stance = static_cast<std::size_t>(s.plan.support);
    const double from_ankle = (s.zmp.point - s.kinematics.sole[stance]).dot(s.line_tangent);
    ASSERT_GE(from_ankle, -0.075) << "t " << s.plan.time;
    ASSERT_LE(from_ankle, 0.105) << "t " << s.plan.time;
    ++checked;
  });
  EXPECT_GT(checked, 1000u);
}

void expect_infeasible(const GaitParams& params, const std::vector<std::string>& parts) {
  try {
    const WalkEvaluator<double> walk = make_walk(table1_model(), params);
    ADD_FAILURE() << "the fixed ZMP was held";
  } catch (const InfeasibleError& e) {
    EXPECT_EQ(e.parameter(), "zmp_region");
    for (const std::string& part : parts) EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(FixedZmp, ARegionNarrowerThanTheTorsoCanHoldEndsInfeasibleSayingWhereAndHowFar) {
  GaitParams params = scenario("level-fixed-zmp");
  params.zmp_region = ZmpRegion{false, 0.0, 0.005};  // 5 mm ahead of the ankle
  expect_infeasible(params, {"zmp_mode = fixed: no torso motion within [-0.35, 0.35] rad holds the ZMP in "
                             "zmp_region = {min: 0, max: 0.005} m: at t = ",
                             " s (step ", " support) it stays ", " m ", " the region ("});
}

TEST(FixedZmp, TableOnesHipMotionCannotBeBalancedByTheTorso) {
  expect_infeasible(scenario("infeasible/level-fixed-zmp-table1"),
                    {"no torso motion within", "zmp_region = auto (the central 80 % of the stance sole)",
                     ": at t = ", "single support) it stays 0.0", " the region (", "slow the hip down"});
}

TEST(FixedZmp, ARegionOffTheFootIsRefused) {
  GaitParams params = scenario("level-fixed-zmp");
  params.zmp_region = ZmpRegion{false, 0.2, 0.3};
  expect_infeasible(params, {"zmp_region = {min: 0.2, max: 0.3} m lies outside the stance foot", "the sole spans -0.1 m to 0.13 m from the ankle"});
}

TEST(FixedZmp, HipsOffTheTorsoOriginAreRefusedNamingTheJoint) {
  // The pass needs the legs' motion independent of the torso pitch (docs/conventions.md).
  Model model = table1_model();
  model.leg(Side::right).hip_origin = Vector2d(0.02, -0.05);
  const WalkEvaluator<double> walk(model, scenario("level-fixed-zmp"));
  try {
    fixed_zmp_torso(walk);
    FAIL() << "the pass ran with the hips off the torso origin";
  } catch (const InfeasibleError& e) {
    FAIL() << "refused as infeasible, not for the model: " << e.what();
  } catch (const Error& e) {
    EXPECT_EQ(e.parameter(), "zmp_mode");
    const std::string what = e.what();
    EXPECT_NE(what.find("zmp_mode = fixed needs the hip joints at the torso frame's origin"), std::string::npos)
        << what;
    EXPECT_NE(what.find("the URDF puts right_hip at (0.02, -0.05) m"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace biped7
