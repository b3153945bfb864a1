// Tests of vandermonde.hpp: the fit honours value and derivative conditions (eq. (8)), recovers a
// known polynomial, reports the condition number (checked against a closed form), refuses an
// ill-conditioned fit, and agrees with the cubic spline through the same breakpoints.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "biped7/motion/spline.hpp"
#include "biped7/motion/vandermonde.hpp"

namespace {

using biped7::FitCondition;
using biped7::VandermondeFit;

template <class Scalar>
class VandermondeTyped : public ::testing::Test {};
using Scalars = ::testing::Types<double, long double>;
TYPED_TEST_SUITE(VandermondeTyped, Scalars);

TYPED_TEST(VandermondeTyped, RecoversASexticFromValuesAndDerivatives) {
  using S = TypeParam;
  // p(t) = Σ a_j t^j on [1, 2.08] (a step late in a walk): 5 values and 2 slopes, as eqs. (7)-(8).
  const S a[7] = {S(0.1), S(-0.4), S(0.9), S(0.3), S(-0.7), S(0.2), S(0.05)};
  const auto p = [&](S t, int d) {
    S sum(0);
    for (int j = d; j < 7; ++j) {
      S f(1);
      for (int k = 0; k < d; ++k) f *= S(j - k);
      sum += a[j] * f * std::pow(t, S(j - d));
    }
    return sum;
  };
  const S t0(1), t1(2.08);
  std::vector<FitCondition<S>> c;
  for (S t : {S(1), S(1.18), S(1.4), S(1.9), S(2.08)}) c.push_back({t, 0, p(t, 0)});
  c.push_back({t0, 1, p(t0, 1)});
  c.push_back({t1, 1, p(t1, 1)});
  const VandermondeFit<S> fit(c, t0, t1, "test");
  EXPECT_EQ(fit.degree(), 6);
  EXPECT_GE(static_cast<double>(fit.condition_number()), 1.0);
  for (int i = 0; i <= 100; ++i) {
    const S t = t0 + (t1 - t0) * S(i) / S(100);
    const auto v = fit.evaluate(t);
    EXPECT_NEAR(static_cast<double>(v.value), static_cast<double>(p(t, 0)), 1e-11);
    EXPECT_NEAR(static_cast<double>(v.first), static_cast<double>(p(t, 1)), 1e-9);
    EXPECT_NEAR(static_cast<double>(v.second), static_cast<double>(p(t, 2)), 1e-8);
  }
}

TEST(Vandermonde, HonoursEveryConditionExactly) {
  // Foot angle of eq. (1): 4 breakpoints, zero velocity and acceleration at both ends.
  const std::vector<FitCondition<double>> c{{0.0, 0, 0.0},  {0.18, 0, -0.2}, {0.9, 0, 0.2},
                                            {1.08, 0, 0.0}, {0.0, 1, 0.0},   {1.08, 1, 0.0},
                                            {0.0, 2, 0.0},  {1.08, 2, 0.0}};
  const VandermondeFit<double> fit(c, 0.0, 1.08, "foot angle");
  for (const auto& k : c) {
    const auto v = fit.evaluate(k.time);
    const double got = k.order == 0 ? v.value : k.order == 1 ? v.first : v.second;
    EXPECT_NEAR(got, k.value, 1e-12) << "t " << k.time << " order " << k.order;
  }
}

TEST(Vandermonde, ConditionNumberMatchesClosedForm) {
  // Values at both ends of the interval: A = [[1, 0], [1, 1]], whose 2-norm condition number is
  // the square of the golden ratio, (3 + √5)/2.
  const VandermondeFit<double> fit({{2.0, 0, 1.0}, {3.0, 0, 4.0}}, 2.0, 3.0);
  EXPECT_NEAR(fit.condition_number(), (3 + std::sqrt(5.0)) / 2, 1e-12);
  EXPECT_NEAR(fit.evaluate(2.5).value, 2.5, 1e-15);
}

TEST(Vandermonde, RefusesAnIllConditionedFit) {
  // Twelve values crowded into the first 2 % of the interval: hopeless conditioning.
  std::vector<FitCondition<double>> c;
  for (int i = 0; i < 12; ++i) c.push_back({0.02 * i / 11.0, 0, std::sin(double(i))});
  try {
    const VandermondeFit<double> fit(c, 0.0, 1.0, "ankle z of step 3");
    FAIL() << "expected a refusal, condition number " << fit.condition_number();
  } catch (const biped7::Error& e) {
    EXPECT_EQ(e.parameter(), "interpolation");
    const std::string what = e.what();
    EXPECT_NE(what.find("ankle z of step 3"), std::string::npos) << what;
    EXPECT_NE(what.find("condition number"), std::string::npos) << what;
    EXPECT_NE(what.find("interpolation: spline"), std::string::npos) << what;
  }
  // A duplicated condition is singular, reported the same way.
  EXPECT_THROW(VandermondeFit<double>({{0.0, 0, 1.0}, {0.0, 0, 1.0}}, 0.0, 1.0), biped7::Error);
}

TEST(Vandermonde, AgreesWithTheSplineThroughTheSameBreakpoints) {
  // Ankle z of a level step (eq. (4) with Table 1) with zero velocities (eq. (8)): the two
  // interpolations of the chapter differ by millimetres, not centimetres.
  const std::vector<double> t{0.0, 0.18, 0.4, 0.9, 1.08};
  const std::vector<double> z{0.1, 0.1238, 0.16, 0.118, 0.1};
  const auto spline = biped7::CubicSpline<double>::clamped(t, z, 0.0, 0.0);
  std::vector<FitCondition<double>> c;
  for (std::size_t i = 0; i < t.size(); ++i) c.push_back({t[i], 0, z[i]});
  c.push_back({0.0, 1, 0.0});
  c.push_back({1.08, 1, 0.0});
  const VandermondeFit<double> fit(c, 0.0, 1.08, "ankle z");
  double worst = 0;
  for (int i = 0; i <= 1080; ++i) {
    const double ti = i * 0.001;
    worst = std::max(worst, std::abs(spline.value(ti) - fit.evaluate(ti).value));
  }
  EXPECT_LT(worst, 0.01);
}

}  // namespace
