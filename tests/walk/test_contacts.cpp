// Tests of contacts.hpp on samples built by hand: heel and toe points and their gaps above the
// ground chosen here, the contacts, the polygon, its line tangent and each foot's interval along
// it worked out from that geometry. A flat foot on level ground, a foot on its toe, a heel down
// alone, single support ignoring a swing foot that touches, the tolerance either side (and
// below the ground), a lifted heel within the tolerance, nothing touching, a flat foot on a
// slope and double support across a stair riser.
#include "biped7/walk/contacts.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

#include <gtest/gtest.h>

namespace biped7 {
namespace {

/// A hand-built sample: the plan's phase and support, each foot's planned contact, its heel and
/// toe and their gaps.
struct Scene {
  GaitSample<double> plan;
  RobotKinematics<double> kinematics;
  SolesGaps<double> gaps{};
  std::array<FootReaction<double>, 2> feet{};
  SupportPolygon<double> polygon;
  Vector2d tangent{Vector2d::Zero()};

  Scene(Phase phase, Side support) {
    plan.phase = phase;
    plan.support = support;
    for (Side side : {Side::left, Side::right}) foot(side, FootContact::free, Vector2d(9, 9), Vector2d(9.2, 9), 1, 1);
  }
  void foot(Side side, FootContact contact, const Vector2d& heel, const Vector2d& toe, double heel_gap,
            double toe_gap) {
    const auto s = static_cast<std::size_t>(side);
    plan.foot(side).contact = contact;
    kinematics.heel[s] = heel;
    kinematics.toe[s] = toe;
    gaps[s].heel = heel_gap;
    gaps[s].toe = toe_gap;
    gaps[s].least = std::min(heel_gap, toe_gap);
  }
  bool find() { return find_contacts(plan, kinematics, gaps, feet, polygon, tangent); }
  const FootReaction<double>& reaction(Side side) const { return feet[static_cast<std::size_t>(side)]; }
};

void expect_point(const Vector2d& actual, const Vector2d& expected, const char* what) {
  EXPECT_NEAR(actual.x(), expected.x(), 1e-15) << what;
  EXPECT_NEAR(actual.y(), expected.y(), 1e-15) << what;
}

void expect_no_contact(const FootReaction<double>& f) {
  EXPECT_FALSE(f.in_contact);
  EXPECT_FALSE(f.heel_down);
  EXPECT_FALSE(f.toe_down);
}

TEST(FindContacts, AFlatFootOnLevelGroundTouchesAtHeelAndToeAndSpansThePolygon) {
  Scene scene(Phase::single_support, Side::right);
  scene.foot(Side::right, FootContact::flat, Vector2d(0.4, 0), Vector2d(0.63, 0), 0, 0);
  // The contacts reset whatever the feet held: a stale force goes.
  scene.feet[0].force = scene.feet[1].force = Vector2d(5, 800);
  scene.feet[0].in_contact = true;
  ASSERT_TRUE(scene.find());
  const FootReaction<double>& r = scene.reaction(Side::right);
  EXPECT_TRUE(r.in_contact);
  EXPECT_TRUE(r.heel_down);
  EXPECT_TRUE(r.toe_down);
  EXPECT_EQ(r.force, Vector2d::Zero());
  expect_no_contact(scene.reaction(Side::left));
  EXPECT_EQ(scene.reaction(Side::left).force, Vector2d::Zero());
  expect_point(scene.polygon.rear, Vector2d(0.4, 0), "rear");
  expect_point(scene.polygon.front, Vector2d(0.63, 0), "front");
  expect_point(scene.tangent, Vector2d(1, 0), "tangent");
  EXPECT_NEAR(r.rear, 0, 1e-15);
  EXPECT_NEAR(r.front, 0.23, 1e-15);
}

TEST(FindContacts, AFootOnItsToeTouchesThereAlone) {
  Scene scene(Phase::single_support, Side::left);
  // The heel 3 cm up, the foot turning about its toe at (0.2, 0).
  scene.foot(Side::left, FootContact::toe, Vector2d(-0.027, 0.03), Vector2d(0.2, 0), 0.03, 0);
  ASSERT_TRUE(scene.find());
  const FootReaction<double>& l = scene.reaction(Side::left);
  EXPECT_TRUE(l.in_contact);
  EXPECT_FALSE(l.heel_down);
  EXPECT_TRUE(l.toe_down);
  // A polygon of one point, its line the forward horizontal.
  expect_point(scene.polygon.rear, Vector2d(0.2, 0), "rear");
  expect_point(scene.polygon.front, Vector2d(0.2, 0), "front");
  expect_point(scene.tangent, Vector2d(1, 0), "tangent");
  EXPECT_EQ(l.rear, 0.0);
  EXPECT_EQ(l.front, 0.0);
}

TEST(FindContacts, SingleSupportIgnoresTheSwingFootEvenWhereItTouches) {
  // At lift-off the rear toe still touches; only the stance foot bears load.
  const auto feet = [](Scene& scene) {
    scene.foot(Side::left, FootContact::toe, Vector2d(-0.1, 0.02), Vector2d(0.13, 0), 0.02, 0);
    scene.foot(Side::right, FootContact::flat, Vector2d(0.4, 0), Vector2d(0.63, 0), 0, 0);
  };
  Scene single(Phase::single_support, Side::right);
  feet(single);
  ASSERT_TRUE(single.find());
  expect_no_contact(single.reaction(Side::left));
  EXPECT_TRUE(single.reaction(Side::right).in_contact);
  expect_point(single.polygon.rear, Vector2d(0.4, 0), "rear");
  expect_point(single.polygon.front, Vector2d(0.63, 0), "front");
  // The same feet in double support: the rear toe is in, the polygon runs from it.
  Scene both(Phase::double_support, Side::right);
  feet(both);
  ASSERT_TRUE(both.find());
  EXPECT_TRUE(both.reaction(Side::left).toe_down);
  EXPECT_FALSE(both.reaction(Side::left).heel_down);
  expect_point(both.polygon.rear, Vector2d(0.13, 0), "rear");
  expect_point(both.polygon.front, Vector2d(0.63, 0), "front");
}

TEST(FindContacts, AFootInTheAirIsNotInContactWhateverItsGaps) {
  Scene scene(Phase::double_support, Side::right);
  scene.foot(Side::left, FootContact::free, Vector2d(-0.1, 0), Vector2d(0.13, 0), 0, 0);
  scene.foot(Side::right, FootContact::flat, Vector2d(0.4, 0), Vector2d(0.63, 0), 0, 0);
  ASSERT_TRUE(scene.find());
  expect_no_contact(scene.reaction(Side::left));
  expect_point(scene.polygon.rear, Vector2d(0.4, 0), "rear");
}

TEST(FindContacts, ContactToleranceCountsEitherSideOfTheGround) {
  // Heel just below the ground, toe just above it, both within contact_tolerance: flat.
  Scene within(Phase::single_support, Side::right);
  within.foot(Side::right, FootContact::flat, Vector2d(0.4, 0), Vector2d(0.63, 0), -0.9 * contact_tolerance,
              0.9 * contact_tolerance);
  ASSERT_TRUE(within.find());
  EXPECT_TRUE(within.reaction(Side::right).heel_down);
  EXPECT_TRUE(within.reaction(Side::right).toe_down);
  // Beyond it on one side: that point is off the ground.
  Scene beyond(Phase::single_support, Side::right);
  beyond.foot(Side::right, FootContact::flat, Vector2d(0.4, 0), Vector2d(0.63, 0), 0, 1.1 * contact_tolerance);
  ASSERT_TRUE(beyond.find());
  EXPECT_TRUE(beyond.reaction(Side::right).heel_down);
  EXPECT_FALSE(beyond.reaction(Side::right).toe_down);
  EXPECT_EQ(beyond.reaction(Side::right).rear, 0.0);
  EXPECT_EQ(beyond.reaction(Side::right).front, 0.0);  // a heel alone: its one point
}

TEST(FindContacts, AHeelThatHasBegunToLiftIsNoContactHoweverSmallItsHeight) {
  // Just after the rear foot starts to turn about its toe its heel is still within
  // contact_tolerance of the ground (θ_a starts with zero rate and acceleration): the plan says
  // it has lifted, so the polygon starts at the toe.
  Scene scene(Phase::double_support, Side::right);
  scene.foot(Side::left, FootContact::toe, Vector2d(-0.1, 1e-12), Vector2d(0.13, 0), 1e-12, 0);
  scene.foot(Side::right, FootContact::heel, Vector2d(0.4, 0), Vector2d(0.63, 1e-12), 0, 1e-12);
  ASSERT_TRUE(scene.find());
  EXPECT_FALSE(scene.reaction(Side::left).heel_down);
  EXPECT_TRUE(scene.reaction(Side::left).toe_down);
  EXPECT_TRUE(scene.reaction(Side::right).heel_down);
  EXPECT_FALSE(scene.reaction(Side::right).toe_down);  // not yet down, as close as it is
  expect_point(scene.polygon.rear, Vector2d(0.13, 0), "rear");
  expect_point(scene.polygon.front, Vector2d(0.4, 0), "front");
  // The same geometry planned flat: both points count.
  Scene flat(Phase::double_support, Side::right);
  flat.foot(Side::left, FootContact::flat, Vector2d(-0.1, 1e-12), Vector2d(0.13, 0), 1e-12, 0);
  flat.foot(Side::right, FootContact::flat, Vector2d(0.4, 0), Vector2d(0.63, 1e-12), 0, 1e-12);
  ASSERT_TRUE(flat.find());
  expect_point(flat.polygon.rear, Vector2d(-0.1, 1e-12), "rear");
  expect_point(flat.polygon.front, Vector2d(0.63, 1e-12), "front");
}

TEST(FindContacts, NothingTouchingReturnsFalse) {
  Scene lifted(Phase::single_support, Side::left);
  lifted.foot(Side::left, FootContact::flat, Vector2d(0, 0.001), Vector2d(0.23, 0.001), 0.001, 0.001);
  lifted.foot(Side::right, FootContact::flat, Vector2d(0.5, 0), Vector2d(0.73, 0), 0, 0);  // swing: ignored
  EXPECT_FALSE(lifted.find());
  expect_no_contact(lifted.reaction(Side::left));
  expect_no_contact(lifted.reaction(Side::right));
  Scene air(Phase::double_support, Side::left);  // both feet flagged in the air
  EXPECT_FALSE(air.find());
}

TEST(FindContacts, OnASlopeThePolygonLineRunsAlongTheSole) {
  const double lambda = 10 * M_PI / 180, length = 0.23;
  const Vector2d heel(0.3, 0.3 * std::tan(lambda));
  const Vector2d along(std::cos(lambda), std::sin(lambda));
  Scene scene(Phase::single_support, Side::left);
  scene.foot(Side::left, FootContact::flat, heel, heel + length * along, 0, 0);
  ASSERT_TRUE(scene.find());
  expect_point(scene.tangent, along, "tangent");
  EXPECT_NEAR(scene.tangent.norm(), 1, 1e-15);
  expect_point(scene.polygon.rear, heel, "rear");
  EXPECT_NEAR(scene.reaction(Side::left).rear, 0, 1e-15);
  EXPECT_NEAR(scene.reaction(Side::left).front, length, 1e-15);
}

TEST(FindContacts, InDoubleSupportEachFootHasItsIntervalAlongTheLine) {
  // Level ground: the rear foot flat from -0.1 to 0.13, the front foot on its heel at 0.4.
  Scene level(Phase::double_support, Side::right);
  level.foot(Side::left, FootContact::flat, Vector2d(-0.1, 0), Vector2d(0.13, 0), 0, 0);
  level.foot(Side::right, FootContact::heel, Vector2d(0.4, 0), Vector2d(0.62, 0.04), 0, 0.04);
  ASSERT_TRUE(level.find());
  expect_point(level.polygon.rear, Vector2d(-0.1, 0), "rear");
  expect_point(level.polygon.front, Vector2d(0.4, 0), "front");
  EXPECT_NEAR(level.reaction(Side::left).rear, 0, 1e-15);
  EXPECT_NEAR(level.reaction(Side::left).front, 0.23, 1e-15);
  EXPECT_NEAR(level.reaction(Side::right).rear, 0.5, 1e-15);
  EXPECT_NEAR(level.reaction(Side::right).front, 0.5, 1e-15);

  // Up a 0.1 m riser: the rear foot on its toe on the lower tread, the front foot flat on the
  // upper one. The line runs from the rear toe to the front toe, through the front heel too.
  Scene stairs(Phase::double_support, Side::right);
  stairs.foot(Side::left, FootContact::toe, Vector2d(0.05, 0.05), Vector2d(0.2, 0), 0.05, 0);
  stairs.foot(Side::right, FootContact::flat, Vector2d(0.6, 0.1), Vector2d(0.83, 0.1), 0, 0);
  ASSERT_TRUE(stairs.find());
  const Vector2d d = Vector2d(0.83, 0.1) - Vector2d(0.2, 0);
  expect_point(stairs.polygon.rear, Vector2d(0.2, 0), "rear");
  expect_point(stairs.polygon.front, Vector2d(0.83, 0.1), "front");
  expect_point(stairs.tangent, d / d.norm(), "tangent");
  EXPECT_NEAR(stairs.reaction(Side::left).rear, 0, 1e-15);
  EXPECT_NEAR(stairs.reaction(Side::left).front, 0, 1e-15);
  // The front heel projected on that line: (0.4, 0.1) · d / |d|.
  EXPECT_NEAR(stairs.reaction(Side::right).rear, (0.4 * d.x() + 0.1 * d.y()) / d.norm(), 1e-15);
  EXPECT_NEAR(stairs.reaction(Side::right).front, d.norm(), 1e-15);
}

}  // namespace
}  // namespace biped7
