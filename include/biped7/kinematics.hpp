#pragma once
/// \file kinematics.hpp
/// Forward kinematics of the seven links (chapter eqs. (16)-(29)): every link's frame, centre of
/// mass, linear velocity and acceleration, and angular velocity and acceleration, in the world
/// frame, from the base (torso) motion and the URDF joint angles, velocities and accelerations.
///
/// The chapter writes the centre-of-mass positions (16)-(22) in the support foot's F.C.S. of a
/// surface of slope λ and differentiates them by hand ((23)-(29)). Here the same chain is walked
/// from the torso in world coordinates, which holds on any slope without a λ term: a link with
/// absolute pitch φ_i and a point r in its frame sits at p = p_parent + R(φ_i) r, so
///   ṗ = ṗ_parent + R'(φ_i) r ω_i,   p̈ = p̈_parent + R'(φ_i) r α_i − R(φ_i) r ω_i²,
/// with ω_i and α_i the sums of the base pitch rate and the joint rates up the chain. This
/// recursion is exactly J q̇ and J q̈ + J̇ q̇ for the point Jacobian J over (x, z, pitch, q),
/// evaluated term by term: analytic, no differencing. to_surface_frame() expresses a world point
/// in the chapter's F.C.S. of a foothold.
///
/// Per-sample functions are noexcept and allocate nothing.

#include <array>
#include <cmath>
#include <cstddef>

#include <Eigen/Core>

#include "biped7/gait_sample.hpp"
#include "biped7/model.hpp"
#include "biped7/planar.hpp"

namespace biped7 {

/// Motion of one rigid link in the world frame.
template <class Scalar>
struct LinkState {
  Vector2<Scalar> origin{Vector2<Scalar>::Zero()};  ///< link frame origin (its proximal joint) in [m]
  Vector2<Scalar> origin_velocity{Vector2<Scalar>::Zero()};      ///< [m/s]
  Vector2<Scalar> origin_acceleration{Vector2<Scalar>::Zero()};  ///< [m/s²]
  Scalar pitch{0};  ///< absolute pitch in [rad]
  Scalar omega{0};  ///< angular velocity about +y in [rad/s]
  Scalar alpha{0};  ///< angular acceleration about +y in [rad/s²]
  Vector2<Scalar> com{Vector2<Scalar>::Zero()};               ///< centre of mass in [m]
  Vector2<Scalar> com_velocity{Vector2<Scalar>::Zero()};      ///< [m/s]
  Vector2<Scalar> com_acceleration{Vector2<Scalar>::Zero()};  ///< [m/s²]

  Scalar cos_pitch{1};  ///< cos(pitch), kept with it by set_pitch() (one sincos per link)
  Scalar sin_pitch{0};  ///< sin(pitch)

  /// Sets the pitch [rad] and its cosine and sine.
  void set_pitch(const Scalar& value) {
    using std::cos;
    using std::sin;
    pitch = value;
    cos_pitch = cos(value);
    sin_pitch = sin(value);
  }
  /// R(pitch) v, dR/dθ v for a vector in the link frame (see planar.hpp).
  template <class Derived>
  Vector2<Scalar> rotate(const Eigen::MatrixBase<Derived>& v) const {
    return Vector2<Scalar>(v.x() * cos_pitch + v.y() * sin_pitch, -v.x() * sin_pitch + v.y() * cos_pitch);
  }
  template <class Derived>
  Vector2<Scalar> rotate_derivative(const Eigen::MatrixBase<Derived>& v) const {
    return Vector2<Scalar>(-v.x() * sin_pitch + v.y() * cos_pitch, -v.x() * cos_pitch - v.y() * sin_pitch);
  }
  /// World position of a point given in this link's frame, in [m].
  template <class Derived>
  Vector2<Scalar> point(const Eigen::MatrixBase<Derived>& local) const {
    return origin + rotate(local);
  }
  /// Its velocity in [m/s].
  template <class Derived>
  Vector2<Scalar> point_velocity(const Eigen::MatrixBase<Derived>& local) const {
    return origin_velocity + rotate_derivative(local) * omega;
  }
  /// Its acceleration in [m/s²].
  template <class Derived>
  Vector2<Scalar> point_acceleration(const Eigen::MatrixBase<Derived>& local) const {
    return origin_acceleration + rotate_derivative(local) * alpha - rotate(local) * (omega * omega);
  }
};

/// All seven links, in LinkId order (torso, left thigh, shank, foot, right thigh, shank, foot),
/// plus the world contact points of each foot.
template <class Scalar>
struct RobotKinematics {
  std::array<LinkState<Scalar>, link_count> links{};
  std::array<Vector2<Scalar>, 2> heel{};  ///< indexed by Side, [m]
  std::array<Vector2<Scalar>, 2> toe{};
  std::array<Vector2<Scalar>, 2> sole{};
  /// Centre of mass of the whole robot, and its velocity and acceleration.
  Vector2<Scalar> com{Vector2<Scalar>::Zero()};
  Vector2<Scalar> com_velocity{Vector2<Scalar>::Zero()};
  Vector2<Scalar> com_acceleration{Vector2<Scalar>::Zero()};

  const LinkState<Scalar>& link(LinkId id) const noexcept { return links[static_cast<std::size_t>(id)]; }
};

namespace detail {
template <class Scalar>
void attach(const LinkState<Scalar>& parent, const Vector2d& joint_origin, const Scalar& q,
            const Scalar& qd, const Scalar& qdd, LinkState<Scalar>& child) noexcept {
  const Vector2<Scalar> o = joint_origin.cast<Scalar>();
  child.origin = parent.point(o);
  child.origin_velocity = parent.point_velocity(o);
  child.origin_acceleration = parent.point_acceleration(o);
  child.set_pitch(parent.pitch + q);
  child.omega = parent.omega + qd;
  child.alpha = parent.alpha + qdd;
}
template <class Scalar>
void fill_com(const LinkInertia& inertia, LinkState<Scalar>& link) noexcept {
  const Vector2<Scalar> c = inertia.com.cast<Scalar>();
  link.com = link.point(c);
  link.com_velocity = link.point_velocity(c);
  link.com_acceleration = link.point_acceleration(c);
}
}  // namespace detail

/// Forward kinematics: base motion and joint q, q̇, q̈ (joint_names order, [rad], [rad/s],
/// [rad/s²]) to every link's state. No allocation.
template <class Scalar, class DQ, class DQd, class DQdd>
void forward_kinematics(const Model& model, const BaseState<Scalar>& base,
                        const Eigen::MatrixBase<DQ>& q, const Eigen::MatrixBase<DQd>& qd,
                        const Eigen::MatrixBase<DQdd>& qdd, RobotKinematics<Scalar>& out) noexcept {
  LinkState<Scalar>& torso = out.links[0];
  torso.origin = base.position;
  torso.origin_velocity = base.velocity;
  torso.origin_acceleration = base.acceleration;
  torso.set_pitch(base.pitch);
  torso.omega = base.pitch_d;
  torso.alpha = base.pitch_dd;
  detail::fill_com(model.torso, torso);
  Scalar mass = Scalar(model.torso.mass);
  Vector2<Scalar> mc = torso.com * mass;
  Vector2<Scalar> mv = torso.com_velocity * mass;
  Vector2<Scalar> ma = torso.com_acceleration * mass;
  for (Side side : {Side::left, Side::right}) {
    const Leg& leg = model.leg(side);
    const auto s = static_cast<std::size_t>(side);
    const auto ji = [&](std::size_t j) { return static_cast<Eigen::Index>(joint_index(side, j)); };
    LinkState<Scalar>& thigh = out.links[static_cast<std::size_t>(leg_link(side, 0))];
    LinkState<Scalar>& shank = out.links[static_cast<std::size_t>(leg_link(side, 1))];
    LinkState<Scalar>& foot = out.links[static_cast<std::size_t>(leg_link(side, 2))];
    detail::attach(torso, leg.hip_origin, Scalar(q[ji(0)]), Scalar(qd[ji(0)]), Scalar(qdd[ji(0)]), thigh);
    detail::attach(thigh, leg.knee_origin, Scalar(q[ji(1)]), Scalar(qd[ji(1)]), Scalar(qdd[ji(1)]), shank);
    detail::attach(shank, leg.ankle_origin, Scalar(q[ji(2)]), Scalar(qd[ji(2)]), Scalar(qdd[ji(2)]), foot);
    detail::fill_com(leg.thigh, thigh);
    detail::fill_com(leg.shank, shank);
    detail::fill_com(leg.foot, foot);
    out.heel[s] = foot.point(leg.heel.cast<Scalar>());
    out.toe[s] = foot.point(leg.toe.cast<Scalar>());
    out.sole[s] = foot.point(leg.sole.cast<Scalar>());
    for (const auto* pair : {&leg.thigh, &leg.shank, &leg.foot}) {
      const LinkState<Scalar>& l = pair == &leg.thigh ? thigh : pair == &leg.shank ? shank : foot;
      const Scalar m = Scalar(pair->mass);
      mass += m;
      mc += l.com * m;
      mv += l.com_velocity * m;
      ma += l.com_acceleration * m;
    }
  }
  out.com = mc / mass;
  out.com_velocity = mv / mass;
  out.com_acceleration = ma / mass;
}

/// A world point in the chapter's fixed coordinate system (F.C.S.) of a support foot: origin at
/// `origin` (e.g. the foothold's sole point), I axis along the surface of slope `lambda` [rad],
/// K axis along its upward normal. Eqs. (16)-(22) are the link centres of mass in this frame.
template <class Scalar, class DerivedP, class DerivedO>
Vector2<Scalar> to_surface_frame(const Eigen::MatrixBase<DerivedP>& world,
                                 const Eigen::MatrixBase<DerivedO>& origin, const Scalar& lambda) {
  const Vector2<Scalar> d = world - origin;
  return Vector2<Scalar>(d.dot(surface_tangent(lambda)), d.dot(surface_normal(lambda)));
}

}  // namespace biped7
