#pragma once
// The witness of a regressor's output, from the recursive algorithms of witness/rnea.hpp alone:
// H(q) q̈_r + C(q, q̇) q̇_r + G(q) for a reference velocity q̇_r that differs from q̇ (what the
// Slotine–Li controller and the base-parameter regressors evaluate). RNEA gives only
// c(v) = C(q, v) v + G; the Christoffel form of C (dynamics.hpp) is symmetric in its two
// velocity arguments, C(q, a) b = C(q, b) a, so polarization recovers the mixed term:
//   C(q, a) b = ¼ [c(a + b) − c(a − b)]   (the G's cancel).
// Shared by test_dynamics_parameters, test_controller and test_adaptive_control.
#include <Eigen/Core>

#include "witness/rnea.hpp"

namespace biped7::testing {

/// H q̈_r + C(q, q̇) q̇_r + G (N) of `tree`, by CRBA and RNEA (see the file comment).
template <int N, class DQ, class DV, class DVR, class DAR>
Eigen::Matrix<double, N, 1> witness_reference_forces(const PlanarTree<N>& tree, const Eigen::MatrixBase<DQ>& q,
                                                     const Eigen::MatrixBase<DV>& qd,
                                                     const Eigen::MatrixBase<DVR>& qd_r,
                                                     const Eigen::MatrixBase<DAR>& qdd_r) {
  using Vec = Eigen::Matrix<double, N, 1>;
  const Vec zero = Vec::Zero();
  const Vec plus = qd + qd_r, minus = qd - qd_r;
  Eigen::Matrix<double, N, N> H;
  crba<double, N>(tree, q, H);
  Vec g, cp, cm;
  rnea<double, N>(tree, q, zero, zero, g);
  rnea<double, N>(tree, q, plus, zero, cp);
  rnea<double, N>(tree, q, minus, zero, cm);
  return H * Vec(qdd_r) + 0.25 * (cp - cm) + g;
}

}  // namespace biped7::testing
