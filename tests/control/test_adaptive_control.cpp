// The Slotine–Li adaptive controller (adaptive_control.hpp) against independent witnesses:
// - the control law b = Y θ̂ − κ Ĥ₀ s against H q̈_r + C(q, q̇) q̇_r + G of the robot that θ̂
//   describes and the initial model's H₀, both from the recursive witness (CRBA and polarized
//   RNEA, support/reference_forces.hpp), split with the least-norm contact forces by an SVD;
// - the references: q̇_r, q̈_r admissible (J q̇_r = 0, J q̈_r + J̇(q, q̇) q̇_r = 0 with J̇ by central
//   differences) and, in single support, exactly q̇_d − Λ e and q̈_d − Λ ė in their joint part;
// - the Lyapunov function V = ½ sᵀ H s + ½ θ̃ᵀ Γ⁻¹ θ̃ of the file comment: its derivative along
//   the plant's forward dynamics (Ḣ by central differences of CRBA, θ̂̇ from the controller's own
//   update) is V̇ = −κ sᵀ Ĥ₀ s ≤ 0 in single support;
// - the adaptation law θ̂̇ = −Γ Yᵀ s as one Euler step, Γ's diagonal per parameter kind, and the
//   projection that clamps θ̂ into its bounds (total mass and lumped inertias non-negative).
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "biped7/control/adaptive_control.hpp"
#include "biped7/control/controller.hpp"
#include "biped7/control/model_error.hpp"
#include "biped7/dynamics/dynamics.hpp"
#include "support/control_fixtures.hpp"
#include "support/motion_fixtures.hpp"
#include "support/reference_forces.hpp"
#include "witness/rnea.hpp"

namespace biped7 {
namespace {

namespace bp = generated::floating_base::base_param;
using testing::least_norm_split;
using testing::level_walk;
using testing::off_plan_state;
using testing::planned_holds;
using testing::PlannedHold;
using testing::table1_model;
using testing::witness_reference_forces;
using Theta = BaseParameterVector<double>;
using RowVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;

// The control step reports failure by status (file comment): it cannot throw.
static_assert(noexcept(std::declval<SlotineLiController<double>&>().compute(
    std::declval<const ContactState&>(), std::declval<const Vector9<double>&>(), std::declval<const Vector9<double>&>(),
    std::declval<const JointReference<double>&>(), std::declval<const double&>(), std::declval<Vector6<double>&>())));

const WalkEvaluator<double>& walk() {
  static const WalkEvaluator<double> w(table1_model(), level_walk(2));
  return w;
}

// The controller's thigh length, the length scale of Γ [m].
double leg_length() { return table1_model().leg(Side::left).thigh_length(); }

// The robot with every link's mass and inertia scaled by 1 + error (model_error.hpp).
Model scaled(double error) {
  std::array<double, link_count> e;
  e.fill(error);
  return model_with_mass_error(table1_model(), e);
}

// The lumped pitch inertias, by name; with the total mass they are what the projection bounds
// below by 0 (the first moments are signed).
bool is_inertia(int k) {
  for (int i : {bp::torso_inertia, bp::left_thigh_inertia, bp::left_shank_inertia, bp::left_foot_inertia,
                bp::right_thigh_inertia, bp::right_shank_inertia, bp::right_foot_inertia})
    if (i == k) return true;
  return false;
}
bool is_bounded(int k) { return k == bp::total_mass || is_inertia(k); }

template <class A, class B>
double rel(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b) {
  return (a - b).norm() / std::max(1.0, b.norm());
}

const Vector6<double>& joint_error() {
  static const Vector6<double> e = (Vector6<double>() << 0.02, -0.03, 0.01, 0.015, 0.025, -0.02).finished();
  return e;
}
const Vector6<double>& joint_velocity_error() {
  static const Vector6<double> e = (Vector6<double>() << 0.3, -0.5, 0.2, 0.4, -0.3, 0.5).finished();
  return e;
}

// Γ = γ diag(θ̂₀,k² + (0.01 σ_k)²), σ_k the total mass M, M L per first moment, M L² per inertia
// (ControlGains::gamma), the kind of each parameter taken from its name.
TEST(AdaptiveControl, AdaptationGainScalesEachParameterByItsKind) {
  Theta theta0 = floating_base_base_parameters(table1_model());
  theta0(bp::left_foot_first_moment_x) = 0;  // only the floor is left of its gain
  const double gamma = 2.5, L = 0.37, M = theta0(bp::total_mass);
  const Theta g = adaptation_gain<double>(theta0, gamma, L);
  int moments = 0, inertias = 0;
  for (int k = 0; k < controller_parameter_count; ++k) {
    double sigma = M;
    if (is_inertia(k)) {
      sigma = M * L * L;
      ++inertias;
    } else if (k != bp::total_mass) {
      sigma = M * L;
      ++moments;
    }
    EXPECT_NEAR(g(k), gamma * (theta0(k) * theta0(k) + 1e-4 * sigma * sigma), 1e-12 * g(k)) << "parameter " << k;
  }
  EXPECT_EQ(moments, 14);
  EXPECT_EQ(inertias, 7);
  EXPECT_NEAR(g(bp::left_foot_first_moment_x), gamma * 1e-4 * M * M * L * L, 1e-15);
}

// On the plan with the exact model the references are the plan itself (s = 0), θ̂ does not move,
// and the torques are the plan's inverse dynamics with the least-norm contact forces.
TEST(AdaptiveControl, OnThePlanTheReferenceIsThePlanAndTheTorquesItsInverseDynamics) {
  const auto& par = walk().dynamics();
  const PlanarTree<9> tree = make_floating_base_tree(table1_model(), walk().params().gravity);
  SlotineLiController<double> sl(par, ControlGains{}, leg_length());
  int checked = 0;
  for (const PlannedHold& h : planned_holds(walk(), {0.2, 0.5, 0.8})) {
    const WalkSample<double>& s = h.sample;
    const Theta before = sl.theta();
    Vector6<double> tau;
    ASSERT_EQ(sl.compute(h.segment.contacts, s.q, s.qd, h.reference(), 1e-3, tau), ControlStatus::ok);
    EXPECT_LT(sl.s().cwiseAbs().maxCoeff(), 1e-12) << "t = " << s.plan.time;
    EXPECT_LT((sl.qd_r() - s.qd).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((sl.qdd_r() - s.qdd).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((sl.theta() - before).cwiseAbs().maxCoeff(), 1e-12 * before.cwiseAbs().maxCoeff());
    Vector9<double> b;
    rnea<double, 9>(tree, s.q, s.qd, s.qdd, b);
    ContactConstraints<double> cc;
    contact_constraints(par, h.segment.contacts, s.q, s.qd, cc);
    if (cc.rows == 3) {
      EXPECT_LT(rel(tau, least_norm_split(cc, b).tau), 1e-11) << "t = " << s.plan.time;
    } else {
      EXPECT_LT(testing::split_residual(cc, b, tau), 1e-11) << "t = " << s.plan.time;
    }
    ++checked;
  }
  EXPECT_EQ(checked, 3 * static_cast<int>(contact_schedule(walk().plan()).size()));
  // No foot held: the step fails and leaves θ̂ alone.
  const Theta before = sl.theta();
  Vector6<double> tau;
  const PlannedHold h = planned_holds(walk(), {0.5})[2];
  EXPECT_EQ(sl.compute(ContactState{}, h.sample.q, h.sample.qd, h.reference(), 1.0, tau), ControlStatus::no_contact);
  EXPECT_EQ(sl.theta(), before);
}

// Off the plan in every phase: the controller's initial model is 30 % too heavy (K_D = κ Ĥ₀ of
// that model), and θ̂ is then set to the base parameters of a robot 20 % too light. The witness of
// b = Y θ̂ − κ Ĥ₀ s uses the recursive algorithms of those two robots.
TEST(AdaptiveControl, ControlLawIsTheRegressorForceMinusTheInertialDamping) {
  const Model heavy = scaled(0.3), light = scaled(-0.2);
  const double g = walk().params().gravity;
  const auto par = FloatingBaseParameters<double>::from_model(heavy, g);
  const PlanarTree<9> heavy_tree = make_floating_base_tree(heavy, g), light_tree = make_floating_base_tree(light, g);
  ControlGains gains;
  gains.lambda = 15;
  gains.kd = 70;
  SlotineLiController<double> sl(par, gains, leg_length());
  int single = 0;
  for (const PlannedHold& h : planned_holds(walk(), {0.3, 0.7})) {
    const ContactState& c = h.segment.contacts;
    Vector9<double> q, qd;
    ASSERT_TRUE(off_plan_state(par, h, joint_error(), joint_velocity_error(), q, qd));
    sl.set_theta(floating_base_base_parameters(light));
    ASSERT_EQ(sl.theta(), floating_base_base_parameters(light));  // within the bounds: not projected
    const JointReference<double> ref = h.reference();
    Vector6<double> tau;
    ASSERT_EQ(sl.compute(c, q, qd, ref, 1e-3, tau), ControlStatus::ok);
    const Vector9<double>& qd_r = sl.qd_r();
    const Vector9<double>& qdd_r = sl.qdd_r();
    EXPECT_EQ(sl.s(), Vector9<double>(qd - qd_r));
    // The references are admissible: J q̇_r = 0 and J q̈_r + J̇(q, q̇) q̇_r = 0, J̇ by central
    // differences along q̇.
    ContactConstraints<double> cc, plus, minus;
    contact_constraints(par, c, q, qd, cc);
    const double step = 1e-6;
    contact_constraints(par, c, Vector9<double>(q + step * qd), qd, plus);
    contact_constraints(par, c, Vector9<double>(q - step * qd), qd, minus);
    const RowVector jdot_qd_r = (plus.jacobian - minus.jacobian) * qd_r / (2 * step);
    EXPECT_LT((cc.jacobian * qd_r).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((cc.jacobian * qdd_r + jdot_qd_r).cwiseAbs().maxCoeff(), 1e-7);
    if (h.segment.phase == Phase::single_support) {
      // The joints are independent coordinates: the lift keeps the joint part as it is.
      const Vector6<double> e = q.tail<6>() - ref.q, ed = qd.tail<6>() - ref.qd;
      EXPECT_LT((qd_r.tail<6>() - (ref.qd - gains.lambda * e)).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_LT((qdd_r.tail<6>() - (ref.qdd - gains.lambda * ed)).cwiseAbs().maxCoeff(), 1e-10);
      ++single;
    }
    Eigen::Matrix<double, 9, 9> H0;
    crba<double, 9>(heavy_tree, q, H0);
    const Vector9<double> b =
        witness_reference_forces<9>(light_tree, q, qd, qd_r, qdd_r) - gains.kd * (H0 * sl.s());
    if (cc.rows == 3) {
      EXPECT_LT(rel(tau, least_norm_split(cc, b).tau), 1e-12) << "t = " << h.sample.plan.time;
    } else {
      EXPECT_LT(testing::split_residual(cc, b, tau), 1e-12) << "t = " << h.sample.plan.time << " rows " << cc.rows;
    }
    EXPECT_GT(sl.s().norm(), 0.1);  // off the plan: the damping term is there
  }
  EXPECT_EQ(single, 2 * 2);
}

// V = ½ sᵀ H s + ½ θ̃ᵀ Γ⁻¹ θ̃ (H and θ the plant's) along the plant's motion, in single support:
//   V̇ = sᵀ H ṡ + ½ sᵀ Ḣ s + θ̃ᵀ Γ⁻¹ θ̂̇,
// with q̈ from forward dynamics under τ, Ḣ by central differences of CRBA along q̇, θ̂̇ the
// controller's own Euler step divided by its period, and ṡ = q̈ − q̈_r, which is the rate of s
// along the motion only if q̈_r is the exact derivative of q̇_r (checked by central differences of
// s, the state advanced by q̇, q̈ and the reference by q̇_d, q̈_d). The file comment's argument
// gives V̇ = −κ sᵀ Ĥ₀ s: the contact forces do no work on s (J s = 0) and Ḣ − 2C is skew.
TEST(AdaptiveControl, LyapunovDerivativeIsMinusTheDampingInSingleSupport) {
  const Model& truth = table1_model();
  const Model heavy = scaled(0.3);
  const double g = walk().params().gravity;
  const auto plant = FloatingBaseParameters<double>::from_model(truth, g);
  const auto model = FloatingBaseParameters<double>::from_model(heavy, g);
  const PlanarTree<9> tree = make_floating_base_tree(truth, g), heavy_tree = make_floating_base_tree(heavy, g);
  ControlGains gains;
  gains.projection = false;  // the raw update: θ̂̇ is the law itself
  const double period = 1e-3;
  int checked = 0;
  for (const PlannedHold& h : planned_holds(walk(), {0.2, 0.5, 0.8})) {
    if (h.segment.phase != Phase::single_support) continue;
    SlotineLiController<double> sl(model, gains, leg_length());
    Vector9<double> q, qd;
    ASSERT_TRUE(off_plan_state(plant, h, joint_error(), joint_velocity_error(), q, qd));
    const Theta before = sl.theta();
    Vector6<double> tau;
    ASSERT_EQ(sl.compute(h.segment.contacts, q, qd, h.reference(), period, tau), ControlStatus::ok);
    const Theta theta_rate = (sl.theta() - before) / period;
    ForwardDynamicsResult<double> fd;
    ASSERT_EQ(forward_dynamics(plant, h.segment.contacts, q, qd, tau, fd), DynamicsStatus::ok);
    const Vector9<double>& s = sl.s();
    const Vector9<double> sdot = fd.qdd - sl.qdd_r();
    const JointReference<double> ref = h.reference();
    const auto s_at = [&](double t) {  // s at time t from now
      SlotineLiController<double> later(model, gains, leg_length());
      JointReference<double> r = ref;
      r.q += t * ref.qd + 0.5 * t * t * ref.qdd;
      r.qd += t * ref.qdd;
      Vector6<double> unused;
      EXPECT_EQ(later.compute(h.segment.contacts, Vector9<double>(q + t * qd + 0.5 * t * t * fd.qdd),
                              Vector9<double>(qd + t * fd.qdd), r, period, unused),
                ControlStatus::ok);
      return Vector9<double>(later.s());
    };
    const double dt = 1e-5;
    const Vector9<double> sdot_fd = (s_at(dt) - s_at(-dt)) / (2 * dt);
    EXPECT_LT((sdot - sdot_fd).cwiseAbs().maxCoeff(), 1e-8 * sdot.cwiseAbs().maxCoeff()) << "t = " << h.sample.plan.time;
    Eigen::Matrix<double, 9, 9> H, Hp, Hm, H0;
    crba<double, 9>(tree, q, H);
    const double step = 1e-6;
    crba<double, 9>(tree, Vector9<double>(q + step * qd), Hp);
    crba<double, 9>(tree, Vector9<double>(q - step * qd), Hm);
    crba<double, 9>(heavy_tree, q, H0);
    const Eigen::Matrix<double, 9, 9> Hdot = (Hp - Hm) / (2 * step);
    const Theta tilde = before - plant.theta;
    const double kinetic = s.dot(H * sdot) + 0.5 * s.dot(Hdot * s);
    const double adaptation = tilde.cwiseQuotient(sl.gamma()).dot(theta_rate);
    const double vdot = kinetic + adaptation;
    const double expected = -gains.kd * s.dot(H0 * s);
    EXPECT_LT(expected, 0);
    EXPECT_LE(vdot, 0) << "t = " << h.sample.plan.time;
    // The tolerance is relative to the two parts that sum to V̇; the estimate error's part is far
    // above it, so a wrong adaptation law (sign, Γ) shows.
    const double tolerance = 1e-9 * (std::abs(kinetic) + std::abs(adaptation));
    EXPECT_NEAR(vdot, expected, tolerance) << "t = " << h.sample.plan.time;
    EXPECT_GT(std::abs(adaptation), 1e6 * tolerance);
    ++checked;
  }
  EXPECT_EQ(checked, 3 * 2);
}

// One step of the law θ̂ ← θ̂ − T Γ Yᵀ s (Y the generated regressor at the controller's own
// references), then with projection the box clamp onto the bounds. A very large γ drives some
// bounded parameters below zero in some of the states (errors of either sign, every phase), which
// the projection stops at zero, leaving the others as the step put them.
TEST(AdaptiveControl, ProjectionClampsTheEulerStepIntoTheBounds) {
  const Model heavy = scaled(0.3);
  const auto par = FloatingBaseParameters<double>::from_model(heavy, walk().params().gravity);
  const double period = 1e-3;
  int below = 0;
  for (const PlannedHold& h : planned_holds(walk(), {0.5}))
    for (double sign : {1.0, -1.0}) {
      Vector9<double> q, qd;
      ASSERT_TRUE(off_plan_state(par, h, sign * joint_error(), sign * joint_velocity_error(), q, qd));
      for (bool projection : {false, true}) {
        SCOPED_TRACE(std::string(projection ? "projection" : "no projection") + " at t = " +
                     std::to_string(h.sample.plan.time) + ", sign " + std::to_string(sign));
        ControlGains gains;
        gains.gamma = 1e5;
        gains.projection = projection;
        SlotineLiController<double> sl(par, gains, leg_length());
        const Theta before = sl.theta();
        Vector6<double> tau;
        ASSERT_EQ(sl.compute(h.segment.contacts, q, qd, h.reference(), period, tau), ControlStatus::ok);
        Eigen::Matrix<double, 9, controller_parameter_count> Y;
        regressor(par, q, qd, sl.qd_r(), sl.qdd_r(), Y);
        const Theta step = before - period * sl.gamma().cwiseProduct(Theta(Y.transpose() * sl.s()));
        for (int k = 0; k < controller_parameter_count; ++k) {
          const bool clamp = projection && is_bounded(k) && step(k) < 0;
          EXPECT_NEAR(sl.theta()(k), clamp ? 0.0 : step(k), 1e-9 * std::abs(step(k))) << "parameter " << k;
          if (projection && is_bounded(k)) {
            EXPECT_GE(sl.theta()(k), 0.0) << "parameter " << k;
          }
          below += clamp ? 1 : 0;
        }
      }
    }
  EXPECT_GT(below, 0);  // the unprojected step did leave the bounds somewhere
}

// set_theta projects as well: negative mass and inertias go to zero, first moments keep their
// sign (they are signed quantities); without projection the estimate is taken as given.
TEST(AdaptiveControl, SetThetaProjectsOntoTheBounds) {
  const auto& par = walk().dynamics();
  Theta wild = par.theta;
  for (int k = 0; k < controller_parameter_count; ++k) wild(k) = -1.0 - k;
  for (bool projection : {false, true}) {
    ControlGains gains;
    gains.projection = projection;
    SlotineLiController<double> sl(par, gains, leg_length());
    EXPECT_EQ(sl.theta(), par.theta);
    sl.set_theta(wild);
    for (int k = 0; k < controller_parameter_count; ++k) {
      EXPECT_EQ(sl.theta()(k), projection && is_bounded(k) ? 0.0 : wild(k)) << "parameter " << k;
    }
  }
}

}  // namespace
}  // namespace biped7
