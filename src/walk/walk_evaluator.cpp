/// \file walk_evaluator.cpp
/// The double-precision walk, compiled once here rather than in every translation unit that
/// includes walk.hpp (its generated dynamics take most of a compile), and the summary helpers.
#include "biped7/walk/walk_evaluator.hpp"

#include <cmath>
#include <string>

namespace biped7 {

template class WalkEvaluator<double>;

void throw_walk_failure(const WalkEvaluator<double>& walk, WalkStatus status, double t,
                                            const WalkSample<double>& sample) {
  // An infeasible plan fails somewhere (out of reach, into the ground, or with motions so wild
  // that no ground reaction can hold them): the checked plan then names the parameter to blame.
  static_cast<void>(GaitPlan<double>(walk.model(), walk.params()));
  const std::string when = "t = " + format_value(t) + " s (step " + std::to_string(sample.plan.step) + ")";
  if (status == WalkStatus::ik_failed) {
    const LegIk<double>& leg = sample.joints.legs[0].status != IkStatus::ok ? sample.joints.legs[0] : sample.joints.legs[1];
    throw InfeasibleError("walk", when,
                          "the " + std::string(side_name(leg.side)) + " leg cannot reach at " + when +
                              ": hip to ankle " + format_value(leg.distance) + " m against a reach of " +
                              format_value(leg.reach) + " m (" + to_string(leg.status) + ")");
  }
  throw InfeasibleError("walk", when,
                        status == WalkStatus::no_contact          ? "no foot touches the ground at " + when
                        : status == WalkStatus::foot_below_ground ? "a foot would go into the ground at " + when
                                                                  : "the ground would have to pull the robot down at " +
                                                                        when + " (no ZMP exists)");
}

void accumulate(WalkSummary& summary, const WalkSample<double>& sample) noexcept {
  const double t = sample.plan.time;
  ++summary.samples;
  if (sample.margin < summary.min_margin) {
    summary.min_margin = sample.margin;
    summary.min_margin_time = t;
    summary.min_margin_step = sample.plan.step;
    summary.min_margin_phase = sample.plan.phase;
  }
  for (std::size_t j = 0; j < joint_count; ++j) {
    const double a = std::abs(sample.tau[static_cast<Eigen::Index>(j)]);
    summary.rms_tau[j] += a * a;
    if (a > summary.peak_tau[j]) {
      summary.peak_tau[j] = a;
      summary.peak_tau_time[j] = t;
    }
  }
  if (sample.friction_ratio > summary.peak_friction_ratio) summary.peak_friction_ratio = sample.friction_ratio;
  const double residual = sample.eom_residual.cwiseAbs().maxCoeff();
  if (residual > summary.max_eom_residual) summary.max_eom_residual = residual;
}

void merge(WalkSummary& summary, const WalkSummary& later) noexcept {
  summary.samples += later.samples;
  if (later.min_margin < summary.min_margin) {
    summary.min_margin = later.min_margin;
    summary.min_margin_time = later.min_margin_time;
    summary.min_margin_step = later.min_margin_step;
    summary.min_margin_phase = later.min_margin_phase;
  }
  for (std::size_t j = 0; j < joint_count; ++j) {
    summary.rms_tau[j] += later.rms_tau[j];
    if (later.peak_tau[j] > summary.peak_tau[j]) {
      summary.peak_tau[j] = later.peak_tau[j];
      summary.peak_tau_time[j] = later.peak_tau_time[j];
    }
  }
  summary.peak_friction_ratio = std::max(summary.peak_friction_ratio, later.peak_friction_ratio);
  summary.max_eom_residual = std::max(summary.max_eom_residual, later.max_eom_residual);
}

void finish_summary(const WalkEvaluator<double>& walk, WalkSummary& summary) {
  summary.steps = walk.plan().step_count();
  summary.duration = walk.plan().duration();
  for (double& r : summary.rms_tau) r = std::sqrt(r / static_cast<double>(summary.samples));
  for (int step = 1; step <= summary.steps; ++step) {
    ImpactReport<double> impact;
    if (walk.impact(step, impact)) {
      summary.impact_energy_lost += impact.energy_lost;
      summary.impacts.push_back(impact);
    }
  }
}

}  // namespace biped7
