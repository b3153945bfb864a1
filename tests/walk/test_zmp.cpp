// The ZMP (zmp.hpp) against three independent witnesses: statics (a robot at rest has its ZMP
// under its centre of mass, along gravity), the chapter's eq. (30) written literally in the
// tilted F.C.S., and the centre of pressure of contact forces built to have a known ZMP.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "biped7/walk/zmp.hpp"
#include "support/motion_fixtures.hpp"

namespace biped7 {
namespace {

template <class Scalar>
class ZmpTest : public ::testing::Test {};
using Scalars = ::testing::Types<double, long double>;
TYPED_TEST_SUITE(ZmpTest, Scalars);

using testing::table1_model;

template <class Scalar>
LinkAccelerations<Scalar> random_links(std::mt19937& rng, double acc_scale) {
  std::uniform_real_distribution<double> pos(-0.3, 0.3), height(0.05, 1.0), acc(-1, 1);
  LinkAccelerations<Scalar> links;
  for (std::size_t i = 0; i < link_count; ++i) {
    links.com[i] = Vector2<Scalar>(Scalar(pos(rng)), Scalar(height(rng)));
    links.com_acc[i] = Vector2<Scalar>(Scalar(acc_scale * acc(rng)), Scalar(acc_scale * acc(rng)));
    links.angular_acc[i] = Scalar(5 * acc_scale * acc(rng));
  }
  return links;
}

template <class Scalar>
Vector2<Scalar> centre_of_mass(const LinkAccelerations<Scalar>& links) {
  Vector2<Scalar> c(Scalar(0), Scalar(0));
  Scalar m(0);
  for (std::size_t i = 0; i < link_count; ++i) {
    const Scalar mi(link_inertia(table1_model(), static_cast<LinkId>(i)).mass);
    c += mi * links.com[i];
    m += mi;
  }
  return c / m;
}

TYPED_TEST(ZmpTest, AtRestTheZmpIsUnderTheCentreOfMassOnAnySlope) {
  using S = TypeParam;
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const LinkAccelerations<S> links = random_links<S>(rng, 0.0);
    const double lambda = (trial % 5 - 2) * 0.1;  // −11.5° … +11.5°
    const Vector2<S> p0(S(0.05 * trial), S(0.01 * trial));
    ZmpPoint<S> zmp;
    ASSERT_TRUE(zmp_from_links(table1_model(), links, S(9.81), p0, surface_tangent(S(lambda)), zmp));
    // Statics: the ground reaction is the weight, vertical through the centre of mass.
    EXPECT_NEAR(double(zmp.point.x()), double(centre_of_mass(links).x()), 1e-12);
    EXPECT_NEAR(double(zmp.normal_force), 81.0 * 9.81 * std::cos(lambda), 1e-9);
    // and the point lies on the ground line
    const Vector2<S> d = zmp.point - p0;
    EXPECT_NEAR(double(d.x() * std::sin(lambda) - d.y() * std::cos(lambda)), 0.0, 1e-12);
  }
}

TYPED_TEST(ZmpTest, MatchesEquation30WrittenInTheTiltedFrame) {
  using S = TypeParam;
  std::mt19937 rng(11);
  const double g = 9.81;
  for (int trial = 0; trial < 200; ++trial) {
    const LinkAccelerations<S> links = random_links<S>(rng, 3.0);
    const double lambda = std::uniform_real_distribution<double>(-0.3, 0.3)(rng);
    const double c = std::cos(lambda), s = std::sin(lambda);
    // The F.C.S.: x' along the slope (cos λ, sin λ), z' along its normal (−sin λ, cos λ), origin
    // on the surface at p0.
    const double p0x = 0.1, p0z = -0.02;
    double num = 0, den = 0;
    for (std::size_t i = 0; i < link_count; ++i) {
      const LinkInertia& b = link_inertia(table1_model(), static_cast<LinkId>(i));
      const double rx = double(links.com[i].x()) - p0x, rz = double(links.com[i].y()) - p0z;
      const double x = c * rx + s * rz, z = -s * rx + c * rz;
      const double ax = c * double(links.com_acc[i].x()) + s * double(links.com_acc[i].y());
      const double az = -s * double(links.com_acc[i].x()) + c * double(links.com_acc[i].y());
      // eq. (30), as printed
      num += b.mass * (g * c + az) * x - b.mass * (g * s + ax) * z - b.inertia * double(links.angular_acc[i]);
      den += b.mass * (g * c + az);
    }
    const double x_zmp = num / den;
    ZmpPoint<S> zmp;
    ASSERT_TRUE(
        zmp_from_links(table1_model(), links, S(g), Vector2<S>(S(p0x), S(p0z)), surface_tangent(S(lambda)), zmp));
    EXPECT_NEAR(double(zmp.along), x_zmp, 1e-10);
    EXPECT_NEAR(double(zmp.normal_force), den, 1e-9);
  }
}

TYPED_TEST(ZmpTest, ContactForcesWithAKnownCentreOfPressure) {
  using S = TypeParam;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 200; ++trial) {
    const double lambda = 0.4 * (u(rng) - 0.5);
    const Vector2<S> t = surface_tangent(S(lambda)), p0(S(0.3), S(0.1));
    // Two contact points on the line and a target centre of pressure between them.
    const S s1(-0.1), s2(0.13), target(S(-0.1) + S(0.23 * u(rng)));
    const Vector2<S> points[2] = {p0 + s1 * t, p0 + s2 * t};
    const S w = (s2 - target) / (s2 - s1);
    const Vector2<S> total(S(200 * (u(rng) - 0.5)), S(800 + 100 * u(rng)));
    const Vector2<S> forces[2] = {w * total, (S(1) - w) * total};
    ZmpPoint<S> zmp;
    ASSERT_TRUE(zmp_from_contact_forces(forces, points, 2, p0, t, zmp));
    EXPECT_NEAR(double(zmp.along), double(target), 1e-12);
  }
}

TYPED_TEST(ZmpTest, BothMethodsAgreeForTheNewtonEulerGroundReaction) {
  using S = TypeParam;
  std::mt19937 rng(5);
  for (int trial = 0; trial < 100; ++trial) {
    const LinkAccelerations<S> links = random_links<S>(rng, 2.0);
    // The ground reaction by Newton–Euler for the whole robot, applied as one force at a point
    // on the ground: a second, force-based route to the same ZMP.
    Vector2<S> force(S(0), S(0));
    S moment(0);
    for (std::size_t i = 0; i < link_count; ++i) {
      const LinkInertia& b = link_inertia(table1_model(), static_cast<LinkId>(i));
      const Vector2<S> f = S(b.mass) * (links.com_acc[i] - Vector2<S>(S(0), S(-9.81)));
      force += f;
      moment += links.com[i].y() * f.x() - links.com[i].x() * f.y() + S(b.inertia) * links.angular_acc[i];
    }
    // A point on the level ground where this force has the moment computed above.
    const Vector2<S> at((-moment) / force.y(), S(0));
    ZmpPoint<S> from_links, from_forces;
    const Vector2<S> t = surface_tangent(S(0)), p0(S(0), S(0));
    ASSERT_TRUE(zmp_from_links(table1_model(), links, S(9.81), p0, t, from_links));
    ASSERT_TRUE(zmp_from_contact_forces(&force, &at, 1, p0, t, from_forces));
    EXPECT_NEAR(double(from_links.along), double(from_forces.along), 1e-10);
  }
}

TYPED_TEST(ZmpTest, NoZmpInFreeFall) {
  using S = TypeParam;
  std::mt19937 rng(1);
  LinkAccelerations<S> links = random_links<S>(rng, 0.0);
  for (auto& a : links.com_acc) a = Vector2<S>(S(0), S(-9.81));  // everything falls with g
  ZmpPoint<S> zmp;
  EXPECT_FALSE(zmp_from_links(table1_model(), links, S(9.81), Vector2<S>(S(0), S(0)), surface_tangent(S(0)), zmp));
  EXPECT_NEAR(double(zmp.normal_force), 0.0, 1e-12);
}

}  // namespace
}  // namespace biped7
