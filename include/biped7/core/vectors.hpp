#pragma once
/// \file vectors.hpp
/// The fixed-size Eigen vectors and matrices of biped7: planar points (x, z) and the
/// generalized coordinates of the dynamics (6 joints, the 7-coordinate stance chain, the
/// 9-coordinate floating base).

#include <Eigen/Core>

namespace biped7 {

/// A point or vector (x, z) in the sagittal plane of scalar type `Scalar`, in [m] or [m/s^k].
template <class Scalar>
using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
/// A point or vector in the sagittal plane: (x, z), in metres.
using Vector2d = Eigen::Matrix<double, 2, 1>;

/// Fixed-size vectors and matrices of the dynamics.
template <class Scalar> using Vector6 = Eigen::Matrix<Scalar, 6, 1>;
template <class Scalar> using Vector7 = Eigen::Matrix<Scalar, 7, 1>;
template <class Scalar> using Vector9 = Eigen::Matrix<Scalar, 9, 1>;
template <class Scalar> using Matrix7 = Eigen::Matrix<Scalar, 7, 7>;
template <class Scalar> using Matrix9 = Eigen::Matrix<Scalar, 9, 9>;

}  // namespace biped7
