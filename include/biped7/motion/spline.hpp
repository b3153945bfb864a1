#pragma once
/// \file spline.hpp
/// Cubic splines through breakpoints (chapter §2.4, "third-order spline"), with the end
/// conditions the gait needs:
/// - clamped: given first derivatives at the ends (eq. (8): zero foot velocities);
/// - natural: given (by default zero) second derivatives at the ends;
/// - clamped in first *and* second derivative: a standing start or stop, or the join of two
///   step blocks with continuous velocity and acceleration. A cubic spline through fixed knots
///   has only one free condition per end, so each such end gets one extra knot, in the middle of
///   its end interval, whose value the fit chooses;
/// - periodic (Huang et al. 2001): equal first and second derivatives at both ends. The end
///   values may differ (a hip that advances one step length per cycle); with equal end values it
///   is the classic periodic spline.
///
/// The fit is done at configuration time (it allocates); the result is a PiecewisePolynomial
/// that is evaluated per sample without allocation.

#include <cmath>
#include <cstddef>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/QR>

#include "biped7/core/planar.hpp"
#include "biped7/motion/curve.hpp"
#include "biped7/core/error.hpp"

namespace biped7 {

/// The condition imposed at one end of a cubic spline.
template <class Scalar>
struct SplineEnd {
  enum class Kind {
    first,         ///< clamped: y' = first
    second,        ///< y'' = second (natural when 0)
    first_second,  ///< y' = first and y'' = second (one extra free knot in the end interval)
    periodic,      ///< y'(t_0) = y'(t_n), y''(t_0) = y''(t_n); must be given at both ends
  };
  Kind kind = Kind::second;
  Scalar first{0};   ///< the end first derivative (first, first_second)
  Scalar second{0};  ///< the end second derivative (second, first_second)

  static SplineEnd clamped(const Scalar& d1) { return {Kind::first, d1, Scalar(0)}; }
  static SplineEnd natural(const Scalar& d2 = Scalar(0)) { return {Kind::second, Scalar(0), d2}; }
  static SplineEnd clamped2(const Scalar& d1, const Scalar& d2) { return {Kind::first_second, d1, d2}; }
  static SplineEnd periodic() { return {Kind::periodic, Scalar(0), Scalar(0)}; }
};

/// A C² cubic spline y(t) through knots (t_i, y_i).
template <class Scalar>
class CubicSpline {
 public:
  CubicSpline() = default;

  /// Fits the spline. `times` strictly increasing in [s], at least two; `values` as many.
  /// Throws biped7::Error (parameter `what`) on bad input or a singular system.
  CubicSpline(const std::vector<Scalar>& times, const std::vector<Scalar>& values,
              const SplineEnd<Scalar>& start, const SplineEnd<Scalar>& end,
              const std::string& what = "spline") {
    fit(times, values, start, end, what);
  }

  /// Clamped spline: y'(t_0) = d_start, y'(t_n) = d_end.
  static CubicSpline clamped(const std::vector<Scalar>& times, const std::vector<Scalar>& values,
                             const Scalar& d_start, const Scalar& d_end) {
    return CubicSpline(times, values, SplineEnd<Scalar>::clamped(d_start), SplineEnd<Scalar>::clamped(d_end));
  }
  /// Natural spline: y'' = 0 at both ends.
  static CubicSpline natural(const std::vector<Scalar>& times, const std::vector<Scalar>& values) {
    return CubicSpline(times, values, SplineEnd<Scalar>::natural(), SplineEnd<Scalar>::natural());
  }
  /// Periodic spline: y' and y'' equal at both ends (the end values may differ, see the file).
  static CubicSpline periodic(const std::vector<Scalar>& times, const std::vector<Scalar>& values) {
    return CubicSpline(times, values, SplineEnd<Scalar>::periodic(), SplineEnd<Scalar>::periodic());
  }

  /// Value, first and second derivative at `t` [s]; no allocation.
  CurvePoint<Scalar> evaluate(const Scalar& t) const noexcept { return curve_.evaluate(t); }
  Scalar value(const Scalar& t) const noexcept { return curve_.evaluate(t).value; }
  Scalar first_derivative(const Scalar& t) const noexcept { return curve_.evaluate(t).first; }
  Scalar second_derivative(const Scalar& t) const noexcept { return curve_.evaluate(t).second; }

  /// The pieces (knots include the extra knots of clamped2 ends).
  const PiecewisePolynomial<Scalar>& curve() const noexcept { return curve_; }

 private:
  using Kind = typename SplineEnd<Scalar>::Kind;
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  void fit(const std::vector<Scalar>& times_in, const std::vector<Scalar>& values_in,
           const SplineEnd<Scalar>& start, const SplineEnd<Scalar>& end, const std::string& what) {
    using std::isfinite;
    if (times_in.size() < 2 || times_in.size() != values_in.size())
      throw Error(what, std::to_string(times_in.size()) + " knots",
                  what + ": a spline needs at least two knots and one value per knot");
    for (std::size_t i = 1; i < times_in.size(); ++i)
      if (!(times_in[i] > times_in[i - 1]))
        throw Error(what, "", what + ": spline knot times must be strictly increasing");
    if ((start.kind == Kind::periodic) != (end.kind == Kind::periodic))
      throw Error(what, "", what + ": a periodic condition must be given at both ends");

    // Knots, with the extra free-valued knot of each clamped2 end (the fit picks its value).
    std::vector<Scalar> t(times_in);
    std::vector<Scalar> y(values_in);
    std::vector<bool> free(t.size(), false);
    const bool extra_start = start.kind == Kind::first_second;
    const bool extra_end = end.kind == Kind::first_second;
    if (extra_start && extra_end && t.size() == 2) {
      // One interval holds both extra knots: put them at its thirds.
      const Scalar h = t[1] - t[0];
      t.insert(t.begin() + 1, {t[0] + h / Scalar(3), t[0] + Scalar(2) * h / Scalar(3)});
      y.insert(y.begin() + 1, {Scalar(0), Scalar(0)});
      free.insert(free.begin() + 1, {true, true});
    } else {
      if (extra_start) {
        t.insert(t.begin() + 1, (t[0] + t[1]) / Scalar(2));
        y.insert(y.begin() + 1, Scalar(0));
        free.insert(free.begin() + 1, true);
      }
      if (extra_end) {
        const std::size_t n = t.size();
        t.insert(t.end() - 1, (t[n - 2] + t[n - 1]) / Scalar(2));
        y.insert(y.end() - 1, Scalar(0));
        free.insert(free.end() - 1, true);
      }
    }

    // Unknowns: the second derivatives M_0..M_m at the knots, then the free values.
    const std::size_t m = t.size() - 1;
    std::vector<int> free_index(t.size(), -1);
    int unknowns = static_cast<int>(m + 1);
    for (std::size_t i = 0; i <= m; ++i)
      if (free[i]) free_index[i] = unknowns++;
    Matrix a = Matrix::Zero(unknowns, unknowns);
    Vector b = Vector::Zero(unknowns);
    std::vector<Scalar> h(m);
    for (std::size_t i = 0; i < m; ++i) h[i] = t[i + 1] - t[i];
    const auto col = [](std::size_t i) { return static_cast<Eigen::Index>(i); };
    // Adds coef * y_i to row r: into the matrix when y_i is free, into the right side otherwise.
    const auto add_y = [&](Eigen::Index r, std::size_t i, const Scalar& coef) {
      if (free[i]) a(r, free_index[i]) += coef;
      else b(r) -= coef * y[i];
    };
    Eigen::Index row = 0;
    // C¹ at interior knots (C⁰ and C² hold by the moment form):
    // h_{i-1} M_{i-1}/6 + (h_{i-1}+h_i) M_i/3 + h_i M_{i+1}/6 = (y_{i+1}-y_i)/h_i - (y_i-y_{i-1})/h_{i-1}.
    for (std::size_t i = 1; i < m; ++i, ++row) {
      a(row, col(i - 1)) += h[i - 1] / Scalar(6);
      a(row, col(i)) += (h[i - 1] + h[i]) / Scalar(3);
      a(row, col(i + 1)) += h[i] / Scalar(6);
      add_y(row, i + 1, -Scalar(1) / h[i]);
      add_y(row, i, Scalar(1) / h[i] + Scalar(1) / h[i - 1]);
      add_y(row, i - 1, -Scalar(1) / h[i - 1]);
    }
    // y'(t_0) = (y_1 - y_0)/h_0 - h_0 (2 M_0 + M_1)/6, written as (lhs in unknowns) = d.
    const auto start_slope = [&](Eigen::Index r, const Scalar& sign) {
      a(r, 0) += sign * (-h[0] / Scalar(3));
      a(r, 1) += sign * (-h[0] / Scalar(6));
      add_y(r, 1, sign / h[0]);
      add_y(r, 0, -sign / h[0]);
    };
    // y'(t_m) = (y_m - y_{m-1})/h + h (M_{m-1} + 2 M_m)/6.
    const auto end_slope = [&](Eigen::Index r, const Scalar& sign) {
      const Scalar hm = h[m - 1];
      a(r, col(m - 1)) += sign * hm / Scalar(6);
      a(r, col(m)) += sign * hm / Scalar(3);
      add_y(r, m, sign / hm);
      add_y(r, m - 1, -sign / hm);
    };
    if (start.kind == Kind::periodic) {
      start_slope(row, Scalar(1));
      end_slope(row, Scalar(-1));
      ++row;
      a(row, 0) = Scalar(1);
      a(row, col(m)) = Scalar(-1);
      ++row;
    } else {
      if (start.kind == Kind::first || start.kind == Kind::first_second) {
        start_slope(row, Scalar(1));
        b(row) += start.first;
        ++row;
      }
      if (start.kind == Kind::second || start.kind == Kind::first_second) {
        a(row, 0) = Scalar(1);
        b(row) = start.second;
        ++row;
      }
      if (end.kind == Kind::first || end.kind == Kind::first_second) {
        end_slope(row, Scalar(1));
        b(row) += end.first;
        ++row;
      }
      if (end.kind == Kind::second || end.kind == Kind::first_second) {
        a(row, col(m)) = Scalar(1);
        b(row) = end.second;
        ++row;
      }
    }
    if (row != unknowns) throw Error(what, "", what + ": internal: spline system is not square");
    const Eigen::FullPivLU<Matrix> lu(a);
    if (!lu.isInvertible()) throw Error(what, "", what + ": the spline conditions are singular");
    // For an automatic-differentiation Scalar, Eigen 3.4's FullPivLU solve returns the right
    // values but wrong derivatives here (measured against central differences, test_optimize);
    // a column-pivoting QR solve carries them correctly. Doubles keep the LU solve.
    Vector x;
    if constexpr (std::is_floating_point_v<Scalar>) x = lu.solve(b);
    else x = a.colPivHouseholderQr().solve(b);
    for (std::size_t i = 0; i <= m; ++i)
      if (free[i]) y[i] = x(free_index[i]);
    for (Eigen::Index i = 0; i < x.size(); ++i)
      if (!std::isfinite(scalar_value(x(i)))) throw Error(what, "", what + ": the spline fit is not finite");

    // Local cubic of piece i in s = t - t_i.
    curve_ = PiecewisePolynomial<Scalar>();
    for (std::size_t i = 0; i < m; ++i) {
      const Scalar mi = x(col(i));
      const Scalar mj = x(col(i + 1));
      typename PiecewisePolynomial<Scalar>::Coefficients c =
          PiecewisePolynomial<Scalar>::Coefficients::Zero();
      c[0] = y[i];
      c[1] = (y[i + 1] - y[i]) / h[i] - h[i] * (Scalar(2) * mi + mj) / Scalar(6);
      c[2] = mi / Scalar(2);
      c[3] = (mj - mi) / (Scalar(6) * h[i]);
      curve_.append(t[i], t[i + 1], c);
    }
  }

  PiecewisePolynomial<Scalar> curve_;
};

}  // namespace biped7
