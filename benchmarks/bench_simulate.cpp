// The closed-loop simulation: 10 steps of the Table 1 walk at 1 kHz control with RK4
// (one integration step per control period), under each controller with a 30 % mass error on
// the held plant (on real feet that error loses the robot in step 0), plan and setup included,
// rows discarded (the CSV is the CLI's business); reported as the ratio of
// simulated to computing time (target: at least 200× real time).
#include <memory>

#include <benchmark/benchmark.h>

#include "biped7/control/simulate.hpp"
#include "biped7/io/urdf_loader.hpp"

namespace {

void BM_Simulate10Steps(benchmark::State& state) {
  const biped7::Model model = biped7::load_model(BIPED7_BENCH_URDF);
  biped7::GaitParams gait;
  gait.terrain[0].steps = 10;
  biped7::SimulationOptions options;
  options.plant = biped7::PlantKind::held;
  options.controller = state.range(0) == 0 ? biped7::ControllerKind::adaptive : biped7::ControllerKind::computed_torque;
  options.mass_error.fill(0.3);
  double simulated = 0;
  for (auto _ : state) {
    const biped7::SimulationResult r = biped7::run_simulation(model, gait, options, [](const biped7::SimulationRow& row) {
      benchmark::DoNotOptimize(row.tau.data());
    });
    simulated = r.duration;
    benchmark::DoNotOptimize(r.steps.back().rms_error);
  }
  state.SetLabel(biped7::to_string(options.controller));
  state.counters["simulated_s"] = simulated;
  state.counters["x_real_time"] =
      benchmark::Counter(simulated * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Simulate10Steps)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// The two plants on the balanced gait (the default walk, 10 steps at 1 kHz, RK4), the adaptive
// controller with the exact model (on the contact plant a 30 % mass error loses the robot in its
// first step, docs/reproduction.md): the stepping alone, the plan set up outside the timing
// (target: the contact plant at least 100× real time). Arg 0: held, 1: contact. A run that stops
// or falls is reported as an error, not timed.
void BM_Simulate10StepsPlant(benchmark::State& state) {
  const biped7::Model model = biped7::load_model(BIPED7_BENCH_URDF);
  biped7::GaitParams gait;
  gait.terrain[0].steps = 10;
  biped7::SimulationOptions options;
  options.controller = biped7::ControllerKind::adaptive;
  options.plant = state.range(0) == 0 ? biped7::PlantKind::held : biped7::PlantKind::contact;
  double simulated = 0;
  biped7::SimulationRow row;
  for (auto _ : state) {
    state.PauseTiming();
    auto sim = std::make_unique<biped7::Simulation>(model, gait, options);
    state.ResumeTiming();
    bool stopped = false;
    while (!sim->done() && !stopped) stopped = sim->step(row) != biped7::SimulationStatus::ok;
    state.PauseTiming();
    if (stopped || sim->result().fall != biped7::FallCause::none) {
      state.SkipWithError(stopped ? "simulation stopped" : "the robot fell");
      break;  // the library's rule: no further timing calls after an error
    }
    simulated = row.time;
    sim.reset();
    state.ResumeTiming();
  }
  state.SetLabel(biped7::to_string(options.plant));
  state.counters["simulated_s"] = simulated;
  state.counters["x_real_time"] =
      benchmark::Counter(simulated * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Simulate10StepsPlant)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// One control period alone (references, controller, contact check, RK4, events), adaptive, over
// whole walks, on the held plant.
void BM_SimulateControlStep(benchmark::State& state) {
  const biped7::Model model = biped7::load_model(BIPED7_BENCH_URDF);
  biped7::GaitParams gait;
  gait.terrain[0].steps = 20;
  biped7::SimulationOptions options;
  options.plant = biped7::PlantKind::held;
  options.mass_error.fill(0.3);
  auto sim = std::make_unique<biped7::Simulation>(model, gait, options);
  biped7::SimulationRow row;
  for (auto _ : state) {
    if (sim->done()) {  // a fresh walk, set up outside the timing
      state.PauseTiming();
      sim = std::make_unique<biped7::Simulation>(model, gait, options);
      state.ResumeTiming();
    }
    if (sim->step(row) != biped7::SimulationStatus::ok) state.SkipWithError("simulation stopped");
    benchmark::DoNotOptimize(row.tau.data());
  }
}
BENCHMARK(BM_SimulateControlStep)->Unit(benchmark::kMicrosecond);

}  // namespace
