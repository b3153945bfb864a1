// The feasibility pass (feasibility.hpp): the first instant a walk cannot be evaluated, against a
// direct measurement of the plan at that instant, and the errors its failure records come to.
#include "biped7/walk/feasibility.hpp"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "biped7/walk/walk.hpp"
#include "support/motion_fixtures.hpp"

namespace biped7 {
namespace {

using biped7::testing::table1_model;

// The hip-joint-to-ankle span of `side` in the plan at `t`, measured from the plan's base and
// foot (the IK's input), not from the IK.
double planned_span(const WalkEvaluator<double>& walk, Side side, double t) {
  GaitSample<double> s;
  walk.plan().evaluate(t, s);
  const Vector2d hip = s.base.position + rotate_pitch(s.base.pitch, walk.model().leg(side).hip_origin);
  return (s.foot(side).ankle - hip).norm();
}

TEST(Feasibility, EveryTerrainWalkIsFeasible) {
  for (const auto& [name, params] : biped7::testing::terrain_walks()) {
    SCOPED_TRACE(name);
    const WalkFailure f = first_failure(make_walk(table1_model(), params));
    EXPECT_FALSE(f.failed()) << "t = " << f.time << ", what = " << static_cast<int>(f.what);
  }
}

TEST(Feasibility, AnUnreachableStepIsFoundAtItsFirstInstantWithTheLegAndByHowMuch) {
  GaitParams p;
  p.hip_motion = HipMotion::huang;  // the plan's own reach, found by the walk
  p.step_length = 1.2;
  const WalkEvaluator<double> walk = make_walk(table1_model(), p);
  const WalkFailure f = first_failure(walk);
  ASSERT_EQ(f.what, WalkStatus::ik_failed);
  EXPECT_EQ(f.ik, IkStatus::out_of_reach);
  const Leg& leg = table1_model().leg(f.side);
  // The record's span and reach are the plan's and the leg's own, measured here directly.
  EXPECT_NEAR(f.distance, planned_span(walk, f.side, f.time), 1e-12);
  EXPECT_DOUBLE_EQ(f.reach, leg.thigh_length() + leg.shank_length());
  EXPECT_NEAR(f.amount, f.distance - f.reach, 1e-15);
  EXPECT_GT(f.amount, 0);
  // It is the first: the walk's first instant (the designed start already spans too far).
  EXPECT_EQ(f.time, 0.0);
  GaitSample<double> s;
  walk.plan().evaluate(f.time, s);
  EXPECT_EQ(f.step, s.step);
  EXPECT_EQ(f.phase, s.phase);
}

TEST(Feasibility, AnUnreachableStepIsRefusedNamingTheParameterTheTimeTheLegAndBy) {
  GaitParams p;
  p.hip_motion = HipMotion::huang;  // the plan's own reach, found by the walk
  p.step_length = 1.2;
  const WalkEvaluator<double> walk = make_walk(table1_model(), p);
  const WalkFailure f = first_failure(walk);
  try {
    require_feasible(walk);
    FAIL() << "an unreachable step passed";
  } catch (const InfeasibleError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.parameter(), "step_length");
    EXPECT_EQ(e.kind(), ErrorKind::infeasible);
    EXPECT_EQ(what.rfind("step_length = 1.2 m is out of reach: at t = " + format_value(f.time) + " s (step " +
                             std::to_string(f.step) + ", " + phase_name(f.phase) + " support) the " +
                             side_name(f.side) + " leg is asked to span ",
                         0),
              0u)
        << what;
    EXPECT_NE(what.find(" m beyond its reach of 0.6"), std::string::npos) << what;
    EXPECT_NE(what.find("; shorten step_length or lower hip_height_max = 0.62 m"), std::string::npos) << what;
  }
}

TEST(Feasibility, NoInstantBeforeTheFirstFailureAsksALegBeyondItsReach) {
  const GaitParams p = biped7::testing::walk_on({biped7::testing::level(2), biped7::testing::stairs(0.5, 3)});
  const WalkEvaluator<double> walk = make_walk(table1_model(), p);
  const WalkFailure f = first_failure(walk);
  ASSERT_EQ(f.what, WalkStatus::ik_failed);
  ASSERT_GT(f.time, 0.5);
  EXPECT_NEAR(planned_span(walk, f.side, f.time), f.distance, 1e-12);
  const double period = std::min(p.sample_period, feasibility_period);
  for (double t = 0; t < f.time - 1e-9; t += period)
    for (Side side : {Side::left, Side::right}) {
      const Leg& leg = table1_model().leg(side);
      EXPECT_LE(planned_span(walk, side, t), leg.thigh_length() + leg.shank_length()) << "t = " << t;
    }
}

TEST(Feasibility, AStairRiserBeyondReachBlamesThatFlight) {
  const GaitParams p = biped7::testing::walk_on({biped7::testing::level(2), biped7::testing::stairs(0.5, 3)});
  try {
    require_feasible(make_walk(table1_model(), p));
    FAIL() << "an unreachable riser passed";
  } catch (const InfeasibleError& e) {
    EXPECT_EQ(e.parameter(), "terrain[1].riser");
    EXPECT_EQ(std::string(e.what()).rfind("terrain[1].riser = 0.5 m is out of reach: at t = ", 0), 0u) << e.what();
  }
  // A downhill slope too steep for Table 1's legs is refused too, blamed on the step.
  try {
    require_feasible(make_walk(table1_model(), biped7::testing::walk_on({biped7::testing::slope(-10, 4)})));
    FAIL() << "an unreachable slope passed";
  } catch (const InfeasibleError& e) {
    EXPECT_EQ(e.parameter(), "step_length");
  }
}

TEST(Feasibility, ASwingFootIntoTheGroundBlamesTheAnklePeakHeightWithItsDepth) {
  GaitParams p;
  p.hip_motion = HipMotion::huang;  // the plan's own reach, found by the walk
  p.ankle_peak_height = 0.01;
  const WalkEvaluator<double> walk = make_walk(table1_model(), p);
  const WalkFailure f = first_failure(walk);
  ASSERT_EQ(f.what, WalkStatus::foot_below_ground);
  // The depth is the sole's own: the pass measures it from the planned foot, which the links'
  // motion at that instant reproduces to rounding.
  WalkSample<double> s;
  ASSERT_EQ(walk.evaluate(f.time, s, WalkStage::kinematics).what, WalkStatus::foot_below_ground);
  const auto k = static_cast<std::size_t>(f.side);
  EXPECT_NEAR(f.amount, -walk.plan().terrain().clearance(s.kinematics.heel[k], s.kinematics.toe[k]), 1e-12);
  EXPECT_GT(f.amount, ground_tolerance);
  try {
    throw_infeasible(walk, f);
    ADD_FAILURE() << "throw_infeasible returned";
  } catch (const InfeasibleError& e) {
    EXPECT_EQ(e.parameter(), "ankle_peak_height");
    EXPECT_NE(std::string(e.what()).find("raise ankle_peak_height"), std::string::npos) << e.what();
  }
}

// The loader refuses masses above 1e6 kg; a model built in code can still carry one whose weight
// overflows double precision, and the walk then fails with a record, never with nan numbers.
TEST(Feasibility, AResultBeyondDoublePrecisionIsAFailureRecordNotNan) {
  Model model = table1_model();
  model.torso.mass = 1e308;
  GaitParams p;
  p.hip_motion = HipMotion::huang;
  // The witness: the robot's weight itself is not a double.
  ASSERT_FALSE(std::isfinite(model.total_mass() * p.gravity));
  const WalkEvaluator<double> walk = make_walk(model, p);
  WalkSample<double> s;
  // The motion does not depend on the masses: it evaluates; the ZMP, the ratio of two infinite
  // moments and forces, cannot.
  EXPECT_FALSE(walk.evaluate(0.0, s, WalkStage::contacts).failed());
  const WalkFailure f = walk.evaluate(0.0, s, WalkStage::dynamics);
  ASSERT_EQ(f.what, WalkStatus::not_finite);
  EXPECT_EQ(f.time, 0.0);
  EXPECT_STREQ(f.quantity, "the ZMP (zmp_x, zmp_z)");
  try {
    throw_infeasible(walk, f);
    ADD_FAILURE() << "throw_infeasible returned";
  } catch (const InfeasibleError& e) {
    EXPECT_EQ(e.kind(), ErrorKind::infeasible);  // exit status 4
    EXPECT_STREQ(e.what(), "the ZMP (zmp_x, zmp_z) would not be finite at t = 0 s (step 0, double support): "
                           "this robot and gait are beyond what double precision evaluates");
  }
}

}  // namespace
}  // namespace biped7
