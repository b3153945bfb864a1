#pragma once
/// \file feedforward_pd.hpp
/// The plan's torques with a joint PD: the controller a robot's firmware runs first, and the one
/// whose law an independent simulator can apply unchanged (tests/python/test_mujoco_walk.py).
///   τ = τ_plan(t + T/2) + K_P (q_d(t) − q(t)) + K_D (q̇_d(t) − q̇(t))
/// - τ_plan is the torque the planned motion needs on the controller's model with the plan's
///   contacts: the computed-torque controller's (controller.hpp) evaluated on the plan itself,
///   where the tracking error is zero, so b = Ĥ q̈_d + Ĉ q̇_d + Ĝ at the planned state and
///   the double-support split is the one real feet can give (split_generalized_force). It is
///   taken at the middle of the control period, as the zero-order hold needs (simulate.hpp).
/// - The PD acts on the measured joints at the control instant, with constant diagonal gains
///   in joint units (ControlGains::pd_kp, pd_kd): no model, no knowledge of the contacts.

#include "biped7/control/control_config.hpp"
#include "biped7/control/controller.hpp"

namespace biped7 {

/// Feed-forward of the planned torques plus a diagonal joint PD.
class FeedforwardPdController {
 public:
  /// \param model the controller's (possibly wrong) model, used for the planned torques only
  FeedforwardPdController(const FloatingBaseParameters<double>& model, const ControlGains& gains)
      : plan_torques_(model, gains), gains_(gains) {}

  /// The torques at the measured (q, q̇) tracking `ref` (the plan at this instant), with the
  /// plan's torques taken at the planned state (q_plan, q̇_plan) of `ahead` (the plan half a
  /// period later) on the plan's contacts there.
  ControlStatus compute(const ContactState& planned, const Vector9<double>& q_plan, const Vector9<double>& qd_plan,
                        const JointReference<double>& ahead, const Vector9<double>& q, const Vector9<double>& qd,
                        const JointReference<double>& ref, Vector6<double>& tau) noexcept {
    const ControlStatus st = plan_torques_.compute(planned, q_plan, qd_plan, ahead, feedforward_);
    if (st != ControlStatus::ok) return st;
    for (int j = 0; j < 6; ++j) {
      const auto i = static_cast<std::size_t>(j);
      tau(j) = feedforward_(j) + gains_.pd_kp[i] * (ref.q(j) - q(3 + j)) + gains_.pd_kd[i] * (ref.qd(j) - qd(3 + j));
    }
    return ControlStatus::ok;
  }

  /// The planned torques of the last compute().
  const Vector6<double>& feedforward() const noexcept { return feedforward_; }
  /// The model's base parameters (constant).
  const BaseParameterVector<double>& theta() const noexcept { return plan_torques_.theta(); }

 private:
  ComputedTorqueController<double> plan_torques_;
  ControlGains gains_;
  Vector6<double> feedforward_ = Vector6<double>::Zero();
};

}  // namespace biped7
