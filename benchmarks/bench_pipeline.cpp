// The per-sample pipeline end to end: one gait sample (trajectory, both legs' IK, link
// kinematics, contacts, ZMP two ways, H q̈ + C q̇ + G with the feet's kinematics, the ground
// reaction and the joint torques: WalkEvaluator<double>::evaluate), target < 1 µs; and one whole
// walking step, run_walk_samples over the T_c / sample_period samples of a steady step with a
// sink that does nothing (what the optimizer pays per step).
//
// And the optimizer's gait objective (BM_GaitObjective, gait_objective.hpp): one evaluation of
// every objective of the default gait, plan included, as the optimizer pays it per candidate.
#include <cmath>
#include <cstddef>
#include <vector>

#include <benchmark/benchmark.h>

#include "biped7/io/urdf_loader.hpp"
#include "biped7/optimize/gait_objective.hpp"
#include "biped7/walk/walk.hpp"

namespace {

using namespace biped7;

struct WalkFixture {
  Model model = load_model(BIPED7_BENCH_URDF);
  GaitParams params{};
  WalkEvaluator<double> walk = make_walk(model, params);
  SampleTimes times = walk.plan().sample_times();
};

const WalkFixture& walk_fixture() {
  static const WalkFixture f;
  return f;
}

// Every sample of the default walk (4 steps at 1 kHz, all phases), visited in turn.
void BM_GaitSampleEndToEnd(benchmark::State& state) {
  const WalkFixture& f = walk_fixture();
  WalkSample<double> s;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.walk.evaluate(f.times[i], s));
    benchmark::DoNotOptimize(s.tau);
    if (++i == f.times.size()) i = 0;
  }
}
BENCHMARK(BM_GaitSampleEndToEnd);

// Step 1 of the default walk (a steady step, [T_c, 2 T_c)): its samples through
// run_walk_samples with a no-op sink.
void BM_WalkStep(benchmark::State& state) {
  const WalkFixture& f = walk_fixture();
  const double tc = f.params.cycle_time;
  const auto per_step = static_cast<std::size_t>(std::llround(tc / f.params.sample_period));
  const auto begin = static_cast<std::size_t>(std::llround(tc / f.params.sample_period));
  for (auto _ : state) {
    const WalkSummary summary =
        run_walk_samples(f.walk, f.times, begin, begin + per_step, [](const WalkSample<double>&) {});
    benchmark::DoNotOptimize(summary.min_margin);
  }
  state.counters["samples"] = static_cast<double>(per_step);
  state.counters["per_sample"] = benchmark::Counter(
      static_cast<double>(per_step) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_WalkStep)->Unit(benchmark::kMicrosecond);

void BM_GaitObjective(benchmark::State& state) {
  const biped7::Model model = biped7::load_model(BIPED7_BENCH_URDF);
  const biped7::GaitParams params;  // Table 1: four steps on level ground, 3781 samples
  for (auto _ : state) {
    const biped7::WalkEvaluator<double> walk = biped7::make_walk(model, params);
    benchmark::DoNotOptimize(biped7::evaluate_objectives(walk).knee_peak);
  }
  state.counters["evaluations_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_GaitObjective)->Unit(benchmark::kMillisecond);

}  // namespace
