// Tests of kinematics.hpp: analytic link velocities and accelerations (linear and angular) against
// central differences of positions, for double and long double; the geometry of the URDF at zero
// angles; the F.C.S. transform; and no heap allocation in the per-sample path (trajectory
// evaluation, both legs' IK and the link kinematics), counted by a replaced operator new.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <random>

#include <gtest/gtest.h>

#include "biped7/motion/ik.hpp"
#include "biped7/motion/kinematics.hpp"
#include "biped7/motion/gait_plan.hpp"
#include "support/motion_fixtures.hpp"

#include "support/allocation_counter.hpp"

namespace {

using namespace biped7;
using biped7::testing::table1_model;

template <class Scalar>
struct Motion {
  BaseState<Scalar> base;
  Eigen::Matrix<Scalar, 6, 1> q, qd, qdd;
  // Evaluate the quadratic-in-time motion with these rates at time t.
  void at(const Scalar& t, BaseState<Scalar>& b, Eigen::Matrix<Scalar, 6, 1>& qt) const {
    b = base;
    b.position = base.position + base.velocity * t + base.acceleration * (t * t / Scalar(2));
    b.pitch = base.pitch + base.pitch_d * t + base.pitch_dd * t * t / Scalar(2);
    qt = q + qd * t + qdd * (t * t / Scalar(2));
  }
};

template <class Scalar>
class KinematicsTyped : public ::testing::Test {};
using Scalars = ::testing::Types<double, long double>;
TYPED_TEST_SUITE(KinematicsTyped, Scalars);

TYPED_TEST(KinematicsTyped, AnalyticRatesMatchCentralDifferences) {
  using S = TypeParam;
  const Model& m = table1_model();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    Motion<S> mo;
    mo.base.position = Vector2<S>(S(u(rng)), S(0.6 + 0.1 * u(rng)));
    mo.base.velocity = Vector2<S>(S(u(rng)), S(u(rng)));
    mo.base.acceleration = Vector2<S>(S(u(rng)), S(u(rng)));
    mo.base.pitch = S(0.3 * u(rng));
    mo.base.pitch_d = S(u(rng));
    mo.base.pitch_dd = S(u(rng));
    for (Eigen::Index i = 0; i < 6; ++i) {
      mo.q[i] = S(u(rng));
      mo.qd[i] = S(2 * u(rng));
      mo.qdd[i] = S(5 * u(rng));
    }
    RobotKinematics<S> k0, km, kp, kmv, kpv;
    forward_kinematics(m, mo.base, mo.q, mo.qd, mo.qdd, k0);
    const S h = S(1e-5);
    BaseState<S> b;
    Eigen::Matrix<S, 6, 1> qt;
    // Positions at t ± h (rates irrelevant there): central differences of positions give
    // velocities; of the analytic velocities (evaluated with the rates at t ± h), accelerations.
    for (int side = -1; side <= 1; side += 2) {
      mo.at(S(side) * h, b, qt);
      b.velocity = mo.base.velocity + mo.base.acceleration * (S(side) * h);
      b.pitch_d = mo.base.pitch_d + mo.base.pitch_dd * (S(side) * h);
      const Eigen::Matrix<S, 6, 1> qdt = mo.qd + mo.qdd * (S(side) * h);
      forward_kinematics(m, b, qt, qdt, mo.qdd, side < 0 ? km : kp);
    }
    for (std::size_t l = 0; l < link_count; ++l) {
      const LinkState<S>& a = k0.links[l];
      const Vector2<S> v = (kp.links[l].com - km.links[l].com) / (S(2) * h);
      const Vector2<S> acc = (kp.links[l].com_velocity - km.links[l].com_velocity) / (S(2) * h);
      EXPECT_NEAR(static_cast<double>((a.com_velocity - v).norm()), 0, 1e-8) << link_names[l];
      EXPECT_NEAR(static_cast<double>((a.com_acceleration - acc).norm()), 0, 1e-7) << link_names[l];
      EXPECT_NEAR(static_cast<double>(a.omega), static_cast<double>((kp.links[l].pitch - km.links[l].pitch) / (S(2) * h)), 1e-8);
      EXPECT_NEAR(static_cast<double>(a.alpha), static_cast<double>((kp.links[l].omega - km.links[l].omega) / (S(2) * h)), 1e-8);
    }
    const Vector2<S> com_v = (kp.com - km.com) / (S(2) * h);
    EXPECT_NEAR(static_cast<double>((k0.com_velocity - com_v).norm()), 0, 1e-8);
  }
}

TEST(Kinematics, ZeroAnglesHangTheLegsStraightDown) {
  const Model& m = table1_model();
  BaseState<double> base;
  base.position = Vector2<double>(1.0, 0.7);
  const Eigen::Matrix<double, 6, 1> zero = Eigen::Matrix<double, 6, 1>::Zero();
  RobotKinematics<double> k;
  forward_kinematics(m, base, zero, zero, zero, k);
  for (Side side : {Side::left, Side::right}) {
    const auto s = static_cast<std::size_t>(side);
    EXPECT_NEAR((k.link(leg_link(side, 2)).origin - Vector2<double>(1.0, 0.1)).norm(), 0, 1e-15);
    EXPECT_NEAR((k.sole[s] - Vector2<double>(1.0, 0.0)).norm(), 0, 1e-15);
    EXPECT_NEAR((k.heel[s] - Vector2<double>(0.9, 0.0)).norm(), 0, 1e-15);
    EXPECT_NEAR((k.toe[s] - Vector2<double>(1.13, 0.0)).norm(), 0, 1e-15);
    EXPECT_NEAR((k.link(leg_link(side, 0)).com - Vector2<double>(1.0, 0.55)).norm(), 0, 1e-15);
  }
  EXPECT_NEAR((k.link(LinkId::torso).com - Vector2<double>(1.0, 0.85)).norm(), 0, 1e-15);
  // Whole-robot centre of mass: the mass-weighted mean, by hand.
  const double mz = 43 * 0.85 + 2 * (10 * 0.55 + 5.7 * 0.25 + 3.3 * 0.05);
  EXPECT_NEAR(k.com.y(), mz / 81.0, 1e-12);
  EXPECT_NEAR(k.com.x(), 1.0 + 2 * 3.3 * 0.015 / 81.0, 1e-12);
}

TEST(Kinematics, SurfaceFrameOfASlope) {
  // A point one metre up a 10° slope from the origin is (1, 0) in the slope's F.C.S.
  const double l = 10 * M_PI / 180;
  const Vector2<double> p(std::cos(l), std::sin(l));
  const Vector2<double> f = to_surface_frame(p, Vector2<double>(0, 0), l);
  EXPECT_NEAR(f.x(), 1, 1e-15);
  EXPECT_NEAR(f.y(), 0, 1e-15);
}

TEST(Kinematics, PerSamplePathAllocatesNothing) {
  const Model& m = table1_model();
  const GaitParams p = biped7::testing::walk_on({biped7::testing::level(2), biped7::testing::stairs(0.1, 2)});
  const GaitPlan<double> plan(m, p);
  const SampleTimes times = plan.sample_times();
  GaitSample<double> s;
  JointMotion<double> j;
  RobotKinematics<double> k;
  double sink = 0;
  allocations = 0;
  counting = true;
  for (double t : times) {
    plan.evaluate(t, s);
    solve_ik(m, s, j);
    forward_kinematics(m, s.base, j.q, j.qd, j.qdd, k);
    sink += k.com.x();
  }
  counting = false;
  EXPECT_EQ(allocations.load(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

// The overload that reuses the IK's sines and cosines gives the joint-angle overload's result.
TEST(Kinematics, SampleOverloadMatchesTheJointAngleOverload) {
  const Model& m = table1_model();
  const GaitParams p = biped7::testing::walk_on({biped7::testing::level(2), biped7::testing::stairs(0.1, 2)});
  const GaitPlan<double> plan(m, p);
  GaitSample<double> s;
  JointMotion<double> j;
  RobotKinematics<double> a, b;
  double worst = 0;
  for (double t : plan.sample_times()) {
    plan.evaluate(t, s);
    ASSERT_EQ(solve_ik(m, s, j), IkStatus::ok);
    forward_kinematics(m, s.base, j.q, j.qd, j.qdd, a);
    forward_kinematics(m, s, j, b);
    for (std::size_t i = 0; i < link_count; ++i) {
      const LinkState<double>& x = a.links[i];
      const LinkState<double>& y = b.links[i];
      for (double d : {(x.origin - y.origin).norm(), (x.com - y.com).norm(),
                       (x.com_velocity - y.com_velocity).norm(),
                       (x.com_acceleration - y.com_acceleration).norm(), x.pitch - y.pitch,
                       x.cos_pitch - y.cos_pitch, x.sin_pitch - y.sin_pitch, x.omega - y.omega,
                       x.alpha - y.alpha})
        worst = std::max(worst, std::abs(d));
    }
    for (std::size_t f = 0; f < 2; ++f)
      worst = std::max({worst, (a.heel[f] - b.heel[f]).norm(), (a.toe[f] - b.toe[f]).norm(),
                        (a.sole[f] - b.sole[f]).norm()});
  }
  EXPECT_LT(worst, 1e-11);
}

}  // namespace
