// Tests of the recursive witness (rnea.hpp) against physics that it does not itself encode:
// CRBA against RNEA columns, ½ q̇ᵀHq̇ against the kinetic energy summed over bodies, the RNEA
// gravity term against finite differences of the potential energy, the power balance
// q̇ᵀτ = dE/dt, and the geometry of the two trees (the re-rooted stance chain sits where the
// floating-base tree puts it). Every test runs for double and long double.
#include <witness/rnea.hpp>

#include "support/motion_fixtures.hpp"
#include "support/random_vector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

namespace {

using biped7::FootPoint;
using biped7::Model;
using biped7::PlanarTree;
using biped7::Side;

using biped7::testing::asymmetric_model;
using biped7::testing::random_vector;
using biped7::testing::table1_model;

template <class T>
class RneaTest : public ::testing::Test {};
using Scalars = ::testing::Types<double, long double>;
TYPED_TEST_SUITE(RneaTest, Scalars);

template <class Scalar, int N>
void check_crba_against_rnea_columns(const PlanarTree<N>& tree, std::mt19937& rng) {
  for (int trial = 0; trial < 50; ++trial) {
    const auto q = random_vector<Scalar, N>(rng, -1.5, 1.5);
    Eigen::Matrix<Scalar, N, N> H;
    biped7::crba<Scalar, N>(tree, q, H);
    const Eigen::Matrix<Scalar, N, 1> zero = Eigen::Matrix<Scalar, N, 1>::Zero();
    Eigen::Matrix<Scalar, N, 1> g, col;
    biped7::rnea<Scalar, N>(tree, q, zero, zero, g);
    for (int j = 0; j < N; ++j) {
      Eigen::Matrix<Scalar, N, 1> e = zero;
      e(j) = Scalar(1);
      biped7::rnea<Scalar, N>(tree, q, zero, e, col);
      // RNEA with q̈ = e_j and q̇ = 0 gives H e_j + G (Walker & Orin's method 1).
      const Eigen::Matrix<Scalar, N, 1> hj = col - g;
      EXPECT_LT(static_cast<double>((hj - H.col(j)).norm()), 1e-12 * (1 + static_cast<double>(H.norm())));
    }
    EXPECT_LT(static_cast<double>((H - H.transpose()).norm()), 1e-13 * static_cast<double>(H.norm()));
  }
}

TYPED_TEST(RneaTest, CrbaEqualsRneaColumns) {
  std::mt19937 rng(11);
  for (const Model& m : {table1_model(), asymmetric_model()}) {
    check_crba_against_rnea_columns<TypeParam, 9>(biped7::make_floating_base_tree(m), rng);
    for (Side s : {Side::left, Side::right})
      for (FootPoint p : {FootPoint::heel, FootPoint::toe, FootPoint::sole})
        check_crba_against_rnea_columns<TypeParam, 7>(
            biped7::make_stance_chain_tree(m, s, p, 0.12), rng);
  }
}

template <class Scalar, int N>
void check_energies(const PlanarTree<N>& tree, std::mt19937& rng) {
  for (int trial = 0; trial < 50; ++trial) {
    const auto q = random_vector<Scalar, N>(rng, -1.5, 1.5);
    const auto qd = random_vector<Scalar, N>(rng, -3, 3);
    const auto qdd = random_vector<Scalar, N>(rng, -10, 10);
    Eigen::Matrix<Scalar, N, N> H;
    biped7::crba<Scalar, N>(tree, q, H);
    // ½ q̇ᵀ H q̇ against the kinetic energy of the bodies, summed directly.
    const Scalar t_h = Scalar(0.5) * qd.dot(H * qd);
    const Scalar t_b = biped7::kinetic_energy<Scalar, N>(tree, q, qd);
    EXPECT_NEAR(static_cast<double>(t_h), static_cast<double>(t_b), 1e-11 * (1 + std::abs(static_cast<double>(t_b))));

    // G = ∂V/∂q by central differences (truncation O(h²) ~ 1e-10 relative).
    const Eigen::Matrix<Scalar, N, 1> zero = Eigen::Matrix<Scalar, N, 1>::Zero();
    Eigen::Matrix<Scalar, N, 1> G;
    biped7::rnea<Scalar, N>(tree, q, zero, zero, G);
    const double h = 1e-5;
    for (int i = 0; i < N; ++i) {
      Eigen::Matrix<Scalar, N, 1> qp = q, qm = q;
      qp(i) += Scalar(h);
      qm(i) -= Scalar(h);
      const double fd = static_cast<double>(biped7::potential_energy<Scalar, N>(tree, qp) -
                                            biped7::potential_energy<Scalar, N>(tree, qm)) / (2 * h);
      EXPECT_NEAR(static_cast<double>(G(i)), fd, 1e-6 * (1 + static_cast<double>(G.norm())));
    }

    // Power balance: q̇ᵀ τ = d/dt (T + V) along q(t) = q + t q̇ + ½ t² q̈.
    Eigen::Matrix<Scalar, N, 1> tau;
    biped7::rnea<Scalar, N>(tree, q, qd, qdd, tau);
    auto energy = [&](double t) {
      const Eigen::Matrix<Scalar, N, 1> qt = q + Scalar(t) * qd + Scalar(0.5 * t * t) * qdd;
      const Eigen::Matrix<Scalar, N, 1> vt = qd + Scalar(t) * qdd;
      return static_cast<double>(biped7::kinetic_energy<Scalar, N>(tree, qt, vt) +
                                 biped7::potential_energy<Scalar, N>(tree, qt));
    };
    const double dEdt = (energy(h) - energy(-h)) / (2 * h);
    const double power = static_cast<double>(qd.dot(tau));
    EXPECT_NEAR(power, dEdt, 1e-5 * (1 + std::abs(power)));
  }
}

TYPED_TEST(RneaTest, EnergiesGravityAndPowerBalance) {
  std::mt19937 rng(12);
  for (const Model& m : {table1_model(), asymmetric_model()}) {
    check_energies<TypeParam, 9>(biped7::make_floating_base_tree(m), rng);
    check_energies<TypeParam, 7>(biped7::make_stance_chain_tree(m, Side::right, FootPoint::toe, -0.1), rng);
  }
}

// The stance chain, re-rooted at the pivot, must place every body where the floating-base tree
// puts it when the floating base is set to the chain's torso pose.
TYPED_TEST(RneaTest, StanceChainGeometryMatchesFloatingBase) {
  using Scalar = TypeParam;
  std::mt19937 rng(13);
  const Model& m = asymmetric_model();
  const PlanarTree<9> fb = biped7::make_floating_base_tree(m);
  for (Side s : {Side::left, Side::right}) {
    for (FootPoint p : {FootPoint::heel, FootPoint::toe, FootPoint::sole}) {
      const double slope = 0.07;
      const PlanarTree<7> ch = biped7::make_stance_chain_tree(m, s, p, slope);
      for (int trial = 0; trial < 20; ++trial) {
        const auto qc = random_vector<Scalar, 7>(rng, -1, 1);
        const Eigen::Matrix<Scalar, 7, 1> zero = Eigen::Matrix<Scalar, 7, 1>::Zero();
        biped7::PlanarTreeState<Scalar, 7> cs;
        biped7::planar_tree_kinematics<Scalar, 7>(ch, qc, zero, zero, cs);
        Eigen::Matrix<Scalar, 9, 1> qf;
        // The torso body of the chain has its origin at the stance hip: move it to the torso
        // frame origin.
        const Eigen::Matrix<Scalar, 2, 1> torso_origin =
            cs.origin[3] - biped7::rnea_detail::rot(cs.angle[3], biped7::rnea_detail::V2<Scalar>(
                                                                     Scalar(m.leg(s).hip_origin.x()),
                                                                     Scalar(m.leg(s).hip_origin.y())));
        qf(0) = torso_origin.x();
        qf(1) = torso_origin.y();
        qf(2) = cs.angle[3];
        const auto st = static_cast<Eigen::Index>(3 + 3 * static_cast<int>(s));
        const auto sw = static_cast<Eigen::Index>(3 + 3 * static_cast<int>(biped7::other(s)));
        for (Eigen::Index k = 0; k < 3; ++k) {
          qf(st + k) = qc(1 + k);
          qf(sw + k) = qc(4 + k);
        }
        const int foot = biped7::floating_base_foot_body(s);
        const Eigen::Matrix<Scalar, 2, 1> pivot =
            biped7::body_point<Scalar, 9>(fb, qf, foot, biped7::foot_point(m.leg(s), p));
        EXPECT_LT(static_cast<double>(pivot.norm()), 1e-13);  // the pivot is the world origin
        // Foot pitch = −λ + q0.
        biped7::PlanarTreeState<Scalar, 9> fs;
        const Eigen::Matrix<Scalar, 9, 1> z9 = Eigen::Matrix<Scalar, 9, 1>::Zero();
        biped7::planar_tree_kinematics<Scalar, 9>(fb, qf, z9, z9, fs);
        EXPECT_NEAR(static_cast<double>(fs.angle[static_cast<std::size_t>(foot)]),
                    static_cast<double>(qc(0)) - slope, 1e-14);
        // Centres of mass agree body by body.
        const int fb_body[7] = {foot, foot - 1, foot - 2, 2,
                                biped7::floating_base_foot_body(biped7::other(s)) - 2,
                                biped7::floating_base_foot_body(biped7::other(s)) - 1,
                                biped7::floating_base_foot_body(biped7::other(s))};
        for (std::size_t b = 0; b < 7; ++b)
          EXPECT_LT(static_cast<double>((cs.com[b] - fs.com[static_cast<std::size_t>(fb_body[b])]).norm()), 1e-13);
      }
    }
  }
}

// A flat foot on level ground at q = 0: the sole point is the pivot, the hip is straight above
// it at the height of the leg (ankle height + shank + thigh).
TEST(Rnea, UprightChainGeometry) {
  const Model& m = table1_model();
  const PlanarTree<7> ch = biped7::make_stance_chain_tree(m, Side::left, FootPoint::sole, 0);
  const Eigen::Matrix<double, 7, 1> zero = Eigen::Matrix<double, 7, 1>::Zero();
  biped7::PlanarTreeState<double, 7> s;
  biped7::planar_tree_kinematics<double, 7>(ch, zero, zero, zero, s);
  EXPECT_NEAR(s.origin[3].x(), 0.0, 1e-15);
  EXPECT_NEAR(s.origin[3].y(), 0.1 + 0.3 + 0.3, 1e-15);
  EXPECT_NEAR(s.com[3].y(), 0.7 + 0.15, 1e-15);  // torso centre of mass 0.15 m above the hip
}

}  // namespace
