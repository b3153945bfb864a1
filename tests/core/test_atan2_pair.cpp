// Tests of atan2_pair.hpp. The witness is the C library's long-double atan2 (64-bit mantissa
// on x86-64, 113-bit on AArch64): every result must lie within 2 units in the last place of the
// double nearest the true angle, across the quadrants, magnitudes and the method's two splits
// (|y| = |x| and a/b = 1/2), with C's signed zeros and axes exact.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "biped7/core/atan2_pair.hpp"

namespace {

using biped7::atan2_pair;

// |result − true angle| in units of the last place of the true angle rounded to double.
double ulps_off(double result, double y, double x) {
  const long double exact = std::atan2(static_cast<long double>(y), static_cast<long double>(x));
  const double nearest = static_cast<double>(exact);
  const double magnitude = std::fabs(nearest);
  const double ulp = std::nextafter(magnitude, std::numeric_limits<double>::infinity()) - magnitude;
  return static_cast<double>(std::fabs(static_cast<long double>(result) - exact) / ulp);
}

// The worst error over `points`, each also evaluated in the other lane (lanes are independent).
double worst_ulps(const std::vector<std::pair<double, double>>& points) {
  double worst = 0;
  for (std::size_t i = 0; i + 1 < points.size(); i += 2) {
    const auto [y0, x0] = points[i];
    const auto [y1, x1] = points[i + 1];
    double a0 = 0, a1 = 0, b0 = 0, b1 = 0;
    atan2_pair(y0, x0, y1, x1, a0, a1);
    atan2_pair(y1, x1, y0, x0, b1, b0);
    EXPECT_EQ(a0, b0) << "lane 0 and lane 1 differ at (" << y0 << ", " << x0 << ")";
    EXPECT_EQ(a1, b1) << "lane 0 and lane 1 differ at (" << y1 << ", " << x1 << ")";
    worst = std::max({worst, ulps_off(a0, y0, x0), ulps_off(a1, y1, x1)});
  }
  return worst;
}

TEST(Atan2Pair, WithinTwoUlpInEveryQuadrant) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<std::pair<double, double>> points;
  for (int i = 0; i < 400000; ++i) points.emplace_back(unit(random), unit(random));
  EXPECT_LE(worst_ulps(points), 2.0);
}

TEST(Atan2Pair, WithinTwoUlpAcrossMagnitudes) {
  // One coordinate scaled by 2^±40: angles near 0, ±π/2 and ±π, and tiny quotients.
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), exponent(-40.0, 40.0);
  std::vector<std::pair<double, double>> points;
  for (int i = 0; i < 200000; ++i) {
    const double scale = std::exp2(exponent(random));
    if (i % 2 == 0) {
      points.emplace_back(unit(random) * scale, unit(random));
    } else {
      points.emplace_back(unit(random), unit(random) * scale);
    }
  }
  EXPECT_LE(worst_ulps(points), 2.0);
}

TEST(Atan2Pair, WithinTwoUlpAtTheMethodsSplits) {
  // |y|/|x| within 1e-9 of 1/2, 1 and 2: the reduction switches branch there.
  std::mt19937_64 random(13);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<std::pair<double, double>> points;
  for (double ratio : {0.5, 1.0, 2.0}) {
    for (int i = 0; i < 100000; ++i) {
      const double x = unit(random);
      const double sign = unit(random) < 0 ? -1.0 : 1.0;
      points.emplace_back(sign * x * ratio * (1 + 1e-9 * unit(random)), x);
    }
  }
  EXPECT_LE(worst_ulps(points), 2.0);
}

TEST(Atan2Pair, WithinTwoUlpForSubnormalAndHugeArguments) {
  // Subnormal a and b (where 0.5 b would round) and magnitudes up to 1e300.
  const double tiny = std::numeric_limits<double>::denorm_min();
  std::vector<std::pair<double, double>> points;
  for (double y : {1.0, 2.0, 3.0, 5.0, -7.0, 1e3})
    for (double x : {1.0, 3.0, -2.0, 4.0, 1e3}) points.emplace_back(y * tiny, x * tiny);
  std::mt19937_64 random(17);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int i = 0; i < 1000; ++i) points.emplace_back(1e300 * unit(random), 1e300 * unit(random));
  EXPECT_LE(worst_ulps(points), 2.0);
}

TEST(Atan2Pair, SignedZerosAndAxesAsInC) {
  const double pi = std::acos(-1.0);
  struct Case {
    double y, x, expected;
  };
  for (const Case& c : {Case{0.0, 0.0, 0.0}, Case{-0.0, 0.0, -0.0}, Case{0.0, -0.0, pi}, Case{-0.0, -0.0, -pi},
                        Case{0.0, 2.5, 0.0}, Case{-0.0, 2.5, -0.0}, Case{0.0, -2.5, pi}, Case{-0.0, -2.5, -pi},
                        Case{3.0, 0.0, pi / 2}, Case{-3.0, 0.0, -pi / 2}, Case{3.0, -0.0, pi / 2},
                        Case{1.0, 1.0, pi / 4}, Case{-1.0, -1.0, -3 * pi / 4}}) {
    double a = 0, b = 0;
    atan2_pair(c.y, c.x, 1.0, 1.0, a, b);
    EXPECT_EQ(a, c.expected) << "atan2(" << c.y << ", " << c.x << ")";
    EXPECT_EQ(std::signbit(a), std::signbit(c.expected)) << "atan2(" << c.y << ", " << c.x << ")";
  }
}

TEST(Atan2Pair, TinyAnglesKeepTheirValue) {
  // atan(t) = t to the last bit for |t| far below one ulp of 1: also subnormal quotients.
  for (double t : {1e-300, -1e-300, 4.9406564584124654e-324, 1e-20, -3e-17}) {
    double a = 0, b = 0;
    atan2_pair(t, 1.0, -t, 1.0, a, b);
    EXPECT_EQ(a, t);
    EXPECT_EQ(b, -t);
  }
}

}  // namespace
