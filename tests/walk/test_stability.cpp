// The stability margin's window (stability.hpp) against the plan's timing worked out by hand:
// Table 1's steps begin at t_start + k T_c, single support runs from T_d after that to the next
// step's start, and the window leaves handover_time out at each end.
#include "biped7/walk/stability.hpp"

#include <gtest/gtest.h>

#include "biped7/motion/gait_plan.hpp"
#include "support/motion_fixtures.hpp"

namespace biped7 {
namespace {

TEST(StabilityMargin, CountsSingleSupportAwayFromTheHandOvers) {
  GaitParams params;
  const GaitPlan<double> plan(testing::table1_model(), params);
  const double start = plan.breakpoints().step_begin(1);  // step 1's double support begins
  const double single = start + 0.18, next = start + 0.9;
  GaitSample<double> s;
  const auto counts = [&](double t) {
    plan.evaluate(t, s);
    return counts_toward_stability_margin(params, plan.breakpoints(), s);
  };
  EXPECT_FALSE(counts(start + 0.1));     // double support
  EXPECT_FALSE(counts(single + 0.05));   // in the first hand-over
  EXPECT_TRUE(counts(single + 0.1001));  // just past it
  EXPECT_TRUE(counts(next - 0.1001));
  EXPECT_FALSE(counts(next - 0.05));     // in the last hand-over
  params.handover_time = 0;              // the whole single support
  EXPECT_TRUE(counts(single + 0.001));
  EXPECT_TRUE(counts(next - 0.001));
}

}  // namespace
}  // namespace biped7
