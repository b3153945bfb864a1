// Tests of walk.hpp against the pieces it puts together, built here on their own: make_walk with
// the moving ZMP is the plain WalkEvaluator sample for sample (for the configuration's design and
// another); with the fixed ZMP its torso is the profile of fixed_zmp_torso on the plain walk and
// its report is set, for double and for another scalar type with a design other than the
// configuration's; feasible_plan refuses an unreachable step naming it and otherwise returns
// make_walk's plan.
#include "biped7/walk/walk.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "support/motion_fixtures.hpp"

namespace biped7 {
namespace {

using testing::scenario;
using testing::table1_model;

void expect_same_samples(const WalkEvaluator<double>& a, const WalkEvaluator<double>& b) {
  WalkSample<double> sa, sb;
  for (double t : a.plan().sample_times()) {
    SCOPED_TRACE(t);
    ASSERT_FALSE(a.evaluate(t, sa).failed());
    ASSERT_FALSE(b.evaluate(t, sb).failed());
    EXPECT_EQ(sa.q, sb.q);
    EXPECT_EQ(sa.qd, sb.qd);
    EXPECT_EQ(sa.qdd, sb.qdd);
    EXPECT_EQ(sa.tau, sb.tau);
    EXPECT_EQ(sa.zmp.point, sb.zmp.point);
    EXPECT_EQ(sa.margin, sb.margin);
  }
}

// The torso profile of a plan against the pass's, piece for piece.
template <class Scalar>
void expect_profile(const PiecewisePolynomial<Scalar>& actual, const PiecewisePolynomial<double>& pass) {
  ASSERT_FALSE(pass.empty());
  ASSERT_EQ(actual.piece_count(), pass.piece_count());
  for (std::size_t i = 0; i <= pass.piece_count(); ++i)
    EXPECT_EQ(static_cast<double>(actual.breaks()[i]), pass.breaks()[i]) << "break " << i;
  for (std::size_t i = 0; i < pass.piece_count(); ++i)
    for (Eigen::Index j = 0; j < pass.coefficients(i).size(); ++j)
      EXPECT_EQ(static_cast<double>(actual.coefficients(i)[j]), pass.coefficients(i)[j]) << "piece " << i;
}

// The fixed-ZMP scenario's walk as make_walk builds it, once for the tests that read it.
const WalkEvaluator<double>& fixed_walk() {
  static const WalkEvaluator<double> walk = make_walk(table1_model(), scenario("level-fixed-zmp"));
  return walk;
}

TEST(MakeWalk, WithTheMovingZmpItIsThePlainEvaluatorSampleForSample) {
  GaitParams p = testing::walk_on({testing::level(2), testing::slope(8, 2)});
  p.sample_period = 0.01;
  ASSERT_EQ(p.zmp_mode, ZmpMode::moving);
  HipDesign<double> design = HipDesign<double>::of(p);
  design.x_ed += 0.01;
  design.torso_pitch = 0.05;
  const WalkEvaluator<double> made = make_walk(table1_model(), p);
  const WalkEvaluator<double> made_design = make_walk(table1_model(), p, design);
  for (const WalkEvaluator<double>* w : {&made, &made_design}) {
    EXPECT_FALSE(w->torso_balance().has_value());
    EXPECT_TRUE(w->plan().torso_pitch().empty());
  }
  {
    SCOPED_TRACE("the configuration's design");
    expect_same_samples(made, WalkEvaluator<double>(table1_model(), p));
  }
  {
    SCOPED_TRACE("another design");
    expect_same_samples(made_design, WalkEvaluator<double>(table1_model(), p, design));
  }
}

TEST(MakeWalk, TheMovingZmpKeepsTheConstantTorsoPitch) {
  GaitParams params = scenario("level");
  params.torso_pitch = 0.1;
  const WalkEvaluator<double> walk = make_walk(table1_model(), params);
  const GaitPlan<double>& plan = walk.plan();
  EXPECT_TRUE(plan.torso_pitch().empty());
  EXPECT_FALSE(walk.torso_balance().has_value());
  GaitSample<double> s;
  plan.evaluate(1.3, s);
  EXPECT_EQ(s.base.pitch, 0.1);
  EXPECT_EQ(s.base.pitch_dd, 0.0);
}

TEST(MakeWalk, WithTheFixedZmpItsTorsoIsThePassesProfileAndItsReportIsSet) {
  const GaitParams p = scenario("level-fixed-zmp");
  ASSERT_EQ(p.zmp_mode, ZmpMode::fixed);
  const WalkEvaluator<double>& walk = fixed_walk();
  const TorsoBalance pass = fixed_zmp_torso(WalkEvaluator<double>(table1_model(), p));
  expect_profile(walk.plan().torso_pitch(), pass.pitch);
  ASSERT_TRUE(walk.torso_balance().has_value());
  const TorsoBalanceReport& r = *walk.torso_balance();
  EXPECT_TRUE(r.held);
  EXPECT_EQ(r.held, pass.report.held);
  EXPECT_EQ(r.samples, pass.report.samples);
  EXPECT_EQ(r.worst_time, pass.report.worst_time);
  EXPECT_EQ(r.worst_distance, pass.report.worst_distance);
  EXPECT_EQ(r.iterations, pass.report.iterations);
  // The walk's base pitch is that profile.
  WalkSample<double> s;
  for (double t : walk.plan().sample_times()) {
    ASSERT_FALSE(walk.evaluate(t, s).failed()) << "t = " << t;
    const CurvePoint<double> want = pass.pitch.evaluate(t);
    EXPECT_EQ(s.plan.base.pitch, want.value) << "t = " << t;
    EXPECT_EQ(s.plan.base.pitch_d, want.first) << "t = " << t;
    EXPECT_EQ(s.q[2], want.value) << "t = " << t;
  }
}

TEST(MakeWalk, WithTheFixedZmpAnotherScalarTypeTakesTheProfileOfItsDesignsDoubleWalk) {
  const GaitParams p = scenario("level-fixed-zmp");
  HipDesign<double> design = HipDesign<double>::of(p);
  design.x_ed += 0.005;
  design.hip_height_max -= 0.002;
  const HipDesign<long double> design_l{design.x_ed, design.x_sd, design.hip_height_min, design.hip_height_max,
                                        design.torso_pitch};
  const WalkEvaluator<long double> walk = make_walk(table1_model(), p, design_l);
  const TorsoBalance pass = fixed_zmp_torso(WalkEvaluator<double>(table1_model(), p, design));
  expect_profile(walk.plan().torso_pitch(), pass.pitch);
  ASSERT_TRUE(walk.torso_balance().has_value());
  EXPECT_EQ(walk.torso_balance()->iterations, pass.report.iterations);
  EXPECT_EQ(walk.torso_balance()->worst_distance, pass.report.worst_distance);
  // The design reached the pass: its profile is not the configuration's.
  const PiecewisePolynomial<double>& table1 = fixed_walk().plan().torso_pitch();
  double differ = 0;
  for (double t = 0; t < pass.pitch.end(); t += 0.01)
    differ = std::max(differ, std::abs(pass.pitch.evaluate(t).value - table1.evaluate(t).value));
  EXPECT_GT(differ, 1e-4);
}

TEST(FeasiblePlan, RefusesAnUnreachableStepNamingIt) {
  GaitParams p;
  p.step_length = 1.2;
  try {
    feasible_plan(table1_model(), p);
    FAIL() << "an unreachable step passed";
  } catch (const InfeasibleError& e) {
    EXPECT_EQ(e.parameter(), "step_length");
    EXPECT_EQ(std::string(e.what()).rfind("step_length = 1.2 m is out of reach: at t = ", 0), 0u) << e.what();
  }
}

TEST(FeasiblePlan, ReturnsMakeWalksPlan) {
  // The moving ZMP: the plan of the configuration, its torso constant.
  const GaitParams params = testing::walk_on({testing::level(3)});
  const GaitPlan<double> moving = feasible_plan(table1_model(), params);
  const GaitPlan<double> plain(table1_model(), params);
  EXPECT_TRUE(moving.torso_pitch().empty());
  // The fixed ZMP: with the pass's torso profile.
  const GaitPlan<double> fixed = feasible_plan(table1_model(), scenario("level-fixed-zmp"));
  const GaitPlan<double>& made = fixed_walk().plan();
  expect_profile(fixed.torso_pitch(), made.torso_pitch());
  for (const auto& [a, b] : {std::make_pair(&moving, &plain), std::make_pair(&fixed, &made)}) {
    EXPECT_EQ(a->duration(), b->duration());
    EXPECT_EQ(a->step_count(), b->step_count());
    GaitSample<double> sa, sb;
    for (double t : b->sample_times()) {
      a->evaluate(t, sa);
      b->evaluate(t, sb);
      ASSERT_EQ(sa.base.position, sb.base.position) << "t = " << t;
      ASSERT_EQ(sa.base.pitch, sb.base.pitch) << "t = " << t;
      ASSERT_EQ(sa.feet[0].ankle, sb.feet[0].ankle) << "t = " << t;
      ASSERT_EQ(sa.feet[1].ankle, sb.feet[1].ankle) << "t = " << t;
    }
  }
}

}  // namespace
}  // namespace biped7
