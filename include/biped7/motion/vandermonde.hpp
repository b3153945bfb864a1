#pragma once
/// \file vandermonde.hpp
/// Polynomial interpolation by the (confluent) Vandermonde matrix, the chapter's second method
/// (§2.4): one polynomial through breakpoints that also honours derivative conditions, e.g. the
/// zero foot velocities of eq. (8) ("a sixth-order polynomial ... for relations (7) and (8)").
///
/// With n conditions the polynomial has degree n − 1. Time is mapped to τ = (t − t_0)/(t_1 − t_0)
/// over the fit interval before the matrix is formed, so that a fit late in a walk is conditioned
/// like one at t = 0; a derivative condition of order d is written in τ (scaled by (t_1 − t_0)^d).
/// The 2-norm condition number of that matrix is reported, and a fit whose condition number
/// exceeds the limit (default 1e10: in double precision fewer than six significant digits of
/// the coefficients would survive) is refused with a biped7::Error.

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "biped7/core/planar.hpp"
#include "biped7/motion/curve.hpp"
#include "biped7/core/error.hpp"

namespace biped7 {

/// One interpolation condition: d^order y / dt^order at `time` equals `value`.
template <class Scalar>
struct FitCondition {
  Scalar time{0};   ///< [s]
  int order = 0;    ///< 0 value, 1 first derivative, 2 second derivative, ...
  Scalar value{0};  ///< in the unit of y per s^order
};

/// Default limit on the condition number of a Vandermonde fit.
inline constexpr double default_max_condition = 1e10;

/// A polynomial fitted by the Vandermonde method.
template <class Scalar>
class VandermondeFit {
 public:
  VandermondeFit() = default;

  /// Fits the polynomial of degree conditions.size() − 1 on [t_begin, t_end] (in [s],
  /// t_end > t_begin; conditions may lie anywhere, usually inside). At most
  /// max_piece_degree + 1 conditions. Throws biped7::Error with parameter "interpolation" when
  /// the system is singular or its condition number exceeds `max_condition`; `what` names the
  /// curve in the message.
  VandermondeFit(const std::vector<FitCondition<Scalar>>& conditions, const Scalar& t_begin,
                 const Scalar& t_end, const std::string& what = "polynomial",
                 double max_condition = default_max_condition) {
    using std::isfinite;
    const auto n = static_cast<Eigen::Index>(conditions.size());
    if (n < 1 || n > max_piece_degree + 1)
      throw Error("interpolation", "vandermonde",
                  "interpolation = vandermonde: the " + what + " fit has " + std::to_string(n) +
                      " conditions; it takes 1 to " + std::to_string(max_piece_degree + 1));
    if (!(t_end > t_begin))
      throw Error("interpolation", "vandermonde", "interpolation = vandermonde: the " + what +
                                                      " fit interval must have positive length");
    const Scalar span = t_end - t_begin;
    Matrix a = Matrix::Zero(n, n);
    Vector b(n);
    for (Eigen::Index r = 0; r < n; ++r) {
      const FitCondition<Scalar>& c = conditions[static_cast<std::size_t>(r)];
      const Scalar tau = (c.time - t_begin) / span;
      // d^d/dτ^d τ^j = j!/(j−d)! τ^(j−d).
      for (Eigen::Index j = c.order; j < n; ++j) {
        Scalar falling(1);
        for (Eigen::Index k = 0; k < c.order; ++k) falling *= Scalar(static_cast<double>(j - k));
        a(r, j) = falling * power(tau, j - c.order);
      }
      b(r) = c.value * power(span, c.order);  // dy/dτ = (t_1 − t_0) dy/dt
    }
    // The condition number decides, it is not differentiated: from the values of `a` (for an
    // automatic-differentiation Scalar the SVD would otherwise run on derivative-carrying numbers).
    const Eigen::MatrixXd values = a.unaryExpr([](const Scalar& x) { return scalar_value(x); });
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(values);
    const Eigen::VectorXd sigma = svd.singularValues();
    const double smallest = sigma(n - 1);
    condition_ = Scalar(smallest > 0 ? sigma(0) / smallest : std::numeric_limits<double>::infinity());
    if (!(condition_ <= Scalar(max_condition))) {
      char text[64];
      std::snprintf(text, sizeof text, "%.3g", scalar_value(condition_));
      char limit[32];
      std::snprintf(limit, sizeof limit, "%.3g", max_condition);
      throw Error("interpolation", "vandermonde",
                  "interpolation = vandermonde: the " + what + " fit (" + std::to_string(n) +
                      " conditions, degree " + std::to_string(n - 1) + ") has condition number " +
                      text + ", above " + limit +
                      ", so its coefficients would be meaningless; use interpolation: spline");
    }
    // As in spline.hpp: FullPivLU's solve loses derivatives of an automatic-differentiation
    // Scalar; a column-pivoting QR keeps them. Doubles keep the LU solve.
    Vector coef_tau;
    if constexpr (std::is_floating_point_v<Scalar>) coef_tau = a.fullPivLu().solve(b);
    else coef_tau = a.colPivHouseholderQr().solve(b);
    // Back from τ to local time s = t − t_begin: c_j = b_j / span^j.
    typename PiecewisePolynomial<Scalar>::Coefficients c =
        PiecewisePolynomial<Scalar>::Coefficients::Zero();
    for (Eigen::Index j = 0; j < n; ++j) {
      c[j] = coef_tau(j) / power(span, j);
      if (!std::isfinite(scalar_value(c[j])))
        throw Error("interpolation", "vandermonde",
                    "interpolation = vandermonde: the " + what + " fit is not finite");
    }
    curve_.append(t_begin, t_end, c);
  }

  /// The 2-norm condition number of the (time-normalised) Vandermonde matrix that was solved.
  const Scalar& condition_number() const noexcept { return condition_; }
  /// Degree of the polynomial.
  int degree() const noexcept { return degree_from(curve_); }

  /// Value, first and second derivative at `t` [s]; no allocation.
  CurvePoint<Scalar> evaluate(const Scalar& t) const noexcept { return curve_.evaluate(t); }
  /// The polynomial as a one-piece curve on [t_begin, t_end] (extended outside).
  const PiecewisePolynomial<Scalar>& curve() const noexcept { return curve_; }

 private:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  static Scalar power(const Scalar& x, Eigen::Index k) {
    Scalar r(1);
    for (Eigen::Index i = 0; i < k; ++i) r *= x;
    return r;
  }
  static int degree_from(const PiecewisePolynomial<Scalar>& curve) {
    if (curve.empty()) return -1;
    int d = max_piece_degree;
    while (d > 0 && curve.coefficients(0)[d] == Scalar(0)) --d;
    return d;
  }

  PiecewisePolynomial<Scalar> curve_;
  Scalar condition_{0};
};

}  // namespace biped7
