#pragma once
/// \file planar.hpp
/// Small planar helpers shared by the motion code: the (x, z) vector of a scalar type and the
/// pitch rotation of docs/conventions.md with its derivative.
///
/// A pitch θ about +y maps a vector (x, z) of the rotated frame to
/// (x cos θ + z sin θ, −x sin θ + z cos θ) in the parent frame (see model.hpp): a positive pitch
/// leans a link's z axis forward (+x), and turns a foot's toe (+x) down.

#include <cmath>

#include <Eigen/Core>

#include "biped7/core/vectors.hpp"

namespace biped7 {

/// The value of a scalar as a double: the scalar itself, or the value of an automatic
/// differentiation scalar (Eigen's AutoDiffScalar, whose value() is the real part), for the
/// decisions (which step, is it finite) and messages that templated code takes in double.
inline double scalar_value(double x) noexcept { return x; }
inline double scalar_value(long double x) noexcept { return static_cast<double>(x); }
template <class Scalar>
auto scalar_value(const Scalar& x) noexcept -> decltype(static_cast<double>(x.value())) {
  return static_cast<double>(x.value());
}

/// The sine and cosine of one angle [rad]. In double with glibc it is one sincos call: GCC
/// merges sin(x) and cos(x) into it only sometimes (GCC 12 did not for the foot pitch in
/// GaitPlan::evaluate_foot), and the two calls cost twice as much.
inline void sin_cos(double x, double& s, double& c) noexcept {
#if defined(__GLIBC__)
  ::sincos(x, &s, &c);
#else
  s = std::sin(x);
  c = std::cos(x);
#endif
}
template <class Scalar>
void sin_cos(const Scalar& x, Scalar& s, Scalar& c) noexcept {
  using std::cos;
  using std::sin;
  s = sin(x);
  c = cos(x);
}

/// R(θ) v from cos θ and sin θ, for callers that have them at hand (a foot's or a link's state).
template <class Scalar, class Derived>
Vector2<Scalar> rotate_pitch(const Scalar& cos_theta, const Scalar& sin_theta,
                             const Eigen::MatrixBase<Derived>& v) noexcept {
  return Vector2<Scalar>(v.x() * cos_theta + v.y() * sin_theta, -v.x() * sin_theta + v.y() * cos_theta);
}

/// R(θ) v: the vector `v` of a frame pitched by `theta` [rad], expressed in the parent frame.
template <class Scalar, class Derived>
Vector2<Scalar> rotate_pitch(const Scalar& theta, const Eigen::MatrixBase<Derived>& v) noexcept {
  using std::cos;
  using std::sin;
  return rotate_pitch(Scalar(cos(theta)), Scalar(sin(theta)), v);
}

/// dR(θ)/dθ v. Its own derivative is −R(θ) v, which the acceleration terms use.
template <class Scalar, class Derived>
Vector2<Scalar> rotate_pitch_derivative(const Scalar& theta, const Eigen::MatrixBase<Derived>& v) noexcept {
  using std::cos;
  using std::sin;
  const Scalar c = cos(theta);
  const Scalar s = sin(theta);
  return Vector2<Scalar>(-v.x() * s + v.y() * c, -v.x() * c - v.y() * s);
}

/// The unit vector along a surface of angle `lambda` [rad] (positive uphill): (cos λ, sin λ).
template <class Scalar>
Vector2<Scalar> surface_tangent(const Scalar& lambda) noexcept {
  using std::cos;
  using std::sin;
  return Vector2<Scalar>(cos(lambda), sin(lambda));
}

/// The upward unit normal of a surface of angle `lambda` [rad]: (−sin λ, cos λ).
template <class Scalar>
Vector2<Scalar> surface_normal(const Scalar& lambda) noexcept {
  using std::cos;
  using std::sin;
  return Vector2<Scalar>(-sin(lambda), cos(lambda));
}

}  // namespace biped7
