/// \file design_evaluation.cpp
/// One configuration as the optimizer sees it (optimize.hpp): evaluate_design walks it once and
/// measures every objective and constraint; design_gradient differentiates them by walking it
/// again on Eigen's AutoDiffScalar.
#include "biped7/optimize/optimize.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "biped7/core/error.hpp"
#include "biped7/walk/walk.hpp"

namespace biped7 {

namespace {

// Both legs' reach is known at every sample, evaluated or not (solve_ik fills both legs): the
// largest deficit so far, and where.
void track_reach(DesignEvaluation& d, const WalkSample<double>& s, double t) {
  for (const LegIk<double>& leg : s.joints.legs) {
    const double deficit = leg.status == IkStatus::too_close ? leg.reach - leg.distance : leg.distance - leg.reach;
    if (deficit > d.reach_deficit) {
      d.reach_deficit = deficit;
      d.reach_time = t;
      d.reach_leg = static_cast<std::size_t>(leg.side);
    }
  }
}

// The largest excess over the URDF's angle, velocity and effort limits so far, and where.
void track_joint_limits(DesignEvaluation& d, const Model& model, const WalkSample<double>& s, double t) {
  for (std::size_t side = 0; side < 2; ++side)
    for (std::size_t j = 0; j < 3; ++j) {
      const JointLimits& lim = model.legs[side].limits[j];
      const auto k = static_cast<Eigen::Index>(3 * side + j);
      const double q = s.joints.q(k);
      const double excess = std::max(q - lim.upper, lim.lower - q);
      if (excess > d.joint_excess) {
        d.joint_excess = excess;
        d.joint_excess_joint = 3 * side + j;
        d.joint_time = t;
      }
      const double velocity = std::abs(s.joints.qd(k)) / lim.velocity - 1;
      if (velocity > d.velocity_excess) {
        d.velocity_excess = velocity;
        d.velocity_time = t;
        d.velocity_joint = 3 * side + j;
      }
      const double effort = std::abs(s.tau(k)) / lim.effort - 1;
      if (effort > d.effort_excess) {
        d.effort_excess = effort;
        d.effort_time = t;
        d.effort_joint = 3 * side + j;
      }
    }
}

// The objectives from the accumulated summary and energy, once every sample is in.
void finish_objectives(DesignEvaluation& d, const WalkEvaluator<double>& walk, const ActuatorEnergy& energy) {
  WalkSummary& summary = d.objectives.summary;
  if (summary.samples > 0) {
    for (double& r : summary.rms_tau) r = std::sqrt(r / static_cast<double>(summary.samples));
  } else {
    summary.min_margin = -1;  // nothing evaluated: no margin to speak of
  }
  summary.steps = walk.plan().step_count();
  summary.duration = walk.plan().duration();
  d.objectives.energy = energy.joules();
  d.objectives.knee_peak = summary.peak_knee_torque();
  d.objectives.knee_rms = summary.knee_rms();
  d.objectives.min_margin = summary.min_margin;
  d.valid = d.failed_samples == 0 && summary.samples > 0;
  if (d.valid) d.failure.clear();
}

}  // namespace

DesignEvaluation evaluate_design(const Model& model, const GaitParams& params) {
  DesignEvaluation d;
  // validate() and the plan (splines through the breakpoints) can refuse the parameters.
  std::optional<WalkEvaluator<double>> built;
  try {
    validate(params);
    // A balanced hip that does not hold its region is measured (its margin), not refused.
    built.emplace(make_walk(model, params, HipDesign<double>::of(params), HipHold::measure));
  } catch (const Error& e) {
    d.failure = e.what();
    return d;
  }
  const WalkEvaluator<double>& walk = *built;
  WalkSample<double> s;
  ActuatorEnergy energy;
  d.reach_deficit = -1e300;
  d.joint_excess = d.velocity_excess = d.effort_excess = -1e300;
  for (const double t : walk.plan().sample_times()) {
    const WalkFailure failure = walk.evaluate(t, s);
    track_reach(d, s, t);
    if (failure.failed()) {
      ++d.failed_samples;
      if (d.failure.empty()) d.failure = "a sample at t = " + format_value(t) + " s could not be evaluated";
      continue;
    }
    accumulate(d.objectives.summary, s);
    energy.add(s);
    track_joint_limits(d, model, s, t);
  }
  finish_objectives(d, walk, energy);
  return d;
}

namespace {

using Ad = Eigen::AutoDiffScalar<Eigen::Matrix<double, static_cast<int>(design_variable_count), 1>>;
using AdVector = Eigen::Matrix<double, static_cast<int>(design_variable_count), 1>;

DesignGradient::Vector derivatives(const Ad& x) {
  DesignGradient::Vector v{};
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = x.derivatives()(static_cast<Eigen::Index>(i));
  return v;
}

double sign(double x) noexcept { return x > 0 ? 1.0 : (x < 0 ? -1.0 : 0.0); }

// The walk of `params` with the five design variables seeded: it carries
// d/d(x_ed, x_sd, H_min, H_max, pitch).
WalkEvaluator<Ad> seeded_walk(const Model& model, const GaitParams& params) {
  HipDesign<Ad> design;
  Ad* seeded[design_variable_count] = {&design.x_ed, &design.x_sd, &design.hip_height_min, &design.hip_height_max,
                                       &design.torso_pitch};
  for (std::size_t i = 0; i < design_variable_count; ++i)
    *seeded[i] = Ad(get(params, static_cast<DesignVariable>(i)), static_cast<int>(design_variable_count),
                    static_cast<int>(i));
  return make_walk(model, params, design, HipHold::measure);
}

// Evaluates the sample at t into s; false if it fails.
bool sample_at(const WalkEvaluator<Ad>& walk, double t, WalkSample<Ad>& s) { return !walk.evaluate(Ad(t), s).failed(); }

// The derivative of joint j's limit excess at t: kind 0 the angle, 1 the velocity, 2 the effort.
DesignGradient::Vector limit_gradient(const Model& model, const WalkEvaluator<Ad>& walk, WalkSample<Ad>& s, double t,
                                      std::size_t j, int kind) {
  DesignGradient::Vector v{};
  if (!sample_at(walk, t, s)) return v;
  const auto k = static_cast<Eigen::Index>(j);
  const JointLimits& lim = model.legs[j / 3].limits[j % 3];
  if (kind == 0) {
    const double q = s.joints.q(k).value();
    v = derivatives(s.joints.q(k));
    if (lim.lower - q > q - lim.upper)
      for (double& x : v) x = -x;
  } else {
    const Ad& x = kind == 1 ? s.joints.qd(k) : s.tau(k);
    v = derivatives(x);
    const double scale = sign(x.value()) / (kind == 1 ? lim.velocity : lim.effort);
    for (double& e : v) e *= scale;
  }
  return v;
}

// The peaks and minima, each differentiated at the sample where `at` found it.
void extremum_gradients(const Model& model, const WalkEvaluator<Ad>& walk, WalkSample<Ad>& s,
                        const DesignEvaluation& at, DesignGradient& g) {
  const WalkSummary& summary = at.objectives.summary;
  // Peak knee: the knee (1 left, 4 right) and the sample where the summary found it.
  const Eigen::Index knee = summary.peak_tau[1] >= summary.peak_tau[4] ? 1 : 4;
  if (sample_at(walk, summary.peak_tau_time[static_cast<std::size_t>(knee)], s)) {
    g.knee_peak = derivatives(s.tau(knee));
    for (double& v : g.knee_peak) v *= sign(s.tau(knee).value());
  }
  if (sample_at(walk, summary.min_margin_time, s)) g.min_margin = derivatives(s.margin);
  if (sample_at(walk, at.reach_time, s)) {
    const LegIk<Ad>& leg = s.joints.legs[at.reach_leg];
    g.reach_deficit = derivatives(leg.status == IkStatus::too_close ? Ad(-leg.distance) : leg.distance);
  }
  g.joint_excess = limit_gradient(model, walk, s, at.joint_time, at.joint_excess_joint, 0);
  g.velocity_excess = limit_gradient(model, walk, s, at.velocity_time, at.velocity_joint, 1);
  g.effort_excess = limit_gradient(model, walk, s, at.effort_time, at.effort_joint, 2);
}

// knee_rms = sqrt((Σ τ_lk² + Σ τ_rk²) / 2N) and energy = trapezoidal ∫ Σ |τ q̇| dt, term by term
// over every sample.
void sum_gradients(const WalkEvaluator<Ad>& walk, WalkSample<Ad>& s, const DesignEvaluation& at, DesignGradient& g) {
  const SampleTimes times = walk.plan().sample_times();
  AdVector squares = AdVector::Zero();
  AdVector energy = AdVector::Zero(), last = energy;
  double last_time = 0;
  for (std::size_t i = 0; i < times.size(); ++i) {
    const double t = times[i];
    if (!sample_at(walk, t, s)) continue;
    squares += s.tau(1).value() * s.tau(1).derivatives() + s.tau(4).value() * s.tau(4).derivatives();
    AdVector power = AdVector::Zero();
    for (Eigen::Index j = 0; j < 6; ++j) {
      const Ad p = s.tau(j) * s.joints.qd(j);
      power += sign(p.value()) * p.derivatives();
    }
    if (i > 0) energy += 0.5 * (power + last) * (t - last_time);
    last = power;
    last_time = t;
  }
  const double n = static_cast<double>(at.objectives.summary.samples);
  if (at.objectives.knee_rms > 0) {
    const AdVector rms = squares / (2 * n * at.objectives.knee_rms);
    for (std::size_t i = 0; i < design_variable_count; ++i) g.knee_rms[i] = rms(static_cast<Eigen::Index>(i));
  }
  for (std::size_t i = 0; i < design_variable_count; ++i) g.energy[i] = energy(static_cast<Eigen::Index>(i));
}

}  // namespace

DesignGradient design_gradient(const Model& model, const GaitParams& params, const DesignEvaluation& at, bool sums) {
  DesignGradient g;
  g.valid = at.valid;
  if (!at.valid) return g;
  const WalkEvaluator<Ad> walk = seeded_walk(model, params);
  WalkSample<Ad> s;  // one sample, re-evaluated at each instant below
  extremum_gradients(model, walk, s, at, g);
  if (sums) sum_gradients(walk, s, at, g);
  return g;
}

}  // namespace biped7
