// Tests of curve.hpp (PiecewisePolynomial): value, first and second derivative against
// polynomials expanded by hand, against the power sums Σ c_j s^j, Σ j c_j s^(j−1),
// Σ j (j−1) c_j s^(j−2) of a full degree-11 piece, and against central finite differences; the
// piece that holds t (the later one at a break, the end pieces extended beyond the ends, not
// clamped); appending, which needs the pieces to meet but leaves their values to the caller;
// and the refusals. Double and long double.
#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "biped7/core/error.hpp"
#include "biped7/motion/curve.hpp"

namespace {

using biped7::CurvePoint;
using biped7::max_piece_degree;
using biped7::PiecewisePolynomial;

template <class Scalar>
typename PiecewisePolynomial<Scalar>::Coefficients coefficients(std::initializer_list<double> c) {
  typename PiecewisePolynomial<Scalar>::Coefficients out = PiecewisePolynomial<Scalar>::Coefficients::Zero();
  Eigen::Index j = 0;
  for (double value : c) out[j++] = Scalar(value);
  return out;
}

// p on [0, 1]: 1 + 2t − 3t² + t³/2. q on [1, 2.5] in s = t − 1: p's value, slope and curvature
// at t = 1 (0.5, −2.5, −3) continued by its own cubic term, 0.5 − 2.5 s − 1.5 s² + 2 s³.
template <class Scalar>
PiecewisePolynomial<Scalar> two_cubics() {
  PiecewisePolynomial<Scalar> c;
  c.append(Scalar(0), Scalar(1), coefficients<Scalar>({1, 2, -3, 0.5}));
  c.append(Scalar(1), Scalar(2.5), coefficients<Scalar>({0.5, -2.5, -1.5, 2}));
  return c;
}

template <class Scalar>
void expect_point(const CurvePoint<Scalar>& p, double value, double first, double second, double tol,
                  const std::string& where) {
  EXPECT_NEAR(static_cast<double>(p.value), value, tol) << where;
  EXPECT_NEAR(static_cast<double>(p.first), first, tol) << where;
  EXPECT_NEAR(static_cast<double>(p.second), second, tol) << where;
}

template <class Scalar>
class CurveTyped : public ::testing::Test {};
using Scalars = ::testing::Types<double, long double>;
TYPED_TEST_SUITE(CurveTyped, Scalars);

TYPED_TEST(CurveTyped, MatchesPolynomialsExpandedByHand) {
  using S = TypeParam;
  const PiecewisePolynomial<S> c = two_cubics<S>();
  // p(t) = 1 + 2t − 3t² + t³/2, p' = 2 − 6t + 3t²/2, p'' = −6 + 3t.
  expect_point(c.evaluate(S(0)), 1, 2, -6, 1e-15, "t = 0");
  expect_point(c.evaluate(S(0.5)), 1.3125, -0.625, -4.5, 1e-15, "t = 0.5");
  // q(s) = 0.5 − 2.5 s − 1.5 s² + 2 s³, q' = −2.5 − 3s + 6s², q'' = −3 + 12s, s = t − 1.
  expect_point(c.evaluate(S(2)), -1.5, 0.5, 9, 1e-15, "t = 2");
  expect_point(c.evaluate(S(1.75)), 0.5 - 1.875 - 0.84375 + 0.84375, -2.5 - 2.25 + 3.375, -3 + 9, 1e-15,
               "t = 1.75");
  expect_point(c.evaluate(S(2.5)), 0.5 - 3.75 - 3.375 + 6.75, -2.5 - 4.5 + 13.5, -3 + 18, 1e-14, "t = end");
  // Both pieces agree at the break, where p was continued to second order.
  expect_point(c.evaluate_piece(0, S(1)), 0.5, -2.5, -3, 1e-15, "piece 0 at t = 1");
  expect_point(c.evaluate_piece(1, S(1)), 0.5, -2.5, -3, 1e-15, "piece 1 at t = 1");
}

TYPED_TEST(CurveTyped, EndPiecesAreExtendedBeyondTheEnds) {
  using S = TypeParam;
  const PiecewisePolynomial<S> c = two_cubics<S>();
  // Not clamped to the end values: p and q go on as polynomials.
  expect_point(c.evaluate(S(-1)), -4.5, 9.5, -9, 1e-14, "t = -1 on p");
  expect_point(c.evaluate(S(3.5)), 16.125, 27.5, 27, 1e-13, "t = 3.5 on q (s = 2.5)");
  EXPECT_EQ(c.piece_at(S(-1)), 0u);
  EXPECT_EQ(c.piece_at(S(3.5)), 1u);
}

TYPED_TEST(CurveTyped, TheLaterPieceHoldsABreak) {
  using S = TypeParam;
  // Three constant pieces 10, 20, 30 on [0, 1], [1, 2], [2, 4]: the value names the piece.
  PiecewisePolynomial<S> c;
  c.append(S(0), S(1), coefficients<S>({10}));
  c.append(S(1), S(2), coefficients<S>({20}));
  c.append(S(2), S(4), coefficients<S>({30}));
  const S below_one = std::nextafter(S(1), S(0));
  EXPECT_EQ(c.piece_at(S(0)), 0u);
  EXPECT_EQ(c.piece_at(below_one), 0u);
  EXPECT_EQ(c.piece_at(S(1)), 1u);
  EXPECT_EQ(c.piece_at(S(1.5)), 1u);
  EXPECT_EQ(c.piece_at(S(2)), 2u);
  EXPECT_EQ(c.piece_at(S(4)), 2u);  // the end belongs to the last piece
  EXPECT_EQ(c.evaluate(below_one).value, S(10));
  EXPECT_EQ(c.evaluate(S(1)).value, S(20));
  EXPECT_EQ(c.evaluate(S(2)).value, S(30));
  EXPECT_EQ(c.evaluate(S(4)).value, S(30));
  // A constant has no slope or curvature.
  EXPECT_EQ(c.evaluate(S(1.5)).first, S(0));
  EXPECT_EQ(c.evaluate(S(1.5)).second, S(0));
}

// Σ c_j s^j, Σ j c_j s^(j−1), Σ j (j−1) c_j s^(j−2): the power form, term by term, with the
// sums of the terms' magnitudes in `bound`, the scale of any rounding error of either form.
template <class Scalar>
CurvePoint<Scalar> power_sums(const typename PiecewisePolynomial<Scalar>::Coefficients& c, Scalar s,
                              CurvePoint<Scalar>& bound) {
  using std::abs;
  CurvePoint<Scalar> p;
  bound = CurvePoint<Scalar>{};
  for (int j = 0; j <= max_piece_degree; ++j) {
    const Scalar term = c[j] * std::pow(s, Scalar(j));
    p.value += term;
    bound.value += abs(term);
    if (j >= 1) {
      const Scalar d = Scalar(j) * c[j] * std::pow(s, Scalar(j - 1));
      p.first += d;
      bound.first += abs(d);
    }
    if (j >= 2) {
      const Scalar dd = Scalar(j * (j - 1)) * c[j] * std::pow(s, Scalar(j - 2));
      p.second += dd;
      bound.second += abs(dd);
    }
  }
  return p;
}

TYPED_TEST(CurveTyped, FullDegreePieceMatchesPowerSumsAndFiniteDifferences) {
  using S = TypeParam;
  const double eps = static_cast<double>(std::numeric_limits<S>::epsilon());
  std::mt19937_64 random(41);
  std::uniform_real_distribution<double> coefficient(-1.0, 1.0);
  typename PiecewisePolynomial<S>::Coefficients c;
  for (int j = 0; j <= max_piece_degree; ++j) c[j] = S(coefficient(random));
  PiecewisePolynomial<S> curve;
  curve.append(S(-0.5), S(0.25), coefficients<S>({0.1, -0.2}));
  curve.append(S(0.25), S(1.45), c);  // the piece under test: s from 0 to 1.2
  // Central differences: truncation h² p'''/6 against rounding ε |p| / h, balanced near
  // h = ε^(1/3); both scale with the magnitudes of the terms.
  const S h = S(std::cbrt(eps));
  const double fd_tol = 3e3 * static_cast<double>(h * h);
  for (int i = 0; i <= 120; ++i) {
    const S t = S(0.25) + S(1.2) * S(i) / S(120);
    const CurvePoint<S> p = curve.evaluate(t);
    CurvePoint<S> bound;
    const CurvePoint<S> sums = power_sums<S>(c, S(t - S(0.25)), bound);
    const std::string where = "t = " + std::to_string(static_cast<double>(t));
    EXPECT_NEAR(static_cast<double>(p.value), static_cast<double>(sums.value),
                32 * eps * static_cast<double>(bound.value)) << where;
    EXPECT_NEAR(static_cast<double>(p.first), static_cast<double>(sums.first),
                32 * eps * static_cast<double>(bound.first)) << where;
    EXPECT_NEAR(static_cast<double>(p.second), static_cast<double>(sums.second),
                32 * eps * static_cast<double>(bound.second)) << where;
    if (i == 0 || i == 120) continue;  // the differences would straddle a break or the end
    const CurvePoint<S> ahead = curve.evaluate(S(t + h));
    const CurvePoint<S> behind = curve.evaluate(S(t - h));
    EXPECT_NEAR(static_cast<double>((ahead.value - behind.value) / (S(2) * h)), static_cast<double>(p.first),
                fd_tol * static_cast<double>(bound.first)) << where;
    EXPECT_NEAR(static_cast<double>((ahead.first - behind.first) / (S(2) * h)), static_cast<double>(p.second),
                fd_tol * static_cast<double>(bound.second)) << where;
  }
}

TYPED_TEST(CurveTyped, VanishingHighCoefficientsLowerTheDegreeOnly) {
  using S = TypeParam;
  // 1 + 2 s² (zero s and s³ … s¹¹ terms), a lone s¹¹ term, and the zero polynomial: each
  // must still evaluate as the polynomial it is.
  PiecewisePolynomial<S> c;
  c.append(S(0), S(1), coefficients<S>({1, 0, 2}));
  typename PiecewisePolynomial<S>::Coefficients top = PiecewisePolynomial<S>::Coefficients::Zero();
  top[max_piece_degree] = S(1);
  c.append(S(1), S(2), top);
  c.append(S(2), S(3), PiecewisePolynomial<S>::Coefficients::Zero());
  expect_point(c.evaluate(S(0.5)), 1.5, 2, 4, 1e-15, "1 + 2 s^2");
  // s^11 at s = 0.5: 2^-11; 11 s^10 = 11 · 2^-10; 110 s^9 = 110 · 2^-9.
  expect_point(c.evaluate(S(1.5)), std::ldexp(1.0, -11), 11 * std::ldexp(1.0, -10), 110 * std::ldexp(1.0, -9), 1e-15,
               "s^11");
  expect_point(c.evaluate(S(2.5)), 0, 0, 0, 0, "zero");
}

TYPED_TEST(CurveTyped, AppendingACurveJoinsItsPiecesAndItsBreaks) {
  using S = TypeParam;
  PiecewisePolynomial<S> head = two_cubics<S>();
  PiecewisePolynomial<S> tail;
  tail.append(S(2.5), S(3), coefficients<S>({-4, 1}));
  tail.append(S(3), S(3.25), coefficients<S>({-3.5, 0, 1}));
  head.append(tail);
  ASSERT_EQ(head.piece_count(), 4u);
  EXPECT_FALSE(head.empty());
  EXPECT_EQ(head.begin(), S(0));
  EXPECT_EQ(head.end(), S(3.25));
  const std::vector<S> breaks{S(0), S(1), S(2.5), S(3), S(3.25)};
  EXPECT_EQ(head.breaks(), breaks);
  EXPECT_EQ(head.coefficients(3), tail.coefficients(1));
  // The appended pieces keep their own local time: −3.5 + s² on [3, 3.25] at s = 0.2.
  expect_point(head.evaluate(S(3.2)), -3.5 + 0.04, 0.4, 2, 1e-15, "appended piece");
  // Appending checks only that the breaks meet: the value may jump (q(2.5) = 0.125 ≠ −4),
  // and continuity is the builder's to provide.
  expect_point(head.evaluate_piece(1, S(2.5)), 0.125, 6.5, 15, 1e-14, "q at the join");
  expect_point(head.evaluate(S(2.5)), -4, 1, 0, 1e-15, "tail at the join");
}

TEST(Curve, AnEmptyCurveTakesAnyStart) {
  PiecewisePolynomial<double> c;
  EXPECT_TRUE(c.empty());
  EXPECT_EQ(c.piece_count(), 0u);
  PiecewisePolynomial<double> empty;
  c.append(empty);  // nothing to append, nothing to check
  EXPECT_TRUE(c.empty());
  c.append(-7.5, -7, coefficients<double>({3}));
  EXPECT_EQ(c.begin(), -7.5);
  EXPECT_EQ(c.breaks().size(), 2u);
  EXPECT_EQ(c.evaluate(-7.25).value, 3);
}

// The message of the Error that `append` throws, or "" (with a failure) if it did not throw.
std::string append_error(PiecewisePolynomial<double>& c, double t_begin, double t_end) {
  try {
    c.append(t_begin, t_end, coefficients<double>({1}));
  } catch (const biped7::Error& e) {
    EXPECT_EQ(e.parameter(), "curve");
    EXPECT_EQ(e.kind(), biped7::ErrorKind::invalid_input);
    return e.what();
  }
  ADD_FAILURE() << "accepted a piece on [" << t_begin << ", " << t_end << "]";
  return "";
}

TEST(Curve, RefusesPiecesThatDoNotMeetOrHaveNoLength) {
  PiecewisePolynomial<double> c = two_cubics<double>();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double gap : {2.4, 2.6, std::nextafter(2.5, 3.0), nan})
    EXPECT_NE(append_error(c, gap, 3).find("must start where the previous one ends"), std::string::npos) << gap;
  for (double end : {2.5, 2.0, nan})
    EXPECT_NE(append_error(c, 2.5, end).find("must have positive length"), std::string::npos) << end;
  PiecewisePolynomial<double> empty;
  EXPECT_NE(append_error(empty, 1, 1).find("must have positive length"), std::string::npos);
  EXPECT_NE(append_error(empty, nan, 1).find("must have positive length"), std::string::npos);
  // Refused pieces leave the curve as it was.
  EXPECT_EQ(c.piece_count(), 2u);
  EXPECT_EQ(c.end(), 2.5);
  EXPECT_TRUE(empty.empty());
  // A whole curve that starts elsewhere is refused the same way.
  PiecewisePolynomial<double> elsewhere;
  elsewhere.append(3, 4, coefficients<double>({0}));
  EXPECT_THROW(c.append(elsewhere), biped7::Error);
}

}  // namespace
