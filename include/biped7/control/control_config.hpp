#pragma once
/// \file control_config.hpp
/// The options of a closed-loop simulation (simulate.hpp): which controller, its gains, its rate,
/// the integrator's substeps, the model error put in on purpose, and their validation. The
/// `control:` section of the gait YAML that sets them is read by io/gait_config.hpp (the same
/// strict parser as the gait). Plain data: no Eigen, so that the YAML code does not compile the
/// dynamics.
///
/// ```yaml
/// control:
///   controller: adaptive    # or computed-torque, or feedforward-pd
///   plant: contact          # unilateral feet with friction (contact_plant.hpp), or held: the
///                           # feet held on the plan's schedule (plant.hpp)
///   friction: 1.0           # Coulomb friction coefficient of the contact plant
///   fall_pitch: 1.0         # [rad] torso pitch from upright taken as a fall
///   control_period: 0.001   # [s] (1 kHz)
///   substeps: 1             # RK4 steps per control period
///   kp: 400                 # computed torque K_p [1/s^2]
///   kv: 40                  # computed torque K_v [1/s]
///   lambda: 20              # Slotine-Li Λ [1/s]
///   kd: 100                 # Slotine-Li damping K_D = kd Ĥ₀(q) [1/s]
///   gamma: 1                # adaptation gain γ [1/J]
///   pd_kp: [2000, 2000, 2000, 2000, 2000, 2000]  # feed-forward + PD K_P per joint [N·m/rad] (or one number)
///   pd_kd: [100, 50, 10, 100, 50, 10]            # feed-forward + PD K_D per joint [N·m·s/rad]
///   projection: true        # keep θ̂ within physical bounds
///   mass_error: 0.3         # every link, or per link: {torso: 0.3, left_thigh: -0.1, ...}
///   initial_error: {q: [0.02, 0, 0, 0, 0, 0], qd: [0, 0, 0, 0, 0, 0]}  # [rad], [rad/s]
/// ```

#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "biped7/core/error.hpp"
#include "biped7/model/model.hpp"

namespace biped7 {

/// The three controllers: Slotine–Li adaptive control (adaptive_control.hpp), computed torque
/// (controller.hpp), and the plan's torques with a joint PD (feedforward_pd.hpp).
enum class ControllerKind : int { adaptive = 0, computed_torque = 1, feedforward_pd = 2 };

/// "adaptive", "computed-torque" or "feedforward-pd", as on the command line and in the YAML.
inline const char* to_string(ControllerKind kind) noexcept {
  switch (kind) {
    case ControllerKind::adaptive: return "adaptive";
    case ControllerKind::computed_torque: return "computed-torque";
    case ControllerKind::feedforward_pd: return "feedforward-pd";
  }
  return "?";
}

/// The plant the controller acts on: the feet held on the plan's schedule (plant.hpp), or
/// unilateral feet with friction that touch, tip, slide and lift as the forces say
/// (contact_plant.hpp).
enum class PlantKind : int { contact = 0, held = 1 };

/// "contact" or "held", as in the YAML.
inline const char* to_string(PlantKind kind) noexcept { return kind == PlantKind::contact ? "contact" : "held"; }

/// Gains of both controllers (controller.hpp, adaptive_control.hpp).
struct ControlGains {
  // Computed torque (acceleration units: the model normalizes the inertia).
  double kp = 400;  ///< K_p [1/s²]
  double kv = 40;   ///< K_v [1/s]
  // Slotine–Li.
  double lambda = 20;  ///< Λ [1/s]: q̇_r = q̇_d − Λ (q − q_d)
  /// κ [1/s] of the damping K_D = κ Ĥ₀(q) (adaptive_control.hpp): every admissible mode of s
  /// decays at about κ, whatever the phase.
  double kd = 100;
  /// Adaptation gain γ [1/J]: Γ = γ diag(θ̂₀,k² + (0.01 σ_k)²), θ̂₀ the initial estimate and σ_k
  /// a scale of parameter k (the total mass, times a thigh length per first moment, times its
  /// square per inertia), so that γ is the relative rate at which parameter k moves per joule of
  /// work its term does against s.
  double gamma = 1;
  // Feed-forward + PD: τ = τ_plan + K_P (q_d − q) + K_D (q̇_d − q̇), joint_names order. Joint
  // gains, not acceleration ones. K_P must exceed the gravity's toppling stiffness about the
  // stance ankle (m g l, about 600 N·m/rad for the bundled robot), or the PD cannot hold the
  // posture once the plant departs from the plan; K_D must stay small at the ankle, where a
  // swinging foot's inertia is small (K_D T / I_foot < 2 at the control period T).
  std::array<double, joint_count> pd_kp{2000, 2000, 2000, 2000, 2000, 2000};  ///< K_P [N·m/rad]
  std::array<double, joint_count> pd_kd{100, 50, 10, 100, 50, 10};            ///< K_D [N·m·s/rad]
  /// The ground's friction coefficient that the controllers' torque split keeps the feet's
  /// forces within (controller.hpp; the simulation sets it to SimulationOptions::friction).
  double friction = 1.0;
  /// Keep θ̂ within physical bounds (total mass and the lumped pitch inertias non-negative) by
  /// projection after each update.
  bool projection = true;
};

/// A state error added at an instant: at t = 0 an initial-state error, later a push.
struct StateError {
  double time = 0;                      ///< [s], applied at the first control instant ≥ time
  std::array<double, joint_count> q{};  ///< joint angle error [rad], joint_names order
  std::array<double, joint_count> qd{}; ///< joint velocity error [rad/s]
};

/// Everything that defines a simulation besides the robot and the gait.
struct SimulationOptions {
  ControllerKind controller = ControllerKind::adaptive;
  PlantKind plant = PlantKind::contact;
  double friction = 1.0;    ///< Coulomb friction coefficient μ of the contact plant
  double fall_pitch = 1.0;  ///< [rad] the contact plant's robot has fallen when |torso pitch| exceeds it
  ControlGains gains{};
  double control_period = 0.001;  ///< controller period [s] (1 kHz)
  int substeps = 1;               ///< RK4 steps per control period (integrator rate = substeps / period)
  /// Relative error of each link's mass and pitch inertia in the controller's model, link_names
  /// order (0.3: 30 % too heavy). Must be > −1.
  std::array<double, link_count> mass_error{};
  std::vector<StateError> state_errors;  ///< errors added to the state during the run
};

/// Sets every link's mass error to `error` (the command line's --mass-error, which overrides the
/// YAML's control.mass_error). Throws biped7::Error naming --mass-error unless error > −1.
inline void set_mass_error(SimulationOptions& o, double error) {
  if (!(error > -1) || !std::isfinite(error))
    throw Error("--mass-error", format_value(error),
                "--mass-error = " + format_value(error) +
                    " must be a finite number greater than -1 (the model's masses are (1 + error) times the true "
                    "ones)");
  o.mass_error.fill(error);
}

/// The controller of a command-line name, adaptive, computed-torque or feedforward-pd (--controller).
inline ControllerKind parse_controller(const std::string& name) {
  if (name == "adaptive") return ControllerKind::adaptive;
  if (name == "computed-torque") return ControllerKind::computed_torque;
  if (name == "feedforward-pd") return ControllerKind::feedforward_pd;
  throw Error("--controller", name,
              "--controller = '" + name + "': valid controllers are adaptive, computed-torque and feedforward-pd");
}

/// Throws biped7::Error naming the option, its value and the valid range.
inline void validate(const SimulationOptions& o) {
  const auto positive = [](const char* key, double v, const char* unit) {
    if (!(v > 0) || !std::isfinite(v))
      throw Error(key, format_value(v), std::string(key) + " = " + format_value(v) + unit + " must be positive");
  };
  const auto non_negative = [](const std::string& key, double v, const char* unit) {
    if (!(v >= 0) || !std::isfinite(v))
      throw Error(key, format_value(v), key + " = " + format_value(v) + unit + " must be zero or positive");
  };
  positive("control_period", o.control_period, " s");
  if (o.control_period > 0.1)
    throw Error("control_period", format_value(o.control_period),
                "control_period = " + format_value(o.control_period) + " s must be at most 0.1 s");
  if (o.substeps < 1 || o.substeps > 1000)
    throw Error("substeps", std::to_string(o.substeps),
                "substeps = " + std::to_string(o.substeps) + " must be a whole number from 1 to 1000");
  non_negative("friction", o.friction, "");
  positive("fall_pitch", o.fall_pitch, " rad");
  if (o.fall_pitch > 1.5707963267948966)
    throw Error("fall_pitch", format_value(o.fall_pitch),
                "fall_pitch = " + format_value(o.fall_pitch) + " rad must be at most pi/2 (1.5708 rad)");
  const ControlGains& g = o.gains;
  non_negative("kp", g.kp, " 1/s^2");
  non_negative("kv", g.kv, " 1/s");
  non_negative("lambda", g.lambda, " 1/s");
  non_negative("kd", g.kd, " 1/s");
  non_negative("gamma", g.gamma, " 1/J");
  for (std::size_t j = 0; j < joint_count; ++j) {
    non_negative(std::string("pd_kp.") + joint_names[j], g.pd_kp[j], " N*m/rad");
    non_negative(std::string("pd_kd.") + joint_names[j], g.pd_kd[j], " N*m*s/rad");
  }
  for (std::size_t i = 0; i < link_count; ++i)
    if (!(o.mass_error[i] > -1) || !std::isfinite(o.mass_error[i])) {
      const std::string key = std::string("mass_error.") + link_names[i];
      throw Error(key, format_value(o.mass_error[i]),
                  key + " = " + format_value(o.mass_error[i]) +
                      " must be greater than -1 (the model's mass is (1 + error) times the true one)");
    }
  for (const StateError& e : o.state_errors) {
    if (!(e.time >= 0) || !std::isfinite(e.time))
      throw Error("initial_error.time", format_value(e.time),
                  "state error time = " + format_value(e.time) + " s must be zero or positive");
    for (std::size_t j = 0; j < joint_count; ++j) {
      const std::string key = std::string("initial_error.q.") + joint_names[j];
      if (!std::isfinite(e.q[j]) || std::abs(e.q[j]) > 0.5)
        throw Error(key, format_value(e.q[j]),
                    key + " = " + format_value(e.q[j]) + " rad must be finite and at most 0.5 rad in size");
      const std::string keyd = std::string("initial_error.qd.") + joint_names[j];
      if (!std::isfinite(e.qd[j]) || std::abs(e.qd[j]) > 10)
        throw Error(keyd, format_value(e.qd[j]),
                    keyd + " = " + format_value(e.qd[j]) + " rad/s must be finite and at most 10 rad/s in size");
    }
  }
}

}  // namespace biped7
