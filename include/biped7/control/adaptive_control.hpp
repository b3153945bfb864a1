#pragma once
/// \file adaptive_control.hpp
/// Slotine–Li adaptive control (Slotine & Li, "On the adaptive control of robot manipulators",
/// IJRR 6(3), 1987), the chapter's controller for the known robot, on the generated regressor of
/// the floating base and on the held-feet system of controller.hpp:
///   e = q_j − q_d,   q̇_r,j = q̇_d − Λ e,   q̈_r,j = q̈_d − Λ ė,
///   q̇_r = lift(q̇_r,j; J q̇_r = 0),   q̈_r = lift(q̈_r,j; J q̈_r = −J̇(q, q̇) q̇_r),
///   s = q̇ − q̇_r (9, admissible),   b = Y(q, q̇, q̇_r, q̈_r) θ̂ = Ĥ q̈_r + Ĉ q̇_r + Ĝ,
///   τ = split(b − K_D s),   K_D = κ Ĥ₀(q),   θ̂̇ = −Γ Yᵀ s,
/// where Ĥ₀ is the inertia matrix of the controller's initial model (positive definite and not
/// adapted, so K_D is a fixed positive-definite function of q): the damping is a generalized
/// force, split into joint torques like the model's, and every admissible mode of s decays at
/// about κ in every phase. (A constant diagonal K_D in joint space gives, on the held double
/// support, modes from below 1/s to above 2000/s for the same gains, measured on the Table 1
/// walk: sluggish and, sampled at 1 kHz, unstable.)
/// With the optional projection of θ̂ onto physical bounds after each update (total mass and the
/// lumped pitch inertias non-negative; Γ is diagonal, so the box projection keeps the property
/// below).
///
/// Why it works in single support: the joints are independent coordinates of the held system
/// (controller.hpp), so q̇ = N q̇_j with N = [−J_b⁻¹ J_j; I], the lift of q̇_r is the same N q̇_r,j,
/// and q̈_r above is its exact time derivative (J̇(q, q̇) q̇_r from the feet's Jacobians,
/// constraint_jdot). Then with H_N = Nᵀ H N (the pinned stance chain's joint inertia) and
/// V = ½ sᵀ H s + ½ θ̃ᵀ Γ⁻¹ θ̃ (sᵀ H s = s_jᵀ H_N s_j),
/// the contact forces do no work on s (J s = 0), Ḣ − 2C is skew, and
///   V̇ = −κ sᵀ Ĥ₀ s ≤ 0
/// in continuous time: the Lyapunov function does not increase within single support (the tests
/// check it on the simulated, sampled loop within a tolerance). In double support the lift is a
/// least-squares projection whose own rate of change is left out of q̈_r (the reference's
/// J̇ term is kept): exact at zero tracking error, a small perturbation otherwise, and the impacts
/// at heel strike and foot-flat jump s; neither phase is covered by the argument above.
///
/// Per-control-step functions are noexcept, allocate nothing and report failure by status.

#include <Eigen/Core>

#include "biped7/control/controller.hpp"
#include "biped7/dynamics/dynamics.hpp"
#include "biped7/model/model.hpp"

namespace biped7 {

/// The diagonal of the adaptation gain Γ for an initial estimate θ̂₀ (ControlGains::gamma).
/// \param leg_length the length scale of the first moments and inertias [m]
template <class Scalar>
BaseParameterVector<Scalar> adaptation_gain(const BaseParameterVector<Scalar>& theta0, double gamma,
                                            double leg_length) {
  namespace bp = generated::floating_base::base_param;
  BaseParameterVector<Scalar> g;
  const Scalar mass = theta0(bp::total_mass);
  for (int k = 0; k < controller_parameter_count; ++k) {
    // Layout: total mass, then (first moment x, z, inertia) per link.
    const int kind = k == 0 ? 0 : ((k - 1) % 3 == 2 ? 2 : 1);
    Scalar scale = mass;
    for (int i = 0; i < kind; ++i) scale *= Scalar(leg_length);
    const Scalar floor = Scalar(0.01) * scale;
    g(k) = Scalar(gamma) * (theta0(k) * theta0(k) + floor * floor);
  }
  return g;
}

/// The Slotine–Li adaptive controller (see the file comment).
template <class Scalar>
class SlotineLiController {
 public:
  /// \param model the controller's initial model of the robot: its kinematic parameters
  ///        (lengths, contact points, gravity: all the regressor uses), its inertia for K_D, its
  ///        base parameters as θ̂₀
  /// \param leg_length the length scale of adaptation_gain [m]
  SlotineLiController(const FloatingBaseParameters<Scalar>& model, const ControlGains& gains, double leg_length)
      : geometry_(model),
        gains_(gains),
        theta_(model.theta),
        gamma_(adaptation_gain<Scalar>(model.theta, gains.gamma, leg_length)) {
    namespace bp = generated::floating_base::base_param;
    lower_.setConstant(Scalar(-1e300));
    upper_.setConstant(Scalar(1e300));
    lower_(bp::total_mass) = Scalar(0);
    for (int k = 3; k < controller_parameter_count; k += 3) lower_(k) = Scalar(0);  // the inertias
    project();
  }

  /// The torques for the state (q, q̇) with `contacts` held, tracking `ref`; then advances θ̂ by
  /// one explicit Euler step of the adaptation law over `period` [s] (the control period:
  /// θ̂ is held with τ until the next call).
  ControlStatus compute(const ContactState& contacts, const Vector9<Scalar>& q, const Vector9<Scalar>& qd,
                        const JointReference<Scalar>& ref, const Scalar& period, Vector6<Scalar>& tau) noexcept {
    const ControlStatus st = hold_feet(geometry_, contacts, q, qd, held_);
    if (st != ControlStatus::ok) return st;
    const Scalar lambda(gains_.lambda);
    const Vector6<Scalar> e = q.template tail<6>() - ref.q;
    const Vector6<Scalar> ed = qd.template tail<6>() - ref.qd;
    const Vector6<Scalar> vr = ref.qd - lambda * e;
    const Vector6<Scalar> ar = ref.qdd - lambda * ed;
    lift(held_, vr, Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, 6, 1>::Zero(held_.c.rows), qd_r_);
    Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, 6, 1> jdot_r;
    constraint_jdot(held_.contacts, held_.feet, qd, qd_r_, jdot_r);
    lift(held_, ar, -jdot_r, qdd_r_);
    s_ = qd - qd_r_;
    regressor(geometry_, q, qd, qd_r_, qdd_r_, y_);
    Matrix9<Scalar> H0;
    mass_matrix(geometry_, q, H0);
    Vector9<Scalar> b;
    b.noalias() = y_ * theta_;
    b.noalias() -= (Scalar(gains_.kd) * H0) * s_;
    split_generalized_force(held_, b, tau, lambda_, Scalar(gains_.friction));
    // θ̂̇ = −Γ Yᵀ s.
    BaseParameterVector<Scalar> yts;
    yts.noalias() = y_.transpose() * s_;
    theta_ -= period * gamma_.cwiseProduct(yts);
    project();
    return ControlStatus::ok;
  }

  /// The current estimate θ̂ (22).
  const BaseParameterVector<Scalar>& theta() const noexcept { return theta_; }
  /// Overrides the estimate (then projected).
  void set_theta(const BaseParameterVector<Scalar>& theta) noexcept {
    theta_ = theta;
    project();
  }
  /// The diagonal of Γ (22).
  const BaseParameterVector<Scalar>& gamma() const noexcept { return gamma_; }
  /// s = q̇ − q̇_r (9) of the last compute().
  const Vector9<Scalar>& s() const noexcept { return s_; }
  /// q̇_r and q̈_r (9) of the last compute().
  const Vector9<Scalar>& qd_r() const noexcept { return qd_r_; }
  const Vector9<Scalar>& qdd_r() const noexcept { return qdd_r_; }
  /// The held feet of the last compute().
  const HeldFeet<Scalar>& held() const noexcept { return held_; }

 private:
  void project() noexcept {
    if (!gains_.projection) return;
    theta_ = theta_.cwiseMax(lower_).cwiseMin(upper_);
  }

  FloatingBaseParameters<Scalar> geometry_;
  ControlGains gains_;
  BaseParameterVector<Scalar> theta_, gamma_, lower_, upper_;
  HeldFeet<Scalar> held_;
  Vector9<Scalar> qd_r_ = Vector9<Scalar>::Zero(), qdd_r_ = Vector9<Scalar>::Zero(), s_ = Vector9<Scalar>::Zero();
  Eigen::Matrix<Scalar, 9, controller_parameter_count> y_;
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, 6, 1> lambda_;
};

}  // namespace biped7
