// Tests of terrain.hpp against the ground and footholds worked out by hand from the rules in its
// header comment (and docs/conventions.md, terrain): D_s/2 along the surface the support foot
// stands on, the riser of a stairs step, D_s/2 along the step's own segment; the ground the
// polyline through those points, 2 m beyond both ends. Level ground, a slope, stairs up and
// down, a crest and a valley: the footholds, the profile, height() (a riser's top), the stair
// nosings and convex corners, normal() and height_and_normal(), sole_gaps()/clearance() for
// soles above, across and into a nosing, and the refusal of a terrain without steps. Double and long double.
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "biped7/core/error.hpp"
#include "biped7/motion/terrain.hpp"
#include "support/motion_fixtures.hpp"

namespace {

using biped7::Terrain;
using biped7::Vector2;
using biped7::testing::level;
using biped7::testing::slope;
using biped7::testing::stairs;
using biped7::testing::walk_on;

template <class Scalar>
Vector2<Scalar> xz(double x, double z) {
  return Vector2<Scalar>(Scalar(x), Scalar(z));
}

template <class Scalar>
void expect_points(const std::vector<Vector2<Scalar>>& actual, const std::vector<Vector2<Scalar>>& expected,
                   double tol, const char* what) {
  ASSERT_EQ(actual.size(), expected.size()) << what;
  for (std::size_t i = 0; i < actual.size(); ++i) {
    EXPECT_NEAR(static_cast<double>(actual[i].x()), static_cast<double>(expected[i].x()), tol) << what << " " << i;
    EXPECT_NEAR(static_cast<double>(actual[i].y()), static_cast<double>(expected[i].y()), tol) << what << " " << i;
  }
}

template <class Scalar>
void expect_footholds(const Terrain<Scalar>& t, const std::vector<Vector2<Scalar>>& soles, double tol) {
  ASSERT_EQ(static_cast<std::size_t>(t.step_count()) + 2, soles.size());
  for (int j = 0; j < t.step_count() + 2; ++j) {
    const Vector2<Scalar>& expected = soles[static_cast<std::size_t>(j)];
    EXPECT_NEAR(static_cast<double>(t.foothold(j).sole.x()), static_cast<double>(expected.x()), tol) << "f_" << j;
    EXPECT_NEAR(static_cast<double>(t.foothold(j).sole.y()), static_cast<double>(expected.y()), tol) << "f_" << j;
    // Every foot stands on the ground.
    EXPECT_NEAR(static_cast<double>(t.height(t.foothold(j).sole.x())), static_cast<double>(expected.y()), tol) << "f_" << j;
  }
}

template <class Scalar>
class TerrainTyped : public ::testing::Test {};
using Scalars = ::testing::Types<double, long double>;
TYPED_TEST_SUITE(TerrainTyped, Scalars);

TYPED_TEST(TerrainTyped, LevelGround) {
  using S = TypeParam;
  const Terrain<S> t(walk_on({level(4)}));  // D_s = 0.5
  ASSERT_EQ(t.step_count(), 4);
  // f_0 one step behind f_1 at the origin; each step but the last D_s further; the last brings
  // the feet together: the front foot advances (N − 1) D_s = 1.5 m.
  expect_footholds(t, {xz<S>(-0.5, 0), xz<S>(0, 0), xz<S>(0.5, 0), xz<S>(1, 0), xz<S>(1.5, 0), xz<S>(1.5, 0)}, 0);
  // Kinks half-way between footholds, 2 m beyond the rear foot and beyond the last.
  expect_points(t.profile(),
                {xz<S>(-2.5, 0), xz<S>(0, 0), xz<S>(0.25, 0), xz<S>(0.5, 0), xz<S>(0.75, 0), xz<S>(1, 0),
                 xz<S>(1.25, 0), xz<S>(1.5, 0), xz<S>(3.5, 0)},
                0, "profile");
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(t.segment_of_step(k), 0);
    EXPECT_EQ(t.riser_of_step(k), S(0));
  }
  for (int j = 0; j < 6; ++j) EXPECT_EQ(t.foothold(j).angle, S(0));
  EXPECT_TRUE(t.edges().empty());
  EXPECT_TRUE(t.corners().empty());
  for (double x : {-10.0, -2.5, -0.3, 0.6, 3.5, 10.0}) EXPECT_EQ(t.height(S(x)), S(0)) << x;
  // Level ground: each gap is the height of that end; the least is the lower end.
  const auto g = t.sole_gaps(xz<S>(0.1, 0.03), xz<S>(0.3, 0.05));
  EXPECT_NEAR(static_cast<double>(g.heel), 0.03, 1e-15);
  EXPECT_NEAR(static_cast<double>(g.toe), 0.05, 1e-15);
  EXPECT_NEAR(static_cast<double>(g.least), 0.03, 1e-15);
  EXPECT_NEAR(static_cast<double>(t.clearance(xz<S>(0.1, 0.03), xz<S>(0.3, -0.01))), -0.01, 1e-15);
}

TYPED_TEST(TerrainTyped, Slope) {
  using S = TypeParam;
  const biped7::GaitParams p = walk_on({slope(10, 3)});
  const Terrain<S> t(p);
  const S l = S(p.terrain[0].angle());
  const double c = static_cast<double>(std::cos(l)), s = static_cast<double>(std::sin(l));
  // Every foothold one D_s further along the surface: f_j = (j − 1) D_s (cos λ, sin λ).
  expect_footholds(t, {xz<S>(-0.5 * c, -0.5 * s), xz<S>(0, 0), xz<S>(0.5 * c, 0.5 * s), xz<S>(c, s), xz<S>(c, s)},
                   1e-15);
  for (int j = 0; j < 5; ++j) EXPECT_EQ(t.foothold(j).angle, l);
  // One plane, extended beyond both ends: z = x tan λ, and no corner.
  for (double x : {-4.0, -2.0, -0.4, 0.2, 0.7, 2.5, 5.0})
    EXPECT_NEAR(static_cast<double>(t.height(S(x))), x * s / c, 1e-15) << x;
  EXPECT_TRUE(t.corners().empty());
  EXPECT_TRUE(t.edges().empty());
  // A sole parallel to the surface, 2 cm above it vertically, across a (straight) kink at
  // x = D_s/2 cos λ; and a level sole, whose uphill toe is the least.
  const double gap = 0.02;
  const auto g = t.sole_gaps(xz<S>(0.1, 0.1 * s / c + gap), xz<S>(0.35, 0.35 * s / c + gap));
  EXPECT_NEAR(static_cast<double>(g.heel), gap, 1e-15);
  EXPECT_NEAR(static_cast<double>(g.toe), gap, 1e-15);
  EXPECT_NEAR(static_cast<double>(g.least), gap, 1e-15);
  const auto flat = t.sole_gaps(xz<S>(0.1, 0.3 * s / c + gap), xz<S>(0.3, 0.3 * s / c + gap));
  EXPECT_NEAR(static_cast<double>(flat.heel), 0.2 * s / c + gap, 1e-15);
  EXPECT_NEAR(static_cast<double>(flat.least), gap, 1e-15);
}

TYPED_TEST(TerrainTyped, StairsUp) {
  using S = TypeParam;
  const Terrain<S> t(walk_on({stairs(0.1, 3)}));
  // Treads one riser apart, each riser half-way between two footholds; the last step (k = 2)
  // brings the feet together and climbs nothing.
  expect_footholds(t, {xz<S>(-0.5, 0), xz<S>(0, 0), xz<S>(0.5, 0.1), xz<S>(1, 0.2), xz<S>(1, 0.2)}, 1e-15);
  expect_points(t.profile(),
                {xz<S>(-2.5, 0), xz<S>(0, 0), xz<S>(0.25, 0), xz<S>(0.25, 0.1), xz<S>(0.5, 0.1), xz<S>(0.75, 0.1),
                 xz<S>(0.75, 0.2), xz<S>(1, 0.2), xz<S>(3, 0.2)},
                1e-15, "profile");
  EXPECT_NEAR(static_cast<double>(t.riser_of_step(0)), 0.1, 1e-15);
  EXPECT_NEAR(static_cast<double>(t.riser_of_step(1)), 0.1, 1e-15);
  EXPECT_EQ(t.riser_of_step(2), S(0));
  // The nosings are the risers' upper corners, and the ground's only convex corners.
  expect_points(t.edges(), {xz<S>(0.25, 0.1), xz<S>(0.75, 0.2)}, 1e-15, "edges");
  expect_points(t.corners(), {xz<S>(0.25, 0.1), xz<S>(0.75, 0.2)}, 1e-15, "corners");
  EXPECT_EQ(t.edge_step(0), 0);
  EXPECT_EQ(t.edge_step(1), 1);
  // At a riser the height is its top; either side, the tread there.
  EXPECT_NEAR(static_cast<double>(t.height(S(0.25))), 0.1, 1e-15);
  EXPECT_EQ(t.height(std::nextafter(S(0.25), S(0))), S(0));
  EXPECT_NEAR(static_cast<double>(t.height(std::nextafter(S(0.25), S(1)))), 0.1, 1e-15);
  EXPECT_NEAR(static_cast<double>(t.height(S(0.75))), 0.2, 1e-15);
  EXPECT_NEAR(static_cast<double>(t.height(S(7))), 0.2, 1e-15);
  // A sole over the first nosing, rising from (0.1, 0.11) to (0.4, 0.14): 2.5 cm above the
  // nosing at z = 0.125, less than at either end (heel 11 cm over the lower tread, toe 4 cm).
  const auto over = t.sole_gaps(xz<S>(0.1, 0.11), xz<S>(0.4, 0.14));
  EXPECT_NEAR(static_cast<double>(over.heel), 0.11, 1e-15);
  EXPECT_NEAR(static_cast<double>(over.toe), 0.04, 1e-15);
  EXPECT_NEAR(static_cast<double>(over.least), 0.025, 1e-15);
  // Both ends above the treads, but the sole line (z = 0.085 at x = 0.25) cuts the nosing.
  const auto into = t.sole_gaps(xz<S>(0.1, 0.04), xz<S>(0.4, 0.13));
  EXPECT_NEAR(static_cast<double>(into.heel), 0.04, 1e-15);
  EXPECT_NEAR(static_cast<double>(into.toe), 0.03, 1e-15);
  EXPECT_NEAR(static_cast<double>(into.least), -0.015, 1e-15);
  EXPECT_NEAR(static_cast<double>(t.clearance(xz<S>(0.1, 0.04), xz<S>(0.4, 0.13))), -0.015, 1e-15);
  // A heel right above the riser is measured from its top.
  EXPECT_NEAR(static_cast<double>(t.sole_gaps(xz<S>(0.25, 0.12), xz<S>(0.45, 0.12)).heel), 0.02, 1e-15);
}

TYPED_TEST(TerrainTyped, StairsDown) {
  using S = TypeParam;
  const Terrain<S> t(walk_on({stairs(-0.1, 3)}));
  expect_footholds(t, {xz<S>(-0.5, 0), xz<S>(0, 0), xz<S>(0.5, -0.1), xz<S>(1, -0.2), xz<S>(1, -0.2)}, 1e-15);
  EXPECT_NEAR(static_cast<double>(t.riser_of_step(0)), -0.1, 1e-15);
  // Going down, a nosing is the corner before the drop.
  expect_points(t.edges(), {xz<S>(0.25, 0), xz<S>(0.75, -0.1)}, 1e-15, "edges");
  expect_points(t.corners(), {xz<S>(0.25, 0), xz<S>(0.75, -0.1)}, 1e-15, "corners");
  EXPECT_EQ(t.height(S(0.25)), S(0));
  EXPECT_NEAR(static_cast<double>(t.height(std::nextafter(S(0.25), S(1)))), -0.1, 1e-15);
  // A level sole 1 cm above the upper tread overhangs the drop: its toe is 11 cm up.
  const auto g = t.sole_gaps(xz<S>(0.1, 0.01), xz<S>(0.35, 0.01));
  EXPECT_NEAR(static_cast<double>(g.toe), 0.11, 1e-15);
  EXPECT_NEAR(static_cast<double>(g.least), 0.01, 1e-15);
}

TYPED_TEST(TerrainTyped, CrestAndValley) {
  using S = TypeParam;
  const biped7::GaitParams up = walk_on({slope(10, 2), level(2)});
  const Terrain<S> crest(up);
  const S l = S(up.terrain[0].angle());
  const double c = static_cast<double>(std::cos(l)), s = static_cast<double>(std::sin(l));
  // Steps 0 and 1 on the slope place f_2 and f_3 on it; step 2 (level) walks D_s/2 up the slope
  // from f_3 to the crest, then D_s/2 level.
  const Vector2<S> top = xz<S>(1.25 * c, 1.25 * s);
  expect_footholds(crest,
                   {xz<S>(-0.5 * c, -0.5 * s), xz<S>(0, 0), xz<S>(0.5 * c, 0.5 * s), xz<S>(c, s),
                    xz<S>(1.25 * c + 0.25, 1.25 * s), xz<S>(1.25 * c + 0.25, 1.25 * s)},
                   1e-15);
  EXPECT_EQ(crest.segment_of_step(1), 0);
  EXPECT_EQ(crest.segment_of_step(2), 1);
  EXPECT_EQ(crest.foothold(3).angle, l);
  EXPECT_EQ(crest.foothold(3).segment, 0);
  EXPECT_EQ(crest.foothold(4).angle, S(0));
  EXPECT_EQ(crest.foothold(4).segment, 1);
  // The crest is a convex corner, but no stair nosing.
  expect_points(crest.corners(), {top}, 1e-15, "corners");
  EXPECT_TRUE(crest.edges().empty());
  EXPECT_NEAR(static_cast<double>(crest.height(S(1.25 * c - 0.1))), (1.25 * c - 0.1) * s / c, 1e-15);
  EXPECT_NEAR(static_cast<double>(crest.height(S(1.25 * c + 0.1))), 1.25 * s, 1e-15);
  // A level sole on the top with its heel out past the crest: it rests on the crest and the
  // level, its heel hangs tan λ · 0.1 m above the slope.
  const auto g = crest.sole_gaps(xz<S>(1.25 * c - 0.1, 1.25 * s), xz<S>(1.25 * c + 0.1, 1.25 * s));
  EXPECT_NEAR(static_cast<double>(g.heel), 0.1 * s / c, 1e-15);
  EXPECT_NEAR(static_cast<double>(g.toe), 0, 1e-15);
  EXPECT_NEAR(static_cast<double>(g.least), 0, 1e-15);
  // Down a slope onto level ground: the kink is concave, no corner.
  const Terrain<S> valley(walk_on({slope(-6, 2), level(2)}));
  EXPECT_TRUE(valley.corners().empty());
}

// normal(): up on a tread (also at a riser's x: the tread at its top), (−sin λ, cos λ) on a
// slope and beyond its ends; on the slope's crest the edge whose height is height(x). And
// height_and_normal() returns height() and normal() exactly, at every vertex and either side.
TYPED_TEST(TerrainTyped, NormalIsTheEdgeUnderThePoint) {
  using S = TypeParam;
  const auto expect_normal = [](const Terrain<S>& t, double x, double nx, double nz) {
    const Vector2<S> n = t.normal(S(x));
    EXPECT_NEAR(static_cast<double>(n.x()), nx, 1e-15) << x;
    EXPECT_NEAR(static_cast<double>(n.y()), nz, 1e-15) << x;
  };
  const Terrain<S> up(walk_on({stairs(0.1, 3)}));
  for (double x : {-3.0, 0.1, 0.25, 0.3, 0.75, 5.0}) expect_normal(up, x, 0, 1);
  const Terrain<S> down(walk_on({stairs(-0.1, 3)}));
  for (double x : {0.1, 0.25, 0.3, 0.75}) expect_normal(down, x, 0, 1);
  const biped7::GaitParams hill = walk_on({slope(10, 2), level(2)});
  const Terrain<S> crest(hill);
  const double l = static_cast<double>(S(hill.terrain[0].angle()));
  const double c = std::cos(l), s = std::sin(l);
  for (double x : {-4.0, 0.2, 1.25 * c - 0.01}) expect_normal(crest, x, -s, c);
  for (double x : {1.25 * c + 0.01, 6.0}) expect_normal(crest, x, 0, 1);
  for (const Terrain<S>* t : {&up, &down, &crest})
    for (const Vector2<S>& v : t->profile())
      for (const S x : {std::nextafter(v.x(), S(-10)), v.x(), std::nextafter(v.x(), S(10))}) {
        S height(-1);
        Vector2<S> normal(S(0), S(0));
        t->height_and_normal(x, height, normal);
        EXPECT_EQ(height, t->height(x)) << static_cast<double>(x);
        EXPECT_EQ(normal, t->normal(x)) << static_cast<double>(x);
      }
}

TEST(Terrain, SegmentsAreNumberedInTheTerrainList) {
  // Step k belongs to the segment that holds it; foothold f_(k+2) is placed by step k, on its
  // segment; a riser belongs to the stairs step that climbs it, the last step climbs none.
  const Terrain<double> t(walk_on({level(2), slope(8, 2), stairs(0.1, 2)}));
  ASSERT_EQ(t.step_count(), 6);
  const std::vector<int> step_segment{0, 0, 1, 1, 2, 2};
  const std::vector<int> foothold_segment{0, 0, 0, 0, 1, 1, 2, 2};
  const std::vector<double> riser{0, 0, 0, 0, 0.1, 0};
  for (int k = 0; k < 6; ++k) {
    EXPECT_EQ(t.segment_of_step(k), step_segment[static_cast<std::size_t>(k)]) << k;
    EXPECT_EQ(t.riser_of_step(k), riser[static_cast<std::size_t>(k)]) << k;
  }
  for (int j = 0; j < 8; ++j) EXPECT_EQ(t.foothold(j).segment, foothold_segment[static_cast<std::size_t>(j)]) << j;
  ASSERT_EQ(t.edges().size(), 1u);
  EXPECT_EQ(t.edge_step(0), 4);
  // A segment without steps holds none (validate() refuses one; Terrain skips it).
  const Terrain<double> skipped(walk_on({level(0), level(2)}));
  EXPECT_EQ(skipped.step_count(), 2);
  EXPECT_EQ(skipped.segment_of_step(0), 1);
  EXPECT_EQ(skipped.foothold(0).segment, 1);
}

TEST(Terrain, RefusesATerrainWithoutSteps) {
  for (const std::vector<biped7::TerrainSegment>& segments :
       {std::vector<biped7::TerrainSegment>{}, std::vector<biped7::TerrainSegment>{level(0), stairs(0.1, 0)}}) {
    try {
      const Terrain<double> t(walk_on(segments));
      ADD_FAILURE() << "built a terrain of " << t.step_count() << " steps from " << segments.size() << " segments";
    } catch (const biped7::Error& e) {
      EXPECT_EQ(e.parameter(), "terrain");
      EXPECT_EQ(e.value(), "[]");
      EXPECT_EQ(e.kind(), biped7::ErrorKind::invalid_input);
      EXPECT_STREQ(e.what(), "terrain must hold at least one step");
    }
  }
}

}  // namespace
