// Tests of spline.hpp: every knot hit, the end conditions, C² at every knot (both sides), and an
// independent witness for each end condition: a cubic spline reproduces exactly any cubic that
// satisfies its end conditions, and converges at O(h⁴) on a smooth function.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "biped7/motion/spline.hpp"

namespace {

using biped7::CubicSpline;
using biped7::SplineEnd;

template <class Scalar>
Scalar cubic(Scalar t) { return Scalar(0.3) - Scalar(1.2) * t + Scalar(0.7) * t * t - Scalar(0.25) * t * t * t; }
template <class Scalar>
Scalar cubic_d(Scalar t) { return -Scalar(1.2) + Scalar(1.4) * t - Scalar(0.75) * t * t; }
template <class Scalar>
Scalar cubic_dd(Scalar t) { return Scalar(1.4) - Scalar(1.5) * t; }

template <class Scalar>
std::vector<Scalar> uneven_knots() {
  return {Scalar(0), Scalar(0.18), Scalar(0.4), Scalar(0.9), Scalar(1.08), Scalar(1.5)};
}

// Checks C⁰, C¹, C² at every interior break by evaluating both adjacent pieces at the break.
template <class Scalar>
void expect_c2(const biped7::PiecewisePolynomial<Scalar>& curve, double tol) {
  for (std::size_t i = 1; i < curve.piece_count(); ++i) {
    const Scalar t = curve.breaks()[i];
    const auto left = curve.evaluate_piece(i - 1, t);
    const auto right = curve.evaluate_piece(i, t);
    EXPECT_NEAR(static_cast<double>(left.value), static_cast<double>(right.value), tol) << "C0 at " << static_cast<double>(t);
    EXPECT_NEAR(static_cast<double>(left.first), static_cast<double>(right.first), tol) << "C1 at " << static_cast<double>(t);
    EXPECT_NEAR(static_cast<double>(left.second), static_cast<double>(right.second), tol) << "C2 at " << static_cast<double>(t);
  }
}

template <class Scalar>
class SplineTyped : public ::testing::Test {};
using Scalars = ::testing::Types<double, long double>;
TYPED_TEST_SUITE(SplineTyped, Scalars);

TYPED_TEST(SplineTyped, ClampedReproducesACubicExactly) {
  using S = TypeParam;
  const std::vector<S> t = uneven_knots<S>();
  std::vector<S> y;
  for (S ti : t) y.push_back(cubic(ti));
  const auto spline = CubicSpline<S>::clamped(t, y, cubic_d(t.front()), cubic_d(t.back()));
  for (int i = 0; i <= 300; ++i) {
    const S ti = S(1.5) * S(i) / S(300);
    const auto p = spline.evaluate(ti);
    EXPECT_NEAR(static_cast<double>(p.value), static_cast<double>(cubic(ti)), 1e-13);
    EXPECT_NEAR(static_cast<double>(p.first), static_cast<double>(cubic_d(ti)), 1e-12);
    EXPECT_NEAR(static_cast<double>(p.second), static_cast<double>(cubic_dd(ti)), 1e-11);
  }
  expect_c2(spline.curve(), 1e-12);
}

TYPED_TEST(SplineTyped, Clamped2ReproducesACubicAndAddsOneKnotPerEnd) {
  using S = TypeParam;
  const std::vector<S> t = uneven_knots<S>();
  std::vector<S> y;
  for (S ti : t) y.push_back(cubic(ti));
  const CubicSpline<S> spline(t, y, SplineEnd<S>::clamped2(cubic_d(t.front()), cubic_dd(t.front())),
                              SplineEnd<S>::clamped2(cubic_d(t.back()), cubic_dd(t.back())));
  EXPECT_EQ(spline.curve().piece_count(), t.size() + 1);
  for (int i = 0; i <= 300; ++i) {
    const S ti = S(1.5) * S(i) / S(300);
    EXPECT_NEAR(static_cast<double>(spline.value(ti)), static_cast<double>(cubic(ti)), 1e-12);
    EXPECT_NEAR(static_cast<double>(spline.second_derivative(ti)), static_cast<double>(cubic_dd(ti)), 1e-10);
  }
}

TYPED_TEST(SplineTyped, Clamped2HonoursArbitraryEndDerivativesAndKnots) {
  using S = TypeParam;
  const std::vector<S> t{S(0), S(0.36), S(0.9)};
  const std::vector<S> y{S(0.6), S(0.62), S(0.6)};
  const CubicSpline<S> spline(t, y, SplineEnd<S>::clamped2(S(0), S(0)), SplineEnd<S>::clamped2(S(0.05), S(-0.4)));
  for (std::size_t i = 0; i < t.size(); ++i)
    EXPECT_NEAR(static_cast<double>(spline.value(t[i])), static_cast<double>(y[i]), 1e-15);
  const auto a = spline.evaluate(S(0));
  const auto b = spline.evaluate(S(0.9));
  EXPECT_NEAR(static_cast<double>(a.first), 0.0, 1e-13);
  EXPECT_NEAR(static_cast<double>(a.second), 0.0, 1e-12);
  EXPECT_NEAR(static_cast<double>(b.first), 0.05, 1e-13);
  EXPECT_NEAR(static_cast<double>(b.second), -0.4, 1e-12);
  expect_c2(spline.curve(), 1e-12);
  // One interval with both ends clamped2: a minimum-order C² transition (two inner free knots).
  const CubicSpline<S> single({S(0), S(1)}, {S(0), S(1)}, SplineEnd<S>::clamped2(S(0), S(0)),
                              SplineEnd<S>::clamped2(S(0), S(0)));
  EXPECT_EQ(single.curve().piece_count(), 3u);
  EXPECT_NEAR(static_cast<double>(single.value(S(0.5))), 0.5, 1e-14);  // odd symmetry about t = 0.5
  expect_c2(single.curve(), 1e-12);
}

TYPED_TEST(SplineTyped, NaturalHasZeroEndCurvatureAndReproducesALine) {
  using S = TypeParam;
  const std::vector<S> t = uneven_knots<S>();
  std::vector<S> line;
  std::vector<S> wave;
  for (S ti : t) {
    line.push_back(S(2) - S(3) * ti);
    wave.push_back(std::sin(S(3) * ti));
  }
  const auto l = CubicSpline<S>::natural(t, line);
  for (int i = 0; i <= 50; ++i) {
    const S ti = S(1.5) * S(i) / S(50);
    EXPECT_NEAR(static_cast<double>(l.value(ti)), static_cast<double>(S(2) - S(3) * ti), 1e-14);
  }
  const auto w = CubicSpline<S>::natural(t, wave);
  EXPECT_NEAR(static_cast<double>(w.second_derivative(t.front())), 0.0, 1e-12);
  EXPECT_NEAR(static_cast<double>(w.second_derivative(t.back())), 0.0, 1e-12);
  for (std::size_t i = 0; i < t.size(); ++i)
    EXPECT_NEAR(static_cast<double>(w.value(t[i])), static_cast<double>(wave[i]), 1e-15);
  expect_c2(w.curve(), 1e-12);
}

TYPED_TEST(SplineTyped, PeriodicMatchesDerivativesAtBothEndsWithDrift) {
  using S = TypeParam;
  // Huang's hip x: advances one step per cycle, equal velocity and acceleration at both ends.
  const std::vector<S> t{S(0), S(0.18), S(0.9)};
  const std::vector<S> y{S(0.23), S(0.27), S(0.73)};
  const auto spline = CubicSpline<S>::periodic(t, y);
  const auto a = spline.evaluate(S(0));
  const auto b = spline.evaluate(S(0.9));
  EXPECT_NEAR(static_cast<double>(a.first), static_cast<double>(b.first), 1e-13);
  EXPECT_NEAR(static_cast<double>(a.second), static_cast<double>(b.second), 1e-12);
  for (std::size_t i = 0; i < t.size(); ++i)
    EXPECT_NEAR(static_cast<double>(spline.value(t[i])), static_cast<double>(y[i]), 1e-15);
  // Stacking copies shifted by the drift gives a C² curve: the reason for Huang's conditions.
  biped7::PiecewisePolynomial<S> stacked = spline.curve();
  for (int k = 1; k < 3; ++k) {
    const auto shifted = CubicSpline<S>::periodic(
        {t[0] + S(0.9) * S(k), t[1] + S(0.9) * S(k), t[2] + S(0.9) * S(k)},
        {y[0] + S(0.5) * S(k), y[1] + S(0.5) * S(k), y[2] + S(0.5) * S(k)});
    stacked.append(shifted.curve());
  }
  expect_c2(stacked, 1e-12);
}

TEST(Spline, PeriodicConvergesAtFourthOrderOnASine) {
  // Independent witness of the periodic system: the error on sin(2πt) over one period falls
  // by ~16 when the knot spacing halves.
  double previous = 0;
  for (int n : {8, 16, 32}) {
    std::vector<double> t;
    std::vector<double> y;
    for (int i = 0; i <= n; ++i) {
      t.push_back(double(i) / n);
      y.push_back(std::sin(2 * M_PI * t.back()));
    }
    const auto s = CubicSpline<double>::periodic(t, y);
    double err = 0;
    for (int i = 0; i <= 1000; ++i) {
      const double ti = i / 1000.0;
      err = std::max(err, std::abs(s.value(ti) - std::sin(2 * M_PI * ti)));
    }
    if (previous > 0) {
      EXPECT_GT(previous / err, 12.0);
      EXPECT_LT(previous / err, 20.0);
    }
    previous = err;
  }
}

TEST(Spline, RejectsBadInput) {
  EXPECT_THROW(CubicSpline<double>::natural({0.0}, {1.0}), biped7::Error);
  EXPECT_THROW(CubicSpline<double>::natural({0.0, 0.0}, {1.0, 2.0}), biped7::Error);
  EXPECT_THROW(CubicSpline<double>::natural({0.0, 1.0}, {1.0}), biped7::Error);
  EXPECT_THROW(CubicSpline<double>({0.0, 1.0}, {1.0, 2.0}, SplineEnd<double>::periodic(),
                                   SplineEnd<double>::natural()),
               biped7::Error);
}

}  // namespace
