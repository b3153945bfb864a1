// The walk end to end (issue 5): `walk` of N steps at the default 1 kHz sampling with its CSV
// (written to /dev/null through the same streaming writer as the CLI), reported as the ratio of
// walking time to computing time, and the process's peak resident memory after each size, which
// stays flat as the walk grows because the CSV is streamed in fixed blocks.
#include <sys/resource.h>

#include <cstdio>

#include <benchmark/benchmark.h>

#include "biped7/urdf_loader.hpp"
#include "biped7/walk_csv.hpp"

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
    const biped7::WalkEvaluator<double> walk(model, params);  // the plan is part of the job
    const biped7::WalkSummary summary = biped7::write_walk_csv(walk, sink, false, 2);
    walked = summary.duration;
    benchmark::DoNotOptimize(summary.min_margin);
  }
  std::fclose(sink);
  state.counters["walked_s"] = walked;
  state.counters["x_real_time"] =
      benchmark::Counter(walked * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["peak_rss_MB"] = peak_rss_mb();
}
BENCHMARK(BM_WalkWithCsv)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
