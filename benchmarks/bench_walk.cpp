// The walk end to end: `walk` of N steps at the default 1 kHz sampling with its CSV
// (written to /dev/null through the same streaming writer as the CLI), reported as the ratio of
// walking time to computing time, and the process's peak resident memory after each size, which
// stays flat as the walk grows because the CSV is streamed in fixed blocks.
#include <sys/resource.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "biped7/core/error.hpp"
#include "biped7/io/gait_config.hpp"
#include "biped7/io/gait_csv.hpp"
#include "biped7/io/urdf_loader.hpp"
#include "biped7/io/walk_csv.hpp"

namespace {

double peak_rss_mb() {
  struct rusage usage {};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

void BM_WalkWithCsv(benchmark::State& state) {
  const biped7::Model model = biped7::load_model(BIPED7_BENCH_URDF);
  biped7::GaitParams params;
  params.terrain = {biped7::TerrainSegment{biped7::TerrainType::level, static_cast<int>(state.range(0)), 0, 0, 0}};
  std::FILE* sink = std::fopen("/dev/null", "w");
  double walked = 0;
  for (auto _ : state) {
    try {
      const biped7::WalkEvaluator<double> walk = biped7::make_walk(model, params);  // the plan is part of the job
      const biped7::WalkSummary summary = biped7::write_walk_csv(walk, sink, false, 2);
      walked = summary.duration;
      benchmark::DoNotOptimize(summary.min_margin);
    } catch (const biped7::Error& e) {
      // A walk the CLI refuses (its status 4) is this benchmark's failure, not the run's end.
      state.SkipWithError(e.what());
      break;
    }
  }
  std::fclose(sink);
  state.counters["walked_s"] = walked;
  state.counters["x_real_time"] =
      benchmark::Counter(walked * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["peak_rss_MB"] = peak_rss_mb();
}
BENCHMARK(BM_WalkWithCsv)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond)->UseRealTime();

// One number of the gait CSV (gait_csv.hpp's append_number, ~40 % of `walk`'s CPU): a fixed,
// seeded mix like a walk's columns, mostly log-uniform magnitudes 1e-3 … 1e3 of both signs
// (the %.17g integer path), with some exact zeros and small integers (t, forces in the air).
// items_per_second is numbers per second; per_number its inverse, the cost of one number.
void BM_AppendNumber(benchmark::State& state) {
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> decade(-3.0, 3.0);
  std::uniform_int_distribution<int> kind(0, 15), small(0, 20);
  std::vector<double> values(4096);
  for (double& v : values) {
    const int k = kind(rng);
    if (k == 0) {
      v = 0;
    } else if (k == 1) {
      v = small(rng);
    } else {
      v = std::pow(10.0, decade(rng));
      if (k % 2 == 0) v = -v;
    }
  }
  std::vector<char> buffer(32 * values.size());
  for (auto _ : state) {
    char* at = buffer.data();
    for (double v : values) at = biped7::append_number(at, v);
    benchmark::DoNotOptimize(at);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(values.size()));
  // A rate of numbers per second, inverted: seconds per number (shown as e.g. "12.3ns").
  state.counters["per_number"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * static_cast<double>(values.size()),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_AppendNumber);

// Planning a walk as the CLI's trajectory does: make_walk (the plan, then its passes over the
// evaluator) and the feasibility pass; the counter is the profile fits' outer iterations.
void plan_walk(benchmark::State& state, const biped7::GaitParams& params) {
  const biped7::Model model = biped7::load_model(BIPED7_BENCH_URDF);
  int iterations = 0;
  for (auto _ : state) {
    const biped7::WalkEvaluator<double> walk = biped7::make_walk(model, params);
    biped7::require_feasible(walk);
    iterations = (walk.torso_balance() ? walk.torso_balance()->iterations : 0) +
                 (walk.hip_balance() ? walk.hip_balance()->iterations : 0);
    benchmark::DoNotOptimize(walk.plan().duration());
  }
  state.counters["solver_iterations"] = iterations;
}

// The fixed ZMP (walk/fixed_zmp.hpp): a fixed-ZMP scenario (the torso's auto detector; 6 steps,
// 6301 samples), and the moving-ZMP plan of the same gait beside it.
void fixed_zmp_plan(benchmark::State& state, const char* name, bool fixed) {
  biped7::GaitParams params = biped7::load_gait_config(std::string(BIPED7_BENCH_SCENARIOS) + "/" + name + ".yaml");
  if (!fixed) params.zmp_mode = biped7::ZmpMode::moving;
  plan_walk(state, params);
}
void BM_FixedZmpPlan_level(benchmark::State& s) { fixed_zmp_plan(s, "level-fixed-zmp", true); }
void BM_FixedZmpPlan_up10(benchmark::State& s) { fixed_zmp_plan(s, "slope-up-10-fixed-zmp", true); }
void BM_FixedZmpPlan_down8(benchmark::State& s) { fixed_zmp_plan(s, "slope-down-8-fixed-zmp", true); }
void BM_MovingZmpPlan_level(benchmark::State& s) { fixed_zmp_plan(s, "level-fixed-zmp", false); }
BENCHMARK(BM_FixedZmpPlan_level)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FixedZmpPlan_up10)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FixedZmpPlan_down8)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MovingZmpPlan_level)->Unit(benchmark::kMillisecond);

// The balanced hip (walk/hip_balance.hpp): the default walk, as `biped7-cli walk` with no
// configuration plans it (Table 1, four level steps, 4501 samples: make_walk fits the hip offset
// and checks it at every output sample). Target: under 100 ms.
void BM_BalancedHipPlan_default(benchmark::State& s) { plan_walk(s, biped7::GaitParams{}); }
BENCHMARK(BM_BalancedHipPlan_default)->Unit(benchmark::kMillisecond);

}  // namespace
