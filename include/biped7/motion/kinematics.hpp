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

#include "biped7/motion/gait_sample.hpp"
#include "biped7/motion/ik.hpp"
#include "biped7/model/model.hpp"
#include "biped7/core/planar.hpp"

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
  void set_pitch(const Scalar& value) noexcept {
    using std::cos;
    using std::sin;
    pitch = value;
    cos_pitch = cos(value);
    sin_pitch = sin(value);
  }
  /// Sets the pitch [rad] with its cosine and sine already known (e.g. from the IK).
  void set_pitch(const Scalar& value, const Scalar& cos_value, const Scalar& sin_value) noexcept {
    pitch = value;
    cos_pitch = cos_value;
    sin_pitch = sin_value;
  }
  /// R(pitch) v, dR/dθ v for a vector in the link frame (see planar.hpp).
  template <class Derived>
  Vector2<Scalar> rotate(const Eigen::MatrixBase<Derived>& v) const noexcept {
    return Vector2<Scalar>(v.x() * cos_pitch + v.y() * sin_pitch, -v.x() * sin_pitch + v.y() * cos_pitch);
  }
  template <class Derived>
  Vector2<Scalar> rotate_derivative(const Eigen::MatrixBase<Derived>& v) const noexcept {
    return Vector2<Scalar>(-v.x() * sin_pitch + v.y() * cos_pitch, -v.x() * cos_pitch - v.y() * sin_pitch);
  }
  /// World position of a point given in this link's frame, in [m].
  template <class Derived>
  Vector2<Scalar> point(const Eigen::MatrixBase<Derived>& local) const noexcept {
    return origin + rotate(local);
  }
  /// Its velocity in [m/s].
  template <class Derived>
  Vector2<Scalar> point_velocity(const Eigen::MatrixBase<Derived>& local) const noexcept {
    return origin_velocity + rotate_derivative(local) * omega;
  }
  /// Its acceleration in [m/s²].
  template <class Derived>
  Vector2<Scalar> point_acceleration(const Eigen::MatrixBase<Derived>& local) const noexcept {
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
/// Origin, velocity and acceleration of a point r (link frame) of `link`, written with
/// R r = (r_x c + r_z s, −r_x s + r_z c) and R' r = ((R r)_z, −(R r)_x): one rotation per point.
template <class Scalar>
inline void point_motion(const LinkState<Scalar>& link, const Vector2d& r, Vector2<Scalar>& p,
                         Vector2<Scalar>& v, Vector2<Scalar>& a) noexcept {
  const Scalar rx = Scalar(r.x()) * link.cos_pitch + Scalar(r.y()) * link.sin_pitch;
  const Scalar rz = Scalar(r.y()) * link.cos_pitch - Scalar(r.x()) * link.sin_pitch;
  const Scalar w2 = link.omega * link.omega;
  p.x() = link.origin.x() + rx;
  p.y() = link.origin.y() + rz;
  v.x() = link.origin_velocity.x() + rz * link.omega;
  v.y() = link.origin_velocity.y() - rx * link.omega;
  a.x() = link.origin_acceleration.x() + rz * link.alpha - rx * w2;
  a.y() = link.origin_acceleration.y() - rx * link.alpha - rz * w2;
}
/// The child link of a joint at `joint_origin` (parent frame), with the child's pitch, its
/// cosine and sine, angular velocity and acceleration.
template <class Scalar>
inline void attach(const LinkState<Scalar>& parent, const Vector2d& joint_origin,
                   const Scalar& pitch, const Scalar& c, const Scalar& s, const Scalar& omega,
                   const Scalar& alpha, LinkState<Scalar>& child) noexcept {
  point_motion(parent, joint_origin, child.origin, child.origin_velocity,
               child.origin_acceleration);
  child.set_pitch(pitch, c, s);
  child.omega = omega;
  child.alpha = alpha;
}
template <class Scalar>
inline void fill_com(const LinkInertia& inertia, LinkState<Scalar>& link) noexcept {
  point_motion(link, inertia.com, link.com, link.com_velocity, link.com_acceleration);
}
/// A point of a link, position only.
template <class Scalar>
inline Vector2<Scalar> point_position(const LinkState<Scalar>& link, const Vector2d& r) noexcept {
  return Vector2<Scalar>(link.origin.x() + Scalar(r.x()) * link.cos_pitch + Scalar(r.y()) * link.sin_pitch,
                         link.origin.y() + Scalar(r.y()) * link.cos_pitch - Scalar(r.x()) * link.sin_pitch);
}

/// Forward kinematics from the link pitches and their cosines and sines (LinkId order), the
/// base motion and the joint rates. Both public overloads end here.
template <class Scalar, class DQd, class DQdd>
void forward_kinematics_from_pitches(const Model& model, const BaseState<Scalar>& base,
                                     const Scalar (&pitch)[link_count],
                                     const Scalar (&c)[link_count], const Scalar (&s)[link_count],
                                     const Eigen::MatrixBase<DQd>& qd,
                                     const Eigen::MatrixBase<DQdd>& qdd,
                                     RobotKinematics<Scalar>& out) noexcept {
  LinkState<Scalar>& torso = out.links[0];
  torso.origin = base.position;
  torso.origin_velocity = base.velocity;
  torso.origin_acceleration = base.acceleration;
  torso.set_pitch(pitch[0], c[0], s[0]);
  torso.omega = base.pitch_d;
  torso.alpha = base.pitch_dd;
  fill_com(model.torso, torso);
  // The mass-weighted sums in scalars: reading a just-written Vector2 back as one 16-byte load
  // stalls on store forwarding (two 8-byte stores), which cost more than the arithmetic here.
  Scalar mass = Scalar(model.torso.mass);
  Scalar mc[2] = {torso.com.x() * mass, torso.com.y() * mass};
  Scalar mv[2] = {torso.com_velocity.x() * mass, torso.com_velocity.y() * mass};
  Scalar ma[2] = {torso.com_acceleration.x() * mass, torso.com_acceleration.y() * mass};
  for (Side side : {Side::left, Side::right}) {
    const Leg& leg = model.leg(side);
    const auto si = static_cast<std::size_t>(side);
    const LinkInertia* inertia[3] = {&leg.thigh, &leg.shank, &leg.foot};
    const Vector2d* joint[3] = {&leg.hip_origin, &leg.knee_origin, &leg.ankle_origin};
    const LinkState<Scalar>* parent = &torso;
    for (int j = 0; j < 3; ++j) {
      const auto li = static_cast<std::size_t>(leg_link(side, j));
      const auto ji = static_cast<Eigen::Index>(joint_index(side, static_cast<std::size_t>(j)));
      LinkState<Scalar>& link = out.links[li];
      attach(*parent, *joint[j], pitch[li], c[li], s[li], Scalar(parent->omega + Scalar(qd[ji])),
             Scalar(parent->alpha + Scalar(qdd[ji])), link);
      fill_com(*inertia[j], link);
      const Scalar m = Scalar(inertia[j]->mass);
      mass += m;
      mc[0] += link.com.x() * m;
      mc[1] += link.com.y() * m;
      mv[0] += link.com_velocity.x() * m;
      mv[1] += link.com_velocity.y() * m;
      ma[0] += link.com_acceleration.x() * m;
      ma[1] += link.com_acceleration.y() * m;
      parent = &link;
    }
    out.heel[si] = point_position(*parent, leg.heel);
    out.toe[si] = point_position(*parent, leg.toe);
    out.sole[si] = point_position(*parent, leg.sole);
  }
  const Scalar inv_mass = Scalar(1) / mass;
  out.com = Vector2<Scalar>(mc[0] * inv_mass, mc[1] * inv_mass);
  out.com_velocity = Vector2<Scalar>(mv[0] * inv_mass, mv[1] * inv_mass);
  out.com_acceleration = Vector2<Scalar>(ma[0] * inv_mass, ma[1] * inv_mass);
}
}  // namespace detail

/// Forward kinematics: base motion and joint q, q̇, q̈ (joint_names order, [rad], [rad/s],
/// [rad/s²]) to every link's state. No allocation; one sine and cosine per link.
template <class Scalar, class DQ, class DQd, class DQdd>
void forward_kinematics(const Model& model, const BaseState<Scalar>& base,
                        const Eigen::MatrixBase<DQ>& q, const Eigen::MatrixBase<DQd>& qd,
                        const Eigen::MatrixBase<DQdd>& qdd, RobotKinematics<Scalar>& out) noexcept {
  using std::cos;
  using std::sin;
  Scalar pitch[link_count], c[link_count], s[link_count];
  link_pitches(base.pitch, q, pitch);
  for (std::size_t i = 0; i < link_count; ++i) {
    c[i] = cos(pitch[i]);
    s[i] = sin(pitch[i]);
  }
  detail::forward_kinematics_from_pitches(model, base, pitch, c, s, qd, qdd, out);
}

/// Forward kinematics of a gait sample and its IK (solve_ik succeeded): the same result as the
/// overload above, but the thigh and shank pitches and their cosines and sines are those the IK
/// found (JointMotion::legs), and the foot pitches with their cosines and sines those of the
/// sample (FootState::set_pitch), so that only the torso needs a sine and cosine (1 instead of
/// 7). No allocation.
template <class Scalar>
void forward_kinematics(const Model& model, const GaitSample<Scalar>& sample,
                        const JointMotion<Scalar>& joints, RobotKinematics<Scalar>& out) noexcept {
  using std::cos;
  using std::sin;
  Scalar pitch[link_count], c[link_count], s[link_count];
  pitch[0] = sample.base.pitch;
  c[0] = cos(pitch[0]);
  s[0] = sin(pitch[0]);
  for (Side side : {Side::left, Side::right}) {
    const LegIk<Scalar>& ik = joints.legs[static_cast<std::size_t>(side)];
    const auto t = static_cast<std::size_t>(leg_link(side, 0));
    pitch[t] = ik.thigh_pitch;
    c[t] = ik.thigh_cos;
    s[t] = ik.thigh_sin;
    pitch[t + 1] = ik.shank_pitch;
    c[t + 1] = ik.shank_cos;
    s[t + 1] = ik.shank_sin;
    pitch[t + 2] = sample.foot(side).pitch;
    c[t + 2] = sample.foot(side).pitch_cos;
    s[t + 2] = sample.foot(side).pitch_sin;
  }
  detail::forward_kinematics_from_pitches(model, sample.base, pitch, c, s, joints.qd, joints.qdd,
                                          out);
}

/// A world point in the chapter's fixed coordinate system (F.C.S.) of a support foot: origin at
/// `origin` (e.g. the foothold's sole point), I axis along the surface of slope `lambda` [rad],
/// K axis along its upward normal. Eqs. (16)-(22) are the link centres of mass in this frame.
template <class Scalar, class DerivedP, class DerivedO>
Vector2<Scalar> to_surface_frame(const Eigen::MatrixBase<DerivedP>& world,
                                 const Eigen::MatrixBase<DerivedO>& origin,
                                 const Scalar& lambda) noexcept {
  const Vector2<Scalar> d = world - origin;
  return Vector2<Scalar>(d.dot(surface_tangent(lambda)), d.dot(surface_normal(lambda)));
}

}  // namespace biped7
