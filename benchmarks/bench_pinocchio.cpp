// Side by side with Pinocchio: the same robot, the same states, the same quantities,
// timed in the same binary as biped7's closed form.
//
// Pinocchio is compiled header-only here (no libpinocchio: its prebuilt library may not match
// our Eigen), in this one translation unit. The robot is built by hand from biped7's Model, so
// that both libraries use identical numbers: a planar base x, z, pitch as a composite joint
// (PX, PZ, RY) carrying the torso, and the six revolute joints about y, with each link's mass,
// centre of mass and pitch inertia (ixx = izz = iyy, as in the bundled URDF; the planar motion
// never uses them). q = v = [base_x, base_z, base_pitch, left hip, knee, ankle, right hip,
// knee, ankle] in both.
//
// Before any timing, a numerical check at every benchmark state (a static initializer, so it
// runs on every invocation of the binary): crba against H, nonLinearEffects against C q̇ + G,
// rnea against H q̈ + C q̇ + G, aba against biped7's forward dynamics in flight. A difference
// above 1e-9 (relative) aborts the binary: the timings would compare different things.
#include <cstdio>
#include <cstdlib>

#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>

#include <benchmark/benchmark.h>

#include "biped7/dynamics/dynamics.hpp"
#include "biped7/io/urdf_loader.hpp"

namespace {

namespace pin = pinocchio;

pin::Inertia inertia_of(const biped7::LinkInertia& li) {
  const Eigen::Vector3d com(li.com.x(), 0.0, li.com.y());
  return pin::Inertia(li.mass, com, Eigen::Matrix3d::Identity() * li.inertia);
}

pin::SE3 at(const biped7::Vector2d& p) {
  return pin::SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(p.x(), 0.0, p.y()));
}

/// How the planar base is modelled in Pinocchio: one composite joint (PX, PZ, RY), or the
/// same three 1-DOF joints in a chain with two massless bodies between them (the same
/// coordinates, through Pinocchio's specialized 1-DOF joint code).
enum class Base { composite, chain };

/// The biped as a Pinocchio model, from biped7's Model (identical numbers).
pin::Model pinocchio_model(const biped7::Model& m, double gravity, Base kind) {
  pin::Model model;
  pin::JointIndex torso = 0;
  if (kind == Base::composite) {
    pin::JointModelComposite base;
    base.addJoint(pin::JointModelPX());
    base.addJoint(pin::JointModelPZ());
    base.addJoint(pin::JointModelRY());
    torso = model.addJoint(0, base, pin::SE3::Identity(), "base");
  } else {
    const auto x = model.addJoint(0, pin::JointModelPX(), pin::SE3::Identity(), "base_x");
    const auto z = model.addJoint(x, pin::JointModelPZ(), pin::SE3::Identity(), "base_z");
    torso = model.addJoint(z, pin::JointModelRY(), pin::SE3::Identity(), "base_pitch");
  }
  model.appendBodyToJoint(torso, inertia_of(m.torso), pin::SE3::Identity());
  for (biped7::Side side : {biped7::Side::left, biped7::Side::right}) {
    const biped7::Leg& leg = m.leg(side);
    const std::string s = biped7::side_name(side);
    const auto hip = model.addJoint(torso, pin::JointModelRY(), at(leg.hip_origin), s + "_hip");
    model.appendBodyToJoint(hip, inertia_of(leg.thigh), pin::SE3::Identity());
    const auto knee = model.addJoint(hip, pin::JointModelRY(), at(leg.knee_origin), s + "_knee");
    model.appendBodyToJoint(knee, inertia_of(leg.shank), pin::SE3::Identity());
    const auto ankle =
        model.addJoint(knee, pin::JointModelRY(), at(leg.ankle_origin), s + "_ankle");
    model.appendBodyToJoint(ankle, inertia_of(leg.foot), pin::SE3::Identity());
  }
  model.gravity.linear(Eigen::Vector3d(0.0, 0.0, -gravity));
  return model;
}

/// The states of the comparison: the dynamics benchmarks' state and three more.
struct States {
  static constexpr int count = 4;
  biped7::Vector9<double> q[count], qd[count], qdd[count];
  biped7::Vector6<double> tau[count];
  States() {
    q[0] << 0.1, 0.7, 0.05, -0.3, 0.5, -0.2, 0.2, 0.3, -0.1;
    qd[0] << 0.2, -0.1, 0.3, 1.0, -0.5, 0.2, -0.7, 0.4, 0.1;
    qdd[0] << 1.0, -2.0, 0.5, 3.0, -1.0, 2.0, -0.5, 1.5, 0.3;
    tau[0] = biped7::Vector6<double>::Constant(10.0);
    for (int i = 1; i < count; ++i) {
      const double a = 0.37 * i;
      for (int j = 0; j < 9; ++j) {
        q[i](j) = 0.6 * std::sin(a + 1.3 * j);
        qd[i](j) = 1.5 * std::cos(2.0 * a + 0.7 * j);
        qdd[i](j) = 4.0 * std::sin(3.0 * a - 0.9 * j);
      }
      q[i](1) += 0.7;
      for (int j = 0; j < 6; ++j) tau[i](j) = 20.0 * std::cos(a + j);
    }
  }
};

struct Fixture {
  biped7::Model model = biped7::load_model(BIPED7_BENCH_URDF);
  biped7::FloatingBaseParameters<double> fb =
      biped7::FloatingBaseParameters<double>::from_model(model);
  pin::Model pm = pinocchio_model(model, biped7::default_gravity, Base::composite);
  pin::Model pm_chain = pinocchio_model(model, biped7::default_gravity, Base::chain);
  mutable pin::Data pd{pm};
  mutable pin::Data pd_chain{pm_chain};
  States states;
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

double relative_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

/// The numerical check of the file comment; aborts on a difference.
struct Check {
  Check() {
    const Fixture& f = fixture();
    double worst = 0;
    for (const pin::Model* pm : {&f.pm, &f.pm_chain})
    for (int i = 0; i < States::count; ++i) {
      pin::Data d(*pm);
      const auto& q = f.states.q[i];
      const auto& v = f.states.qd[i];
      const auto& a = f.states.qdd[i];
      biped7::Vector9<double> tau9 = biped7::Vector9<double>::Zero();
      tau9.tail<6>() = f.states.tau[i];
      biped7::DynamicsTerms<double> t;
      biped7::dynamics_terms(f.fb, q, v, t);
      pin::crba(*pm, d, q);
      d.M.triangularView<Eigen::StrictlyLower>() = d.M.transpose().triangularView<Eigen::StrictlyLower>();
      worst = std::max(worst, relative_difference(d.M, t.H));
      pin::nonLinearEffects(*pm, d, q, v);
      worst = std::max(worst, relative_difference(d.nle, t.cqd + t.G));
      biped7::Vector9<double> gf;
      biped7::generalized_forces(f.fb, q, v, a, gf);
      pin::rnea(*pm, d, q, v, a);
      worst = std::max(worst, relative_difference(d.tau, gf));
      biped7::ForwardDynamicsResult<double> r;
      biped7::forward_dynamics(f.fb, {biped7::FootContact::free, biped7::FootContact::free}, q, v,
                               f.states.tau[i], r);
      pin::aba(*pm, d, q, v, tau9);
      worst = std::max(worst, relative_difference(d.ddq, r.qdd));
    }
    std::fprintf(stderr,
                 "pinocchio %s check: crba, nonLinearEffects, rnea, aba equal biped7's H, C qd + G, "
                 "H qdd + C qd + G, forward dynamics at %d states, composite and chained base: max "
                 "relative difference %.3g\n",
                 PINOCCHIO_VERSION, States::count, worst);
    if (!(worst < 1e-9)) {
      std::fprintf(stderr, "pinocchio check FAILED: the timings would not compare the same thing\n");
      std::abort();
    }
  }
};
const Check check;

// The pairs, state 0 (the state of bench_dynamics.cpp). Names: Compare/<quantity>/<library>.

template <bool Chain>
const pin::Model& pmodel(const Fixture& f) { return Chain ? f.pm_chain : f.pm; }
template <bool Chain>
pin::Data& pdata(const Fixture& f) { return Chain ? f.pd_chain : f.pd; }

void Compare_HCqG_biped7(benchmark::State& state) {
  const Fixture& f = fixture();
  biped7::DynamicsTerms<double> t;
  for (auto _ : state) {
    biped7::dynamics_terms(f.fb, f.states.q[0], f.states.qd[0], t);
    benchmark::DoNotOptimize(t);
  }
}
template <bool Chain>
void Compare_HCqG_pinocchio_crba_nle(benchmark::State& state) {
  const Fixture& f = fixture();
  const pin::Model& pm = pmodel<Chain>(f);
  pin::Data& pd = pdata<Chain>(f);
  for (auto _ : state) {
    pin::crba(pm, pd, f.states.q[0]);
    pin::nonLinearEffects(pm, pd, f.states.q[0], f.states.qd[0]);
    benchmark::DoNotOptimize(pd.M);
    benchmark::DoNotOptimize(pd.nle);
  }
}
template <bool Chain>
void Compare_H_pinocchio_crba(benchmark::State& state) {
  const Fixture& f = fixture();
  const pin::Model& pm = pmodel<Chain>(f);
  pin::Data& pd = pdata<Chain>(f);
  for (auto _ : state) {
    pin::crba(pm, pd, f.states.q[0]);
    benchmark::DoNotOptimize(pd.M);
  }
}
template <bool Chain>
void Compare_CqG_pinocchio_nle(benchmark::State& state) {
  const Fixture& f = fixture();
  const pin::Model& pm = pmodel<Chain>(f);
  pin::Data& pd = pdata<Chain>(f);
  for (auto _ : state) {
    pin::nonLinearEffects(pm, pd, f.states.q[0], f.states.qd[0]);
    benchmark::DoNotOptimize(pd.nle);
  }
}
void Compare_inverse_dynamics_biped7(benchmark::State& state) {
  const Fixture& f = fixture();
  biped7::Vector9<double> gf;
  for (auto _ : state) {
    biped7::generalized_forces(f.fb, f.states.q[0], f.states.qd[0], f.states.qdd[0], gf);
    benchmark::DoNotOptimize(gf);
  }
}
template <bool Chain>
void Compare_inverse_dynamics_pinocchio_rnea(benchmark::State& state) {
  const Fixture& f = fixture();
  const pin::Model& pm = pmodel<Chain>(f);
  pin::Data& pd = pdata<Chain>(f);
  for (auto _ : state) {
    pin::rnea(pm, pd, f.states.q[0], f.states.qd[0], f.states.qdd[0]);
    benchmark::DoNotOptimize(pd.tau);
  }
}
void Compare_forward_dynamics_biped7(benchmark::State& state) {
  const Fixture& f = fixture();
  biped7::ForwardDynamicsResult<double> r;
  const biped7::ContactState flight{biped7::FootContact::free, biped7::FootContact::free};
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        biped7::forward_dynamics(f.fb, flight, f.states.q[0], f.states.qd[0], f.states.tau[0], r));
    benchmark::DoNotOptimize(r);
  }
}
template <bool Chain>
void Compare_forward_dynamics_pinocchio_aba(benchmark::State& state) {
  const Fixture& f = fixture();
  const pin::Model& pm = pmodel<Chain>(f);
  pin::Data& pd = pdata<Chain>(f);
  biped7::Vector9<double> tau9 = biped7::Vector9<double>::Zero();
  tau9.tail<6>() = f.states.tau[0];
  for (auto _ : state) {
    pin::aba(pm, pd, f.states.q[0], f.states.qd[0], tau9);
    benchmark::DoNotOptimize(pd.ddq);
  }
}
// <false>: the composite base joint; <true>: the chained base.
BENCHMARK(Compare_HCqG_biped7);
BENCHMARK_TEMPLATE(Compare_HCqG_pinocchio_crba_nle, false);
BENCHMARK_TEMPLATE(Compare_HCqG_pinocchio_crba_nle, true);
BENCHMARK_TEMPLATE(Compare_H_pinocchio_crba, false);
BENCHMARK_TEMPLATE(Compare_H_pinocchio_crba, true);
BENCHMARK_TEMPLATE(Compare_CqG_pinocchio_nle, false);
BENCHMARK_TEMPLATE(Compare_CqG_pinocchio_nle, true);
BENCHMARK(Compare_inverse_dynamics_biped7);
BENCHMARK_TEMPLATE(Compare_inverse_dynamics_pinocchio_rnea, false);
BENCHMARK_TEMPLATE(Compare_inverse_dynamics_pinocchio_rnea, true);
BENCHMARK(Compare_forward_dynamics_biped7);
BENCHMARK_TEMPLATE(Compare_forward_dynamics_pinocchio_aba, false);
BENCHMARK_TEMPLATE(Compare_forward_dynamics_pinocchio_aba, true);

}  // namespace
