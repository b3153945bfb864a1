// Tests of the closed-form dynamics (dynamics.hpp, generated/*.hpp) against independent
// witnesses: the recursive Newton–Euler / CRBA implementation (rnea.hpp), physical laws
// (symmetry and positive definiteness of H, skew-symmetry of Ḣ − 2C, energy conservation of a
// passive simulation), finite differences (G = ∇V, Jacobians, J̇q̇) and the consistency of the
// two models (the stance chain's torques equal the floating base's with the foot held).
// Bundled URDF and a URDF whose legs differ; double and long double where cheap, an
// automatic-differentiation scalar for the gradient of the potential.
#include <biped7/dynamics/dynamics.hpp>
#include <witness/rnea.hpp>

#include "support/motion_fixtures.hpp"
#include "support/random_vector.hpp"

#include <gtest/gtest.h>
#include <unsupported/Eigen/AutoDiff>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace {

using biped7::FootPoint;
using biped7::Model;
using biped7::Side;

using biped7::testing::random_vector;

std::vector<const Model*> models() {
  return {&biped7::testing::table1_model(), &biped7::testing::asymmetric_model()};
}

/// ‖a − b‖ / ‖b‖ (norm-wise relative error), in double.
template <class A, class B>
double rel(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b) {
  const double nb = static_cast<double>(b.norm());
  return static_cast<double>((a - b).norm()) / (nb > 0 ? nb : 1.0);
}

struct ChainCase {
  Side stance;
  FootPoint pivot;
  double slope;
};
std::vector<ChainCase> chain_cases() {
  std::vector<ChainCase> c;
  for (Side s : {Side::left, Side::right})
    for (FootPoint p : {FootPoint::heel, FootPoint::toe, FootPoint::sole})
      for (double l : {0.0, 0.14, -0.2}) c.push_back({s, p, l});
  return c;
}

template <class T>
class DynamicsTest : public ::testing::Test {};
using Scalars = ::testing::Types<double, long double>;
TYPED_TEST_SUITE(DynamicsTest, Scalars);

// ---------------------------------------------------------------------------------------------
// Closed form against the recursive witness
// ---------------------------------------------------------------------------------------------

// 1000 random states per robot (fixed seed): H against CRBA, C q̇ + G and H q̈ + C q̇ + G
// against RNEA, G against RNEA at rest, and the generated C times q̇ against the generated C q̇.
TYPED_TEST(DynamicsTest, FloatingBaseMatchesRecursiveWitness) {
  using Scalar = TypeParam;
  const int states = std::is_same<Scalar, double>::value ? 1000 : 200;
  std::mt19937 rng(2024);
  for (const Model* m : models()) {
    const auto par = biped7::FloatingBaseParameters<Scalar>::from_model(*m);
    const biped7::PlanarTree<9> tree = biped7::make_floating_base_tree(*m);
    double worst = 0;
    for (int k = 0; k < states; ++k) {
      const auto q = random_vector<Scalar, 9>(rng, -1.5, 1.5);
      const auto qd = random_vector<Scalar, 9>(rng, -4, 4);
      const auto qdd = random_vector<Scalar, 9>(rng, -20, 20);
      biped7::DynamicsTerms<Scalar> t;
      biped7::dynamics_terms(par, q, qd, t);
      biped7::Matrix9<Scalar> Hw, C;
      biped7::crba<Scalar, 9>(tree, q, Hw);
      biped7::Vector9<Scalar> zero = biped7::Vector9<Scalar>::Zero(), cg, g, full;
      biped7::rnea<Scalar, 9>(tree, q, qd, zero, cg);
      biped7::rnea<Scalar, 9>(tree, q, zero, zero, g);
      biped7::rnea<Scalar, 9>(tree, q, qd, qdd, full);
      biped7::coriolis_matrix(par, q, qd, C);
      // The separate generated functions agree with the combined ones (same derivation,
      // separately generated and CSE'd code).
      biped7::Matrix9<Scalar> Hs;
      biped7::Vector9<Scalar> cs, gs;
      biped7::mass_matrix(par, q, Hs);
      biped7::coriolis_times_velocity(par, q, qd, cs);
      biped7::gravity_vector(par, q, gs);
      biped7::DynamicsTerms<Scalar> t2;
      biped7::FootKinematics<Scalar> feet[2], fl;
      biped7::dynamics_terms_and_feet(par, q, qd, t2, feet);
      biped7::foot_kinematics(par, Side::left, q, qd, fl);
      for (double e : {rel(Hs, t.H), rel(cs, t.cqd), rel(gs, t.G), rel(t2.H, t.H),
                       rel(t2.cqd, t.cqd), rel(t2.G, t.G), rel(feet[0].jacobian, fl.jacobian),
                       rel(feet[0].jdot_qd, fl.jdot_qd), rel(feet[0].position, fl.position)})
        worst = std::max(worst, e);
      const biped7::Vector9<Scalar> closed = t.H * qdd + t.cqd + t.G;
      const biped7::Vector9<Scalar> cqd_from_c = C * qd;
      const biped7::Vector9<Scalar> cqd_plus_g = t.cqd + t.G;
      for (double e : {rel(t.H, Hw), rel(cqd_plus_g, cg), rel(t.G, g), rel(closed, full),
                       rel(cqd_from_c, t.cqd)})
        worst = std::max(worst, e);
    }
    EXPECT_LT(worst, 1e-10) << m->name;
  }
}

TYPED_TEST(DynamicsTest, StanceChainMatchesRecursiveWitness) {
  using Scalar = TypeParam;
  const int per_case = std::is_same<Scalar, double>::value ? 56 : 12;  // 18 cases: > 1000 states
  std::mt19937 rng(2025);
  for (const Model* m : models()) {
    for (const ChainCase& c : chain_cases()) {
      const auto par =
          biped7::StanceChainParameters<Scalar>::from_model(*m, c.stance, c.pivot, c.slope);
      const biped7::PlanarTree<7> tree =
          biped7::make_stance_chain_tree(*m, c.stance, c.pivot, c.slope);
      double worst = 0;
      for (int k = 0; k < per_case; ++k) {
        const auto q = random_vector<Scalar, 7>(rng, -1.5, 1.5);
        const auto qd = random_vector<Scalar, 7>(rng, -4, 4);
        const auto qdd = random_vector<Scalar, 7>(rng, -20, 20);
        biped7::Matrix7<Scalar> H, Hw, C;
        biped7::Vector7<Scalar> cqd, G, tau, zero = biped7::Vector7<Scalar>::Zero(), g, full;
        biped7::mass_matrix(par, q, H);
        biped7::coriolis_matrix(par, q, qd, C);
        biped7::coriolis_times_velocity(par, q, qd, cqd);
        biped7::gravity_vector(par, q, G);
        biped7::inverse_dynamics(par, q, qd, qdd, tau);
        biped7::crba<Scalar, 7>(tree, q, Hw);
        biped7::rnea<Scalar, 7>(tree, q, zero, zero, g);
        biped7::rnea<Scalar, 7>(tree, q, qd, qdd, full);
        const biped7::Vector7<Scalar> cq = C * qd;
        for (double e : {rel(H, Hw), rel(G, g), rel(tau, full), rel(cq, cqd)})
          worst = std::max(worst, e);
      }
      EXPECT_LT(worst, 1e-10) << m->name << " stance " << biped7::side_name(c.stance)
                              << " pivot " << static_cast<int>(c.pivot) << " slope " << c.slope;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Structure of H and C
// ---------------------------------------------------------------------------------------------

template <class Scalar, int N>
void expect_spd(const Eigen::Matrix<Scalar, N, N>& H) {
  EXPECT_EQ(static_cast<double>((H - H.transpose()).norm()), 0.0);  // mirrored: exactly symmetric
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> es(H.template cast<double>());
  EXPECT_GT(es.eigenvalues().minCoeff(), 1e-6);
}

TEST(Dynamics, MassMatricesSymmetricPositiveDefinite) {
  std::mt19937 rng(7);
  for (const Model* m : models()) {
    const auto fb = biped7::FloatingBaseParameters<double>::from_model(*m);
    for (int k = 0; k < 200; ++k) {
      biped7::Matrix9<double> H;
      biped7::mass_matrix(fb, random_vector<double, 9>(rng, -3, 3), H);
      expect_spd<double, 9>(H);
    }
    for (const ChainCase& c : chain_cases()) {
      const auto sc = biped7::StanceChainParameters<double>::from_model(*m, c.stance, c.pivot, c.slope);
      for (int k = 0; k < 20; ++k) {
        biped7::Matrix7<double> H;
        biped7::mass_matrix(sc, random_vector<double, 7>(rng, -3, 3), H);
        expect_spd<double, 7>(H);
      }
    }
  }
}

// Ḣ − 2C is skew-symmetric, with Ḣ = dH/dt along q̇ by central differences (O(h²)).
template <int N, class Par>
void check_skew(const Par& par, std::mt19937& rng) {
  for (int k = 0; k < 30; ++k) {
    const auto q = random_vector<double, N>(rng, -1.5, 1.5);
    const auto qd = random_vector<double, N>(rng, -3, 3);
    const double h = 1e-5;
    Eigen::Matrix<double, N, N> Hp, Hm, C;
    const Eigen::Matrix<double, N, 1> qp = q + h * qd, qm = q - h * qd;
    biped7::mass_matrix(par, qp, Hp);
    biped7::mass_matrix(par, qm, Hm);
    biped7::coriolis_matrix(par, q, qd, C);
    const Eigen::Matrix<double, N, N> Hdot = (Hp - Hm) / (2 * h);
    const Eigen::Matrix<double, N, N> S = Hdot - 2 * C;
    EXPECT_LT((S + S.transpose()).norm(), 1e-7 * (1 + S.norm()));
    // The skew part is not trivially zero: C really carries the velocity terms.
    EXPECT_GT(S.norm(), 1e-3);
  }
}

TEST(Dynamics, HdotMinusTwoCIsSkewSymmetric) {
  std::mt19937 rng(8);
  for (const Model* m : models()) {
    check_skew<9>(biped7::FloatingBaseParameters<double>::from_model(*m), rng);
    for (const ChainCase& c : chain_cases())
      check_skew<7>(biped7::StanceChainParameters<double>::from_model(*m, c.stance, c.pivot, c.slope), rng);
  }
}

// ---------------------------------------------------------------------------------------------
// G = ∇V
// ---------------------------------------------------------------------------------------------

// Central differences of the potential energy of the recursive model (Σ m g z_c).
template <int N, class Par, class Tree>
void check_gravity_fd(const Par& par, const Tree& tree, std::mt19937& rng) {
  for (int k = 0; k < 30; ++k) {
    const auto q = random_vector<double, N>(rng, -1.5, 1.5);
    Eigen::Matrix<double, N, 1> G;
    biped7::gravity_vector(par, q, G);
    const double h = 1e-5;
    for (int i = 0; i < N; ++i) {
      Eigen::Matrix<double, N, 1> qp = q, qm = q;
      qp(i) += h;
      qm(i) -= h;
      const double fd = (biped7::potential_energy<double, N>(tree, qp) -
                         biped7::potential_energy<double, N>(tree, qm)) / (2 * h);
      EXPECT_NEAR(G(i), fd, 1e-7 * (1 + G.norm()));
    }
  }
}

TEST(Dynamics, GravityIsGradientOfPotentialFiniteDifferences) {
  std::mt19937 rng(9);
  for (const Model* m : models()) {
    check_gravity_fd<9>(biped7::FloatingBaseParameters<double>::from_model(*m),
                        biped7::make_floating_base_tree(*m), rng);
    for (const ChainCase& c : chain_cases())
      check_gravity_fd<7>(biped7::StanceChainParameters<double>::from_model(*m, c.stance, c.pivot, c.slope),
                          biped7::make_stance_chain_tree(*m, c.stance, c.pivot, c.slope), rng);
  }
}

// The same with an automatic-differentiation scalar: the exact gradient of V (through the
// recursive model's forward kinematics) against the generated G evaluated in AutoDiff.
TEST(Dynamics, GravityIsGradientOfPotentialAutoDiff) {
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 9, 1>>;
  std::mt19937 rng(10);
  for (const Model* m : models()) {
    const auto par = biped7::FloatingBaseParameters<AD>::from_model(*m);
    const biped7::PlanarTree<9> tree = biped7::make_floating_base_tree(*m);
    for (int k = 0; k < 30; ++k) {
      const auto qv = random_vector<double, 9>(rng, -1.5, 1.5);
      biped7::Vector9<AD> q;
      for (int i = 0; i < 9; ++i) q(i) = AD(qv(i), 9, i);
      const AD V = biped7::potential_energy<AD, 9>(tree, q);
      biped7::Vector9<AD> G;
      biped7::gravity_vector(par, q, G);
      Eigen::Matrix<double, 9, 1> g;
      for (int i = 0; i < 9; ++i) g(i) = G(i).value();
      EXPECT_LT(rel(g, V.derivatives()), 1e-12);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Regressor
// ---------------------------------------------------------------------------------------------

template <int N, int NB, class Par>
void check_regressor(const Par& par, std::mt19937& rng) {
  Eigen::Matrix<double, Eigen::Dynamic, NB> stacked(40 * N, NB);
  for (int k = 0; k < 40; ++k) {
    const auto q = random_vector<double, N>(rng, -1.5, 1.5);
    const auto qd = random_vector<double, N>(rng, -3, 3);
    const auto qdr = random_vector<double, N>(rng, -3, 3);
    const auto qddr = random_vector<double, N>(rng, -10, 10);
    Eigen::Matrix<double, N, NB> Y;
    biped7::regressor(par, q, qd, qdr, qddr, Y);
    Eigen::Matrix<double, N, N> H, C;
    Eigen::Matrix<double, N, 1> G;
    biped7::mass_matrix(par, q, H);
    biped7::coriolis_matrix(par, q, qd, C);
    biped7::gravity_vector(par, q, G);
    const Eigen::Matrix<double, N, 1> lhs = Y * par.theta;
    const Eigen::Matrix<double, N, 1> rhs = H * qddr + C * qdr + G;
    EXPECT_LT(rel(lhs, rhs), 1e-11);
    stacked.template middleRows<N>(N * k) = Y;
  }
  // Minimality: the stacked regressor has full column rank, so θ is identifiable.
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(stacked);
  const auto& sv = svd.singularValues();
  EXPECT_GT(sv(sv.size() - 1) / sv(0), 1e-9) << "smallest/largest singular value";
}

TEST(Dynamics, RegressorTimesBaseParametersEqualsDynamics) {
  std::mt19937 rng(11);
  for (const Model* m : models()) {
    check_regressor<9, biped7::generated::floating_base::base_param_count>(
        biped7::FloatingBaseParameters<double>::from_model(*m), rng);
    for (const ChainCase& c : chain_cases())
      check_regressor<7, biped7::generated::stance_chain::base_param_count>(
          biped7::StanceChainParameters<double>::from_model(*m, c.stance, c.pivot, c.slope), rng);
  }
}

// ---------------------------------------------------------------------------------------------
// Energy conservation of a passive simulation
// ---------------------------------------------------------------------------------------------

// τ = 0 on every joint and at the pinned pivot, RK4 for 1 s from a slightly bent upright
// posture at rest: the chain collapses freely, and its energy T + V (V measured from the
// pivot, so E(0) is the potential energy of the upright robot) must stay constant.
TEST(Dynamics, PassiveStanceChainConservesEnergy) {
  for (const Model* m : models()) {
    const auto par = biped7::StanceChainParameters<double>::from_model(*m, Side::left, FootPoint::toe, 0.1);
    const biped7::PlanarTree<7> tree = biped7::make_stance_chain_tree(*m, Side::left, FootPoint::toe, 0.1);
    using V7 = biped7::Vector7<double>;
    V7 q;
    q << 0.05, -0.2, 0.3, -0.1, 0.25, 0.4, -0.1;
    V7 v = V7::Zero();
    const V7 tau = V7::Zero();
    auto energy = [&](const V7& qq, const V7& vv) {
      biped7::Matrix7<double> H;
      biped7::mass_matrix(par, qq, H);
      return 0.5 * vv.dot(H * vv) + biped7::potential_energy<double, 7>(tree, qq);
    };
    auto accel = [&](const V7& qq, const V7& vv) {
      V7 a;
      EXPECT_EQ(biped7::forward_dynamics(par, qq, vv, tau, a), biped7::DynamicsStatus::ok);
      return a;
    };
    const double e0 = energy(q, v);
    const double dt = 2e-5;
    double worst = 0, peak_kinetic = 0;
    for (int step = 0; step < 50000; ++step) {
      const V7 k1q = v, k1v = accel(q, v);
      const V7 k2q = v + 0.5 * dt * k1v, k2v = accel(q + 0.5 * dt * k1q, k2q);
      const V7 k3q = v + 0.5 * dt * k2v, k3v = accel(q + 0.5 * dt * k2q, k3q);
      const V7 k4q = v + dt * k3v, k4v = accel(q + dt * k3q, k4q);
      q += dt / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
      v += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
      if (step % 100 == 99) {
        worst = std::max(worst, std::abs(energy(q, v) - e0) / std::abs(e0));
        biped7::Matrix7<double> H;
        biped7::mass_matrix(par, q, H);
        peak_kinetic = std::max(peak_kinetic, 0.5 * v.dot(H * v));
      }
    }
    EXPECT_LT(worst, 1e-8) << m->name;
    // The motion is not trivial: a good part of the potential energy became kinetic.
    EXPECT_GT(peak_kinetic, 0.05 * std::abs(e0)) << m->name;
  }
}

// ---------------------------------------------------------------------------------------------
// Contacts
// ---------------------------------------------------------------------------------------------

// Positions against the recursive model's forward kinematics, Jacobians against central
// differences of the positions, J̇q̇ against central differences of J along q̇.
TEST(Dynamics, ContactPointKinematics) {
  std::mt19937 rng(12);
  for (const Model* m : models()) {
    const auto par = biped7::FloatingBaseParameters<double>::from_model(*m);
    const biped7::PlanarTree<9> tree = biped7::make_floating_base_tree(*m);
    for (Side s : {Side::left, Side::right}) {
      for (int k = 0; k < 30; ++k) {
        const auto q = random_vector<double, 9>(rng, -1.5, 1.5);
        const auto qd = random_vector<double, 9>(rng, -3, 3);
        biped7::FootKinematics<double> fk;
        biped7::foot_kinematics(par, s, q, qd, fk);
        for (int p = 0; p < 3; ++p) {
          const Eigen::Vector2d w = biped7::body_point<double, 9>(
              tree, q, biped7::floating_base_foot_body(s),
              biped7::foot_point(m->leg(s), static_cast<FootPoint>(p)));
          EXPECT_LT((fk.position.segment<2>(2 * p) - w).norm(), 1e-14);
        }
        const double h = 1e-6;
        for (int j = 0; j < 9; ++j) {
          biped7::Vector9<double> qp = q, qm = q;
          qp(j) += h;
          qm(j) -= h;
          biped7::FootKinematics<double> a, b;
          biped7::foot_kinematics(par, s, qp, qd, a);
          biped7::foot_kinematics(par, s, qm, qd, b);
          const Eigen::Matrix<double, 6, 1> col = (a.position - b.position) / (2 * h);
          EXPECT_LT((col - fk.jacobian.col(j)).norm(), 1e-8);
        }
        const double ht = 1e-5;
        biped7::FootKinematics<double> a, b;
        const biped7::Vector9<double> qp = q + ht * qd, qm = q - ht * qd;
        biped7::foot_kinematics(par, s, qp, qd, a);
        biped7::foot_kinematics(par, s, qm, qd, b);
        const Eigen::Matrix<double, 6, 1> jdqd = (a.jacobian - b.jacobian) / (2 * ht) * qd;
        EXPECT_LT((jdqd - fk.jdot_qd).norm(), 1e-6 * (1 + fk.jdot_qd.norm()));
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Inverse dynamics
// ---------------------------------------------------------------------------------------------

// A motion of the stance chain (flat foot, q0 = 0, on level ground with the sole point as
// pivot) is also a floating-base motion with that foot held. Two independent routes must give
// the same joint torques: the chain's H q̈ + C q̇ + G, and the floating base's single-support
// inverse dynamics (which also gives the ground wrench: its moment equals the chain's τ0, and
// its force balances the whole robot's momentum rate). The floating-base state comes from the
// recursive model's kinematics of the chain.
TYPED_TEST(DynamicsTest, SingleSupportInverseDynamicsMatchesStanceChain) {
  using Scalar = TypeParam;
  std::mt19937 rng(13);
  for (const Model* m : models()) {
    for (Side s : {Side::left, Side::right}) {
      const auto fb = biped7::FloatingBaseParameters<Scalar>::from_model(*m);
      const auto ch = biped7::StanceChainParameters<Scalar>::from_model(*m, s, FootPoint::sole, 0);
      const biped7::PlanarTree<7> tree = biped7::make_stance_chain_tree(*m, s, FootPoint::sole, 0);
      const biped7::PlanarTree<9> fbt = biped7::make_floating_base_tree(*m);
      for (int k = 0; k < 50; ++k) {
        biped7::Vector7<Scalar> q = random_vector<Scalar, 7>(rng, -1, 1);
        biped7::Vector7<Scalar> qd = random_vector<Scalar, 7>(rng, -3, 3);
        biped7::Vector7<Scalar> qdd = random_vector<Scalar, 7>(rng, -10, 10);
        q(0) = qd(0) = qdd(0) = Scalar(0);  // foot flat and held
        biped7::PlanarTreeState<Scalar, 7> st;
        biped7::planar_tree_kinematics<Scalar, 7>(tree, q, qd, qdd, st);
        // The torso frame origin is the stance hip body origin minus R(θ) hip_origin.
        const Eigen::Matrix<Scalar, 2, 1> ho(Scalar(m->leg(s).hip_origin.x()),
                                             Scalar(m->leg(s).hip_origin.y()));
        const Scalar th = st.angle[3], w = st.omega[3], al = st.alpha[3];
        const Eigen::Matrix<Scalar, 2, 1> r = biped7::rnea_detail::rot(th, ho);
        const Eigen::Matrix<Scalar, 2, 1> o = st.origin[3] - r;
        const Eigen::Matrix<Scalar, 2, 1> vo = st.velocity[3] - biped7::rnea_detail::wcross(w, r);
        const Eigen::Matrix<Scalar, 2, 1> ao =
            st.acceleration[3] - biped7::rnea_detail::wcross(al, r) + w * w * r;
        biped7::Vector9<Scalar> fq, fv, fa;
        fq << o.x(), o.y(), th, biped7::chain_to_joints<Scalar>(s, q);
        fv << vo.x(), vo.y(), w, biped7::chain_to_joints<Scalar>(s, qd);
        fa << ao.x(), ao.y(), al, biped7::chain_to_joints<Scalar>(s, qdd);
        biped7::Vector6<Scalar> tau;
        Eigen::Matrix<Scalar, 3, 1> wrench;
        biped7::inverse_dynamics_single_support(fb, s, fq, fv, fa, tau, wrench);
        biped7::Vector7<Scalar> tc;
        biped7::inverse_dynamics(ch, q, qd, qdd, tc);
        const biped7::Vector6<Scalar> tcj = biped7::chain_to_joints<Scalar>(s, tc);
        EXPECT_LT(rel(tau, tcj), 1e-10);
        EXPECT_NEAR(static_cast<double>(wrench(2)), static_cast<double>(tc(0)),
                    1e-9 * (1 + std::abs(static_cast<double>(tc(0)))));
        // Newton for the whole robot: f = Σ m (a_c + g e_z).
        biped7::PlanarTreeState<Scalar, 9> fs;
        biped7::planar_tree_kinematics<Scalar, 9>(fbt, fq, fv, fa, fs);
        Eigen::Matrix<Scalar, 2, 1> f = Eigen::Matrix<Scalar, 2, 1>::Zero();
        for (std::size_t b = 0; b < 9; ++b)
          f += Scalar(fbt.mass[b]) * (fs.com_acceleration[b] + Eigen::Matrix<Scalar, 2, 1>(Scalar(0), Scalar(fbt.gravity)));
        EXPECT_LT(rel(wrench.template head<2>(), f), 1e-10);
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Forward dynamics
// ---------------------------------------------------------------------------------------------

// For every contact state: the equation of motion holds with the returned multipliers, the
// constraints hold at the acceleration level, and a flat single support round-trips through
// the inverse dynamics (same τ, same wrench).
TYPED_TEST(DynamicsTest, ForwardDynamicsSatisfiesKktAndRoundTrips) {
  using Scalar = TypeParam;
  using biped7::FootContact;
  std::mt19937 rng(14);
  const std::vector<biped7::ContactState> states = {
      {FootContact::free, FootContact::free},  {FootContact::flat, FootContact::free},
      {FootContact::free, FootContact::flat},  {FootContact::flat, FootContact::flat},
      {FootContact::toe, FootContact::free},   {FootContact::free, FootContact::heel},
      {FootContact::heel, FootContact::toe},   {FootContact::flat, FootContact::toe}};
  for (const Model* m : models()) {
    const auto par = biped7::FloatingBaseParameters<Scalar>::from_model(*m);
    for (const biped7::ContactState& cs : states) {
      for (int k = 0; k < 20; ++k) {
        const auto q = random_vector<Scalar, 9>(rng, -1.2, 1.2);
        const auto qd = random_vector<Scalar, 9>(rng, -3, 3);
        const auto tau = random_vector<Scalar, 6>(rng, -100, 100);
        biped7::ForwardDynamicsResult<Scalar> r;
        ASSERT_EQ(biped7::forward_dynamics(par, cs, q, qd, tau, r), biped7::DynamicsStatus::ok);
        biped7::ContactConstraints<Scalar> cc;
        biped7::contact_constraints(par, cs, q, qd, cc);
        ASSERT_EQ(r.lambda.size(), cc.rows);
        biped7::DynamicsTerms<Scalar> t;
        biped7::dynamics_terms(par, q, qd, t);
        biped7::Vector9<Scalar> res = t.H * r.qdd + t.cqd + t.G;
        res.template tail<6>() -= tau;
        if (cc.rows > 0) res -= cc.jacobian.transpose() * r.lambda;
        EXPECT_LT(static_cast<double>(res.norm()), 1e-9 * (1 + static_cast<double>(t.G.norm())));
        if (cc.rows > 0) {
          const Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, 6, 1> acc = cc.jacobian * r.qdd + cc.jdot_qd;
          EXPECT_LT(static_cast<double>(acc.norm()), 1e-9 * (1 + static_cast<double>(r.qdd.norm())));
        }
        const bool single_flat = (cs.left == FootContact::flat) != (cs.right == FootContact::flat) &&
                                 (cs.left == FootContact::free || cs.right == FootContact::free);
        if (single_flat) {
          const Side s = cs.left == FootContact::flat ? Side::left : Side::right;
          biped7::Vector6<Scalar> tau2;
          Eigen::Matrix<Scalar, 3, 1> wrench;
          biped7::inverse_dynamics_single_support(par, s, q, qd, r.qdd, tau2, wrench);
          EXPECT_LT(rel(tau2, tau), 1e-9);
          EXPECT_LT(rel(wrench, r.lambda), 1e-9);
        }
      }
    }
  }
}

TYPED_TEST(DynamicsTest, StanceChainForwardInverseRoundTrip) {
  using Scalar = TypeParam;
  std::mt19937 rng(15);
  for (const Model* m : models()) {
    for (const ChainCase& c : chain_cases()) {
      const auto par = biped7::StanceChainParameters<Scalar>::from_model(*m, c.stance, c.pivot, c.slope);
      for (int k = 0; k < 5; ++k) {
        const auto q = random_vector<Scalar, 7>(rng, -1.2, 1.2);
        const auto qd = random_vector<Scalar, 7>(rng, -3, 3);
        const auto tau = random_vector<Scalar, 7>(rng, -100, 100);
        biped7::Vector7<Scalar> qdd, tau2;
        ASSERT_EQ(biped7::forward_dynamics(par, q, qd, tau, qdd), biped7::DynamicsStatus::ok);
        biped7::inverse_dynamics(par, q, qd, qdd, tau2);
        EXPECT_LT(rel(tau2, tau), 1e-10);
      }
    }
  }
}

TEST(Dynamics, ChainCoordinatesFollowTheStanceLeg) {
  biped7::Vector6<double> j;
  j << 1, 2, 3, 4, 5, 6;
  const biped7::Vector7<double> l = biped7::chain_coordinates<double>(Side::left, 0.5, j);
  const biped7::Vector7<double> r = biped7::chain_coordinates<double>(Side::right, 0.5, j);
  EXPECT_EQ(l, (biped7::Vector7<double>() << 0.5, 1, 2, 3, 4, 5, 6).finished());
  EXPECT_EQ(r, (biped7::Vector7<double>() << 0.5, 4, 5, 6, 1, 2, 3).finished());
  EXPECT_EQ(biped7::chain_to_joints<double>(Side::right, r), j);
  EXPECT_EQ(biped7::chain_to_joints<double>(Side::left, l), j);
}

// The fast path (generated/floating_base_fast.hpp: robot constants precomputed, primitive
// coordinates) against the straight generated functions and the recursive witness.
TEST(Dynamics, FastPathEqualsTheDirectFormAndTheWitness) {
  std::mt19937 rng(16);
  for (const Model* m : models()) {
    const auto par = biped7::FloatingBaseParameters<double>::from_model(*m);
    const biped7::PlanarTree<9> tree = biped7::make_floating_base_tree(*m);
    for (int k = 0; k < 200; ++k) {
      const auto q = random_vector<double, 9>(rng, -1.5, 1.5);
      const auto qd = random_vector<double, 9>(rng, -3, 3);
      const auto qdd = random_vector<double, 9>(rng, -10, 10);
      biped7::Matrix9<double> H_fast, H_direct;
      biped7::mass_matrix(par, q, H_fast);
      biped7::generated::floating_base::mass_matrix<double>(par.p, q, H_direct);
      EXPECT_LT((H_fast - H_direct).norm(), 1e-12 * H_direct.norm());
      biped7::DynamicsTerms<double> t;
      biped7::FootKinematics<double> feet[2], feet2[2];
      biped7::dynamics_terms_and_feet(par, q, qd, t, feet);
      biped7::Vector9<double> witness, gf, gf2;
      biped7::rnea<double, 9>(tree, q, qd, qdd, witness);
      biped7::generalized_forces(par, q, qd, qdd, gf);
      biped7::generalized_forces_and_feet(par, q, qd, qdd, gf2, feet2);
      const double scale = std::max(1.0, witness.norm());
      EXPECT_LT((gf - witness).norm(), 1e-10 * scale);
      EXPECT_LT((gf2 - witness).norm(), 1e-10 * scale);
      // The overload that takes the seven link pitches' cosines and sines (the walk's, from its
      // kinematics): torso, left thigh, shank, foot, right thigh, shank, foot.
      const double th[7] = {q[2],        q[2] + q[3],        q[2] + q[3] + q[4], q[2] + q[3] + q[4] + q[5],
                            q[2] + q[6], q[2] + q[6] + q[7], q[2] + q[6] + q[7] + q[8]};
      double cos_th[7], sin_th[7];
      for (int i = 0; i < 7; ++i) {
        cos_th[i] = std::cos(th[i]);
        sin_th[i] = std::sin(th[i]);
      }
      biped7::Vector9<double> gf3;
      biped7::FootKinematics<double> feet3[2];
      biped7::generalized_forces_and_feet(par, q, qd, qdd, cos_th, sin_th, gf3, feet3);
      EXPECT_LT((gf3 - witness).norm(), 1e-10 * scale);
      EXPECT_LT((feet3[1].position - feet2[1].position).norm(), 1e-12);
      EXPECT_LT((feet3[0].jdot_qd - feet2[0].jdot_qd).norm(), 1e-11 * std::max(1.0, feet2[0].jdot_qd.norm()));
      EXPECT_LT((t.H * qdd + t.cqd + t.G - witness).norm(), 1e-10 * scale);
      for (Side s : {Side::left, Side::right}) {
        biped7::FootKinematics<double> ref;
        biped7::foot_kinematics(par, s, q, qd, ref);
        for (const biped7::FootKinematics<double>* fk :
             {&feet[static_cast<int>(s)], &feet2[static_cast<int>(s)]}) {
          EXPECT_LT((fk->position - ref.position).norm(), 1e-12);
          EXPECT_LT((fk->jacobian - ref.jacobian).norm(), 1e-12);
          EXPECT_LT((fk->jdot_qd - ref.jdot_qd).norm(), 1e-11 * std::max(1.0, ref.jdot_qd.norm()));
        }
      }
    }
  }
}

}  // namespace
