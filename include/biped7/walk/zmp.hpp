#pragma once
/// \file zmp.hpp
/// The zero moment point, two independent ways:
/// - from the links' motion, the chapter's slope-aware eq. (30) with the link inertia terms;
/// - from the ground reaction forces at the contact points (their centre of pressure).
/// When the contact forces satisfy the robot's Newton–Euler equations the two agree; the tests
/// hold one against the other.
///
/// Both work in the world frame (x forward, z up, gravity −z) and return the ZMP on a given
/// ground line through `line_point` along the unit `line_tangent` (cos λ, sin λ). Eq. (30) is the
/// same condition written in the chapter's tilted F.C.S., where gravity has components
/// (g sin λ, g cos λ): the moment of the gravity-plus-inertia forces about the ZMP vanishes.

#include <array>

#include <Eigen/Core>

#include "biped7/model/model.hpp"
#include "biped7/core/planar.hpp"
#include "biped7/motion/kinematics.hpp"

namespace biped7 {

/// A ZMP on a ground line.
template <class Scalar>
struct ZmpPoint {
  Vector2<Scalar> point{Scalar(0), Scalar(0)};  ///< world (x, z) in [m]
  Scalar along = Scalar(0);        ///< distance from `line_point` along the line in [m]
  Scalar normal_force = Scalar(0); ///< ground reaction normal to the line in [N] (> 0 to exist)
};

/// The motion of the seven links at one instant, in LinkId order, world frame.
template <class Scalar>
struct LinkAccelerations {
  std::array<Vector2<Scalar>, link_count> com;      ///< centre of mass position [m]
  std::array<Vector2<Scalar>, link_count> com_acc;  ///< centre of mass acceleration [m/s²]
  std::array<Scalar, link_count> angular_acc;       ///< pitch acceleration about +y [rad/s²]
};

/// The links' part of `kinematics` that eq. (30) takes.
template <class Scalar>
LinkAccelerations<Scalar> link_accelerations(const RobotKinematics<Scalar>& kinematics) noexcept {
  LinkAccelerations<Scalar> links;
  for (std::size_t i = 0; i < link_count; ++i) {
    links.com[i] = kinematics.links[i].com;
    links.com_acc[i] = kinematics.links[i].com_acceleration;
    links.angular_acc[i] = kinematics.links[i].alpha;
  }
  return links;
}

/// The point on a line where a planar force system (total force `force`, moment `moment_origin`
/// about the world origin, about +y) has zero moment. Returns false when the force has no
/// component pushing along the line's upward normal (no ZMP exists: the robot would lift off).
template <class Scalar>
bool zero_moment_point_on_line(const Vector2<Scalar>& force, const Scalar& moment_origin,
                               const Vector2<Scalar>& line_point, const Vector2<Scalar>& line_tangent,
                               ZmpPoint<Scalar>& out) noexcept {
  // Upward normal n = (−t_z, t_x). The moment about p = p0 + s t is
  // M(p) = M_O − (p × F)_y = M_O − p_z F_x + p_x F_z, with (a × b)_y = a_z b_x − a_x b_z.
  const Scalar normal = -line_tangent.y() * force.x() + line_tangent.x() * force.y();
  out.normal_force = normal;
  if (!(normal > Scalar(0))) return false;
  const Scalar m0 = moment_origin - line_point.y() * force.x() + line_point.x() * force.y();
  // M(p0 + s t) = m0 − s (t_z F_x − t_x F_z) = m0 + s·normal = 0.
  out.along = -m0 / normal;
  out.point = line_point + out.along * line_tangent;
  return true;
}

/// Adds one link's terms of eq. (30): its share m (a − g⃗) of the ground reaction to `force` [N]
/// and that force's moment about the world origin with the link's I θ̈ to `moment` [N·m], from
/// its centre of mass `com` [m], that point's acceleration `com_acc` [m/s²] and its pitch
/// acceleration `angular_acc` [rad/s²].
template <class Scalar>
void add_link_reaction(const LinkInertia& body, const Vector2<Scalar>& com, const Vector2<Scalar>& com_acc,
                       const Scalar& angular_acc, const Scalar& gravity, Vector2<Scalar>& force,
                       Scalar& moment) noexcept {
  const Scalar m(body.mass);
  // m (a − g⃗) with g⃗ = (0, −g)
  const Vector2<Scalar> f(m * com_acc.x(), m * (com_acc.y() + gravity));
  force += f;
  moment += com.y() * f.x() - com.x() * f.y() + Scalar(body.inertia) * angular_acc;
}

/// The ZMP from the links' motion, eq. (30) of the chapter generalised to any ground line:
/// x_zmp = [Σ m_i (g cos λ + z̈_i) x_i − Σ m_i (g sin λ + ẍ_i) z_i − Σ I_i θ̈_i] / Σ m_i (g cos λ + z̈_i)
/// in the F.C.S. Here the ground reaction is R = Σ m_i (a_i − g⃗) and its moment about the origin
/// is Σ r_i × m_i (a_i − g⃗) + Σ I_i θ̈_i (the rate of the whole robot's angular momentum minus
/// the gravity moment). Returns false when R has no positive normal component.
template <class Scalar>
bool zmp_from_links(const Model& model, const LinkAccelerations<Scalar>& links, const Scalar& gravity,
                    const Vector2<Scalar>& line_point, const Vector2<Scalar>& line_tangent,
                    ZmpPoint<Scalar>& out) noexcept {
  Vector2<Scalar> force(Scalar(0), Scalar(0));
  Scalar moment(0);
  for (std::size_t i = 0; i < link_count; ++i)
    add_link_reaction(link_inertia(model, static_cast<LinkId>(i)), links.com[i], links.com_acc[i],
                      links.angular_acc[i], gravity, force, moment);
  return zero_moment_point_on_line(force, moment, line_point, line_tangent, out);
}

/// The ZMP from ground reaction forces: the centre of pressure on the line of `count` contact
/// forces `forces[k]` [N] acting at `points[k]` (world (x, z), [m]). Returns false when their sum
/// has no positive normal component.
template <class Scalar>
bool zmp_from_contact_forces(const Vector2<Scalar>* forces, const Vector2<Scalar>* points, int count,
                             const Vector2<Scalar>& line_point, const Vector2<Scalar>& line_tangent,
                             ZmpPoint<Scalar>& out) noexcept {
  Vector2<Scalar> force(Scalar(0), Scalar(0));
  Scalar moment(0);
  for (int k = 0; k < count; ++k) {
    force += forces[k];
    moment += points[k].y() * forces[k].x() - points[k].x() * forces[k].y();
  }
  return zero_moment_point_on_line(force, moment, line_point, line_tangent, out);
}

}  // namespace biped7
