// The fixed ZMP's solver (torso_balance.hpp, the chapter's "auto detector") against witnesses
// that share no code with it:
// - the B-spline basis: partition of unity, derivatives against central differences, the
//   piecewise-polynomial form against the basis, C² at the knots;
// - the banded solve against a dense factorization;
// - the torso's share of eq. (30) against zmp_from_links over the whole robot's kinematics at
//   the same pitch, and its analytic gradient against central differences;
// - the fit's gradient against central differences of its objective, its normal matrix banded.
// The pass that feeds it from a walk (fixed_zmp.hpp) is tested in test_fixed_zmp.cpp.
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "biped7/motion/gait_plan.hpp"
#include "biped7/motion/ik.hpp"
#include "biped7/motion/kinematics.hpp"
#include "biped7/walk/torso_balance.hpp"
#include "biped7/walk/zmp.hpp"
#include "support/motion_fixtures.hpp"

namespace biped7 {
namespace {

using testing::scenario;
using testing::table1_model;

TEST(CubicBSplineBasis, SumsToOneAndItsDerivativesMatchCentralDifferences) {
  const CubicBSplineBasis basis({0.0, 0.1, 0.25, 0.3, 0.5, 0.9, 1.0});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> time(0.001, 0.999);
  const double h = 1e-5;
  for (int trial = 0; trial < 200; ++trial) {
    const double t = time(rng);
    double d[4][4], dp[4][4], dm[4][4];
    const std::size_t span = basis.evaluate(t, d);
    // the neighbours in the same span (h is far below the shortest span, 0.05 s)
    if (basis.evaluate(t + h, dp) != span || basis.evaluate(t - h, dm) != span) continue;
    double sum = 0, sum_d = 0;
    for (int j = 0; j < 4; ++j) {
      sum += d[0][j];
      sum_d += d[1][j];
      EXPECT_GE(d[0][j], -1e-15);
      for (int k = 0; k < 3; ++k) {
        const double central = (dp[k][j] - dm[k][j]) / (2 * h);
        EXPECT_NEAR(d[k + 1][j], central, 1e-5 * (1 + std::abs(central))) << "t " << t << " k " << k;
      }
    }
    EXPECT_NEAR(sum, 1.0, 1e-14);
    EXPECT_NEAR(sum_d, 0.0, 1e-10);
  }
}

TEST(CubicBSplineBasis, ItsPiecewisePolynomialIsTheSplineAndC2AtTheKnots) {
  const std::vector<double> breaks{0.0, 0.1, 0.25, 0.3, 0.5, 0.9, 1.0};
  const CubicBSplineBasis basis(breaks);
  Eigen::VectorXd control(static_cast<Eigen::Index>(basis.size()));
  for (Eigen::Index j = 0; j < control.size(); ++j) control[j] = std::sin(1.3 * static_cast<double>(j)) * 0.3;
  const PiecewisePolynomial<double> curve = basis.curve(control);
  ASSERT_EQ(curve.piece_count(), breaks.size() - 1);
  for (double t = 0; t <= 1.0; t += 0.0137) {
    double d[4][4];
    const std::size_t span = basis.evaluate(t, d);
    const CurvePoint<double> p = curve.evaluate(t);
    double v[3] = {0, 0, 0};
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 4; ++j) v[k] += d[k][j] * control[static_cast<Eigen::Index>(span - 3) + j];
    EXPECT_NEAR(p.value, v[0], 1e-13);
    EXPECT_NEAR(p.first, v[1], 1e-11);
    EXPECT_NEAR(p.second, v[2], 1e-9);
  }
  for (std::size_t i = 1; i + 1 < breaks.size(); ++i) {
    const CurvePoint<double> left = curve.evaluate_piece(i - 1, breaks[i]);
    const CurvePoint<double> right = curve.evaluate_piece(i, breaks[i]);
    EXPECT_NEAR(left.value, right.value, 1e-13);
    EXPECT_NEAR(left.first, right.first, 1e-11);
    EXPECT_NEAR(left.second, right.second, 1e-8);
  }
}

TEST(TorsoBalance, TheBandedSolveAgreesWithADenseFactorization) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  const Eigen::Index n = 40, width = 3;
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(3 * n, n);  // rows touching 4 neighbouring columns
  for (Eigen::Index r = 0; r < 3 * n; ++r)
    for (Eigen::Index c = std::min(r / 3, n - 4), k = 0; k < 4; ++k) j(r, c + k) = u(rng);
  const Eigen::MatrixXd a = j.transpose() * j + 1e-6 * Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) b[i] = u(rng);
  detail::BandMatrix band(n, width);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index k = std::max<Eigen::Index>(0, i - width); k <= i; ++k) band.add(i, k, a(i, k));
  ASSERT_EQ(band.dense(), a);
  const Eigen::VectorXd banded = detail::solve_banded_spd(band, b);
  const Eigen::VectorXd dense = a.ldlt().solve(b);
  EXPECT_LT((banded - dense).norm(), 1e-9 * dense.norm());
  EXPECT_LT((a * banded - b).norm(), 1e-10 * b.norm());
}

TorsoBody torso_body() {
  return TorsoBody{table1_model().torso.mass, table1_model().torso.inertia, table1_model().torso.com, 9.81};
}

// The torso's share of eq. (30) at a gait sample with the torso pitch set to (θ, θ̇, θ̈): the legs'
// terms from the whole robot's kinematics, and the ZMP of all seven links by zmp_from_links.
struct Witness {
  TorsoZmpTerms terms;
  double along = 0;  // zmp_from_links [m]
};

Witness whole_robot_zmp(const GaitSample<double>& planned, double theta, double theta_d, double theta_dd,
                        const Vector2d& line_point, const Vector2d& line_tangent) {
  GaitSample<double> s = planned;
  s.base.pitch = theta;
  s.base.pitch_d = theta_d;
  s.base.pitch_dd = theta_dd;
  JointMotion<double> joints;
  EXPECT_EQ(solve_ik(table1_model(), s, joints), IkStatus::ok);
  RobotKinematics<double> kin;
  forward_kinematics(table1_model(), s.base, joints.q, joints.qd, joints.qdd, kin);
  LinkAccelerations<double> links;
  Witness w;
  for (std::size_t i = 0; i < link_count; ++i) {
    links.com[i] = kin.links[i].com;
    links.com_acc[i] = kin.links[i].com_acceleration;
    links.angular_acc[i] = kin.links[i].alpha;
    if (i == 0) continue;
    const LinkInertia& b = link_inertia(table1_model(), static_cast<LinkId>(i));
    const Vector2d f = b.mass * (kin.links[i].com_acceleration + Vector2d(0, 9.81));
    w.terms.legs_force += f;
    w.terms.legs_moment += kin.links[i].com.y() * f.x() - kin.links[i].com.x() * f.y() + b.inertia * kin.links[i].alpha;
  }
  ZmpPoint<double> zmp;
  EXPECT_TRUE(zmp_from_links(table1_model(), links, 9.81, line_point, line_tangent, zmp));
  w.along = zmp.along;
  w.terms.line_point = line_point;
  w.terms.line_tangent = line_tangent;
  w.terms.hip = s.base.position;
  w.terms.hip_acceleration = s.base.acceleration;
  return w;
}

TEST(TorsoZmp, IsEquation30OfTheWholeRobotAndItsGradientMatchesCentralDifferences) {
  const GaitPlan<double> plan(table1_model(), scenario("slope-up-10"));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> time(0.0, static_cast<double>(plan.duration()));
  std::uniform_real_distribution<double> pitch(-0.35, 0.35), rate(-2, 2), acc(-30, 30);
  const double lambda = 10 * 3.14159265358979323846 / 180;
  const Vector2d tangent(std::cos(lambda), std::sin(lambda));
  GaitSample<double> s;
  for (int trial = 0; trial < 50; ++trial) {
    plan.evaluate(time(rng), s);
    const double th = pitch(rng), thd = rate(rng), thdd = acc(rng);
    const Vector2d point = s.foot(s.support).ankle;  // any point of the line
    const Witness w = whole_robot_zmp(s, th, thd, thdd, point, tangent);
    double along = 0;
    Eigen::Vector3d gradient;
    ASSERT_TRUE(torso_zmp(torso_body(), w.terms, th, thd, thdd, along, &gradient));
    EXPECT_NEAR(along, w.along, 1e-10);
    const double h[3] = {1e-6, 1e-5, 1e-4};
    for (int u = 0; u < 3; ++u) {
      double x[3] = {th, thd, thdd}, plus = 0, minus = 0;
      x[u] += h[u];
      ASSERT_TRUE(torso_zmp(torso_body(), w.terms, x[0], x[1], x[2], plus));
      x[u] -= 2 * h[u];
      ASSERT_TRUE(torso_zmp(torso_body(), w.terms, x[0], x[1], x[2], minus));
      const double central = (plus - minus) / (2 * h[u]);
      EXPECT_NEAR(gradient[u], central, 1e-6 * (1 + std::abs(central))) << "u " << u;
    }
  }
}

// The fit's gradient (Jᵀ r, half the gradient of its squared objective), assembled from
// torso_zmp's gradient and the B-spline basis, against central differences of the objective.
TEST(TorsoBalance, TheFitsAnalyticGradientMatchesCentralDifferences) {
  const GaitPlan<double> plan(table1_model(), scenario("level"));
  const std::vector<double> breaks = torso_profile_breaks({0.18, 0.9, 1.08}, 1.26);
  const CubicBSplineBasis spline(breaks);
  std::vector<TorsoZmpTerms> terms;
  std::vector<detail::BalanceSampleBasis> basis;
  std::vector<double> weight;
  GaitSample<double> s;
  for (double t = 0; t <= 1.26; t += 0.01) {
    plan.evaluate(t, s);
    Witness w = whole_robot_zmp(s, 0, 0, 0, s.foot(s.support).ankle, Vector2d(1, 0));
    w.terms.time = t;
    w.terms.lo = -0.02;  // a narrow region, so that many samples lie outside it
    w.terms.hi = 0.03;
    terms.push_back(w.terms);
    detail::BalanceSampleBasis b;
    double d[4][4];
    b.span = spline.evaluate(t, d);
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 4; ++j) b.d[k][j] = d[k][j];
    basis.push_back(b);
    weight.push_back(0.01);
  }
  const std::size_t n = spline.size();
  const Eigen::Index np = static_cast<Eigen::Index>(n) - 4;
  std::vector<Eigen::Index> to_param(n);
  for (std::size_t j = 0; j < n; ++j) to_param[j] = std::clamp(static_cast<Eigen::Index>(j) - 2, Eigen::Index(0), np - 1);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  Eigen::VectorXd p(np);
  for (Eigen::Index j = 0; j < np; ++j) p[j] = u(rng);
  const auto controls = [&](const Eigen::VectorXd& q) {
    Eigen::VectorXd c(static_cast<Eigen::Index>(n));
    for (std::size_t j = 0; j < n; ++j) c[static_cast<Eigen::Index>(j)] = q[to_param[j]];
    return c;
  };
  const double smooth = 1e-4, pin = 1e-3, pin_value = 0.05;
  detail::BandMatrix band(np, 3);
  Eigen::VectorXd gradient(np);
  const TorsoBody body = torso_body();
  const auto zmp = [&](std::size_t i, const double (&v)[3], double& along, Eigen::Vector3d* g) {
    return torso_zmp(body, terms[i], v[0], v[1], v[2], along, g);
  };
  detail::balance_objective(terms, zmp, basis, weight, controls(p), to_param, smooth, pin, pin_value, {}, &band,
                            &gradient);
  const Eigen::MatrixXd normal = band.dense();
  EXPECT_GT(gradient.norm(), 1e-3);
  const double h = 1e-7;
  for (Eigen::Index j = 0; j < np; ++j) {
    Eigen::VectorXd plus = p, minus = p;
    plus[j] += h;
    minus[j] -= h;
    const double fp = detail::balance_objective(terms, zmp, basis, weight, controls(plus), to_param, smooth,
                                                pin, pin_value, {}, nullptr, nullptr);
    const double fm = detail::balance_objective(terms, zmp, basis, weight, controls(minus), to_param, smooth,
                                                pin, pin_value, {}, nullptr, nullptr);
    const double central = 0.5 * (fp - fm) / (2 * h);
    EXPECT_NEAR(gradient[j], central, 1e-5 * (1 + std::abs(central))) << "parameter " << j;
  }
  // The normal matrix is the Gauss–Newton JᵀJ (plus the pin's diagonal): positive semi-definite.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(normal);
  EXPECT_GT(eigen.eigenvalues().minCoeff(), -1e-9 * eigen.eigenvalues().maxCoeff());
  EXPECT_GT(normal.trace(), 0.0);
}

}  // namespace
}  // namespace biped7
