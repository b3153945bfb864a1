// Timings of the per-sample dynamics (their targets on the 2-core CI machine):
// H + C q̇ + G of the 9-coordinate model ≤ 250 ns, inverse dynamics ≤ 300 ns, forward
// dynamics ≤ 700 ns. The recursive witness (rnea.hpp) is timed beside the closed form.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include <biped7/dynamics/dynamics.hpp>
#include <witness/rnea.hpp>
#include <biped7/io/urdf_loader.hpp>

#include <benchmark/benchmark.h>

namespace {

using biped7::FootContact;
using biped7::Side;

struct Fixture {
  biped7::Model model = biped7::load_model(BIPED7_BENCH_URDF);
  biped7::FloatingBaseParameters<double> fb = biped7::FloatingBaseParameters<double>::from_model(model);
  biped7::PlanarTree<9> tree = biped7::make_floating_base_tree(model);
  biped7::Vector9<double> q, qd, qdd;
  biped7::Vector6<double> tau = biped7::Vector6<double>::Constant(10.0);
  Fixture() {
    q << 0.1, 0.7, 0.05, -0.3, 0.5, -0.2, 0.2, 0.3, -0.1;
    qd << 0.2, -0.1, 0.3, 1.0, -0.5, 0.2, -0.7, 0.4, 0.1;
    qdd << 1.0, -2.0, 0.5, 3.0, -1.0, 2.0, -0.5, 1.5, 0.3;
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

void BM_HCqG_closed_form(benchmark::State& state) {
  const Fixture& f = fixture();
  biped7::DynamicsTerms<double> t;
  for (auto _ : state) {
    biped7::dynamics_terms(f.fb, f.q, f.qd, t);
    benchmark::DoNotOptimize(t);
  }
}
BENCHMARK(BM_HCqG_closed_form);

void BM_HCqG_recursive_witness(benchmark::State& state) {
  const Fixture& f = fixture();
  biped7::Matrix9<double> H;
  biped7::Vector9<double> cg;
  const biped7::Vector9<double> zero = biped7::Vector9<double>::Zero();
  for (auto _ : state) {
    biped7::crba<double, 9>(f.tree, f.q, H);
    biped7::rnea<double, 9>(f.tree, f.q, f.qd, zero, cg);
    benchmark::DoNotOptimize(H);
    benchmark::DoNotOptimize(cg);
  }
}
BENCHMARK(BM_HCqG_recursive_witness);

void BM_inverse_dynamics_single_support(benchmark::State& state) {
  const Fixture& f = fixture();
  biped7::Vector6<double> tau;
  Eigen::Matrix<double, 3, 1> wrench;
  for (auto _ : state) {
    biped7::inverse_dynamics_single_support(f.fb, Side::left, f.q, f.qd, f.qdd, tau, wrench);
    benchmark::DoNotOptimize(tau);
    benchmark::DoNotOptimize(wrench);
  }
}
BENCHMARK(BM_inverse_dynamics_single_support);

void BM_inverse_dynamics_recursive_witness(benchmark::State& state) {
  const Fixture& f = fixture();
  biped7::Vector9<double> tau;
  for (auto _ : state) {
    biped7::rnea<double, 9>(f.tree, f.q, f.qd, f.qdd, tau);
    benchmark::DoNotOptimize(tau);
  }
}
BENCHMARK(BM_inverse_dynamics_recursive_witness);

// What the walk needs per sample: b = H q̈ + C q̇ + G and both feet's contact kinematics, two
// ways: the terms and H q̈ (as walk.hpp does), and the one call that does not form H.
void BM_walk_demand_terms_then_H_qdd(benchmark::State& state) {
  const Fixture& f = fixture();
  biped7::DynamicsTerms<double> t;
  biped7::FootKinematics<double> feet[2];
  biped7::Vector9<double> b;
  for (auto _ : state) {
    biped7::dynamics_terms_and_feet(f.fb, f.q, f.qd, t, feet);
    b = t.cqd + t.G;
    b.noalias() += t.H * f.qdd;
    benchmark::DoNotOptimize(b);
    benchmark::DoNotOptimize(feet);
  }
}
BENCHMARK(BM_walk_demand_terms_then_H_qdd);

// As the walk calls it: the link pitches' cosines and sines come from its kinematics.
void BM_walk_demand_generalized_forces_and_feet(benchmark::State& state) {
  const Fixture& f = fixture();
  biped7::FootKinematics<double> feet[2];
  biped7::Vector9<double> b;
  double cos_th[7], sin_th[7];
  for (int i = 0; i < 7; ++i) {
    const double th = f.q[2] + (i == 0 ? 0.0 : i <= 3 ? f.q.segment(3, i).sum() : f.q.segment(6, i - 3).sum());
    cos_th[i] = std::cos(th);
    sin_th[i] = std::sin(th);
  }
  for (auto _ : state) {
    biped7::generalized_forces_and_feet(f.fb, f.q, f.qd, f.qdd, cos_th, sin_th, b, feet);
    benchmark::DoNotOptimize(b);
    benchmark::DoNotOptimize(feet);
  }
}
BENCHMARK(BM_walk_demand_generalized_forces_and_feet);

void forward(benchmark::State& state, biped7::ContactState cs) {
  const Fixture& f = fixture();
  biped7::ForwardDynamicsResult<double> r;
  for (auto _ : state) {
    benchmark::DoNotOptimize(biped7::forward_dynamics(f.fb, cs, f.q, f.qd, f.tau, r));
    benchmark::DoNotOptimize(r);
  }
}
void BM_forward_dynamics_flight(benchmark::State& s) { forward(s, {FootContact::free, FootContact::free}); }
void BM_forward_dynamics_single_support(benchmark::State& s) { forward(s, {FootContact::flat, FootContact::free}); }
void BM_forward_dynamics_double_support(benchmark::State& s) { forward(s, {FootContact::flat, FootContact::flat}); }
BENCHMARK(BM_forward_dynamics_flight);
BENCHMARK(BM_forward_dynamics_single_support);
BENCHMARK(BM_forward_dynamics_double_support);

void BM_stance_chain_forward_dynamics(benchmark::State& state) {
  const Fixture& f = fixture();
  const auto ch = biped7::StanceChainParameters<double>::from_model(f.model, Side::left, biped7::FootPoint::sole);
  const biped7::Vector7<double> q = f.q.tail<7>(), qd = f.qd.tail<7>();
  const biped7::Vector7<double> tau = biped7::Vector7<double>::Zero();
  biped7::Vector7<double> qdd;
  for (auto _ : state) {
    benchmark::DoNotOptimize(biped7::forward_dynamics(ch, q, qd, tau, qdd));
    benchmark::DoNotOptimize(qdd);
  }
}
BENCHMARK(BM_stance_chain_forward_dynamics);

// H(q) alone, one state: the C++ side of biped7.dynamics.mass_matrix(model, q)'s per-call
// overhead (benchmarks/bench_python.py times the Python call).
void BM_mass_matrix(benchmark::State& state) {
  const Fixture& f = fixture();
  biped7::Matrix9<double> h;
  for (auto _ : state) {
    biped7::mass_matrix(f.fb, f.q, h);
    benchmark::DoNotOptimize(h);
  }
}
BENCHMARK(BM_mass_matrix);

// H(q) of a batch of states, each written in C order into one buffer: the loop the Python
// module runs for an (N, 9) array. `fresh`: the buffer is allocated for every batch (uninitialized,
// as numpy.empty's: the kernel provides its pages on first touch), as a new result array is;
// otherwise it is reused, as an `out=` array is.
void mass_matrix_batch(benchmark::State& state, bool fresh) {
  const Fixture& f = fixture();
  const auto n = static_cast<std::size_t>(state.range(0));
  std::vector<double> states(9 * n);
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t i = 0; i < 9; ++i)
      states[9 * k + i] = f.q(static_cast<Eigen::Index>(i)) + 1e-5 * static_cast<double>(k % 1000);
  std::unique_ptr<double[]> reused(new double[81 * n]);
  for (auto _ : state) {
    std::unique_ptr<double[]> new_buffer(fresh ? new double[81 * n] : nullptr);
    double* out = fresh ? new_buffer.get() : reused.get();
    for (std::size_t k = 0; k < n; ++k) {
      biped7::Matrix9<double> h;
      biped7::mass_matrix(f.fb, Eigen::Map<const biped7::Vector9<double>>(states.data() + 9 * k), h);
      Eigen::Map<Eigen::Matrix<double, 9, 9, Eigen::RowMajor>>(out + 81 * k) = h;
    }
    benchmark::DoNotOptimize(out);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * state.range(0));
}
void BM_mass_matrix_batch(benchmark::State& state) { mass_matrix_batch(state, false); }
void BM_mass_matrix_batch_new(benchmark::State& state) { mass_matrix_batch(state, true); }
BENCHMARK(BM_mass_matrix_batch)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_mass_matrix_batch_new)->Arg(100000)->Unit(benchmark::kMillisecond);

}  // namespace
