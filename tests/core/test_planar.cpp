// Tests of planar.hpp. The pitch rotation R(θ) of docs/conventions.md is checked by its
// defining properties rather than by its formula: the sense (a positive pitch leans +z forward
// and turns +x down), R(a) R(b) = R(a + b), R(−θ) R(θ) = 1, lengths kept; its derivative against
// central finite differences and against automatic differentiation, with d²R/dθ² = −R; the
// surface tangent and normal as the pitched frame of a foot standing on the slope; and sin_cos
// bit for bit against std::sin and std::cos. Double and long double throughout.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>
#include <unsupported/Eigen/AutoDiff>  // after Eigen/Core, which it needs

#include "biped7/core/planar.hpp"

namespace {

using biped7::rotate_pitch;
using biped7::rotate_pitch_derivative;
using biped7::surface_normal;
using biped7::surface_tangent;
using biped7::Vector2;

template <class Scalar>
struct Tolerance;
template <>
struct Tolerance<double> {
  static constexpr double exact = 1e-15;  // a few rounding errors on O(1) values
  static constexpr double step = 1e-5;    // finite-difference step: O(h²) = 1e-10, rounding 1e-11
  static constexpr double difference = 1e-9;
};
template <>
struct Tolerance<long double> {
  static constexpr double exact = 1e-18;
  static constexpr double step = 1e-6;    // O(h²) = 1e-12, rounding 1e-13 with a 64-bit mantissa
  static constexpr double difference = 1e-11;
};

// Fixed-seed angles over several turns (both signs) and vectors of a link's size.
template <class Scalar>
std::vector<Scalar> angles() {
  std::mt19937_64 random(5);
  std::uniform_real_distribution<double> turn(-10.0, 10.0);
  std::vector<Scalar> out{Scalar(0), Scalar(0.3), Scalar(-1.2), Scalar(3.1), Scalar(-3.1)};
  for (int i = 0; i < 200; ++i) out.push_back(Scalar(turn(random)));
  return out;
}
template <class Scalar>
std::vector<Vector2<Scalar>> vectors() {
  std::mt19937_64 random(6);
  std::uniform_real_distribution<double> coordinate(-0.6, 0.6);
  std::vector<Vector2<Scalar>> out{Vector2<Scalar>(Scalar(1), Scalar(0)), Vector2<Scalar>(Scalar(0), Scalar(1))};
  for (int i = 0; i < 20; ++i) out.emplace_back(Scalar(coordinate(random)), Scalar(coordinate(random)));
  return out;
}

template <class Scalar>
double distance(const Vector2<Scalar>& a, const Vector2<Scalar>& b) {
  return static_cast<double>((a - b).norm());
}

template <class Scalar>
class PlanarTyped : public ::testing::Test {};
using Scalars = ::testing::Types<double, long double>;
TYPED_TEST_SUITE(PlanarTyped, Scalars);

TYPED_TEST(PlanarTyped, PositivePitchLeansZForwardAndTurnsXDown) {
  using S = TypeParam;
  const double tol = Tolerance<S>::exact;
  const S theta(0.4);
  const Vector2<S> z_axis = rotate_pitch(theta, Vector2<S>(S(0), S(1)));
  const Vector2<S> x_axis = rotate_pitch(theta, Vector2<S>(S(1), S(0)));
  // The frame's z axis tips forward by θ, its x axis (the toe) down by θ.
  EXPECT_NEAR(static_cast<double>(z_axis.x()), static_cast<double>(std::sin(theta)), tol);
  EXPECT_NEAR(static_cast<double>(z_axis.y()), static_cast<double>(std::cos(theta)), tol);
  EXPECT_NEAR(static_cast<double>(x_axis.x()), static_cast<double>(std::cos(theta)), tol);
  EXPECT_NEAR(static_cast<double>(x_axis.y()), static_cast<double>(-std::sin(theta)), tol);
  // A quarter turn: the toe points straight down, the z axis straight forward.
  const S quarter = S(std::acos(-1.0L) / 2);
  EXPECT_LT(distance(rotate_pitch(quarter, Vector2<S>(S(1), S(0))), Vector2<S>(S(0), S(-1))), tol);
  EXPECT_LT(distance(rotate_pitch(quarter, Vector2<S>(S(0), S(1))), Vector2<S>(S(1), S(0))), tol);
}

TYPED_TEST(PlanarTyped, RotationsComposeInvertAndKeepLengths) {
  using S = TypeParam;
  const double tol = 20 * Tolerance<S>::exact;
  const std::vector<S> a = angles<S>();
  for (std::size_t i = 0; i + 1 < a.size(); ++i) {
    for (const Vector2<S>& v : vectors<S>()) {
      const Vector2<S> both = rotate_pitch(a[i], rotate_pitch(a[i + 1], v));
      EXPECT_LT(distance(both, rotate_pitch(S(a[i] + a[i + 1]), v)), tol);
      EXPECT_LT(distance(rotate_pitch(S(-a[i]), rotate_pitch(a[i], v)), v), tol);
      EXPECT_NEAR(static_cast<double>(rotate_pitch(a[i], v).norm()), static_cast<double>(v.norm()), tol);
    }
  }
  // A whole turn is the identity.
  const S turn = S(2 * std::acos(-1.0L));
  for (const Vector2<S>& v : vectors<S>()) EXPECT_LT(distance(rotate_pitch(turn, v), v), tol);
}

TYPED_TEST(PlanarTyped, DerivativeMatchesCentralFiniteDifferences) {
  using S = TypeParam;
  const S h = S(Tolerance<S>::step);
  const double tol = Tolerance<S>::difference;
  for (const S theta : angles<S>()) {
    for (const Vector2<S>& v : vectors<S>()) {
      // dR/dθ v ≈ (R(θ + h) − R(θ − h)) v / 2h, and d/dθ (dR/dθ v) = −R(θ) v likewise.
      const Vector2<S> first = (rotate_pitch(S(theta + h), v) - rotate_pitch(S(theta - h), v)) / (S(2) * h);
      EXPECT_LT(distance(rotate_pitch_derivative(theta, v), first), tol) << static_cast<double>(theta);
      const Vector2<S> second =
          (rotate_pitch_derivative(S(theta + h), v) - rotate_pitch_derivative(S(theta - h), v)) / (S(2) * h);
      EXPECT_LT(distance(second, Vector2<S>(-rotate_pitch(theta, v))), tol) << static_cast<double>(theta);
    }
  }
}

TEST(Planar, DerivativeMatchesAutomaticDifferentiation) {
  // The same derivative through Eigen's AutoDiffScalar: rotate_pitch taken in dual numbers
  // gives dR/dθ v to rounding, independently of rotate_pitch_derivative's formula.
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
  for (const double theta : angles<double>()) {
    const AD t(theta, 1, 0);
    for (const Vector2<double>& v : vectors<double>()) {
      const Vector2<AD> r = rotate_pitch(t, Vector2<AD>(AD(v.x()), AD(v.y())));
      const Vector2<double> d = rotate_pitch_derivative(theta, v);
      EXPECT_NEAR(r.x().derivatives()[0], d.x(), 1e-15);
      EXPECT_NEAR(r.y().derivatives()[0], d.y(), 1e-15);
      EXPECT_EQ(biped7::scalar_value(r.x()), r.x().value());
    }
  }
}

TYPED_TEST(PlanarTyped, SurfaceTangentAndNormalAreTheFrameOfAFootOnTheSlope) {
  using S = TypeParam;
  const double tol = 4 * Tolerance<S>::exact;
  for (const double deg : {0.0, 10.0, -6.0, 30.0, -44.0}) {
    const S lambda = S(deg * std::acos(-1.0L) / 180);
    const Vector2<S> t = surface_tangent(lambda);
    const Vector2<S> n = surface_normal(lambda);
    // A foot flat on a surface of angle λ has pitch −λ (positive pitch turns the toe down, an
    // uphill λ turns it up): its x and z axes are the tangent and the normal.
    EXPECT_LT(distance(t, rotate_pitch(S(-lambda), Vector2<S>(S(1), S(0)))), tol) << deg;
    EXPECT_LT(distance(n, rotate_pitch(S(-lambda), Vector2<S>(S(0), S(1)))), tol) << deg;
    EXPECT_NEAR(static_cast<double>(t.norm()), 1.0, tol);
    EXPECT_NEAR(static_cast<double>(t.dot(n)), 0.0, tol);
    EXPECT_GT(static_cast<double>(n.y()), 0.0) << "the normal points up";
    // Uphill (λ > 0) the tangent rises: its slope is tan λ.
    EXPECT_NEAR(static_cast<double>(t.y() / t.x()), static_cast<double>(std::tan(lambda)), 2 * tol) << deg;
  }
}

// The witnesses, each alone in a function that is never inlined: side by side on one angle,
// GCC (with -fno-math-errno) merges std::sin and std::cos into a sincos call itself, and the
// test would compare sincos with sincos.
[[gnu::noinline]] double separate_sin(double x) { return std::sin(x); }
[[gnu::noinline]] double separate_cos(double x) { return std::cos(x); }

std::uint64_t bits(double x) {
  std::uint64_t b = 0;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

TEST(Planar, SinCosIsBitIdenticalToStdSinAndCos) {
  // Run-time angles only (a literal could be folded by the compiler with another rounding):
  // uniform over ±10 turns, tiny and huge magnitudes (the argument reduction's paths), and the
  // axes and signed zeros.
  std::mt19937_64 random(29);
  std::uniform_real_distribution<double> turn(-63.0, 63.0), exponent(-30.0, 30.0);
  std::vector<double> xs;
  for (int i = 0; i < 100000; ++i) xs.push_back(turn(random));
  for (int i = 0; i < 20000; ++i) xs.push_back((i % 2 == 0 ? 1 : -1) * std::exp2(exponent(random)));
  const double pi = std::acos(-1.0);
  for (double x : {0.0, -0.0, pi / 2, pi, -pi, 2 * pi, 1e22, 1e300, 5e-324, 0.2, -0.2}) xs.push_back(x);
  std::size_t differ = 0;
  for (const double x : xs) {
    volatile double hidden = x;
    const double y = hidden;
    double s = 2, c = 2;
    biped7::sin_cos(y, s, c);
    if (bits(s) != bits(separate_sin(y)) || bits(c) != bits(separate_cos(y))) {
      if (++differ <= 5) ADD_FAILURE() << "sin_cos(" << y << ") = (" << s << ", " << c << ")";
    }
  }
  EXPECT_EQ(differ, 0u);
  // Outside the domain both are NaN, like std::sin and std::cos.
  for (double x : {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                   std::numeric_limits<double>::quiet_NaN()}) {
    double s = 0, c = 0;
    biped7::sin_cos(x, s, c);
    EXPECT_TRUE(std::isnan(s));
    EXPECT_TRUE(std::isnan(c));
  }
}

TEST(Planar, SinCosOfOtherScalarsIsStdSinAndCos) {
  std::mt19937_64 random(31);
  std::uniform_real_distribution<double> turn(-20.0, 20.0);
  for (int i = 0; i < 1000; ++i) {
    volatile long double hidden = static_cast<long double>(turn(random));
    const long double x = hidden;
    long double s = 2, c = 2;
    biped7::sin_cos(x, s, c);
    EXPECT_EQ(s, std::sin(x));
    EXPECT_EQ(c, std::cos(x));
  }
  // In dual numbers: value and derivative (d sin = cos, d cos = −sin).
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
  volatile double hidden = 0.7;
  const double x = hidden;
  AD s, c;
  biped7::sin_cos(AD(x, 1, 0), s, c);
  EXPECT_EQ(s.value(), std::sin(x));
  EXPECT_EQ(c.value(), std::cos(x));
  EXPECT_EQ(s.derivatives()[0], std::cos(x));
  EXPECT_EQ(c.derivatives()[0], -std::sin(x));
}

TEST(Planar, ScalarValueIsTheRealPart) {
  EXPECT_EQ(biped7::scalar_value(0.25), 0.25);
  EXPECT_EQ(biped7::scalar_value(0.1L), static_cast<double>(0.1L));
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 2, 1>>;
  EXPECT_EQ(biped7::scalar_value(AD(-1.5, 2, 1)), -1.5);
}

}  // namespace
