#pragma once
/// \file support_polygon.hpp
/// The support polygon of a phase and the signed stability margin (docs/conventions.md, `zmp_margin`).
///
/// In the sagittal plane the convex hull of the contact points is a segment: in single support
/// the stance sole from heel to toe; in double support the hull of both feet's contact points
/// (the front foot rotating about its heel, the rear foot about its toe). The ZMP lies on the line
/// of that segment — the ground surface, or for stairs the line through the two feet's contacts —
/// and the margin is its signed distance along that line to the nearest end: positive inside,
/// zero on an edge, negative outside.

#include <cmath>

#include <Eigen/Core>

#include "biped7/core/planar.hpp"

namespace biped7 {

/// A support polygon: the segment from its rear end to its front end, world (x, z) in [m].
template <class Scalar>
struct SupportPolygon {
  Vector2<Scalar> rear{Scalar(0), Scalar(0)};
  Vector2<Scalar> front{Scalar(0), Scalar(0)};

  /// Length of the polygon along the surface in [m].
  Scalar length() const noexcept { return (front - rear).norm(); }
};

/// The hull of a set of contact points that lie on one line: the two extreme points along the
/// direction `tangent` (a unit vector along the surface, forward).
/// \param points  contact points, world (x, z) [m]
/// \param count   number of points used (1 to 4; the span [points, points + count))
template <class Scalar>
SupportPolygon<Scalar> hull_along(const Vector2<Scalar>* points, int count,
                                  const Vector2<Scalar>& tangent) noexcept {
  SupportPolygon<Scalar> hull{points[0], points[0]};
  Scalar lo = points[0].dot(tangent), hi = lo;
  for (int i = 1; i < count; ++i) {
    const Scalar s = points[i].dot(tangent);
    if (s < lo) { lo = s; hull.rear = points[i]; }
    if (s > hi) { hi = s; hull.front = points[i]; }
  }
  return hull;
}

/// Position of `point` along the polygon's line, measured from its rear end, in [m]
/// (the projection onto the line rear→front).
template <class Scalar>
Scalar along_polygon(const SupportPolygon<Scalar>& polygon, const Vector2<Scalar>& point) noexcept {
  const Vector2<Scalar> d = polygon.front - polygon.rear;
  const Scalar n = d.norm();
  if (!(n > Scalar(0))) return (point - polygon.rear).norm();  // a single contact point
  return (point - polygon.rear).dot(d) / n;
}

/// The signed stability margin in [m]: the distance along the polygon's line from the ZMP to the
/// nearest end of the polygon, positive inside, negative outside. For a polygon shrunk to one
/// point it is minus the distance to that point.
template <class Scalar>
Scalar stability_margin(const SupportPolygon<Scalar>& polygon, const Vector2<Scalar>& zmp) noexcept {
  const Scalar length = polygon.length();
  if (!(length > Scalar(0))) return -(zmp - polygon.rear).norm();
  const Scalar s = along_polygon(polygon, zmp);
  const Scalar to_rear = s;
  const Scalar to_front = length - s;
  return to_rear < to_front ? to_rear : to_front;
}

}  // namespace biped7
