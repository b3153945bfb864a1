// Real-time proof: every per-sample API — trajectory evaluation, IK, link kinematics,
// H / C / G and the regressors, contact kinematics, inverse and forward dynamics of the floating
// base and of the stance-pivot chain, the ZMP and support-polygon functions and the walk sample
// end to end — is noexcept (checked at compile time, below) and allocates nothing: each is called
// on every sample of walks over every terrain type with Eigen's malloc guard closed
// (EIGEN_RUNTIME_NO_MALLOC: an allocation inside Eigen aborts) and a counting global operator
// new (an allocation anywhere fails the test).
#define EIGEN_RUNTIME_NO_MALLOC

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <vector>

#include <gtest/gtest.h>

#include "biped7/dynamics/dynamics.hpp"
#include "biped7/motion/ik.hpp"
#include "biped7/motion/kinematics.hpp"
#include "biped7/walk/support_polygon.hpp"
#include "biped7/motion/gait_plan.hpp"
#include "biped7/walk/walk.hpp"
#include "biped7/walk/zmp.hpp"
#include "support/motion_fixtures.hpp"

#include "support/allocation_counter.hpp"

namespace {

using namespace biped7;
using biped7::testing::table1_model;

/// Opens both guards for the lifetime of the object.
struct NoAllocation {
  NoAllocation() {
    allocations = 0;
    counting = true;
    Eigen::internal::set_is_malloc_allowed(false);
  }
  ~NoAllocation() {
    Eigen::internal::set_is_malloc_allowed(true);
    counting = false;
  }
};

// Everything that is set up once (models, plans, parameter structs), outside the guards.
struct Setup {
  const Model& model = table1_model();
  GaitParams params;
  GaitPlan<double> plan;
  WalkEvaluator<double> walk;
  FloatingBaseParameters<double> fb = FloatingBaseParameters<double>::from_model(model);
  StanceChainParameters<double> chain[3] = {
      StanceChainParameters<double>::from_model(model, Side::left, FootPoint::sole, 0.05),
      StanceChainParameters<double>::from_model(model, Side::right, FootPoint::heel),
      StanceChainParameters<double>::from_model(model, Side::left, FootPoint::toe, -0.1)};
  std::vector<double> times;
  explicit Setup(GaitParams p) : params(p), plan(model, params), walk(model, params) {
    for (double t : plan.sample_times()) times.push_back(t);
  }
};

// Every per-sample call, once per sample; returns a sum of results so that nothing is optimized
// away.
double per_sample_calls(const Setup& s, double t) {
  double sink = 0;
  // trajectory, IK (both legs and one leg), link kinematics (both overloads)
  GaitSample<double> g;
  s.plan.evaluate(t, g);
  JointMotion<double> j;
  if (solve_ik(s.model, g, j) != IkStatus::ok) return std::nan("");
  Vector2<double> hp, hv, ha;
  hip_joint_motion(s.model.leg(Side::left), g.base, hp, hv, ha);
  const LegIk<double> leg = solve_leg_position(s.model.leg(Side::left), Side::left, t, hp,
                                               g.foot(Side::left).ankle);
  RobotKinematics<double> k, k2;
  forward_kinematics(s.model, g.base, j.q, j.qd, j.qdd, k);
  forward_kinematics(s.model, g, j, k2);
  sink += leg.thigh_pitch + k.com_acceleration.x() + k2.com.y();
  sink += to_surface_frame(k.com, k.sole[0], 0.1).x();

  // floating-base dynamics
  Vector9<double> q, qd, qdd;
  q << g.base.position.x(), g.base.position.y(), g.base.pitch, j.q;
  qd << g.base.velocity.x(), g.base.velocity.y(), g.base.pitch_d, j.qd;
  qdd << g.base.acceleration.x(), g.base.acceleration.y(), g.base.pitch_dd, j.qdd;
  DynamicsTerms<double> terms;
  FootKinematics<double> feet[2];
  Matrix9<double> H, C;
  Vector9<double> cqd, G, f;
  mass_matrix(s.fb, q, H);
  coriolis_matrix(s.fb, q, qd, C);
  coriolis_times_velocity(s.fb, q, qd, cqd);
  gravity_vector(s.fb, q, G);
  dynamics_terms(s.fb, q, qd, terms);
  dynamics_terms_and_feet(s.fb, q, qd, terms, feet);
  generalized_forces(s.fb, q, qd, qdd, f);
  generalized_forces_and_feet(s.fb, q, qd, qdd, f, feet);
  Eigen::Matrix<double, 9, generated::floating_base::base_param_count> Y;
  regressor(s.fb, q, qd, qd, qdd, Y);
  FootKinematics<double> fk;
  foot_kinematics(s.fb, Side::right, q, qd, fk);
  ContactConstraints<double> cc;
  contact_constraints(s.fb, ContactState{FootContact::flat, FootContact::toe}, q, qd, cc);
  Vector6<double> tau;
  Eigen::Matrix<double, 3, 1> wrench;
  inverse_dynamics_single_support(s.fb, g.support, q, qd, qdd, tau, wrench);
  sink += H(2, 2) + C(3, 4) + cqd(2) + G(1) + f(5) + Y(2, 3) + fk.position(0) + cc.jacobian(0, 0) +
          tau(1) + wrench(1);
  for (const ContactState cs : {ContactState{FootContact::free, FootContact::free},
                                ContactState{FootContact::flat, FootContact::free},
                                ContactState{FootContact::heel, FootContact::toe},
                                ContactState{FootContact::flat, FootContact::flat}}) {
    ForwardDynamicsResult<double> r;
    if (forward_dynamics(s.fb, cs, q, qd, tau, r) != DynamicsStatus::ok) return std::nan("");
    sink += r.qdd(3);
  }

  // stance-pivot chain
  for (const StanceChainParameters<double>& ch : s.chain) {
    const Vector7<double> qc = chain_coordinates(ch.stance, 0.01, j.q);
    const Vector7<double> vc = chain_coordinates(ch.stance, 0.0, j.qd);
    const Vector7<double> ac = chain_coordinates(ch.stance, 0.0, j.qdd);
    Matrix7<double> Hc, Cc;
    Vector7<double> cc7, gc, tc, ddc;
    mass_matrix(ch, qc, Hc);
    coriolis_matrix(ch, qc, vc, Cc);
    coriolis_times_velocity(ch, qc, vc, cc7);
    gravity_vector(ch, qc, gc);
    Eigen::Matrix<double, 7, generated::stance_chain::base_param_count> Yc;
    regressor(ch, qc, vc, vc, ac, Yc);
    inverse_dynamics(ch, qc, vc, ac, tc);
    if (forward_dynamics(ch, qc, vc, tc, ddc) != DynamicsStatus::ok) return std::nan("");
    const Vector6<double> tj = chain_to_joints<double>(ch.stance, tc);
    sink += Hc(1, 1) + Cc(0, 1) + cc7(2) + gc(3) + Yc(1, 2) + ddc(4) + tj(0);
  }

  // ZMP two ways and the support polygon
  LinkAccelerations<double> links;
  for (std::size_t i = 0; i < link_count; ++i) {
    links.com[i] = k.links[i].com;
    links.com_acc[i] = k.links[i].com_acceleration;
    links.angular_acc[i] = k.links[i].alpha;
  }
  const Vector2<double> tangent(1.0, 0.0);
  const Vector2<double> points[4] = {k.heel[0], k.toe[0], k.heel[1], k.toe[1]};
  const SupportPolygon<double> polygon = hull_along(points, 4, tangent);
  ZmpPoint<double> z1, z2, z3;
  if (zmp_from_links(s.model, links, 9.81, polygon.rear, tangent, z1))
    sink += stability_margin(polygon, z1.point) + along_polygon(polygon, z1.point);
  const Vector2<double> forces[2] = {Vector2<double>(1.0, 400.0), Vector2<double>(-2.0, 395.0)};
  const Vector2<double> cops[2] = {k.sole[0], k.sole[1]};
  if (zmp_from_contact_forces(forces, cops, 2, polygon.rear, tangent, z2)) sink += z2.point.x();
  if (zero_moment_point_on_line(forces[0], 3.0, polygon.rear, tangent, z3)) sink += z3.point.x();

  // the walk sample end to end
  WalkSample<double> w;
  if (s.walk.evaluate(t, w).failed()) return std::nan("");
  sink += w.tau(2) + w.margin;
  return sink;
}

// Compile-time proof that the per-sample API is noexcept (the same calls as above).
[[maybe_unused]] void noexcept_checks(const Setup& s, double t) {
  GaitSample<double> g;
  JointMotion<double> j;
  RobotKinematics<double> k;
  Vector2<double> p;
  Vector9<double> q = Vector9<double>::Zero(), f;
  DynamicsTerms<double> terms;
  FootKinematics<double> feet[2];
  Matrix9<double> H;
  Vector6<double> tau;
  Eigen::Matrix<double, 3, 1> wrench;
  ForwardDynamicsResult<double> r;
  ContactConstraints<double> cc;
  Vector7<double> q7 = Vector7<double>::Zero(), t7;
  Matrix7<double> H7;
  LinkAccelerations<double> links;
  SupportPolygon<double> polygon;
  ZmpPoint<double> z;
  WalkSample<double> w;
  const Vector2<double> pts[1] = {p};
  static_assert(noexcept(s.plan.evaluate(t, g)));
  static_assert(noexcept(solve_ik(s.model, g, j)));
  static_assert(noexcept(solve_leg_position(s.model.leg(Side::left), Side::left, t, p, p)));
  static_assert(noexcept(hip_joint_motion(s.model.leg(Side::left), g.base, p, p, p)));
  static_assert(noexcept(forward_kinematics(s.model, g.base, j.q, j.qd, j.qdd, k)));
  static_assert(noexcept(forward_kinematics(s.model, g, j, k)));
  static_assert(noexcept(k.links[0].set_pitch(t)));
  static_assert(noexcept(k.links[0].point_acceleration(p)));
  static_assert(noexcept(to_surface_frame(p, p, t)));
  static_assert(noexcept(mass_matrix(s.fb, q, H)));
  static_assert(noexcept(coriolis_matrix(s.fb, q, q, H)));
  static_assert(noexcept(coriolis_times_velocity(s.fb, q, q, f)));
  static_assert(noexcept(gravity_vector(s.fb, q, f)));
  static_assert(noexcept(dynamics_terms(s.fb, q, q, terms)));
  static_assert(noexcept(dynamics_terms_and_feet(s.fb, q, q, terms, feet)));
  static_assert(noexcept(generalized_forces(s.fb, q, q, q, f)));
  static_assert(noexcept(generalized_forces_and_feet(s.fb, q, q, q, f, feet)));
  const double trig[7] = {1, 1, 1, 1, 1, 1, 1};
  static_assert(noexcept(generalized_forces_and_feet(s.fb, q, q, q, trig, trig, f, feet)));
  static_assert(noexcept(foot_kinematics(s.fb, Side::left, q, q, feet[0])));
  static_assert(noexcept(contact_constraints(s.fb, ContactState{}, q, q, cc)));
  static_assert(noexcept(inverse_dynamics_single_support(s.fb, Side::left, q, q, q, tau, wrench)));
  static_assert(noexcept(forward_dynamics(s.fb, ContactState{}, q, q, tau, r)));
  static_assert(noexcept(mass_matrix(s.chain[0], q7, H7)));
  static_assert(noexcept(inverse_dynamics(s.chain[0], q7, q7, q7, t7)));
  static_assert(noexcept(forward_dynamics(s.chain[0], q7, q7, q7, t7)));
  static_assert(noexcept(chain_coordinates(Side::left, t, tau)));
  static_assert(noexcept(zmp_from_links(s.model, links, t, p, p, z)));
  static_assert(noexcept(zmp_from_contact_forces(pts, pts, 1, p, p, z)));
  static_assert(noexcept(zero_moment_point_on_line(p, t, p, p, z)));
  static_assert(noexcept(hull_along(pts, 1, p)));
  static_assert(noexcept(stability_margin(polygon, p)));
  static_assert(noexcept(along_polygon(polygon, p)));
  static_assert(noexcept(s.walk.evaluate(t, w)));
}

void check_walk(const GaitParams& params) {
  const Setup s(params);
  ASSERT_FALSE(s.times.empty());
  double sink = 0;
  long allocated = 0;
  {
    const NoAllocation guard;
    for (double t : s.times) sink += per_sample_calls(s, t);
    allocated = allocations.load();
  }
  EXPECT_EQ(allocated, 0) << "heap allocations on the per-sample path";
  EXPECT_TRUE(std::isfinite(sink)) << "a per-sample call failed";
}

TEST(RealTime, PerSampleApiAllocatesNothingOnLevelGround) {
  check_walk(biped7::testing::walk_on({biped7::testing::level(3)}));
}

TEST(RealTime, PerSampleApiAllocatesNothingOnStairsAndSlopes) {
  check_walk(biped7::testing::walk_on({biped7::testing::level(1), biped7::testing::stairs(0.1, 2),
                                       biped7::testing::slope(-5, 2)}));
}

// The fixed ZMP: the plan's torso pitch profile is evaluated per sample like the other curves.
TEST(RealTime, PerSampleApiAllocatesNothingWithTheFixedZmp) {
  GaitParams p = biped7::testing::walk_on({biped7::testing::level(3)});
  p.zmp_mode = ZmpMode::fixed;
  p.x_ed = p.x_sd = 0.20;  // Table 1's 0.23 m is beyond the torso (scenarios/level-fixed-zmp.yaml)
  check_walk(p);
}

// The guards themselves work: an allocation under them is seen.
TEST(RealTime, TheCountingOperatorNewSeesAnAllocation) {
  long seen = 0;
  {
    const NoAllocation guard;
    std::vector<int>* v = new std::vector<int>();
    seen = allocations.load();
    delete v;
  }
  EXPECT_EQ(seen, 1);
}

}  // namespace
