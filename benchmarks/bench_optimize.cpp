// The hip optimization (optimize.hpp): the default `biped7-cli optimize` on the level
// scenario (target < 2 s), the same with a feasible constraint, and the evaluations per second of
// the optimizer's inner call (evaluate_design) at the search sampling and the configured one.
#include <benchmark/benchmark.h>

#include <string>

#include "biped7/io/gait_config.hpp"
#include "biped7/optimize/optimize.hpp"
#include "biped7/io/urdf_loader.hpp"

namespace {

biped7::GaitParams level() { return biped7::load_gait_config(BIPED7_BENCH_SOURCE "/scenarios/level.yaml"); }

// `biped7-cli optimize --config scenarios/level.yaml`: knee-peak, min margin 0.02 m, the bundled
// URDF's joint limits. Infeasible on this robot (see README), so it runs its whole fallback: the
// constrained search, then the margin search that names the best margin.
void BM_OptimizeLevelDefault(benchmark::State& state) {
  const biped7::Model model = biped7::load_model(BIPED7_BENCH_URDF);
  const biped7::GaitParams start = level();
  int evaluations = 0;
  for (auto _ : state) {
    const biped7::OptimizeResult r = biped7::optimize_gait(model, start);
    evaluations = r.evaluations;
    benchmark::DoNotOptimize(r.best_margin);
  }
  state.counters["walks"] = evaluations;
}
BENCHMARK(BM_OptimizeLevelDefault)->Unit(benchmark::kMillisecond)->Iterations(3);

// `optimize --config scenarios/level.yaml --min-margin -0.2967 --no-joint-limits`: a feasible
// problem (margin no worse than Table 1's), the README's before/after.
void BM_OptimizeLevelFeasible(benchmark::State& state) {
  const biped7::Model model = biped7::load_model(BIPED7_BENCH_URDF);
  const biped7::GaitParams start = level();
  biped7::OptimizeSettings s;
  s.min_margin = -0.2967;
  s.joint_limits = false;
  int evaluations = 0;
  for (auto _ : state) {
    const biped7::OptimizeResult r = biped7::optimize_gait(model, start, s);
    evaluations = r.evaluations;
    benchmark::DoNotOptimize(r.after.knee_peak);
  }
  state.counters["walks"] = evaluations;
}
BENCHMARK(BM_OptimizeLevelFeasible)->Unit(benchmark::kMillisecond)->Iterations(3);

// `biped7-cli optimize --output opt.yaml` with no configuration: Table 1's level walk on the
// balanced hip, knee-peak, min margin 0.02 m, the default algorithm (auto: COBYLA from the start
// for a balanced hip). Target: under 5 s.
void BM_OptimizeBalancedDefault(benchmark::State& state) {
  const biped7::Model model = biped7::load_model(BIPED7_BENCH_URDF);
  const biped7::GaitParams start;
  int evaluations = 0;
  for (auto _ : state) {
    const biped7::OptimizeResult r = biped7::optimize_gait(model, start);
    evaluations = r.evaluations;
    benchmark::DoNotOptimize(r.after.knee_peak);
  }
  state.counters["walks"] = evaluations;
}
BENCHMARK(BM_OptimizeBalancedDefault)->Unit(benchmark::kMillisecond)->Iterations(1);

// One evaluation as the optimizer pays it (plan, every sample, objectives and constraints), on
// the 6-step level scenario, sampled every Arg microseconds (10000: the search; 1000: configured).
void BM_DesignEvaluation(benchmark::State& state) {
  const biped7::Model model = biped7::load_model(BIPED7_BENCH_URDF);
  biped7::GaitParams p = level();
  p.sample_period = static_cast<double>(state.range(0)) * 1e-6;
  for (auto _ : state) benchmark::DoNotOptimize(biped7::evaluate_design(model, p).objectives.knee_peak);
  state.counters["evaluations_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DesignEvaluation)->Arg(10000)->Arg(1000)->Unit(benchmark::kMillisecond);

}  // namespace
