// Heel strike (impact.hpp) on constructed pre-impact states, against conditions it must meet
// and quantities computed here directly: after the impact both the heel and the stance foot are
// at rest; the energy lost equals KE⁻ − KE⁺ computed from H; the velocity jump lies in the span
// of H⁻¹Jᵀ (an impulse only through the contacts).
#include <random>

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "biped7/dynamics/impact.hpp"
#include "biped7/io/urdf_loader.hpp"

namespace biped7 {
namespace {

TEST(HeelStrike, StopsTheHeelAndLosesTheRightEnergy) {
  const Model model = load_model(BIPED7_TEST_URDF);
  const FloatingBaseParameters<double> par = FloatingBaseParameters<double>::from_model(model);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 100; ++trial) {
    const Side stance = trial % 2 ? Side::left : Side::right;
    Vector9<double> q;
    q << 0.2, 0.6, 0.1 * u(rng), -0.3 + 0.1 * u(rng), 0.4 + 0.1 * u(rng), -0.1, 0.2 * u(rng), 0.3 + 0.1 * u(rng),
        0.1 * u(rng);
    // A pre-impact velocity that keeps the stance foot still (it was held in single support).
    Vector9<double> v;
    for (int i = 0; i < 9; ++i) v(i) = u(rng);
    ContactState held;
    (stance == Side::left ? held.left : held.right) = FootContact::flat;
    ContactConstraints<double> c;
    contact_constraints(par, held, q, v, c);
    const Eigen::MatrixXd J = c.jacobian;
    v -= J.transpose() * (J * J.transpose()).ldlt().solve(J * v);
    ImpactReport<double> r;
    ASSERT_TRUE(heel_strike(par, stance, q, v, Vector2<double>(0, 1), r));
    const Vector9<double> after = v + r.velocity_jump;
    // Both contacts at rest after the strike.
    ContactState both = held;
    (stance == Side::left ? both.right : both.left) = FootContact::heel;
    ContactConstraints<double> cb;
    contact_constraints(par, both, q, after, cb);
    EXPECT_LT((cb.jacobian * after).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_GT(r.heel_velocity.norm(), 1e-3);  // there was something to stop
    // Energy bookkeeping, directly.
    Matrix9<double> H;
    mass_matrix(par, q, H);
    const double before = 0.5 * v.dot(H * v), ke_after = 0.5 * after.dot(H * after);
    EXPECT_NEAR(r.energy_before, before, 1e-12 * (1 + before));
    EXPECT_NEAR(r.energy_lost, before - ke_after, 1e-10 * (1 + before));
    EXPECT_GE(r.energy_lost, 0.0);
    // H Δq̇ = Jᵀ Λ: no impulse outside the contacts.
    const Eigen::MatrixXd Jb = cb.jacobian;
    const Eigen::VectorXd impulse = H * r.velocity_jump;
    const Eigen::VectorXd lambda = (Jb * Jb.transpose()).ldlt().solve(Jb * impulse);
    EXPECT_LT((impulse - Jb.transpose() * lambda).cwiseAbs().maxCoeff(), 1e-10);
  }
}

TEST(HeelStrike, AHeelArrivingAtRestSuffersNothing) {
  const Model model = load_model(BIPED7_TEST_URDF);
  const FloatingBaseParameters<double> par = FloatingBaseParameters<double>::from_model(model);
  Vector9<double> q;
  q << 0.2, 0.6, 0.0, -0.3, 0.4, -0.1, 0.2, 0.3, -0.2;
  ImpactReport<double> r;
  ASSERT_TRUE(heel_strike(par, Side::left, q, Vector9<double>::Zero(), Vector2<double>(0, 1), r));
  EXPECT_EQ(r.energy_lost, 0.0);
  EXPECT_EQ(r.max_joint_velocity_jump, 0.0);
  EXPECT_FALSE(r.pulls);
}

}  // namespace
}  // namespace biped7
