// The parameter vectors of the generated dynamics (dynamics_parameters.hpp): every entry of the
// standard vectors p named after the Model field it copies, on a model whose values are all
// distinct (a swap cannot hide); the base parameters θ against the lumped link parameters of the
// file comment written out link by link; and, the physical witness, Y θ = H q̈_r + C(q, q̇) q̇_r + G
// against the recursive Newton–Euler algorithms of witness/rnea.hpp, for robots whose masses,
// centres of mass and inertias are drawn at random while their geometry stays (the regressor
// sees the geometry only, so θ must carry every inertial value).
#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "biped7/dynamics/dynamics.hpp"
#include "biped7/dynamics/dynamics_parameters.hpp"
#include "biped7/io/urdf_loader.hpp"
#include "biped7/model/gait_params.hpp"
#include "support/motion_fixtures.hpp"
#include "support/random_vector.hpp"
#include "support/reference_forces.hpp"
#include "witness/rnea.hpp"

namespace biped7 {
namespace {

namespace fb = generated::floating_base;
namespace sc = generated::stance_chain;
using testing::asymmetric_model;
using testing::random_vector;
using testing::table1_model;
using testing::witness_reference_forces;

template <class A, class B>
double rel(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b) {
  return (a - b).norm() / std::max(1.0, b.norm());
}

// Every length, point, mass, centre of mass and inertia of `model` moved by its own small
// amount, so that no two entries of p are equal (the layout checks below catch any swap).
Model with_distinct_values(Model m) {
  double k = 0;
  const auto bump = [&k](double& v) { v += 1e-3 * ++k; };
  const auto bump2 = [&](Vector2d& v) { bump(v.x()); bump(v.y()); };
  const auto bump_link = [&](LinkInertia& li) { bump(li.mass); bump2(li.com); bump(li.inertia); };
  bump_link(m.torso);
  for (Leg& leg : m.legs) {
    for (Vector2d* v : {&leg.hip_origin, &leg.knee_origin, &leg.ankle_origin, &leg.heel, &leg.toe, &leg.sole}) bump2(*v);
    for (LinkInertia* li : {&leg.thigh, &leg.shank, &leg.foot}) bump_link(*li);
  }
  return m;
}

// The same geometry with every link's mass, centre of mass and pitch inertia drawn at random.
Model with_random_inertia(Model m, std::mt19937& rng) {
  std::uniform_real_distribution<double> scale(0.5, 1.5), shift(-0.05, 0.05), iscale(0.5, 2.0);
  const auto draw = [&](LinkInertia& li) {
    li.mass *= scale(rng);
    li.com += Vector2d(shift(rng), shift(rng));
    li.inertia *= iscale(rng);
  };
  draw(m.torso);
  for (Leg& leg : m.legs)
    for (LinkInertia* li : {&leg.thigh, &leg.shank, &leg.foot}) draw(*li);
  return m;
}

using Entries = std::vector<std::pair<int, double>>;

// The 24 entries of one leg, by the names of the generated enum (ns::prefix_...).
#define BIPED7_LEG_ENTRIES(ns, prefix, leg)                                                          \
  {ns::prefix##_hip_origin_x, (leg).hip_origin.x()}, {ns::prefix##_hip_origin_z, (leg).hip_origin.y()},     \
  {ns::prefix##_knee_origin_x, (leg).knee_origin.x()}, {ns::prefix##_knee_origin_z, (leg).knee_origin.y()}, \
  {ns::prefix##_ankle_origin_x, (leg).ankle_origin.x()},                                                  \
  {ns::prefix##_ankle_origin_z, (leg).ankle_origin.y()},                                                  \
  {ns::prefix##_thigh_mass, (leg).thigh.mass}, {ns::prefix##_thigh_com_x, (leg).thigh.com.x()},           \
  {ns::prefix##_thigh_com_z, (leg).thigh.com.y()}, {ns::prefix##_thigh_inertia, (leg).thigh.inertia},     \
  {ns::prefix##_shank_mass, (leg).shank.mass}, {ns::prefix##_shank_com_x, (leg).shank.com.x()},           \
  {ns::prefix##_shank_com_z, (leg).shank.com.y()}, {ns::prefix##_shank_inertia, (leg).shank.inertia},     \
  {ns::prefix##_foot_mass, (leg).foot.mass}, {ns::prefix##_foot_com_x, (leg).foot.com.x()},               \
  {ns::prefix##_foot_com_z, (leg).foot.com.y()}, {ns::prefix##_foot_inertia, (leg).foot.inertia},         \
  {ns::prefix##_heel_x, (leg).heel.x()}, {ns::prefix##_heel_z, (leg).heel.y()},                           \
  {ns::prefix##_toe_x, (leg).toe.x()}, {ns::prefix##_toe_z, (leg).toe.y()},                               \
  {ns::prefix##_sole_x, (leg).sole.x()}, {ns::prefix##_sole_z, (leg).sole.y()}

// Each entry of p is the named value, and the names cover the whole vector once.
template <class Vec>
void expect_entries(const Vec& p, const Entries& entries) {
  std::set<int> seen;
  for (const auto& [index, value] : entries) {
    EXPECT_TRUE(seen.insert(index).second) << "entry " << index << " named twice";
    EXPECT_EQ(p(index), value) << "entry " << index;
  }
  EXPECT_EQ(static_cast<Eigen::Index>(seen.size()), p.size());
}

TEST(DynamicsParameters, FloatingBaseVectorNamesEveryModelValue) {
  const Model m = with_distinct_values(asymmetric_model());
  const Leg &l = m.leg(Side::left), &r = m.leg(Side::right);
  const auto p = floating_base_parameter_vector(m, 3.7);
  expect_entries(p, Entries{{fb::param::torso_mass, m.torso.mass},
                            {fb::param::torso_com_x, m.torso.com.x()},
                            {fb::param::torso_com_z, m.torso.com.y()},
                            {fb::param::torso_inertia, m.torso.inertia},
                            BIPED7_LEG_ENTRIES(fb::param, left, l),
                            BIPED7_LEG_ENTRIES(fb::param, right, r),
                            {fb::param::gravity, 3.7}});
}

TEST(DynamicsParameters, StanceChainVectorPutsTheStanceLegFirstAndItsPivot) {
  const Model m = with_distinct_values(asymmetric_model());
  for (Side stance : {Side::left, Side::right})
    for (FootPoint pivot : {FootPoint::heel, FootPoint::toe, FootPoint::sole}) {
      SCOPED_TRACE(std::string(side_name(stance)) + " stance, pivot " + std::to_string(static_cast<int>(pivot)));
      const Leg &st = m.leg(stance), &sw = m.leg(other(stance));
      const Vector2d c = foot_point(st, pivot);  // the witness's own choice of point
      const auto p = stance_chain_parameter_vector(m, stance, pivot, -0.13, 1.62);
      expect_entries(p, Entries{{sc::param::torso_mass, m.torso.mass},
                                {sc::param::torso_com_x, m.torso.com.x()},
                                {sc::param::torso_com_z, m.torso.com.y()},
                                {sc::param::torso_inertia, m.torso.inertia},
                                BIPED7_LEG_ENTRIES(sc::param, stance, st),
                                BIPED7_LEG_ENTRIES(sc::param, swing, sw),
                                {sc::param::pivot_x, c.x()},
                                {sc::param::pivot_z, c.y()},
                                {sc::param::slope, -0.13},
                                {sc::param::gravity, 1.62}});
    }
}

#undef BIPED7_LEG_ENTRIES

// "GaitParams::gravity's default": both vectors take it when no gravity is given.
TEST(DynamicsParameters, DefaultGravityIsTheGaitDefault) {
  EXPECT_EQ(default_gravity, GaitParams{}.gravity);
  EXPECT_EQ(floating_base_parameter_vector(table1_model())(fb::param::gravity), GaitParams{}.gravity);
  EXPECT_EQ(stance_chain_parameter_vector(table1_model(), Side::left, FootPoint::toe, 0)(sc::param::gravity),
            GaitParams{}.gravity);
}

// The regrouping of the file comment written out per link: a link's first moment and inertia
// about its joint, plus the mass of everything below it as a point mass at its child joint.
TEST(DynamicsParameters, FloatingBaseBaseParametersAreTheLumpedLinks) {
  namespace bp = fb::base_param;
  std::mt19937 rng(31);
  for (const Model& m : {table1_model(), asymmetric_model(), with_random_inertia(asymmetric_model(), rng)}) {
    const auto theta = floating_base_base_parameters(m);
    EXPECT_NEAR(theta(bp::total_mass), m.total_mass(), 1e-12);
    // The first moment h and inertia I about the origin of a link's frame of the link alone.
    const auto h = [](const LinkInertia& li) -> Vector2d { return li.mass * li.com; };
    const auto i0 = [](const LinkInertia& li) { return li.inertia + li.mass * li.com.squaredNorm(); };
    struct LegRows { int thigh_x, shank_x, foot_x; };
    const LegRows rows[2] = {{bp::left_thigh_first_moment_x, bp::left_shank_first_moment_x, bp::left_foot_first_moment_x},
                             {bp::right_thigh_first_moment_x, bp::right_shank_first_moment_x, bp::right_foot_first_moment_x}};
    const int inertia_of[2][3] = {{bp::left_thigh_inertia, bp::left_shank_inertia, bp::left_foot_inertia},
                                  {bp::right_thigh_inertia, bp::right_shank_inertia, bp::right_foot_inertia}};
    Vector2d torso_h = h(m.torso);
    double torso_i = i0(m.torso);
    for (Side side : {Side::left, Side::right}) {
      SCOPED_TRACE(side_name(side));
      const Leg& leg = m.leg(side);
      const auto s = static_cast<std::size_t>(side);
      const double below_knee = leg.shank.mass + leg.foot.mass;
      const double leg_mass = leg.thigh.mass + below_knee;
      const Vector2d foot_h = h(leg.foot);
      const Vector2d shank_h = h(leg.shank) + leg.foot.mass * leg.ankle_origin;
      const Vector2d thigh_h = h(leg.thigh) + below_knee * leg.knee_origin;
      EXPECT_NEAR(theta(rows[s].foot_x), foot_h.x(), 1e-12);
      EXPECT_NEAR(theta(rows[s].foot_x + 1), foot_h.y(), 1e-12);
      EXPECT_NEAR(theta(rows[s].shank_x), shank_h.x(), 1e-12);
      EXPECT_NEAR(theta(rows[s].shank_x + 1), shank_h.y(), 1e-12);
      EXPECT_NEAR(theta(rows[s].thigh_x), thigh_h.x(), 1e-12);
      EXPECT_NEAR(theta(rows[s].thigh_x + 1), thigh_h.y(), 1e-12);
      EXPECT_NEAR(theta(inertia_of[s][2]), i0(leg.foot), 1e-12);
      EXPECT_NEAR(theta(inertia_of[s][1]), i0(leg.shank) + leg.foot.mass * leg.ankle_origin.squaredNorm(), 1e-12);
      EXPECT_NEAR(theta(inertia_of[s][0]), i0(leg.thigh) + below_knee * leg.knee_origin.squaredNorm(), 1e-12);
      torso_h += leg_mass * leg.hip_origin;
      torso_i += leg_mass * leg.hip_origin.squaredNorm();
    }
    EXPECT_NEAR(theta(bp::torso_first_moment_x), torso_h.x(), 1e-12);
    EXPECT_NEAR(theta(bp::torso_first_moment_z), torso_h.y(), 1e-12);
    EXPECT_NEAR(theta(bp::torso_inertia), torso_i, 1e-12);
  }
}

// Y θ against the recursive witness: with q̇_r = q̇, q̈_r = q̈ it is RNEA itself; with a reference
// velocity of its own, CRBA and polarized RNEA (support/reference_forces.hpp). Y is evaluated on
// the geometry of the unperturbed robot: its inertial entries of p must not matter.
TEST(DynamicsParameters, FloatingBaseBaseParametersReproduceTheRecursiveDynamics) {
  std::mt19937 rng(32);
  int checked = 0;
  for (const Model* geometry : {&table1_model(), &asymmetric_model()}) {
    for (int variant = 0; variant < 4; ++variant) {
      const Model m = variant == 0 ? *geometry : with_random_inertia(*geometry, rng);
      for (double gravity : {default_gravity, 3.7}) {
        const auto par = FloatingBaseParameters<double>::from_model(*geometry, gravity);
        const auto theta = floating_base_base_parameters(m);
        const PlanarTree<9> tree = make_floating_base_tree(m, gravity);
        double worst = 0;
        for (int k = 0; k < 25; ++k) {
          const auto q = random_vector<double, 9>(rng, -1.5, 1.5);
          const auto qd = random_vector<double, 9>(rng, -3, 3);
          const auto qd_r = random_vector<double, 9>(rng, -3, 3);
          const auto qdd_r = random_vector<double, 9>(rng, -10, 10);
          Eigen::Matrix<double, 9, fb::base_param_count> Y;
          regressor(par, q, qd, qd, qdd_r, Y);
          Eigen::Matrix<double, 9, 1> witness;
          rnea<double, 9>(tree, q, qd, qdd_r, witness);
          worst = std::max(worst, rel(Y * theta, witness));
          regressor(par, q, qd, qd_r, qdd_r, Y);
          worst = std::max(worst, rel(Y * theta, witness_reference_forces<9>(tree, q, qd, qd_r, qdd_r)));
          ++checked;
        }
        EXPECT_LT(worst, 1e-10) << geometry->name << " variant " << variant << " g " << gravity;
      }
    }
  }
  EXPECT_EQ(checked, 2 * 4 * 2 * 25);
}

TEST(DynamicsParameters, StanceChainBaseParametersReproduceTheRecursiveDynamics) {
  std::mt19937 rng(33);
  for (const Model* geometry : {&table1_model(), &asymmetric_model()}) {
    for (int variant = 0; variant < 3; ++variant) {
      const Model m = variant == 0 ? *geometry : with_random_inertia(*geometry, rng);
      for (Side stance : {Side::left, Side::right})
        for (FootPoint pivot : {FootPoint::heel, FootPoint::toe, FootPoint::sole})
          for (double slope : {0.0, 0.14, -0.2}) {
            const auto par = StanceChainParameters<double>::from_model(*geometry, stance, pivot, slope, 9.0);
            const auto theta = stance_chain_base_parameters(m, stance, pivot);
            const PlanarTree<7> tree = make_stance_chain_tree(m, stance, pivot, slope, 9.0);
            double worst = 0;
            for (int k = 0; k < 6; ++k) {
              const auto q = random_vector<double, 7>(rng, -1.5, 1.5);
              const auto qd = random_vector<double, 7>(rng, -3, 3);
              const auto qd_r = random_vector<double, 7>(rng, -3, 3);
              const auto qdd_r = random_vector<double, 7>(rng, -10, 10);
              Eigen::Matrix<double, 7, sc::base_param_count> Y;
              regressor(par, q, qd, qd_r, qdd_r, Y);
              worst = std::max(worst, rel(Y * theta, witness_reference_forces<7>(tree, q, qd, qd_r, qdd_r)));
            }
            EXPECT_LT(worst, 1e-10) << geometry->name << " variant " << variant << " stance "
                                    << side_name(stance) << " pivot " << static_cast<int>(pivot) << " slope " << slope;
          }
    }
  }
}

}  // namespace
}  // namespace biped7
