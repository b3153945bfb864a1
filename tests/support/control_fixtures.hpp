#pragma once
// Shared fixtures of the controller tests (test_controller, test_adaptive_control): the Table 1
// robot's level walk, the plan's state in every segment of its contact schedule, states off the
// plan that the held feet admit, and the independent witness of the torque split of
// controller.hpp.
#include <initializer_list>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SVD>
#include <gtest/gtest.h>

#include "biped7/control/contact_schedule.hpp"
#include "biped7/control/controller.hpp"
#include "biped7/walk/walk_evaluator.hpp"
#include "support/motion_fixtures.hpp"

namespace biped7::testing {

/// A walk of `steps` steps on level ground with the default gait.
inline GaitParams level_walk(int steps) { return walk_on({level(steps)}); }

/// One instant of the plan: the contact state of its schedule segment and the plan's sample.
struct PlannedHold {
  ScheduleSegment segment;
  WalkSample<double> sample;
  JointReference<double> reference() const {
    JointReference<double> r;
    r.q = sample.q.tail<6>();
    r.qd = sample.qd.tail<6>();
    r.qdd = sample.qdd.tail<6>();
    return r;
  }
};

/// The plan at the given fractions of every segment of its contact schedule.
inline std::vector<PlannedHold> planned_holds(const WalkEvaluator<double>& walk,
                                              std::initializer_list<double> fractions) {
  std::vector<PlannedHold> out;
  for (const ScheduleSegment& seg : contact_schedule(walk.plan()))
    for (double f : fractions) {
      PlannedHold h;
      h.segment = seg;
      const double t = seg.begin + f * (seg.end - seg.begin);
      EXPECT_FALSE(walk.evaluate(t, h.sample).failed()) << "t = " << t;
      out.push_back(h);
    }
  return out;
}

/// A state off the plan that the held feet admit: the joints moved by `dq` from the plan, the
/// velocity the admissible one whose joint part is the plan's plus `dv` (J q̇ = 0). The contact
/// points are held wherever the moved joints put them. False if the feet cannot be held there.
[[nodiscard]] inline bool off_plan_state(const FloatingBaseParameters<double>& par, const PlannedHold& h,
                                         const Vector6<double>& dq, const Vector6<double>& dv, Vector9<double>& q,
                                         Vector9<double>& qd) {
  q = h.sample.q;
  q.tail<6>() += dq;
  HeldFeet<double> held;
  if (hold_feet(par, h.segment.contacts, q, h.sample.qd, held) != ControlStatus::ok) return false;
  const Vector6<double> vj = h.sample.qd.tail<6>() + dv;
  lift(held, vj, Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>::Zero(held.c.rows), qd);
  return true;
}

/// The witness of split_generalized_force: the contact multipliers of least norm with
/// J_bᵀ λ = b_b (the SVD's solution of that underdetermined system, not the normal equations the
/// header solves) and the joint torques τ = b_j − J_jᵀ λ that then supply the rest of b.
struct WitnessSplit {
  Eigen::VectorXd lambda;
  Vector6<double> tau;
};

inline WitnessSplit least_norm_split(const ContactConstraints<double>& c, const Vector9<double>& b) {
  const Eigen::MatrixXd J = c.jacobian;
  const Eigen::MatrixXd jbt = J.leftCols(3).transpose();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(jbt, Eigen::ComputeThinU | Eigen::ComputeThinV);
  WitnessSplit w;
  w.lambda = svd.solve(Eigen::Vector3d(b.head<3>()));
  w.tau = b.tail<6>() - J.rightCols(6).transpose() * w.lambda;
  return w;
}

/// How far the torques τ are from supplying b with some contact forces: the residual of the
/// least-squares Jᵀ λ = b − Sᵀ τ, relative to |b| (zero when some λ does).
inline double split_residual(const ContactConstraints<double>& c, const Vector9<double>& b, const Vector6<double>& tau) {
  Vector9<double> rest = b;
  rest.tail<6>() -= tau;
  const Eigen::MatrixXd jt = c.jacobian.transpose();
  const Eigen::VectorXd lambda = jt.colPivHouseholderQr().solve(rest);
  return (jt * lambda - rest).norm() / b.norm();
}

}  // namespace biped7::testing
