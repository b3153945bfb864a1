// The balanced hip (hip_balance.hpp) on the balanced scenarios, as make_walk applies it. Witnesses:
// the support polygon's margin at every output sample from the evaluator (not the pass's own
// check), the whole-body equation of motion, the hip against the chapter's hip of the same
// configuration (only its horizontal motion changes, by the offset), and the offset's rest at
// both ends from its own curve.
#include "biped7/walk/hip_balance.hpp"

#include <cmath>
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

class BalancedScenario : public ::testing::TestWithParam<const char*> {};

TEST_P(BalancedScenario, KeepsTheZmpOnTheFeetWithAStabilityMarginOf2cm) {
  const GaitParams params = scenario(std::string("balanced-") + GetParam());
  ASSERT_EQ(params.hip_motion, HipMotion::balanced);
  const WalkEvaluator<double> walk = make_walk(table1_model(), params);
  ASSERT_TRUE(walk.hip_balance().has_value());
  double least = 1e300, residual = 0;
  const WalkSummary summary = run_walk(walk, [&](const WalkSample<double>& s) {
    least = std::min(least, stability_margin(s.polygon, s.zmp.point));
    residual = std::max(residual, s.eom_residual.cwiseAbs().maxCoeff());
  });
  EXPECT_GE(least, -params.zmp_tolerance);
  EXPECT_TRUE(summary.balanced);
  EXPECT_GE(summary.min_margin, 0.02);
  EXPECT_LT(residual, 1e-6);
  EXPECT_TRUE(walk.hip_balance()->held);
}

INSTANTIATE_TEST_SUITE_P(Scenarios, BalancedScenario,
                         ::testing::Values("level", "slope-up-10", "slope-down-8", "stairs-up", "stairs-down",
                                           "combined"),
                         testing::ScenarioTestName());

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

}  // namespace
}  // namespace biped7
