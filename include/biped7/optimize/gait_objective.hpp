#pragma once
/// \file gait_objective.hpp
/// The gait objectives of the hip optimization, passes over a whole walk that write no files: the peak or RMS knee torque over both legs, the actuator energy
/// ∫ Σ_j |τ_j q̇_j| dt, and the stability margin (Huang's choice, to be maximized: returned
/// negated so that every objective is minimized).

#include <cmath>

#include "biped7/walk/walk.hpp"
#include "biped7/walk/walk_summary.hpp"

namespace biped7 {

/// What the optimizer minimizes.
enum class GaitObjective {
  knee_peak,  ///< max |τ_knee| over both legs and the walk [N·m]
  knee_rms,   ///< RMS of both knees' torques over the walk [N·m]
  energy,     ///< ∫ Σ_j |τ_j q̇_j| dt over the walk, trapezoidal rule [J]
  margin,     ///< − (minimum stability margin) [m]
};

/// "knee-peak", "knee-rms", "energy" or "margin", as on the command line.
inline const char* to_string(GaitObjective objective) noexcept {
  switch (objective) {
    case GaitObjective::knee_peak: return "knee-peak";
    case GaitObjective::knee_rms: return "knee-rms";
    case GaitObjective::energy: return "energy";
    case GaitObjective::margin: return "margin";
  }
  return "knee-peak";
}

/// Every objective of one walk, and its summary.
struct GaitObjectives {
  double knee_peak = 0;   ///< [N·m]
  double knee_rms = 0;    ///< [N·m]
  double energy = 0;      ///< [J]
  double min_margin = 0;  ///< [m]
  WalkSummary summary;

  /// The value the optimizer minimizes for `objective`.
  double value(GaitObjective objective) const noexcept {
    switch (objective) {
      case GaitObjective::knee_peak: return knee_peak;
      case GaitObjective::knee_rms: return knee_rms;
      case GaitObjective::energy: return energy;
      case GaitObjective::margin: return -min_margin;
    }
    return knee_peak;
  }
};

/// The actuator energy ∫ Σ_j |τ_j q̇_j| dt of the samples added, in time order, by the
/// trapezoidal rule [J].
class ActuatorEnergy {
 public:
  void add(const WalkSample<double>& s) noexcept {
    double power = 0;
    for (Eigen::Index j = 0; j < 6; ++j) power += std::abs(s.tau(j) * s.joints.qd(j));
    if (!first_) joules_ += 0.5 * (power + last_power_) * (s.plan.time - last_time_);
    first_ = false;
    last_power_ = power;
    last_time_ = s.plan.time;
  }
  double joules() const noexcept { return joules_; }

 private:
  double joules_ = 0, last_time_ = 0, last_power_ = 0;
  bool first_ = true;
};

/// Walks the whole gait once (run_walk, no output) and returns every objective. Throws
/// InfeasibleError like run_walk.
inline GaitObjectives evaluate_objectives(const WalkEvaluator<double>& walk) {
  GaitObjectives o;
  ActuatorEnergy energy;
  o.summary = run_walk(walk, [&](const WalkSample<double>& s) { energy.add(s); });
  o.energy = energy.joules();
  o.knee_peak = o.summary.peak_knee_torque();
  o.knee_rms = o.summary.knee_rms();
  o.min_margin = o.summary.min_margin;
  return o;
}

}  // namespace biped7
