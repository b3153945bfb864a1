// The balanced hip (hip_balance.hpp) on the balanced scenarios, as make_walk applies it. Witnesses:
// the support polygon's margin at every output sample from the evaluator (not the pass's own
// check), the whole-body equation of motion, the hip against the chapter's hip of the same
// configuration (only its horizontal motion changes, by the offset), the offset's rest at both
// ends from its own curve, and each foot's centre of pressure against its own contact points.
#include "biped7/walk/hip_balance.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "biped7/core/error.hpp"
#include "biped7/walk/walk.hpp"
#include "support/scenario_test_name.hpp"
#include "support/motion_fixtures.hpp"

namespace biped7 {
namespace {

using testing::scenario;
using testing::table1_model;
using ::testing::HasSubstr;

/// How far a loaded foot's centre of pressure lies from its own contacts (the segment of its
/// contact points, heel to toe or one point, each on the ground), the worst foot [m].
double centre_of_pressure_off_contacts(const WalkSample<double>& s) {
  double worst = 0;
  for (std::size_t k = 0; k < 2; ++k) {
    const FootReaction<double>& f = s.feet[k];
    if (!f.in_contact) continue;
    const Vector2d a = f.heel_down ? s.kinematics.heel[k] : s.kinematics.toe[k];
    const Vector2d b = f.toe_down ? s.kinematics.toe[k] : s.kinematics.heel[k];
    const Vector2d ab = b - a;
    const double along = ab.squaredNorm() > 0 ? std::clamp((f.cop - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
    worst = std::max(worst, (f.cop - (a + along * ab)).norm());
  }
  return worst;
}

class BalancedScenario : public ::testing::TestWithParam<const char*> {};

TEST_P(BalancedScenario, KeepsTheZmpOnTheFeetWithAStabilityMarginOf2cm) {
  const GaitParams params = scenario(std::string("balanced-") + GetParam());
  ASSERT_EQ(params.hip_motion, HipMotion::balanced);
  const WalkEvaluator<double> walk = make_walk(table1_model(), params);
  ASSERT_TRUE(walk.hip_balance().has_value());
  double least = 1e300, residual = 0, cop_off = 0;
  const WalkSummary summary = run_walk(walk, [&](const WalkSample<double>& s) {
    least = std::min(least, stability_margin(s.polygon, s.zmp.point));
    residual = std::max(residual, s.eom_residual.cwiseAbs().maxCoeff());
    cop_off = std::max(cop_off, centre_of_pressure_off_contacts(s));
  });
  EXPECT_GE(least, -params.zmp_tolerance);
  EXPECT_TRUE(summary.balanced);
  EXPECT_GE(summary.min_margin, 0.02);
  EXPECT_LT(residual, 1e-6);
  // Each foot's centre of pressure on the ground at its own contacts, across risers too; the
  // ZMP's tolerance is the most it may stray.
  EXPECT_LE(cop_off, params.zmp_tolerance);
  EXPECT_TRUE(walk.hip_balance()->held);
}

INSTANTIATE_TEST_SUITE_P(Scenarios, BalancedScenario,
                         ::testing::Values("level", "slope-up-10", "slope-down-8", "stairs-up", "stairs-down",
                                           "combined"),
                         testing::ScenarioTestName());

// The default hip motion on the chapter's own configurations: Table 1's hips (0.60/0.62 m) on
// every terrain the chapter walks, with hip_motion switched to balanced.
class BalancedAtTable1Hips : public ::testing::TestWithParam<const char*> {};

TEST_P(BalancedAtTable1Hips, KeepsTheZmpOnTheFeetWithAStabilityMarginOf2cm) {
  GaitParams params = scenario(GetParam());
  ASSERT_EQ(params.hip_motion, HipMotion::huang);
  params.hip_motion = HipMotion::balanced;
  const WalkEvaluator<double> walk = make_walk(table1_model(), params);
  const WalkSummary summary = run_walk(walk, [](const WalkSample<double>&) {});
  EXPECT_TRUE(summary.balanced) << "least zmp_margin " << summary.least_margin << " m at t = "
                                << summary.least_margin_time << " s";
  EXPECT_GE(summary.min_margin, 0.02);
}

INSTANTIATE_TEST_SUITE_P(Scenarios, BalancedAtTable1Hips,
                         ::testing::Values("level", "slope-up-10", "slope-down-8", "stairs-up", "stairs-down",
                                           "combined"),
                         testing::ScenarioTestName());

// The default walk (the default configuration, balanced hips) is balanced however long: the plan's
// support phase and its feet change at the same instants on every step. Were they decided by
// different sums of the same times, those would round apart on some steps (the 73rd of this walk
// among them), a sample would fall in single support with the stance foot still on its heel, and
// the walk would be refused.
TEST(HipBalance, TheDefaultWalkOf100StepsIsBalanced) {
  GaitParams params;
  ASSERT_EQ(params.hip_motion, HipMotion::balanced);
  params.terrain = {testing::level(100)};
  const WalkEvaluator<double> walk = make_walk(table1_model(), params);
  ASSERT_TRUE(walk.hip_balance().has_value());
  const WalkSummary summary = run_walk(walk, [](const WalkSample<double>&) {});
  EXPECT_TRUE(summary.balanced) << "least zmp_margin " << summary.least_margin << " m at t = "
                                << summary.least_margin_time << " s";
  EXPECT_TRUE(walk.hip_balance()->held);
  EXPECT_EQ(summary.steps, 100);
}

// The chapter's finding (Figs. 1.8-1.13) with balanced hips: on level ground, up +10° and down
// -8°, the lowered hip (0.50/0.52 m) needs more knee torque than the nominal one (Table 1's
// 0.60/0.62 m), in its peak and in its RMS over the walk. (On Huang's hip the peak does not hold
// uphill; docs/reproduction.md.) Measured: level 155.1 -> 195.3 N·m peak, 61.9 -> 87.0 RMS;
// +10° 192.4 -> 211.6, 62.5 -> 88.3; -8° 156.3 -> 204.5, 63.0 -> 91.5. The margins asserted
// (+5 % in the peak, +30 % in the RMS) stand clear of how far the balanced fit moves with
// rounding: breakpoint times changed in their last bits moved these peaks by up to 3.6 % (-8°,
// lowered: 197.3 -> 204.5 N·m) and the RMS by under 0.4 % (docs/reproduction.md).
class KneeTorqueWithBalancedHips : public ::testing::TestWithParam<const char*> {};

TEST_P(KneeTorqueWithBalancedHips, IsHigherWithTheLoweredHipInPeakAndRms) {
  WalkSummary summary[2];
  const std::string names[2] = {GetParam(), std::string(GetParam()) + "-low-hip"};
  for (int k = 0; k < 2; ++k) {
    GaitParams params = scenario(names[k]);
    params.hip_motion = HipMotion::balanced;
    summary[k] = run_walk(make_walk(table1_model(), params), [](const WalkSample<double>&) {});
    ASSERT_TRUE(summary[k].balanced) << names[k];
  }
  const WalkSummary &nominal = summary[0], &lowered = summary[1];
  EXPECT_GT(lowered.peak_knee_torque(), 1.05 * nominal.peak_knee_torque());
  EXPECT_GT(lowered.knee_rms(), 1.3 * nominal.knee_rms());
  std::printf("%s: knee peak %.2f -> %.2f N m, knee rms %.2f -> %.2f N m\n", GetParam(), nominal.peak_knee_torque(),
              lowered.peak_knee_torque(), nominal.knee_rms(), lowered.knee_rms());
}

INSTANTIATE_TEST_SUITE_P(Scenarios, KneeTorqueWithBalancedHips,
                         ::testing::Values("level", "slope-up-10", "slope-down-8"), testing::ScenarioTestName());

TEST(HipBalance, MovesOnlyTheHipsHorizontalMotionByTheOffsetAtRestAtBothEnds) {
  GaitParams params = scenario("balanced-level");
  const WalkEvaluator<double> balanced = make_walk(table1_model(), params);
  params.hip_motion = HipMotion::huang;
  const WalkEvaluator<double> huang = make_walk(table1_model(), params);
  const PiecewisePolynomial<double>& offset = balanced.plan().hip_offset();
  ASSERT_FALSE(offset.empty());
  double largest = 0;
  GaitSample<double> a, b;
  for (const double t : balanced.plan().sample_times()) {
    balanced.plan().evaluate(t, a);
    huang.plan().evaluate(t, b);
    const CurvePoint<double> d = offset.evaluate(t);
    EXPECT_NEAR(a.base.position.x() - b.base.position.x(), d.value, 1e-12);
    EXPECT_NEAR(a.base.acceleration.x() - b.base.acceleration.x(), d.second, 1e-9);
    EXPECT_EQ(a.base.position.y(), b.base.position.y());
    EXPECT_EQ(a.base.pitch, b.base.pitch);
    for (std::size_t k = 0; k < 2; ++k) EXPECT_EQ(a.feet[k].ankle, b.feet[k].ankle);
    largest = std::max(largest, std::abs(d.value));
  }
  EXPECT_GT(largest, 0.02);  // the chapter's hip does not hold the ZMP: the offset is real
  for (const double t : {0.0, balanced.plan().duration()}) {
    const CurvePoint<double> d = offset.evaluate(t);
    EXPECT_NEAR(d.first, 0.0, 1e-12);
    EXPECT_NEAR(d.second, 0.0, 1e-9);
  }
}

TEST(HipBalance, ARegionNarrowerThanAnyHipCanHoldIsInfeasibleNamingWhereAndByHowMuch) {
  GaitParams params = scenario("balanced-level");
  params.zmp_region = ZmpRegion{false, 0.0, 0.004};  // 4 mm of the sole ahead of the ankle
  try {
    make_walk(table1_model(), params);
    FAIL() << "expected an InfeasibleError";
  } catch (const InfeasibleError& e) {
    EXPECT_EQ(e.parameter(), "zmp_region");
    EXPECT_THAT(e.what(), HasSubstr("hip_motion = balanced: no hip motion holds the ZMP in zmp_region = "));
    EXPECT_THAT(e.what(), HasSubstr(" s (step "));
    EXPECT_THAT(e.what(), HasSubstr(" m from the polygon's rear end"));
  }
}

TEST(HipBalance, AnUnheldRegionIsMeasuredNotThrownWhenTheOptimizerAsks) {
  GaitParams params = scenario("balanced-level");
  params.zmp_region = ZmpRegion{false, 0.0, 0.004};
  const WalkEvaluator<double> walk =
      make_walk(table1_model(), params, HipDesign<double>::of(params), HipHold::measure);
  ASSERT_TRUE(walk.hip_balance().has_value());
  EXPECT_FALSE(walk.hip_balance()->held);
  EXPECT_LT(walk.hip_balance()->worst_distance, 0.0);
  // The walk itself still evaluates at every sample (the region is well inside the polygon, so
  // its margin stays positive: what is measured is the walk, not the region).
  const WalkSummary summary = run_walk(walk, [](const WalkSample<double>&) {});
  EXPECT_EQ(summary.samples, walk.plan().sample_times().size());
  // require_held names the shortfall the measure mode kept.
  EXPECT_THAT([&] { require_held(walk, HipBalance{walk.plan().hip_offset(), *walk.hip_balance()}); },
              ::testing::ThrowsMessage<InfeasibleError>(HasSubstr("no hip motion holds the ZMP in zmp_region")));
}

TEST(HipBalance, AShortfallOfReachIsNamedWithTheLegTheSpanAndTheReach) {
  const GaitParams params = scenario("balanced-level");
  const WalkEvaluator<double> walk = make_walk(table1_model(), params);
  HipBalance balance{walk.plan().hip_offset(), *walk.hip_balance()};
  balance.report.held = false;
  balance.report.out_of_reach = {true, 2.5, 2, Phase::single_support, Side::right, 0.6012, 0.6};
  EXPECT_THAT([&] { require_held(walk, balance); },
              ::testing::ThrowsMessage<InfeasibleError>(HasSubstr(
                  "asks for more reach than the legs have: at t = 2.5 s (step 2, single support) the right leg "
                  "would span 0.6012 m against a reach of 0.6 m")));
}

}  // namespace
}  // namespace biped7
