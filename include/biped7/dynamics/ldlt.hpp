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

/// The pieces of ldlt_solve, each written for one size N so that the compiler unrolls it.
namespace ldlt_sizes {

/// In-place L D L^T factorization of the symmetric positive definite leading N×N block of `a`
/// (lower triangle read): on return its strict lower triangle holds the unit lower factor L and
/// `d_inv` the inverses of D. No square roots. False if a pivot is not positive (the block is not
/// positive definite).
template <int N, class Scalar, int MaxN>
bool factor_in_place(Eigen::Matrix<Scalar, MaxN, MaxN>& a, Eigen::Matrix<Scalar, MaxN, 1>& d_inv) noexcept {
  for (int j = 0; j < N; ++j) {
    // a(j, k) for k < j holds L(j, k) D(k); turn it into L(j, k) after use.
    Scalar dj = a(j, j);
    for (int k = 0; k < j; ++k) dj -= a(j, k) * a(j, k) * d_inv(k);
    if (!(dj > Scalar(0))) return false;
    d_inv(j) = Scalar(1) / dj;
    for (int i = j + 1; i < N; ++i) {
      Scalar s = a(i, j);
      for (int k = 0; k < j; ++k) s -= a(i, k) * a(j, k) * d_inv(k);
      a(i, j) = s;  // L(i, j) D(j)
    }
  }
  for (int j = 0; j < N; ++j)
    for (int i = j + 1; i < N; ++i) a(i, j) *= d_inv(j);
  return true;
}

/// Whether every pivot D (given as its d_inv) is above `ratio` times the largest: dependent rows
/// leave a pivot at rounding level.
template <int N, class Scalar, int MaxN>
bool pivots_above(const Eigen::Matrix<Scalar, MaxN, 1>& d_inv, const Scalar& ratio) noexcept {
  Scalar largest(0), smallest(0);  // of d_inv: the inverse pivots
  for (int i = 0; i < N; ++i) {
    if (i == 0 || d_inv(i) > largest) largest = d_inv(i);
    if (i == 0 || d_inv(i) < smallest) smallest = d_inv(i);
  }
  return smallest > ratio * largest;
}

/// x ← L⁻¹ x (unit lower L from factor_in_place).
template <int N, class Scalar, int MaxN, class X>
void forward_substitute(const Eigen::Matrix<Scalar, MaxN, MaxN>& l, X& x) noexcept {
  for (int j = 0; j < N; ++j)
    for (int i = j + 1; i < N; ++i) x(i) -= l(i, j) * x(j);
}

/// x ← L⁻ᵀ x.
template <int N, class Scalar, int MaxN, class X>
void back_substitute(const Eigen::Matrix<Scalar, MaxN, MaxN>& l, X& x) noexcept {
  for (int j = N - 1; j >= 0; --j)
    for (int i = j + 1; i < N; ++i) x(j) -= l(i, j) * x(i);
}

template <int N, class Scalar, int MaxN, class X>
bool solve(Eigen::Matrix<Scalar, MaxN, MaxN>& a, X& x, const Scalar& ratio) noexcept {
  Eigen::Matrix<Scalar, MaxN, 1> d_inv;
  if (!factor_in_place<N>(a, d_inv) || !pivots_above<N>(d_inv, ratio)) return false;
  forward_substitute<N>(a, x);
  for (int i = 0; i < N; ++i) x(i) *= d_inv(i);
  back_substitute<N>(a, x);
  return true;
}

}  // namespace ldlt_sizes

/// x ← a⁻¹ x for the symmetric positive definite leading n×n block of a (1 ≤ n ≤ MaxN ≤ 6; its
/// lower triangle read, then overwritten by its L D Lᵀ factors), by code unrolled at each size.
/// False if a pivot is not positive or not above `ratio` times the largest.
template <class Scalar, int MaxN, class X>
bool ldlt_solve(Eigen::Matrix<Scalar, MaxN, MaxN>& a, X& x, int n, const Scalar& ratio) noexcept {
  static_assert(MaxN <= 6, "sizes up to 6 are unrolled");
  switch (n) {
    case 1: return ldlt_sizes::solve<1>(a, x, ratio);
    case 2: if constexpr (MaxN >= 2) return ldlt_sizes::solve<2>(a, x, ratio); else return false;
    case 3: if constexpr (MaxN >= 3) return ldlt_sizes::solve<3>(a, x, ratio); else return false;
    case 4: if constexpr (MaxN >= 4) return ldlt_sizes::solve<4>(a, x, ratio); else return false;
    case 5: if constexpr (MaxN >= 5) return ldlt_sizes::solve<5>(a, x, ratio); else return false;
    case 6: if constexpr (MaxN >= 6) return ldlt_sizes::solve<6>(a, x, ratio); else return false;
    default: return false;
  }
}

}  // namespace dynamics_detail

}  // namespace biped7
