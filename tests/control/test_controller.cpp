// Joint-space control on the held feet (controller.hpp) against independent witnesses. On the
// plan, computed torque gives the plan's inverse dynamics: H q̈ + C q̇ + G by recursive
// Newton–Euler (witness/rnea.hpp), split with the least-norm contact forces solved by an SVD, and
// in single support the pinned stance chain's recursive inverse dynamics. Off the plan, with the
// exact model, the plant's forward dynamics obeys the closed-loop equation ë + K_v ė + K_p e = 0 of
// the file comment, and an initial error follows that equation's analytic solution. The pieces:
// the lift meets the optimality conditions of the nearest admissible motion, constraint_jdot is
// the rate of the Jacobian by central differences, split_generalized_force is the cheapest split
// that real feet can give (sampled against every feasible one), and hold_feet refuses contacts
// that cannot hold the base.
#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "biped7/control/controller.hpp"
#include "biped7/dynamics/dynamics.hpp"
#include "support/control_fixtures.hpp"
#include "support/motion_fixtures.hpp"
#include "witness/rnea.hpp"

namespace biped7 {
namespace {

using testing::least_norm_split;
using testing::level_walk;
using testing::off_plan_state;
using testing::planned_holds;
using testing::PlannedHold;
using testing::table1_model;
using RowVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;

// The control step reports failure by status (file comment): it cannot throw.
static_assert(noexcept(std::declval<ComputedTorqueController<double>&>().compute(
    std::declval<const ContactState&>(), std::declval<const Vector9<double>&>(), std::declval<const Vector9<double>&>(),
    std::declval<const JointReference<double>&>(), std::declval<Vector6<double>&>())));

const WalkEvaluator<double>& walk() {
  static const WalkEvaluator<double> w(table1_model(), level_walk(2));
  return w;
}

template <class A, class B>
double rel(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b) {
  return (a - b).norm() / std::max(1.0, b.norm());
}

ContactState stance_flat(Side stance) {
  ContactState c;
  (stance == Side::left ? c.left : c.right) = FootContact::flat;
  return c;
}

TEST(Controller, HoldFeetRefusesContactsThatCannotHoldTheBase) {
  const PlannedHold h = planned_holds(walk(), {0.5})[2];
  const auto& par = walk().dynamics();
  const auto status = [&](FootContact left, FootContact right) {
    HeldFeet<double> held;
    return hold_feet(par, ContactState{left, right}, h.sample.q, h.sample.qd, held);
  };
  EXPECT_EQ(status(FootContact::free, FootContact::free), ControlStatus::no_contact);
  // One point (2 rows) cannot fix the base's three coordinates (J_bᵀ J_b is singular), at any
  // posture of the walk.
  for (const PlannedHold& p : planned_holds(walk(), {0.1, 0.3, 0.5, 0.7, 0.9}))
    for (const auto& [l, r] : {std::pair{FootContact::heel, FootContact::free}, std::pair{FootContact::toe, FootContact::free},
                               std::pair{FootContact::free, FootContact::heel}, std::pair{FootContact::free, FootContact::toe}}) {
      HeldFeet<double> held;
      EXPECT_EQ(hold_feet(par, ContactState{l, r}, p.sample.q, p.sample.qd, held), ControlStatus::singular_constraints)
          << "t = " << p.sample.plan.time;
    }
  for (const auto& [l, r] : {std::pair{FootContact::flat, FootContact::free}, std::pair{FootContact::free, FootContact::flat},
                             std::pair{FootContact::toe, FootContact::heel}, std::pair{FootContact::flat, FootContact::heel},
                             std::pair{FootContact::flat, FootContact::flat}})
    EXPECT_EQ(status(l, r), ControlStatus::ok) << static_cast<int>(l) << " " << static_cast<int>(r);
  ComputedTorqueController<double> ct(par, ControlGains{});
  Vector6<double> tau;
  EXPECT_EQ(ct.compute(ContactState{}, h.sample.q, h.sample.qd, h.reference(), tau), ControlStatus::no_contact);
  EXPECT_EQ(ct.compute(ContactState{FootContact::heel, FootContact::free}, h.sample.q, h.sample.qd, h.reference(), tau),
            ControlStatus::singular_constraints);
}

// On the plan (e = ė = 0) the command is the plan's q̈ and the torques are its inverse dynamics:
// Sᵀτ + Jᵀλ = H q̈ + C q̇ + G with λ of least norm, in every phase of the schedule.
TEST(Controller, ComputedTorqueOnThePlanIsItsInverseDynamics) {
  const Model& model = table1_model();
  const auto& par = walk().dynamics();
  const PlanarTree<9> tree = make_floating_base_tree(model, walk().params().gravity);
  ComputedTorqueController<double> ct(par, ControlGains{});
  EXPECT_EQ(ct.theta(), par.theta);
  int single = 0, dual = 0;
  for (const PlannedHold& h : planned_holds(walk(), {0.2, 0.5, 0.8})) {
    const ContactState& c = h.segment.contacts;
    const WalkSample<double>& s = h.sample;
    Vector6<double> tau;
    ASSERT_EQ(ct.compute(c, s.q, s.qd, h.reference(), tau), ControlStatus::ok);
    EXPECT_EQ(ct.held().contacts.left, c.left);
    EXPECT_EQ(ct.held().contacts.right, c.right);
    Vector9<double> b;
    rnea<double, 9>(tree, s.q, s.qd, s.qdd, b);
    ContactConstraints<double> cc;
    contact_constraints(par, c, s.q, s.qd, cc);
    // One flat foot: the split is unique (the least-norm witness); more rows: some contact
    // forces supply the rest (which ones is split_generalized_force's test).
    if (cc.rows == 3) {
      EXPECT_LT(rel(tau, least_norm_split(cc, b).tau), 1e-11) << "t = " << s.plan.time;
    } else {
      EXPECT_LT(testing::split_residual(cc, b, tau), 1e-11) << "t = " << s.plan.time << " rows " << cc.rows;
    }
    if (h.segment.phase == Phase::single_support) {
      // The pinned stance chain (pivot: the sole point; foot flat on level ground: q0 = 0).
      const Side stance = h.segment.support;
      ASSERT_NEAR(s.q(2) + s.q.segment<3>(3 + 3 * static_cast<Eigen::Index>(stance)).sum(), 0, 1e-12);
      const PlanarTree<7> chain = make_stance_chain_tree(model, stance, FootPoint::sole, 0, walk().params().gravity);
      Vector7<double> tc;
      rnea<double, 7>(chain, chain_coordinates<double>(stance, 0.0, s.q.tail<6>()),
                      chain_coordinates<double>(stance, 0.0, s.qd.tail<6>()),
                      chain_coordinates<double>(stance, 0.0, s.qdd.tail<6>()), tc);
      EXPECT_LT(rel(tau, chain_to_joints<double>(stance, tc)), 1e-11) << "t = " << s.plan.time;
      ++single;
    } else {
      ++dual;
    }
  }
  EXPECT_EQ(single, 3 * 2);
  EXPECT_EQ(dual, 3 * 4);  // the designed start, two double supports and the final one
}

// Off the plan, with the exact model: in single support the joints are independent coordinates
// of the held system, so the plant's joint accelerations are the command exactly, ë = −K_v ė − K_p e.
TEST(Controller, ComputedTorqueClosedLoopObeysTheErrorEquation) {
  const auto& par = walk().dynamics();
  ControlGains gains;
  gains.kp = 400;
  gains.kv = 50;
  ComputedTorqueController<double> ct(par, gains);
  Vector6<double> dq, dv;
  dq << 0.02, -0.03, 0.01, 0.015, 0.025, -0.02;
  dv << 0.1, -0.2, 0.05, 0.3, -0.1, 0.2;
  int checked = 0;
  for (const PlannedHold& h : planned_holds(walk(), {0.3, 0.7})) {
    if (h.segment.phase != Phase::single_support) continue;
    Vector9<double> q, qd;
    ASSERT_TRUE(off_plan_state(par, h, dq, dv, q, qd));
    const JointReference<double> ref = h.reference();
    Vector6<double> tau;
    ASSERT_EQ(ct.compute(h.segment.contacts, q, qd, ref, tau), ControlStatus::ok);
    ForwardDynamicsResult<double> fd;
    ASSERT_EQ(forward_dynamics(par, h.segment.contacts, q, qd, tau, fd), DynamicsStatus::ok);
    const Vector6<double> e = q.tail<6>() - ref.q, ed = qd.tail<6>() - ref.qd;
    const Vector6<double> edd = fd.qdd.tail<6>() - ref.qdd;
    const Vector6<double> expected = -gains.kv * ed - gains.kp * e;
    EXPECT_LT((edd - expected).cwiseAbs().maxCoeff(), 1e-9 * (1 + expected.cwiseAbs().maxCoeff()))
        << "t = " << h.sample.plan.time;
    ++checked;
  }
  EXPECT_EQ(checked, 4);
}

// The same closed loop over time: a single-support posture held as the reference (q̇_d = q̈_d = 0),
// an initial joint error e₀, ė₀, the plant integrated by RK4 with the controller evaluated at every
// stage (continuous-time control). With K_p = 400, K_v = 50 the roots are −10 and −40 [1/s], so
// each joint's error is e(t) = A e^{−10t} + B e^{−40t}, A = (40 e₀ + ė₀)/30, B = −(10 e₀ + ė₀)/30.
TEST(Controller, ComputedTorqueTrackingErrorDecaysAtTheClosedLoopRates) {
  const auto& par = walk().dynamics();
  ControlGains gains;
  gains.kp = 400;
  gains.kv = 50;
  ComputedTorqueController<double> ct(par, gains);
  const PlannedHold h = planned_holds(walk(), {0.5})[2];
  ASSERT_EQ(h.segment.phase, Phase::single_support);
  const ContactState c = stance_flat(h.segment.support);
  JointReference<double> ref;
  ref.q = h.sample.q.tail<6>();
  Vector6<double> e0, ed0;
  e0 << 0.02, -0.03, 0.01, 0.015, 0.025, -0.02;
  ed0 << 0.1, -0.2, 0.05, 0.3, -0.1, 0.2;
  Vector9<double> q, qd;
  ASSERT_TRUE(off_plan_state(par, h, e0, ed0 - h.sample.qd.tail<6>(), q, qd));
  ASSERT_LT((qd.tail<6>() - ed0).norm(), 1e-12);
  const auto accel = [&](const Vector9<double>& x, const Vector9<double>& v) {
    Vector6<double> tau;
    EXPECT_EQ(ct.compute(c, x, v, ref, tau), ControlStatus::ok);
    ForwardDynamicsResult<double> fd;
    EXPECT_EQ(forward_dynamics(par, c, x, v, tau, fd), DynamicsStatus::ok);
    return Vector9<double>(fd.qdd);
  };
  const double dt = 1e-3;
  double worst = 0;
  for (int k = 1; k <= 200; ++k) {
    const Vector9<double> a1 = accel(q, qd);
    const Vector9<double> v2 = qd + 0.5 * dt * a1, a2 = accel(q + 0.5 * dt * qd, v2);
    const Vector9<double> v3 = qd + 0.5 * dt * a2, a3 = accel(q + 0.5 * dt * v2, v3);
    const Vector9<double> v4 = qd + dt * a3, a4 = accel(q + dt * v3, v4);
    q += dt / 6 * (qd + 2 * v2 + 2 * v3 + v4);
    qd += dt / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
    const double t = k * dt;
    const Vector6<double> A = (40 * e0 + ed0) / 30, B = -(10 * e0 + ed0) / 30;
    const Vector6<double> analytic = A * std::exp(-10 * t) + B * std::exp(-40 * t);
    worst = std::max(worst, (q.tail<6>() - ref.q - analytic).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-8);
  // It did decay: after 0.2 s the slow mode is at e^{−2} of its start.
  EXPECT_LT((q.tail<6>() - ref.q).cwiseAbs().maxCoeff(), 0.3 * e0.cwiseAbs().maxCoeff());
  // And the held foot stayed held (the constraints are integrated at the acceleration level).
  ContactConstraints<double> cc;
  contact_constraints(par, c, q, qd, cc);
  EXPECT_LT((cc.jacobian * qd).cwiseAbs().maxCoeff(), 1e-9);
}

// The lift is the admissible motion nearest in its joint part, by its optimality conditions:
// J x = rhs, and the joint part's distance from the target is orthogonal to the joint part of
// every admissible direction (the null space of J, from a full-pivoting LU). An admissible motion
// is therefore returned unchanged, base part included. Every contact state of the walk.
TEST(Controller, LiftIsTheNearestAdmissibleMotionInItsJointPart) {
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> u(-1, 1);
  int checked = 0, over_actuated = 0;
  for (const PlannedHold& h : planned_holds(walk(), {0.5})) {
    HeldFeet<double> held;
    ASSERT_EQ(hold_feet(walk().dynamics(), h.segment.contacts, h.sample.q, h.sample.qd, held), ControlStatus::ok);
    const int m = held.c.rows;
    const Eigen::MatrixXd J = held.c.jacobian;
    const Eigen::MatrixXd null = Eigen::FullPivLU<Eigen::MatrixXd>(J).kernel();
    ASSERT_EQ(null.cols(), 9 - m);
    if (m > 3) {
      // U: an orthonormal basis of the complement of range(J_b).
      const Eigen::MatrixXd U = held.u;
      ASSERT_EQ(U.rows(), m);
      ASSERT_EQ(U.cols(), m - 3);
      EXPECT_LT((U.transpose() * U - Eigen::MatrixXd::Identity(m - 3, m - 3)).cwiseAbs().maxCoeff(), 1e-14);
      EXPECT_LT((U.transpose() * J.leftCols(3)).cwiseAbs().maxCoeff(), 1e-12 * J.leftCols(3).norm());
    }
    for (int k = 0; k < 5; ++k) {
      Vector6<double> target;
      RowVector rhs(m);
      for (Eigen::Index i = 0; i < 6; ++i) target(i) = u(rng);
      for (Eigen::Index i = 0; i < m; ++i) rhs(i) = u(rng);
      Vector9<double> x;
      lift(held, target, rhs, x);
      EXPECT_LT((J * x - rhs).cwiseAbs().maxCoeff(), 1e-12) << "rows " << m;
      const Eigen::VectorXd dist = x.tail<6>() - target;
      EXPECT_LT((null.bottomRows(6).transpose() * dist).cwiseAbs().maxCoeff(), 1e-12) << "rows " << m;
      if (m > 3) {
        EXPECT_GT(dist.norm(), 1e-3);  // a random target is not admissible: the lift moved it
        ++over_actuated;
      }
      // An admissible motion is its own nearest: x comes back unchanged.
      Vector9<double> back;
      lift(held, Vector6<double>(x.tail<6>()), rhs, back);
      EXPECT_LT((back - x).cwiseAbs().maxCoeff(), 1e-12) << "rows " << m;
    }
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(contact_schedule(walk().plan()).size()));
  EXPECT_GT(over_actuated, 0);
}

// J̇(q, q̇) v from the Jacobian's columns against (J(q + h q̇) − J(q − h q̇)) v / 2h, against the
// polarization of the generated J̇ q̇ (¼ [J̇(q̇ + v)(q̇ + v) − J̇(q̇ − v)(q̇ − v)]), and symmetric; with
// v = q̇ it is the generated J̇ q̇ of the held constraints.
TEST(Controller, ConstraintJdotIsTheRateOfTheJacobian) {
  const auto& par = walk().dynamics();
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-2, 2);
  for (const PlannedHold& h : planned_holds(walk(), {0.5})) {
    const ContactState& c = h.segment.contacts;
    Vector9<double> q = h.sample.q, qd, v;
    for (Eigen::Index i = 0; i < 9; ++i) {
      qd(i) = u(rng);
      v(i) = u(rng);
    }
    FootKinematics<double> feet[2];
    foot_kinematics(par, Side::left, q, qd, feet[0]);
    foot_kinematics(par, Side::right, q, qd, feet[1]);
    RowVector out, swapped;
    constraint_jdot(c, feet, qd, v, out);
    constraint_jdot(c, feet, v, qd, swapped);
    const double step = 1e-6;
    ContactConstraints<double> plus, minus, here, sum, difference;
    contact_constraints(par, c, Vector9<double>(q + step * qd), qd, plus);
    contact_constraints(par, c, Vector9<double>(q - step * qd), qd, minus);
    contact_constraints(par, c, q, qd, here);
    contact_constraints(par, c, q, Vector9<double>(qd + v), sum);
    contact_constraints(par, c, q, Vector9<double>(qd - v), difference);
    const RowVector fd = (plus.jacobian - minus.jacobian) * v / (2 * step);
    const RowVector polarized = 0.25 * (sum.jdot_qd - difference.jdot_qd);
    ASSERT_EQ(out.size(), here.rows);
    const double scale = 1 + fd.cwiseAbs().maxCoeff();
    EXPECT_LT((out - fd).cwiseAbs().maxCoeff(), 1e-7 * scale) << "rows " << here.rows;
    EXPECT_LT((out - polarized).cwiseAbs().maxCoeff(), 1e-12 * scale) << "rows " << here.rows;
    EXPECT_LT((out - swapped).cwiseAbs().maxCoeff(), 1e-12 * scale) << "rows " << here.rows;
    EXPECT_GT(fd.cwiseAbs().maxCoeff(), 0.1);  // the posture bends the feet's paths
    constraint_jdot(c, feet, qd, qd, out);
    EXPECT_LT((out - here.jdot_qd).cwiseAbs().maxCoeff(), 1e-12 * (1 + here.jdot_qd.cwiseAbs().maxCoeff()));
  }
}

// The torque split at the plan's holds, for the generalized force the plan needs there and for
// random ones: Sᵀτ + Jᵀλ = b always; with one flat foot λ is the unique solution of J_bᵀ λ = b_b
// (the least-norm witness); with more rows, whenever λ keeps every point of the feet pushing and
// every foot's force inside 0.8 of the friction cone (the conditions, recomputed here from the
// feet's heel, toe and sole points), no split that supplies b_b and keeps them costs less in the
// squared sum of the point forces: 2000 random feasible moves along the null space of J_bᵀ, each
// costed from the point forces recomputed here, are none of them cheaper.
TEST(Controller, SplitGeneralizedForceIsTheCheapestSplitThatRealFeetGive) {
  std::mt19937 rng(43);
  std::uniform_real_distribution<double> u(-1, 1);
  const double mu = 1.0;
  int checked_double = 0;
  for (const PlannedHold& h : planned_holds(walk(), {0.2, 0.5, 0.8})) {
    HeldFeet<double> held;
    ASSERT_EQ(hold_feet(walk().dynamics(), h.segment.contacts, h.sample.q, h.sample.qd, held), ControlStatus::ok);
    DynamicsTerms<double> terms;
    dynamics_terms(walk().dynamics(), h.sample.q, h.sample.qd, terms);
    const Vector9<double> planned = terms.H * h.sample.qdd + terms.cqd + terms.G;
    for (int trial = 0; trial < 3; ++trial) {
      Vector9<double> b = planned;
      if (trial > 0)
        for (Eigen::Index i = 0; i < 9; ++i) b(i) += 50 * u(rng);
      Vector6<double> tau;
      RowVector lambda;
      split_generalized_force(held, b, tau, lambda, mu);
      ASSERT_EQ(lambda.size(), held.c.rows);
      Vector9<double> supplied = held.c.jacobian.transpose() * lambda;
      supplied.tail<6>() += tau;
      EXPECT_LT((supplied - b).cwiseAbs().maxCoeff(), 1e-9 * b.norm());
      if (held.c.rows == 3) {
        const testing::WitnessSplit w = least_norm_split(held.c, b);
        EXPECT_LT((lambda - w.lambda).cwiseAbs().maxCoeff(), 1e-9 * b.norm());
        continue;
      }
      // The point forces of a split, foot by foot in row order: a flat foot's tangential force
      // and heel and toe normal forces, a point contact's (x, z) force.
      const auto point_forces = [&](const Eigen::VectorXd& l, std::vector<double>& normals, std::vector<double>& all,
                                    std::vector<std::pair<double, double>>& feet) {
        normals.clear();
        all.clear();
        feet.clear();
        Eigen::Index r = 0;
        for (Side side : {Side::left, Side::right}) {
          const FootContact f = side == Side::left ? h.segment.contacts.left : h.segment.contacts.right;
          if (f == FootContact::free) continue;
          const FootKinematics<double>& fk = held.feet[static_cast<std::size_t>(side)];
          if (f == FootContact::flat) {
            const Eigen::Vector2d heel(fk.position(0), fk.position(1)), toe(fk.position(2), fk.position(3)),
                sole(fk.position(4), fk.position(5));
            const Eigen::Vector2d t = (toe - heel).normalized(), n(-t.y(), t.x());
            const double a_h = (heel - sole).dot(t), a_t = (toe - sole).dot(t);
            const Eigen::Vector2d force(l(r), l(r + 1));
            const double fn = n.dot(force), ft = t.dot(force);
            const double f_toe = (-l(r + 2) - a_h * fn) / (a_t - a_h);
            normals.insert(normals.end(), {fn - f_toe, f_toe});
            all.insert(all.end(), {ft, fn - f_toe, f_toe});
            feet.emplace_back(fn, ft);
            r += 3;
          } else {
            normals.push_back(l(r + 1));
            all.insert(all.end(), {l(r), l(r + 1)});
            feet.emplace_back(l(r + 1), l(r));
            r += 2;
          }
        }
      };
      std::vector<double> normals, all;
      std::vector<std::pair<double, double>> feet;
      const auto feasible = [&](const Eigen::VectorXd& l, double floor, double tolerance) {
        point_forces(l, normals, all, feet);
        for (double f : normals)
          if (f < floor - tolerance) return false;
        for (const auto& [fn, ft] : feet)
          if (std::abs(ft) > 0.8 * mu * fn + tolerance) return false;
        return true;
      };
      const auto cost = [&](const Eigen::VectorXd& l) {
        point_forces(l, normals, all, feet);
        double c = 0;
        for (double f : all) c += f * f;
        return c;
      };
      const Eigen::VectorXd found = lambda;
      // The points keep 2 % of the load each where they can (point_load_margin), else zero.
      point_forces(found, normals, all, feet);
      const double margin = 0.02 * std::abs(b(1)) / static_cast<double>(normals.size());
      const double tolerance = 1e-6 * b.norm();
      const double floor = feasible(found, margin, tolerance) ? margin : 0.0;
      if (!feasible(found, floor, tolerance)) continue;  // nothing keeps the feet on the ground
      ++checked_double;
      const Eigen::MatrixXd jbt = held.c.jacobian.leftCols(3).transpose();
      const Eigen::MatrixXd null = Eigen::FullPivLU<Eigen::MatrixXd>(jbt).kernel();
      const double c0 = cost(found);
      for (int k = 0; k < 2000; ++k) {
        Eigen::VectorXd z(null.cols());
        for (Eigen::Index i = 0; i < z.size(); ++i) z(i) = u(rng);
        const Eigen::VectorXd other = found + (k % 2 ? 1.0 : 20.0) * null * z;
        if (!feasible(other, floor, 0)) continue;
        EXPECT_GE(cost(other), c0 * (1 - 1e-9)) << "rows " << held.c.rows;
      }
    }
  }
  EXPECT_GT(checked_double, 10);
}

}  // namespace
}  // namespace biped7
