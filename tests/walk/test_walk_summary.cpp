// Tests of walk_summary.hpp: accumulate, merge and finish_summary on four fabricated samples
// against the summary worked out by hand (the peak |τ| of every joint and when, ties to the
// earlier, the RMS, the least margin and where, the peak friction ratio and EOM residual); merge
// of two stretches against accumulating all in one; knee_rms and peak_knee_torque against their
// definitions; and run_walk against accumulating the samples its sink receives.
#include "biped7/walk/walk_summary.hpp"

#include <cmath>
#include <cstddef>
#include <vector>

#include <gtest/gtest.h>

#include "biped7/walk/walk.hpp"
#include "support/motion_fixtures.hpp"

namespace biped7 {
namespace {

using testing::table1_model;

WalkSample<double> fabricated(double t, int step, Phase phase, double margin, const Vector6<double>& tau,
                              double friction, double residual) {
  WalkSample<double> s;
  s.plan.time = t;
  s.plan.step = step;
  s.plan.phase = phase;
  s.margin = margin;
  s.in_margin_window = phase == Phase::single_support;  // as if away from the hand-overs
  s.tau = tau;
  s.friction_ratio = friction;
  s.eom_residual = Vector9<double>::Zero();
  s.eom_residual[3] = residual;
  s.eom_residual[7] = 0.5 * residual;
  return s;
}

Vector6<double> tau(double a, double b, double c, double d, double e, double f) {
  Vector6<double> v;
  v << a, b, c, d, e, f;
  return v;
}

// Two steps' worth of samples with ties: joint 0 peaks at 5 at 0.01 s and again at 0.02 s, joint
// 3 at 2 at 0.01 s and 0.02 s, joint 5 at 3 at 0.02 s and 0.03 s, the margin at -0.01 m at 0.01 s
// and 0.03 s.
std::vector<WalkSample<double>> samples() {
  return {fabricated(0.00, 0, Phase::double_support, 0.05, tau(1, -2, 3, 0.5, 4, -1), 0.1, 1e-9),
          fabricated(0.01, 0, Phase::single_support, -0.01, tau(-5, 1, 0, 2, -6, 1), 0.3, 2e-9),
          fabricated(0.02, 1, Phase::single_support, 0.02, tau(5, 7, -1, -2, 0, 3), 0.2, -4e-9),
          fabricated(0.03, 1, Phase::double_support, -0.01, tau(0, 0, 0, 0, 0, -3), 0.25, 0)};
}

WalkSummary accumulated(const std::vector<WalkSample<double>>& s, std::size_t begin, std::size_t end) {
  WalkSummary summary;
  for (std::size_t i = begin; i < end; ++i) accumulate(summary, s[i]);
  return summary;
}

void expect_same(const WalkSummary& a, const WalkSummary& b) {
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.duration, b.duration);
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_EQ(a.min_margin, b.min_margin);
  EXPECT_EQ(a.min_margin_time, b.min_margin_time);
  EXPECT_EQ(a.min_margin_step, b.min_margin_step);
  EXPECT_EQ(a.min_margin_phase, b.min_margin_phase);
  EXPECT_EQ(a.least_margin, b.least_margin);
  EXPECT_EQ(a.least_margin_time, b.least_margin_time);
  EXPECT_EQ(a.balanced, b.balanced);
  for (std::size_t j = 0; j < joint_count; ++j) {
    EXPECT_EQ(a.peak_tau[j], b.peak_tau[j]) << "joint " << j;
    EXPECT_EQ(a.peak_tau_time[j], b.peak_tau_time[j]) << "joint " << j;
    EXPECT_DOUBLE_EQ(a.rms_tau[j], b.rms_tau[j]) << "joint " << j;
  }
  EXPECT_EQ(a.peak_friction_ratio, b.peak_friction_ratio);
  EXPECT_EQ(a.max_eom_residual, b.max_eom_residual);
  ASSERT_EQ(a.impacts.size(), b.impacts.size());
  for (std::size_t k = 0; k < a.impacts.size(); ++k) {
    EXPECT_EQ(a.impacts[k].step, b.impacts[k].step);
    EXPECT_EQ(a.impacts[k].energy_lost, b.impacts[k].energy_lost);
  }
  EXPECT_EQ(a.impact_energy_lost, b.impact_energy_lost);
}

TEST(WalkSummary, AccumulateGathersPeaksSumsOfSquaresAndTheLeastMarginWorkedOutByHand) {
  const WalkSummary s = accumulated(samples(), 0, 4);
  EXPECT_EQ(s.samples, 4u);
  const double peak[6] = {5, 7, 3, 2, 6, 3};
  const double when[6] = {0.01, 0.02, 0.00, 0.01, 0.01, 0.02};  // ties: the earlier
  const double squares[6] = {51, 54, 10, 8.25, 52, 20};         // Σ τ² until finish_summary
  for (std::size_t j = 0; j < 6; ++j) {
    EXPECT_EQ(s.peak_tau[j], peak[j]) << "joint " << j;
    EXPECT_EQ(s.peak_tau_time[j], when[j]) << "joint " << j;
    EXPECT_DOUBLE_EQ(s.rms_tau[j], squares[j]) << "joint " << j;
  }
  EXPECT_EQ(s.min_margin, -0.01);
  EXPECT_EQ(s.min_margin_time, 0.01);  // the tie at 0.03 s keeps the earlier
  EXPECT_EQ(s.min_margin_step, 0);
  EXPECT_EQ(s.min_margin_phase, Phase::single_support);
  EXPECT_EQ(s.least_margin, -0.01);
  EXPECT_EQ(s.least_margin_time, 0.01);
  EXPECT_EQ(s.peak_friction_ratio, 0.3);
  EXPECT_EQ(s.max_eom_residual, 4e-9);  // |−4e-9|
}

// The stability margin counts only the samples in its window (single support away from the
// hand-overs); the least zmp_margin counts every sample.
TEST(WalkSummary, TheStabilityMarginLeavesOutSamplesOutsideItsWindow) {
  std::vector<WalkSample<double>> s = samples();
  s[3].margin = -0.03;       // double support: below every other
  s[2].in_margin_window = false;
  s[2].margin = -0.02;       // single support, but in a hand-over
  const WalkSummary summary = accumulated(s, 0, 4);
  EXPECT_EQ(summary.min_margin, -0.01);
  EXPECT_EQ(summary.min_margin_time, 0.01);
  EXPECT_EQ(summary.least_margin, -0.03);
  EXPECT_EQ(summary.least_margin_time, 0.03);
  EXPECT_EQ(summary.least_margin_phase, Phase::double_support);
}

TEST(WalkSummary, MergingTwoStretchesEqualsAccumulatingAllInOne) {
  const std::vector<WalkSample<double>> s = samples();
  const WalkSummary all = accumulated(s, 0, 4);
  for (std::size_t split = 0; split <= 4; ++split) {
    SCOPED_TRACE(split);
    WalkSummary merged = accumulated(s, 0, split);
    merge(merged, accumulated(s, split, 4));
    expect_same(merged, all);
  }
}

TEST(WalkSummary, FinishSummaryTakesTheRmsAndTheWalksStepsDurationAndHeelStrikes) {
  const WalkEvaluator<double> walk(table1_model(), testing::walk_on({testing::level(2)}));
  WalkSummary s = accumulated(samples(), 0, 4);
  finish_summary(walk, s);
  const double squares[6] = {51, 54, 10, 8.25, 52, 20};
  for (std::size_t j = 0; j < 6; ++j) EXPECT_DOUBLE_EQ(s.rms_tau[j], std::sqrt(squares[j] / 4)) << "joint " << j;
  EXPECT_EQ(s.samples, 4u);
  EXPECT_EQ(s.steps, 2);
  EXPECT_EQ(s.duration, walk.plan().duration());
  // One heel strike a step, each where that step begins, and their energy summed.
  ASSERT_EQ(s.impacts.size(), 2u);
  double lost = 0;
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(s.impacts[k].step, static_cast<int>(k) + 1);
    EXPECT_NEAR(s.impacts[k].time, walk.plan().breakpoints().step_begin(static_cast<int>(k) + 1), 1e-15);
    EXPECT_GT(s.impacts[k].energy_lost, 0);
    lost += s.impacts[k].energy_lost;
  }
  EXPECT_DOUBLE_EQ(s.impact_energy_lost, lost);
  // The knees (joints 1 and 4): the larger peak, and the RMS over both knees' samples together.
  EXPECT_EQ(s.peak_knee_torque(), 7);
  EXPECT_DOUBLE_EQ(s.knee_rms(), std::sqrt((54.0 + 52.0) / 8));
}

TEST(WalkSummary, PeakKneeTorqueIsTheLargerOfEitherKnee) {
  WalkSummary s;
  s.peak_tau = {30, 2, 40, 50, 9, 60};  // hips, ankles larger: only the knees count
  EXPECT_EQ(s.peak_knee_torque(), 9);
  s.peak_tau[1] = 11;
  EXPECT_EQ(s.peak_knee_torque(), 11);
  s.rms_tau = {100, 3, 100, 100, 4, 100};
  EXPECT_DOUBLE_EQ(s.knee_rms(), std::sqrt(12.5));
}

TEST(WalkSummary, RunWalksSummaryIsAccumulateOverTheSamplesItsSinkReceives) {
  GaitParams p = testing::walk_on({testing::level(2)});
  p.sample_period = 0.01;
  const WalkEvaluator<double> walk = make_walk(table1_model(), p);
  WalkSummary mine;
  std::vector<double> times;
  const WalkSummary summary = run_walk(walk, [&](const WalkSample<double>& s) {
    accumulate(mine, s);
    times.push_back(s.plan.time);
  });
  finish_summary(walk, mine);
  expect_same(summary, mine);
  // Every output instant, in order.
  std::vector<double> expected;
  for (double t : walk.plan().sample_times()) expected.push_back(t);
  EXPECT_EQ(times, expected);
  EXPECT_EQ(summary.samples, expected.size());
  // Stretches of the walk merged are the whole walk.
  const SampleTimes st = walk.plan().sample_times();
  const auto none = [](const WalkSample<double>&) {};
  WalkSummary parts = run_walk_samples(walk, st, 0, 100, none);
  merge(parts, run_walk_samples(walk, st, 100, st.size(), none));
  finish_summary(walk, parts);
  expect_same(parts, summary);
}

}  // namespace
}  // namespace biped7
