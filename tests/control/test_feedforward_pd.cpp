// The plan's torques with a joint PD (feedforward_pd.hpp): its feed-forward is the walk's own
// torque where that is unique (single support, a different code path: the stance wrench
// solved from the base rows), it supplies the plan's motion in double support, its PD is the
// documented law; and on the contact plant it walks the balanced gait within 1e-3 rad RMS.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "biped7/control/contact_schedule.hpp"
#include "biped7/control/feedforward_pd.hpp"
#include "biped7/control/simulate.hpp"
#include "biped7/walk/walk.hpp"
#include "support/motion_fixtures.hpp"

namespace biped7 {
namespace {

using biped7::testing::table1_model;

JointReference<double> reference_of(const WalkSample<double>& s) {
  JointReference<double> r;
  r.q = s.joints.q;
  r.qd = s.joints.qd;
  r.qdd = s.joints.qdd;
  return r;
}

// At the middle of every phase of the balanced gait, on the plan itself (no tracking error):
// single support, the feed-forward equals the walk's torques; every phase, the torques with
// the split's contact forces give the plan's accelerations (the model's H q̈ + C q̇ + G − Sᵀτ
// lies in the span of the held contacts' Jᵀ, checked by least squares).
TEST(FeedforwardPd, FeedforwardIsThePlansTorque) {
  GaitParams gait;
  const WalkEvaluator<double> walk = make_walk(table1_model(), gait);
  const FloatingBaseParameters<double> par = FloatingBaseParameters<double>::from_model(table1_model(), gait.gravity);
  FeedforwardPdController controller(par, ControlGains{});
  int single = 0, double_ = 0;
  for (const ScheduleSegment& seg : contact_schedule(walk.plan())) {
    WalkSample<double> s;
    ASSERT_FALSE(walk.evaluate(0.5 * (seg.begin + seg.end), s).failed());
    const JointReference<double> ref = reference_of(s);
    Vector6<double> tau;
    ASSERT_EQ(controller.compute(seg.contacts, s.q, s.qd, ref, s.q, s.qd, ref, tau), ControlStatus::ok);
    if (seg.phase == Phase::single_support) {
      EXPECT_LT((tau - s.tau).cwiseAbs().maxCoeff(), 1e-9 * s.tau.cwiseAbs().maxCoeff()) << "t = " << seg.begin;
      ++single;
    } else {
      ++double_;
    }
    HeldFeet<double> held;
    ASSERT_EQ(hold_feet(par, seg.contacts, s.q, s.qd, held), ControlStatus::ok);
    Vector9<double> b;
    generalized_forces(par, s.q, s.qd, s.qdd, b);
    b.tail<6>() -= tau;
    const Eigen::MatrixXd jt = held.c.jacobian.transpose();
    const Eigen::VectorXd lambda = jt.colPivHouseholderQr().solve(b);
    EXPECT_LT((jt * lambda - b).norm(), 1e-9 * b.norm()) << "t = " << seg.begin;
  }
  EXPECT_GE(single, 4);
  EXPECT_GE(double_, 4);
}

// τ = τ_plan + K_P (q_d − q) + K_D (q̇_d − q̇), joint by joint with its own gains.
TEST(FeedforwardPd, PdActsOnEachJointWithItsGains) {
  GaitParams gait;
  const WalkEvaluator<double> walk = make_walk(table1_model(), gait);
  const FloatingBaseParameters<double> par = FloatingBaseParameters<double>::from_model(table1_model(), gait.gravity);
  ControlGains gains;
  gains.pd_kp = {100, 200, 300, 400, 500, 600};
  gains.pd_kd = {1, 2, 3, 4, 5, 6};
  FeedforwardPdController controller(par, gains);
  const ScheduleSegment seg = contact_schedule(walk.plan()).at(1);
  WalkSample<double> s;
  ASSERT_FALSE(walk.evaluate(0.5 * (seg.begin + seg.end), s).failed());
  const JointReference<double> ref = reference_of(s);
  Vector6<double> tau0, tau;
  ASSERT_EQ(controller.compute(seg.contacts, s.q, s.qd, ref, s.q, s.qd, ref, tau0), ControlStatus::ok);
  Vector9<double> q = s.q, qd = s.qd;
  for (int j = 0; j < 6; ++j) {
    q(3 + j) += 0.001 * (j + 1);
    qd(3 + j) -= 0.01 * (j + 1);
  }
  q.head<3>() += Eigen::Vector3d(0.01, -0.02, 0.03);  // the base is not the PD's
  ASSERT_EQ(controller.compute(seg.contacts, s.q, s.qd, ref, q, qd, ref, tau), ControlStatus::ok);
  for (int j = 0; j < 6; ++j) {
    const auto i = static_cast<std::size_t>(j);
    const double expected = tau0(j) - gains.pd_kp[i] * 0.001 * (j + 1) + gains.pd_kd[i] * 0.01 * (j + 1);
    EXPECT_NEAR(tau(j), expected, 1e-9 * std::abs(expected)) << joint_names[i];
  }
}

// The planned torques of the balanced gait with the default PD, the exact model, on real feet:
// the robot walks the whole gait, its joints within 1e-3 rad RMS of the plan in every step.
TEST(FeedforwardPd, PlannedTorquesWalkTheBalancedGaitOnRealFeet) {
  GaitParams gait;
  SimulationOptions o;
  o.plant = PlantKind::contact;
  o.controller = ControllerKind::feedforward_pd;
  const SimulationResult r = run_simulation(table1_model(), gait, o, [](const SimulationRow&) {});
  EXPECT_EQ(r.fall, FallCause::none) << to_string(r.fall) << " at " << r.fall_time;
  for (const StepSummary& s : r.steps) {
    EXPECT_LT(s.rms_error, 1e-3) << "step " << s.step;
    EXPECT_EQ(s.missed_contacts, 0) << "step " << s.step;
  }
}

}  // namespace
}  // namespace biped7
