// One sample of the motion: trajectory evaluation, both legs' IK with joint velocities
// and accelerations, and the link kinematics of all seven links. Target: ≤ 300 ns.
#include <vector>

#include <benchmark/benchmark.h>

#include "biped7/model/gait_params.hpp"
#include "biped7/motion/ik.hpp"
#include "biped7/motion/kinematics.hpp"
#include "biped7/motion/gait_plan.hpp"
#include "biped7/io/urdf_loader.hpp"

namespace {

using namespace biped7;

// Times spread over the walk (every 7 ms, all phases), visited in turn.
struct MotionFixture {
  Model model = load_model(BIPED7_BENCH_URDF);
  GaitPlan<double> plan{model, GaitParams{}};
  std::vector<double> times = [this] {
    std::vector<double> t;
    for (double s = 0; s < plan.duration(); s += 0.007) t.push_back(s);
    return t;
  }();
};

void BM_MotionSample(benchmark::State& state) {
  static const MotionFixture f;
  GaitSample<double> s;
  JointMotion<double> j;
  RobotKinematics<double> k;
  std::size_t i = 0;
  for (auto _ : state) {
    f.plan.evaluate(f.times[i], s);
    solve_ik(f.model, s, j);
    forward_kinematics(f.model, s, j, k);  // reuses the IK's sines and cosines
    benchmark::DoNotOptimize(k.com_acceleration);
    if (++i == f.times.size()) i = 0;
  }
}
BENCHMARK(BM_MotionSample);

void BM_TrajectoryEvaluate(benchmark::State& state) {
  static const MotionFixture f;
  GaitSample<double> s;
  std::size_t i = 0;
  for (auto _ : state) {
    f.plan.evaluate(f.times[i], s);
    benchmark::DoNotOptimize(s.base.acceleration);
    if (++i == f.times.size()) i = 0;
  }
}
BENCHMARK(BM_TrajectoryEvaluate);

// The parts: both legs' IK with rates, and the seven links' kinematics, on precomputed samples.
void BM_IkBothLegs(benchmark::State& state) {
  static const MotionFixture f;
  std::vector<GaitSample<double>> samples(f.times.size());
  for (std::size_t i = 0; i < f.times.size(); ++i) f.plan.evaluate(f.times[i], samples[i]);
  JointMotion<double> j;
  std::size_t i = 0;
  for (auto _ : state) {
    solve_ik(f.model, samples[i], j);
    benchmark::DoNotOptimize(j.qdd);
    if (++i == samples.size()) i = 0;
  }
}
BENCHMARK(BM_IkBothLegs);

void BM_LinkKinematics(benchmark::State& state) {
  static const MotionFixture f;
  GaitSample<double> s;
  JointMotion<double> j;
  f.plan.evaluate(1.0, s);
  solve_ik(f.model, s, j);
  RobotKinematics<double> k;
  for (auto _ : state) {
    forward_kinematics(f.model, s.base, j.q, j.qd, j.qdd, k);
    benchmark::DoNotOptimize(k.com_acceleration);
  }
}
BENCHMARK(BM_LinkKinematics);

// The same from the sample and its IK (three sines and cosines instead of seven).
void BM_LinkKinematicsFromIk(benchmark::State& state) {
  static const MotionFixture f;
  GaitSample<double> s;
  JointMotion<double> j;
  f.plan.evaluate(1.0, s);
  solve_ik(f.model, s, j);
  RobotKinematics<double> k;
  for (auto _ : state) {
    forward_kinematics(f.model, s, j, k);
    benchmark::DoNotOptimize(k.com_acceleration);
  }
}
BENCHMARK(BM_LinkKinematicsFromIk);

}  // namespace
