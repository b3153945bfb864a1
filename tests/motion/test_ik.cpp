// Tests of ik.hpp: IK→FK round trip to 1e-10 at every sample of a walk on each terrain (FK from
// kinematics.hpp is the independent witness), the knee-forward branch, Newton's convergence,
// joint rates against central differences of the IK angles, and the failure reports.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "biped7/motion/ik.hpp"
#include "biped7/motion/kinematics.hpp"
#include "biped7/motion/gait_plan.hpp"
#include "support/motion_fixtures.hpp"

namespace {

using namespace biped7;
using biped7::testing::all_walks;
using biped7::testing::table1_model;

TEST(Ik, RoundTripThroughForwardKinematicsAtEverySampleOnEveryTerrain) {
  const Model& m = table1_model();
  for (const auto& [name, params] : all_walks()) {
    SCOPED_TRACE(name);
    const GaitPlan<double> plan(m, params);
    GaitSample<double> s;
    JointMotion<double> j;
    RobotKinematics<double> k;
    double worst = 0;
    int samples = 0;
    for (double t : plan.sample_times()) {
      plan.evaluate(t, s);
      ASSERT_EQ(solve_ik(m, s, j), IkStatus::ok) << "t = " << t;
      forward_kinematics(m, s.base, j.q, j.qd, j.qdd, k);
      for (Side side : {Side::left, Side::right}) {
        const LinkState<double>& foot = k.link(leg_link(side, 2));
        worst = std::max(worst, (foot.origin - s.foot(side).ankle).norm());
        worst = std::max(worst, std::abs(foot.pitch - s.foot(side).pitch));
        // The FK velocities and accelerations of the ankle reproduce the planned ones.
        EXPECT_NEAR((foot.origin_velocity - s.foot(side).ankle_d).norm(), 0, 1e-9) << "t = " << t;
        EXPECT_NEAR((foot.origin_acceleration - s.foot(side).ankle_dd).norm(), 0, 1e-7) << "t = " << t;
        EXPECT_NEAR(foot.omega, s.foot(side).pitch_d, 1e-9);
        EXPECT_NEAR(foot.alpha, s.foot(side).pitch_dd, 1e-7);
        // Knee-forward branch.
        EXPECT_GT(j.q[static_cast<Eigen::Index>(joint_index(side, 1))], 0.0) << "t = " << t;
        EXPECT_LE(j.legs[static_cast<std::size_t>(side)].iterations, 3);
      }
      ++samples;
    }
    EXPECT_LT(worst, 1e-10);
    EXPECT_GT(samples, 1000);
  }
}

TEST(Ik, JointRatesMatchCentralDifferencesOfTheAngles) {
  const Model& m = table1_model();
  for (const auto& [name, params] : biped7::testing::terrain_walks()) {
    SCOPED_TRACE(name);
    const GaitPlan<double> plan(m, params);
    GaitSample<double> s;
    JointMotion<double> j, jm, jp;
    // Off the 1 ms grid on which most knots lie: across a knot the jerk jumps, which biases a
    // central difference of q̇ by about Δjerk·h/2.
    const double h = 1e-6;
    const SampleTimes times = plan.sample_times();
    for (std::size_t i = 1; i + 1 < times.size(); i += 7) {
      const double t = times[i] + 3.7e-4;
      plan.evaluate(t, s);
      solve_ik(m, s, j);
      plan.evaluate(t - h, s);
      solve_ik(m, s, jm);
      plan.evaluate(t + h, s);
      solve_ik(m, s, jp);
      for (Eigen::Index q = 0; q < 6; ++q) {
        EXPECT_NEAR(j.qd[q], (jp.q[q] - jm.q[q]) / (2 * h), 2e-6) << joint_names[static_cast<std::size_t>(q)] << " t " << t;
        EXPECT_NEAR(j.qdd[q], (jp.qd[q] - jm.qd[q]) / (2 * h), 5e-4) << joint_names[static_cast<std::size_t>(q)] << " t " << t;
      }
    }
  }
}

TEST(Ik, ReportsUnreachableTooCloseAndSingularTargets) {
  const Model& m = table1_model();
  const Leg& leg = m.leg(Side::right);
  const Vector2<double> hip(0.1, 0.7);
  const LegIk<double> far = solve_leg_position<double>(leg, Side::right, 1.25, hip, Vector2<double>(0.1, 0.0));
  EXPECT_EQ(far.status, IkStatus::out_of_reach);
  EXPECT_EQ(far.side, Side::right);
  EXPECT_DOUBLE_EQ(far.time, 1.25);
  EXPECT_NEAR(far.distance, 0.7, 1e-15);
  EXPECT_NEAR(far.reach, 0.6, 1e-15);
  const LegIk<double> straight = solve_leg_position<double>(leg, Side::right, 0.0, hip, Vector2<double>(0.1, 0.1));
  EXPECT_EQ(straight.status, IkStatus::singular);
  EXPECT_NEAR(straight.distance, 0.6, 1e-15);
  const LegIk<double> close = solve_leg_position<double>(leg, Side::right, 0.0, hip, hip);
  EXPECT_EQ(close.status, IkStatus::too_close);
  // Through the per-sample entry point: the failing leg is named, the other solved.
  GaitSample<double> s;
  s.time = 2.5;
  s.base.position = Vector2<double>(0, 0.6);
  s.foot(Side::left).ankle = Vector2<double>(0.7, 0.1);
  s.foot(Side::right).ankle = Vector2<double>(0.0, 0.1);
  JointMotion<double> j;
  EXPECT_EQ(solve_ik(m, s, j), IkStatus::out_of_reach);
  EXPECT_EQ(j.legs[0].status, IkStatus::out_of_reach);
  EXPECT_DOUBLE_EQ(j.legs[0].time, 2.5);
  EXPECT_EQ(j.legs[1].status, IkStatus::ok);
}

TEST(Ik, NewtonConvergesFromTheClosedFormInDoubleAndLongDouble) {
  const Model& m = table1_model();
  const Leg& leg = m.leg(Side::left);
  for (double ax : {-0.3, -0.1, 0.0, 0.2, 0.35}) {
    for (double az : {0.0, 0.1, 0.25}) {
      const LegIk<double> d = solve_leg_position<double>(leg, Side::left, 0.0, Vector2<double>(0, 0.6), Vector2<double>(ax, az));
      if (d.status != IkStatus::ok) continue;
      EXPECT_LE(d.residual, 1e-12);
      const LegIk<long double> l = solve_leg_position<long double>(
          leg, Side::left, 0.0L, Vector2<long double>(0, 0.6L), Vector2<long double>(ax, az));
      ASSERT_EQ(l.status, IkStatus::ok);
      EXPECT_LE(static_cast<double>(l.residual), 1e-12);
      EXPECT_NEAR(static_cast<double>(l.thigh_pitch), d.thigh_pitch, 1e-12);
      EXPECT_NEAR(static_cast<double>(l.shank_pitch), d.shank_pitch, 1e-12);
      // Knee forward: the shank pitched back of the thigh.
      EXPECT_GT(d.shank_pitch - d.thigh_pitch, 0.0);
    }
  }
}

// The loader caches each leg's constant lengths and hang angles (LegIkConstants); a leg edited
// afterwards must not be solved with the stale ones.
TEST(Ik, ALegEditedAfterLoadingIsSolvedWithItsNewGeometry) {
  Leg leg = table1_model().leg(Side::left);
  ASSERT_TRUE(leg.ik_constants.derived_from(leg.knee_origin, leg.ankle_origin));
  leg.knee_origin = Vector2d(0.02, -0.35);  // longer, offset thigh
  leg.ankle_origin = Vector2d(-0.01, -0.28);
  const Vector2<double> hip(0, 0.55), ankle(0.12, 0.05);
  const auto reached = [&](const LegIk<double>& r) {  // eqs. (14)-(15) evaluated by hand
    const double c1 = std::cos(r.thigh_pitch), s1 = std::sin(r.thigh_pitch);
    const double c2 = std::cos(r.shank_pitch), s2 = std::sin(r.shank_pitch);
    const Vector2d k = leg.knee_origin, a = leg.ankle_origin;
    return Vector2d(hip.x() + k.x() * c1 + k.y() * s1 + a.x() * c2 + a.y() * s2,
                    hip.y() - k.x() * s1 + k.y() * c1 - a.x() * s2 + a.y() * c2);
  };
  const LegIk<double> stale = solve_leg_position<double>(leg, Side::left, 0.0, hip, ankle);
  ASSERT_EQ(stale.status, IkStatus::ok);
  EXPECT_NEAR(stale.reach, leg.knee_origin.norm() + leg.ankle_origin.norm(), 1e-15);
  EXPECT_LT((reached(stale) - ankle).norm(), 1e-12);
  leg.update_ik_constants();
  const LegIk<double> cached = solve_leg_position<double>(leg, Side::left, 0.0, hip, ankle);
  EXPECT_EQ(cached.thigh_pitch, stale.thigh_pitch);
  EXPECT_EQ(cached.shank_pitch, stale.shank_pitch);
}

}  // namespace
