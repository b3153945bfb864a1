// The support polygon and signed margin (support_polygon.hpp) on constructed cases: inside, on
// the edge and outside, level and sloped, and a polygon shrunk to one point.
#include <cmath>

#include <gtest/gtest.h>

#include "biped7/walk/support_polygon.hpp"

namespace biped7 {
namespace {

template <class Scalar>
class SupportPolygonTest : public ::testing::Test {};
using Scalars = ::testing::Types<double, long double>;
TYPED_TEST_SUITE(SupportPolygonTest, Scalars);

TYPED_TEST(SupportPolygonTest, MarginOnLevelGround) {
  using S = TypeParam;
  // A flat stance foot with heel at x = −0.1 and toe at 0.13.
  const SupportPolygon<S> foot{Vector2<S>(S(-0.1), S(0)), Vector2<S>(S(0.13), S(0))};
  EXPECT_NEAR(double(stability_margin(foot, Vector2<S>(S(0.0), S(0)))), 0.1, 1e-15);     // nearer the heel
  EXPECT_NEAR(double(stability_margin(foot, Vector2<S>(S(0.1), S(0)))), 0.03, 1e-15);    // nearer the toe
  EXPECT_NEAR(double(stability_margin(foot, Vector2<S>(S(0.015), S(0)))), 0.115, 1e-15); // centre
  EXPECT_NEAR(double(stability_margin(foot, Vector2<S>(S(-0.1), S(0)))), 0.0, 1e-15);    // heel edge
  EXPECT_NEAR(double(stability_margin(foot, Vector2<S>(S(0.13), S(0)))), 0.0, 1e-15);    // toe edge
  EXPECT_NEAR(double(stability_margin(foot, Vector2<S>(S(0.2), S(0)))), -0.07, 1e-15);   // ahead
  EXPECT_NEAR(double(stability_margin(foot, Vector2<S>(S(-0.25), S(0)))), -0.15, 1e-15); // behind
}

TYPED_TEST(SupportPolygonTest, MarginIsMeasuredAlongASlope) {
  using S = TypeParam;
  const double lambda = -8 * M_PI / 180;
  const Vector2<S> t(S(std::cos(lambda)), S(std::sin(lambda))), origin(S(1), S(-0.2));
  const SupportPolygon<S> foot{origin - S(0.1) * t, origin + S(0.13) * t};
  for (double s : {-0.3, -0.1, -0.05, 0.0, 0.05, 0.13, 0.2}) {
    const double expected = std::min(s + 0.1, 0.13 - s);
    EXPECT_NEAR(double(stability_margin(foot, Vector2<S>(origin + S(s) * t))), expected, 1e-14) << s;
  }
}

TYPED_TEST(SupportPolygonTest, DoubleSupportHullSpansBothFeet) {
  using S = TypeParam;
  // Rear foot on its toe at x = 0.13, front foot on its heel at x = 0.4; stance sole points too.
  const Vector2<S> points[4] = {Vector2<S>(S(0.13), S(0)), Vector2<S>(S(0.4), S(0)),
                                Vector2<S>(S(0.2), S(0)), Vector2<S>(S(0.3), S(0))};
  const SupportPolygon<S> hull = hull_along(points, 4, Vector2<S>(S(1), S(0)));
  EXPECT_EQ(hull.rear.x(), S(0.13));
  EXPECT_EQ(hull.front.x(), S(0.4));
  EXPECT_NEAR(double(hull.length()), 0.27, 1e-15);
  EXPECT_NEAR(double(stability_margin(hull, Vector2<S>(S(0.25), S(0)))), 0.12, 1e-15);
  // On stairs the two feet are at different heights: the polygon is the inclined segment.
  const Vector2<S> stairs[2] = {Vector2<S>(S(0.13), S(0)), Vector2<S>(S(0.4), S(0.1))};
  const SupportPolygon<S> inclined = hull_along(stairs, 2, Vector2<S>(S(1), S(0)));
  const Vector2<S> mid = (stairs[0] + stairs[1]) / S(2);
  EXPECT_NEAR(double(stability_margin(inclined, mid)), double(inclined.length() / S(2)), 1e-15);
}

TYPED_TEST(SupportPolygonTest, SinglePointPolygon) {
  using S = TypeParam;
  const SupportPolygon<S> point{Vector2<S>(S(0.5), S(0)), Vector2<S>(S(0.5), S(0))};
  EXPECT_NEAR(double(stability_margin(point, Vector2<S>(S(0.53), S(0.04)))), -0.05, 1e-15);
  EXPECT_EQ(stability_margin(point, Vector2<S>(S(0.5), S(0))), S(0));
}

}  // namespace
}  // namespace biped7
