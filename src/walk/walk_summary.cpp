/// \file walk_summary.cpp
/// The summary of a walk, sample by sample.
#include "biped7/walk/walk_summary.hpp"

#include <algorithm>
#include <cmath>

namespace biped7 {

void accumulate(WalkSummary& summary, const WalkSample<double>& sample) noexcept {
  const double t = sample.plan.time;
  ++summary.samples;
  if (sample.margin < summary.least_margin) {
    summary.least_margin = sample.margin;
    summary.least_margin_time = t;
    summary.least_margin_step = sample.plan.step;
    summary.least_margin_phase = sample.plan.phase;
  }
  if (sample.in_margin_window && sample.margin < summary.min_margin) {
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
  if (later.least_margin < summary.least_margin) {
    summary.least_margin = later.least_margin;
    summary.least_margin_time = later.least_margin_time;
    summary.least_margin_step = later.least_margin_step;
    summary.least_margin_phase = later.least_margin_phase;
  }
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
  summary.balanced = summary.least_margin >= -walk.params().zmp_tolerance;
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
