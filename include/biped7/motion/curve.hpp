#pragma once
/// \file curve.hpp
/// A piecewise polynomial of one variable (time), the common form in which both interpolations
/// of the chapter (§2.4: cubic spline and Vandermonde polynomial) are stored and evaluated. It is
/// built at configuration time (allocation allowed) and evaluated per sample without allocation.

#include <algorithm>
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "biped7/core/error.hpp"

namespace biped7 {

/// A value with its first and second time derivatives, e.g. a position in [m], a velocity in
/// [m/s] and an acceleration in [m/s²].
template <class Scalar>
struct CurvePoint {
  Scalar value{0};
  Scalar first{0};   ///< d/dt
  Scalar second{0};  ///< d²/dt²
};

/// Highest polynomial degree a piece may have (12 coefficients): enough for the sixth- and
/// seventh-order Vandermonde fits of the chapter's breakpoints with eq. (8) conditions.
inline constexpr int max_piece_degree = 11;

/// A piecewise polynomial: piece i covers [break(i), break(i+1)] and is
/// p_i(t) = Σ_j c_ij s^j with local time s = t − break(i) in [s]. Outside [begin(), end()] the
/// end pieces are extended.
template <class Scalar>
class PiecewisePolynomial {
 public:
  /// Coefficients of one piece, c_0 … c_max_piece_degree (unused ones zero).
  using Coefficients = Eigen::Matrix<Scalar, max_piece_degree + 1, 1>;

  PiecewisePolynomial() = default;

  /// Appends a piece on [t_begin, t_end]; `t_begin` must equal the current end() (or the curve
  /// must be empty) and t_end > t_begin. Throws biped7::Error otherwise.
  void append(const Scalar& t_begin, const Scalar& t_end, const Coefficients& coefficients) {
    if (!breaks_.empty() && !(t_begin == breaks_.back()))
      throw Error("curve", "", "internal: a curve piece must start where the previous one ends");
    if (!(t_end > t_begin)) throw Error("curve", "", "internal: a curve piece must have positive length");
    if (breaks_.empty()) breaks_.push_back(t_begin);
    breaks_.push_back(t_end);
    coefficients_.push_back(coefficients);
    // The highest non-zero coefficient bounds the Horner loop: cubic pieces cost a cubic.
    int degree = max_piece_degree;
    while (degree > 0 && coefficients[degree] == Scalar(0)) --degree;
    degrees_.push_back(degree);
  }

  /// Appends every piece of `other`, which must start at end().
  void append(const PiecewisePolynomial& other) {
    for (std::size_t i = 0; i < other.piece_count(); ++i)
      append(other.breaks_[i], other.breaks_[i + 1], other.coefficients_[i]);
  }

  bool empty() const noexcept { return coefficients_.empty(); }
  std::size_t piece_count() const noexcept { return coefficients_.size(); }
  /// First and last break in [s] (curve must not be empty).
  const Scalar& begin() const noexcept { return breaks_.front(); }
  const Scalar& end() const noexcept { return breaks_.back(); }
  /// The breaks (knots) in [s], piece_count() + 1 of them.
  const std::vector<Scalar>& breaks() const noexcept { return breaks_; }
  const Coefficients& coefficients(std::size_t piece) const noexcept { return coefficients_[piece]; }

  /// The piece that holds `t`: the last piece whose start is ≤ t (the first piece before
  /// begin()). At a break the later piece is used.
  std::size_t piece_at(const Scalar& t) const noexcept {
    // upper_bound over the interior breaks: binary search, no allocation.
    const auto first = breaks_.begin() + 1;
    const auto last = breaks_.end() - 1;
    return static_cast<std::size_t>(std::upper_bound(first, last, t) - first);
  }

  /// Value, first and second derivative at `t` [s], on a given piece.
  CurvePoint<Scalar> evaluate_piece(std::size_t piece, const Scalar& t) const noexcept {
    const Coefficients& c = coefficients_[piece];
    const Scalar s = t - breaks_[piece];
    // Horner for p, p', p'' together.
    const int degree = degrees_[piece];
    Scalar p = c[degree];
    Scalar dp(0);
    Scalar ddp(0);
    for (int j = degree - 1; j >= 0; --j) {
      ddp = ddp * s + Scalar(2) * dp;
      dp = dp * s + p;
      p = p * s + c[j];
    }
    return {p, dp, ddp};
  }

  /// Value, first and second derivative at `t` [s]. No allocation.
  CurvePoint<Scalar> evaluate(const Scalar& t) const noexcept { return evaluate_piece(piece_at(t), t); }

 private:
  std::vector<Scalar> breaks_;
  std::vector<Coefficients> coefficients_;
  std::vector<int> degrees_;
};

}  // namespace biped7
