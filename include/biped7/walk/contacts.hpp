#pragma once
/// \file contacts.hpp
/// Which points of the feet touch the ground at one sample, and the support polygon they span:
/// the one contact finding of the walk (walk_evaluator.hpp) and of its passes.
///
/// A foot touches the ground at those of its heel and toe that the plan holds down (flat, or
/// the point it turns about: a heel that has begun to lift is no contact however small its
/// height, motion/gait_sample.hpp's FootContact) and that lie on the terrain (within
/// contact_tolerance: a flat foot whose toe overhangs a crest touches at its heel alone). So a
/// flat foot contacts along heel–toe and a foot turning about its toe or heel at that one
/// point. In single support only the stance foot bears load, also at the lift-off instant
/// itself, where the rear toe still touches the ground with zero force. The support polygon is
/// the hull of all contact points; the ZMP lies on its line (the ground surface, or on stairs
/// the line through the two feet's contacts).

#include <array>
#include <cmath>
#include <cstddef>

#include "biped7/core/planar.hpp"
#include "biped7/model/model.hpp"
#include "biped7/motion/gait_sample.hpp"
#include "biped7/motion/kinematics.hpp"
#include "biped7/motion/terrain.hpp"
#include "biped7/walk/support_polygon.hpp"

namespace biped7 {

/// How far below the ground a foot may be at a sample before the walk is refused, in [m]: 1 µm,
/// far below any physical meaning, above the rounding of the contact geometry (1e-16 m) and the
/// sub-micrometre third-order lift of a polynomial toe (Vandermonde) at lift-off.
inline constexpr double ground_tolerance = 1e-6;

/// How close to the ground a heel or toe that the plan holds down must lie to touch it, in [m]:
/// far above the IK's 1e-12 m, far below any overhang. (Whether a point has lifted is the
/// plan's to say, not this tolerance's.)
inline constexpr double contact_tolerance = 1e-7;

/// How the ground holds one foot at one sample: its contacts (find_contacts) and the force on it
/// (the walk's distribution of the ground reaction).
template <class Scalar>
struct FootReaction {
  bool in_contact = false;
  bool heel_down = false;   ///< the heel touches the ground
  bool toe_down = false;    ///< the toe touches the ground
  Scalar rear{0}, front{0}; ///< the foot's contact interval along the polygon line [m]
  Vector2<Scalar> force{Vector2<Scalar>::Zero()};  ///< ground force on the foot, world [N]
  Vector2<Scalar> cop{Vector2<Scalar>::Zero()};    ///< its centre of pressure, world [m]
};

/// Each sole's gaps above the terrain at its heel and toe (kinematics' points), indexed by Side.
template <class Scalar>
using SolesGaps = std::array<typename Terrain<Scalar>::SoleGaps, 2>;

/// Fills `feet` (contacts only; forces zero), the support polygon and its unit line tangent from
/// the planned sample, the links' kinematics and the soles' gaps. Returns false when no point
/// touches the ground. No allocation, never throws.
template <class Scalar>
bool find_contacts(const GaitSample<Scalar>& plan, const RobotKinematics<Scalar>& kinematics,
                   const SolesGaps<Scalar>& gaps, std::array<FootReaction<Scalar>, 2>& feet,
                   SupportPolygon<Scalar>& polygon, Vector2<Scalar>& line_tangent) noexcept {
  using std::abs;
  Vector2<Scalar> points[4];
  int n = 0;
  for (Side side : {Side::left, Side::right}) {
    const auto s = static_cast<std::size_t>(side);
    FootReaction<Scalar>& f = feet[s];
    f = FootReaction<Scalar>{};
    const FootState<Scalar>& planned = plan.foot(side);
    if (!planned.on_ground()) continue;
    if (plan.phase == Phase::single_support && side != plan.support) continue;
    f.heel_down = planned.heel_down() && abs(gaps[s].heel) < Scalar(contact_tolerance);
    f.toe_down = planned.toe_down() && abs(gaps[s].toe) < Scalar(contact_tolerance);
    f.in_contact = f.heel_down || f.toe_down;
    if (f.heel_down) points[n++] = kinematics.heel[s];
    if (f.toe_down) points[n++] = kinematics.toe[s];
  }
  if (n == 0) return false;
  polygon = hull_along(points, n, Vector2<Scalar>(Scalar(1), Scalar(0)));
  const Vector2<Scalar> d = polygon.front - polygon.rear;
  const Scalar length = d.norm();
  line_tangent = length > Scalar(0) ? Vector2<Scalar>(d / length) : Vector2<Scalar>(Scalar(1), Scalar(0));
  for (Side side : {Side::left, Side::right}) {
    const auto s = static_cast<std::size_t>(side);
    FootReaction<Scalar>& f = feet[s];
    if (!f.in_contact) continue;
    const Scalar heel = along_polygon(polygon, kinematics.heel[s]);
    const Scalar toe = along_polygon(polygon, kinematics.toe[s]);
    f.rear = f.heel_down ? heel : toe;
    f.front = f.toe_down ? toe : heel;
  }
  return true;
}

}  // namespace biped7
