#pragma once
/// \file simulation_result.hpp
/// What a closed-loop simulation (control/simulate.hpp) reports: the status of each control
/// step and its text, a row per control instant, a summary per step of the walk and the
/// result of the whole run; and how the rows add up to the step summaries.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "biped7/control/contact_plant.hpp"
#include "biped7/control/control_config.hpp"
#include "biped7/control/controller.hpp"
#include "biped7/model/contact_state.hpp"
#include "biped7/dynamics/dynamics.hpp"
#include "biped7/model/model.hpp"
#include "biped7/motion/gait_sample.hpp"

namespace biped7 {

/// Outcome of one control step of the simulation.
enum class SimulationStatus : int {
  ok = 0,
  done = 1,               ///< the walk is over: nothing was simulated
  ik_failed = 2,          ///< the plan's reference could not be computed
  controller_failed = 3,  ///< the controller could not hold the feet (ControlStatus)
  dynamics_failed = 4,    ///< singular mass matrix or constraints in the plant
  diverged = 5,           ///< the state left any sensible range (|q̇| > 1e3 or not finite)
};

/// What the status means, as run_simulation's failure message says it ("the simulation
/// diverged (joint velocities beyond 1000 rad/s)").
inline const char* to_string(SimulationStatus status) noexcept {
  switch (status) {
    case SimulationStatus::ok: return "ok";
    case SimulationStatus::done: return "done";
    case SimulationStatus::ik_failed: return "the plan's IK failed";
    case SimulationStatus::controller_failed: return "the controller could not hold the feet";
    case SimulationStatus::dynamics_failed: return "the plant's dynamics became singular";
    case SimulationStatus::diverged: return "the simulation diverged (joint velocities beyond 1000 rad/s)";
  }
  return "?";
}

/// One control instant of the simulation (the state at `time` and the controller's output).
struct SimulationRow {
  double time = 0;  ///< [s]
  int step = 0;
  Phase phase = Phase::double_support;
  Side support = Side::right;
  ContactState contacts{};
  Vector9<double> q = Vector9<double>::Zero();   ///< actual floating-base coordinates
  Vector9<double> qd = Vector9<double>::Zero();  ///< and velocities
  JointReference<double> ref{};                  ///< the plan's joint motion
  Vector6<double> tau = Vector6<double>::Zero(); ///< torques applied over the next period [N·m]
  BaseParameterVector<double> theta = BaseParameterVector<double>::Zero();  ///< θ̂ used for tau
  /// The plant's contact multipliers at this instant under tau (contact_constraints row order).
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1> lambda;
  std::array<double, 2> normal_force{};  ///< ground normal force on each foot [N] (0 in the air)
  std::array<double, 2> tangential_force{};  ///< and along the ground, forward [N]
  std::array<bool, 2> pulls{};           ///< that foot's normal force is negative
  std::array<bool, 2> cop_outside{};     ///< a flat foot's centre of pressure is off its sole
  double lyapunov = 0;     ///< ½ sᵀ H s + ½ θ̃ᵀ Γ⁻¹ θ̃ (adaptive; NaN for computed torque) [J]
  double work = 0;         ///< ∫ τᵀ q̇_j dt from t = 0 [J]
  double impact_loss = 0;  ///< kinetic energy lost in the impacts so far [J]
  double friction_loss = 0;  ///< energy dissipated by the contacts' friction so far (contact plant) [J]
  double max_error = 0;    ///< max_j |q_j − q_d,j| [rad]
};

/// The plan's changes of contact, as the contact plant's summary compares them: the front foot's
/// heel strike, its toe coming down (foot flat), the rear foot's heel lifting and its toe off.
enum class PlannedContact : int { heel_strike = 0, foot_flat = 1, heel_lift = 2, toe_off = 3 };
inline constexpr std::size_t planned_contact_count = 4;

/// "heel strike", "foot flat", "heel lift", "toe off".
inline const char* to_string(PlannedContact c) noexcept {
  switch (c) {
    case PlannedContact::heel_strike: return "heel strike";
    case PlannedContact::foot_flat: return "foot flat";
    case PlannedContact::heel_lift: return "heel lift";
    case PlannedContact::toe_off: return "toe off";
  }
  return "?";
}

/// What one step of the simulated walk comes to (the CLI prints one line per step).
struct StepSummary {
  int step = 0;
  double begin = 0, end = 0;    ///< [s]
  std::size_t samples = 0;      ///< control instants in the step
  double rms_error = 0;         ///< RMS of q − q_d over the step's instants and the six joints [rad]
  double peak_error = 0;        ///< max |q_j − q_d,j| [rad]
  double end_error = 0;         ///< max_j |q_j − q_d,j| at the step's last instant [rad]
  double end_velocity_error = 0;  ///< max_j |q̇_j − q̇_d,j| there [rad/s]
  double peak_velocity_error = 0; ///< max |q̇_j − q̇_d,j| over the step [rad/s]
  double parameter_error = 0;   ///< |θ̂ − θ| / |θ| at the step's end
  double peak_tau = 0;          ///< max |τ| [N·m] ...
  int peak_tau_joint = 0;       ///< ... of this joint (joint_names index)
  bool struck = false;          ///< a heel strike began the step
  Side striking = Side::left;
  double heel_speed = 0;        ///< striking heel's speed before the strike [m/s]
  double heel_gap = 0;          ///< its height above the ground at the strike [m]
  double strike_energy_lost = 0;  ///< [J]
  bool strike_pulls = false;    ///< the strike's impulse would pull the heel down
  double flat_energy_lost = 0;  ///< lost when the front foot came down flat [J]
  int pull_samples = 0;         ///< instants with a contact pulling on the ground
  int cop_outside_samples = 0;  ///< instants with a flat foot's centre of pressure off its sole
  double max_constraint_drift = 0;  ///< largest drift of a held contact from where it was held, at the ends of the step's phases [m, rad]
  // The contact plant's (NaN / 0 for the held plant):
  /// When the plan's contact changes of the step happened, less their planned instant [s]
  /// (PlannedContact order; NaN: not planned in this step, or missed).
  std::array<double, planned_contact_count> contact_offset{
      {std::nan(""), std::nan(""), std::nan(""), std::nan("")}};
  int missed_contacts = 0;     ///< planned contact changes that did not happen
  int unplanned_contacts = 0;  ///< contacts made or lost that the plan does not have
  double slip_distance = 0;    ///< how far the feet slid [m]
  double least_normal_force = std::numeric_limits<double>::infinity();  ///< least normal force on a foot on the ground [N]
  bool fell = false;           ///< the robot fell in this step
};

/// The whole run.
struct SimulationResult {
  ControllerKind controller = ControllerKind::adaptive;
  std::vector<StepSummary> steps;    ///< steps 0 … N (N: the final double support)
  BaseParameterVector<double> theta_true = BaseParameterVector<double>::Zero();
  BaseParameterVector<double> theta_initial = BaseParameterVector<double>::Zero();
  BaseParameterVector<double> theta_final = BaseParameterVector<double>::Zero();
  std::size_t samples = 0;           ///< rows
  double duration = 0;               ///< [s]
  double impact_energy_lost = 0;     ///< [J]
  double work = 0;                   ///< ∫ τᵀ q̇_j dt [J]
  double friction_energy_lost = 0;   ///< dissipated by sliding feet (contact plant) [J]
  PlantKind plant = PlantKind::held;
  FallCause fall = FallCause::none;  ///< why the robot fell (contact plant), or none
  double fall_time = 0;              ///< [s]
  int fall_step = 0;
};

namespace detail {

// Adds one row to its step's summary; rms_error holds the sum of squares until
// finish_step_summary. The impact and drift fields are the plant's (control/plant.hpp).
inline void add_to_step_summary(const SimulationRow& row, const BaseParameterVector<double>& theta_true,
                                StepSummary& s) noexcept {
  const Vector6<double> e = row.q.tail<6>() - row.ref.q;
  const Vector6<double> ed = row.qd.tail<6>() - row.ref.qd;
  ++s.samples;
  s.rms_error += e.squaredNorm();  // a sum until the step ends
  s.peak_error = std::max(s.peak_error, e.cwiseAbs().maxCoeff());
  s.end_error = e.cwiseAbs().maxCoeff();
  s.end_velocity_error = ed.cwiseAbs().maxCoeff();
  s.peak_velocity_error = std::max(s.peak_velocity_error, s.end_velocity_error);
  s.parameter_error = (row.theta - theta_true).norm() / theta_true.norm();
  for (Eigen::Index j = 0; j < 6; ++j)
    if (std::abs(row.tau(j)) > s.peak_tau) {
      s.peak_tau = std::abs(row.tau(j));
      s.peak_tau_joint = static_cast<int>(j);
    }
  if (row.pulls[0] || row.pulls[1]) ++s.pull_samples;
  if (row.cop_outside[0] || row.cop_outside[1]) ++s.cop_outside_samples;
}

// The sum of squares turned into the RMS over the step's instants and the six joints.
inline void finish_step_summary(StepSummary& s) noexcept {
  if (s.samples > 0) s.rms_error = std::sqrt(s.rms_error / (6.0 * static_cast<double>(s.samples)));
}

}  // namespace detail

}  // namespace biped7
