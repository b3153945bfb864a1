#pragma once
/// \file ldlt.hpp
/// Small dense factorizations for the real-time path of the dynamics: an in-place L D Lᵀ of a
/// symmetric positive definite matrix of fixed maximum size and its triangular solves, and the
/// fixed-size view of an argument that the generated code takes. No allocation.

#include <type_traits>

#include <Eigen/Core>

namespace biped7 {

namespace dynamics_detail {

/// The argument itself when it already is the fixed-size vector the generated code takes (no
/// copy), otherwise a copy of it in that type.
template <class Scalar, int N, class D>
decltype(auto) fixed_vector(const Eigen::MatrixBase<D>& v) noexcept {
  if constexpr (std::is_same_v<D, Eigen::Matrix<Scalar, N, 1>>)
    return static_cast<const D&>(v.derived());
  else
    return Eigen::Matrix<Scalar, N, 1>(v);
}

/// In-place L D L^T factorization of a symmetric positive definite n×n matrix (n ≤ MaxN,
/// lower triangle read): on return the strict lower triangle holds the unit lower factor L and `d_inv` the
/// inverses of D. No square roots; the fixed bounds let the compiler unroll. Returns false if
/// a pivot is not positive (the matrix is not positive definite).
template <class Scalar, int MaxN>
bool ldlt_in_place(Eigen::Matrix<Scalar, MaxN, MaxN>& a, Eigen::Matrix<Scalar, MaxN, 1>& d_inv,
                   int n = MaxN) noexcept {
  for (int j = 0; j < n; ++j) {
    // a(j, k) for k < j holds L(j, k) D(k); turn it into L(j, k) after use.
    Scalar dj = a(j, j);
    for (int k = 0; k < j; ++k) dj -= a(j, k) * a(j, k) * d_inv(k);
    if (!(dj > Scalar(0))) return false;
    d_inv(j) = Scalar(1) / dj;
    for (int i = j + 1; i < n; ++i) {
      Scalar s = a(i, j);
      for (int k = 0; k < j; ++k) s -= a(i, k) * a(j, k) * d_inv(k);
      a(i, j) = s;  // L(i, j) D(j)
    }
  }
  for (int j = 0; j < n; ++j)
    for (int i = j + 1; i < n; ++i) a(i, j) *= d_inv(j);
  return true;
}

/// Whether every pivot D of ldlt_in_place (given as its d_inv) is above `ratio` times the
/// largest: dependent rows leave a pivot at rounding level.
template <class Scalar, int MaxN>
bool pivots_above(const Eigen::Matrix<Scalar, MaxN, 1>& d_inv, int n, const Scalar& ratio) noexcept {
  Scalar largest(0), smallest(0);  // of d_inv: the inverse pivots
  for (int i = 0; i < n; ++i) {
    if (i == 0 || d_inv(i) > largest) largest = d_inv(i);
    if (i == 0 || d_inv(i) < smallest) smallest = d_inv(i);
  }
  return smallest > ratio * largest;
}

/// x ← L⁻¹ x (unit lower L from ldlt_in_place).
template <class Scalar, int MaxN, class X>
void forward_substitute(const Eigen::Matrix<Scalar, MaxN, MaxN>& l, X& x, int n = MaxN) noexcept {
  for (int j = 0; j < n; ++j)
    for (int i = j + 1; i < n; ++i) x(i) -= l(i, j) * x(j);
}

/// x ← L⁻ᵀ x.
template <class Scalar, int MaxN, class X>
void back_substitute(const Eigen::Matrix<Scalar, MaxN, MaxN>& l, X& x, int n = MaxN) noexcept {
  for (int j = n - 1; j >= 0; --j)
    for (int i = j + 1; i < n; ++i) x(j) -= l(i, j) * x(i);
}

}  // namespace dynamics_detail

}  // namespace biped7
