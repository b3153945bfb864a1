#pragma once
/// \file walk_summary.hpp
/// What a whole walk comes to: a pass over the evaluator (walk_evaluator.hpp) at the output
/// sample times that hands every sample to a sink (the CSV writer, an objective) and gathers
/// the summary the CLI prints: the least stability margin and where, the peak and RMS torque of
/// every joint, the peak friction ratio, the equation-of-motion residual and the heel strikes.

#include <array>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include "biped7/dynamics/impact.hpp"
#include "biped7/motion/sample_times.hpp"
#include "biped7/walk/feasibility.hpp"
#include "biped7/walk/walk_evaluator.hpp"

namespace biped7 {

/// What a whole walk comes to (the CLI prints it on standard error).
struct WalkSummary {
  int steps = 0;                 ///< number of steps
  double duration = 0;           ///< [s]
  std::size_t samples = 0;       ///< rows evaluated
  /// The stability margin (stability.hpp): the least zmp_margin over the single-support samples
  /// away from the hand-overs [m] ...
  double min_margin = 1e300;
  double min_margin_time = 0;    ///< ... at this time [s] ...
  int min_margin_step = 0;       ///< ... in this step ...
  Phase min_margin_phase = Phase::double_support;  ///< ... and phase
  /// The least zmp_margin over every sample, hand-overs and double support included [m] ...
  double least_margin = 1e300;
  double least_margin_time = 0;  ///< ... at this time [s] ...
  int least_margin_step = 0;     ///< ... in this step ...
  Phase least_margin_phase = Phase::double_support;  ///< ... and phase
  /// least_margin ≥ −zmp_tolerance (set by finish_summary): the ZMP never leaves the polygon.
  bool balanced = false;
  std::array<double, joint_count> peak_tau{};       ///< largest |τ| per joint [N·m]
  std::array<double, joint_count> peak_tau_time{};  ///< when [s]
  std::array<double, joint_count> rms_tau{};        ///< root mean square τ per joint over the samples [N·m]
  double peak_friction_ratio = 0;                   ///< largest |R_t| / R_n
  double max_eom_residual = 0;                      ///< largest |EOM residual| [N or N·m]
  std::vector<ImpactReport<double>> impacts;        ///< one per heel strike
  double impact_energy_lost = 0;                    ///< Σ energy lost [J]

  /// Peak |knee torque| over both legs [N·m] (joints 1 and 4 are the knees).
  double peak_knee_torque() const noexcept {
    return peak_tau[1] > peak_tau[4] ? peak_tau[1] : peak_tau[4];
  }
  /// RMS of both knees' torques over every sample [N·m], once finish_summary made rms_tau RMS.
  double knee_rms() const noexcept { return std::sqrt(0.5 * (rms_tau[1] * rms_tau[1] + rms_tau[4] * rms_tau[4])); }
};

/// Adds one sample to a summary (rms_tau holds sums of squares until finish_summary).
void accumulate(WalkSummary& summary, const WalkSample<double>& sample) noexcept;

/// Merges the summary of a later stretch of samples into `summary` (ties keep the earlier).
void merge(WalkSummary& summary, const WalkSummary& later) noexcept;

/// Completes a summary: the RMS torques, the walk's steps and duration, and its heel strikes.
void finish_summary(const WalkEvaluator<double>& walk, WalkSummary& summary);

/// Evaluates samples [begin, end) of the walk, calling `sink(const WalkSample<double>&)` for each
/// in time order, and returns their (unfinished) summary. Throws InfeasibleError on a sample that
/// cannot be evaluated.
template <class Sink>
WalkSummary run_walk_samples(const WalkEvaluator<double>& walk, const SampleTimes& times, std::size_t begin,
                             std::size_t end, Sink&& sink) {
  WalkSummary summary;
  WalkSample<double> sample;
  for (std::size_t i = begin; i < end; ++i) {
    const WalkFailure failure = walk.evaluate(times[i], sample);
    if (failure.failed()) throw_walk_failure(walk, failure);
    accumulate(summary, sample);
    sink(static_cast<const WalkSample<double>&>(sample));
  }
  return summary;
}

/// Evaluates the whole walk at its output times (every sample_period, and its end) and calls
/// `sink(const WalkSample<double>&)` for each, in time order; returns the summary. The
/// optimizer calls it with a sink that does nothing, the CLI streams the CSV (walk_csv.hpp).
/// Throws biped7::InfeasibleError naming the time and the leg if a sample cannot be evaluated.
template <class Sink>
WalkSummary run_walk(const WalkEvaluator<double>& walk, Sink&& sink) {
  const SampleTimes times = walk.plan().sample_times();
  WalkSummary summary = run_walk_samples(walk, times, 0, times.size(), std::forward<Sink>(sink));
  finish_summary(walk, summary);
  return summary;
}

}  // namespace biped7
