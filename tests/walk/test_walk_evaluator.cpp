// The walk (walk.hpp) on the chapter's scenarios, against witnesses that share no code with it:
// - the whole-robot and per-joint Newton–Euler balance (subtree by subtree, from the links'
//   motion and the feet's ground forces at their centres of pressure) — the equation of motion
//   with both feet's forces, row by row;
// - the ZMP of eq. (30) against the ZMP from the ground reaction forces;
// - single-support torques against the stance-pivot chain's closed form;
// - the chapter's finding: a lowered hip needs more knee torque.
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "biped7/walk/walk.hpp"
#include "support/scenario_test_name.hpp"
#include "support/motion_fixtures.hpp"

namespace biped7 {
namespace {

using testing::scenario;
using testing::table1_model;

// Moment about +y of force f at r relative to p: ((r − p) × f)_y.
double moment_about(const Vector2d& p, const Vector2d& r, const Vector2d& f) {
  const Vector2d d = r - p;
  return d.y() * f.x() - d.x() * f.y();
}

// Newton–Euler of the subtree made of `links` about point p: Σ (r − p) × m (a − g) + I α minus
// the ground forces on those links' feet. For a joint it is the joint torque; for the whole
// robot (p anywhere) it must vanish.
double subtree_moment(const WalkSample<double>& s, const std::vector<LinkId>& links, const Vector2d& p,
                      double g, bool include_feet_of_side[2]) {
  double m_total = 0;
  for (LinkId id : links) {
    const LinkInertia& b = link_inertia(table1_model(), id);
    const LinkState<double>& l = s.kinematics.link(id);
    const Vector2d f = b.mass * (l.com_acceleration - Vector2d(0, -g));
    m_total += moment_about(p, l.com, f) + b.inertia * l.alpha;
  }
  for (std::size_t side = 0; side < 2; ++side)
    if (include_feet_of_side[side] && s.feet[side].in_contact)
      m_total -= moment_about(p, s.feet[side].cop, s.feet[side].force);
  return m_total;
}

const char* all_scenarios[] = {"level", "level-low-hip", "slope-up-10", "slope-up-10-low-hip", "slope-down-8",
                               "slope-down-8-low-hip", "stairs-up", "stairs-down", "combined",
                               // the fixed ZMP (torso_balance.hpp): the torso pitch moves
                               "level-fixed-zmp", "slope-up-10-fixed-zmp", "slope-down-8-fixed-zmp"};

class WalkScenario : public ::testing::TestWithParam<const char*> {};

TEST_P(WalkScenario, EquationOfMotionWithBothFeetHoldsAtEverySample) {
  const GaitParams params = scenario(GetParam());
  const WalkEvaluator<double> walk = make_walk(table1_model(), params);
  const double weight = table1_model().total_mass() * params.gravity;  // [N]; moments relative to weight · 1 m
  double worst = 0;
  std::size_t samples = 0;
  run_walk(walk, [&](const WalkSample<double>& s) {
    ++samples;
    // Whole robot: Σ m (a − g) = Σ ground forces, and zero net moment about the origin.
    Vector2d force(0, 0);
    for (std::size_t i = 0; i < link_count; ++i) {
      const double m = link_inertia(table1_model(), static_cast<LinkId>(i)).mass;
      force += m * (s.kinematics.links[i].com_acceleration - Vector2d(0, -params.gravity));
    }
    for (const auto& f : s.feet)
      if (f.in_contact) force -= f.force;
    std::vector<LinkId> everything;
    for (std::size_t i = 0; i < link_count; ++i) everything.push_back(static_cast<LinkId>(i));
    bool both[2] = {true, true};
    worst = std::max({worst, force.cwiseAbs().maxCoeff() / weight,
                      std::abs(subtree_moment(s, everything, Vector2d(0, 0), params.gravity, both)) / weight});
    // Each joint: the torque is the Newton–Euler moment of the subtree below it about the joint.
    for (Side side : {Side::left, Side::right}) {
      const auto k = static_cast<std::size_t>(side);
      bool this_foot[2] = {false, false};
      this_foot[k] = true;
      for (int j = 0; j < 3; ++j) {
        std::vector<LinkId> below;
        for (int seg = j; seg < 3; ++seg) below.push_back(leg_link(side, seg));
        const Vector2d joint = s.kinematics.link(leg_link(side, j)).origin;
        const double expected = subtree_moment(s, below, joint, params.gravity, this_foot);
        const double tau = s.tau(static_cast<Eigen::Index>(joint_index(side, static_cast<std::size_t>(j))));
        worst = std::max(worst, std::abs(tau - expected) / weight);
      }
    }
  });
  EXPECT_GT(samples, 100u);
  EXPECT_LT(worst, 1e-8) << GetParam();
}

TEST_P(WalkScenario, ZmpOfEquation30EqualsTheZmpOfTheGroundReaction) {
  const WalkEvaluator<double> walk = make_walk(table1_model(), scenario(GetParam()));
  double worst = 0;
  run_walk(walk, [&](const WalkSample<double>& s) {
    worst = std::max(worst, (s.zmp.point - s.zmp_from_reaction.point).norm());
  });
  EXPECT_LT(worst, 1e-9) << GetParam();
}

TEST_P(WalkScenario, MarginIsTheSignedDistanceToThePolygon) {
  const WalkEvaluator<double> walk = make_walk(table1_model(), scenario(GetParam()));
  run_walk(walk, [&](const WalkSample<double>& s) {
    const double along = along_polygon(s.polygon, s.zmp.point);
    const double expected = std::min(along, s.polygon.length() - along);
    ASSERT_NEAR(s.margin, expected, 1e-12);
    // unilateral contacts exactly while the ZMP is inside the polygon
    if (s.margin >= 0)
      for (const auto& f : s.feet)
        if (f.in_contact) {
          ASSERT_GE(f.force.dot(Vector2d(-s.line_tangent.y(), s.line_tangent.x())), -1e-9);
        }
  });
}

TEST_P(WalkScenario, SingleSupportTorquesEqualTheStancePivotChain) {
  const GaitParams params = scenario(GetParam());
  const WalkEvaluator<double> walk = make_walk(table1_model(), params);
  double worst = 0;
  int compared = 0;
  run_walk(walk, [&](const WalkSample<double>& s) {
    if (s.plan.phase != Phase::single_support) return;
    const Side stance = s.plan.support;
    const double slope = -s.plan.foot(stance).pitch;  // a flat foot lies along its surface
    const StanceChainParameters<double> chain =
        StanceChainParameters<double>::from_model(table1_model(), stance, FootPoint::sole, slope, params.gravity);
    const Vector7<double> q = chain_coordinates(stance, 0.0, s.joints.q);
    const Vector7<double> qd = chain_coordinates(stance, 0.0, s.joints.qd);
    const Vector7<double> qdd = chain_coordinates(stance, 0.0, s.joints.qdd);
    Vector7<double> tau;
    inverse_dynamics(chain, q, qd, qdd, tau);
    const Vector6<double> joints = chain_to_joints<double>(stance, tau);
    worst = std::max(worst, (joints - s.tau).cwiseAbs().maxCoeff());
    ++compared;
  });
  EXPECT_GT(compared, 100);
  EXPECT_LT(worst, 1e-8) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(ChapterScenarios, WalkScenario, ::testing::ValuesIn(all_scenarios),
                         testing::ScenarioTestName());

// Knee torque statistics of a walk: the peak over all samples, the peak over the samples where
// the ZMP is inside the support polygon (the motion a held foot can actually bear), and the RMS.
struct KneeTorque {
  double peak = 0, peak_balanced = 0, rms = 0;
};

KneeTorque knee_torque(const char* name) {
  KneeTorque k;
  double sum = 0;
  std::size_t n = 0;
  run_walk(make_walk(table1_model(), scenario(name)), [&](const WalkSample<double>& s) {
    const double knee = std::max(std::abs(s.tau(1)), std::abs(s.tau(4)));
    k.peak = std::max(k.peak, knee);
    if (s.margin >= 0) k.peak_balanced = std::max(k.peak_balanced, knee);
    sum += s.tau(1) * s.tau(1) + s.tau(4) * s.tau(4);
    n += 2;
  });
  k.rms = std::sqrt(sum / static_cast<double>(n));
  return k;
}

TEST(Walk, LoweredHipNeedsMoreKneeTorque) {
  // The chapter's finding (§4, Figs. 1.8–1.13 h): at the lower hip the knee bends more and
  // needs more torque. It holds for the peak over the balanced samples and for the RMS on all
  // three surfaces, and for the whole-walk peak on level ground and downhill. Uphill (+10°) the
  // whole-walk peak of both gaits is set by the first instant of single support, where the
  // Table 1 hip motion has left the ZMP some 0.2 m behind the new stance heel (the foot would
  // tip): there the nominal gait's knee peaks at 239.3 N·m against the lowered gait's 233.7 N·m,
  // so the whole-walk peak is not asserted there (README, "The walk").
  for (const auto& [nominal, lowered, whole_walk_peak] : {std::tuple{"level", "level-low-hip", true},
                                                          std::tuple{"slope-up-10", "slope-up-10-low-hip", false},
                                                          std::tuple{"slope-down-8", "slope-down-8-low-hip", true}}) {
    const KneeTorque a = knee_torque(nominal), b = knee_torque(lowered);
    SCOPED_TRACE(std::string(nominal) + ": peak " + std::to_string(a.peak) + " / " + std::to_string(b.peak) +
                 ", balanced peak " + std::to_string(a.peak_balanced) + " / " + std::to_string(b.peak_balanced) +
                 ", rms " + std::to_string(a.rms) + " / " + std::to_string(b.rms));
    EXPECT_GT(b.peak_balanced, a.peak_balanced);
    EXPECT_GT(b.rms, a.rms);
    if (whole_walk_peak) {
      EXPECT_GT(b.peak, a.peak);
    }
  }
}

TEST(Walk, DesignedStartKeepsTheZmpBetweenTheFlatFeet) {
  // The first double support lasts T_c (breakpoints.hpp): the hip accelerates from rest with
  // both feet flat, so the ZMP stays inside the polygon (rear heel to front toe) throughout it,
  // for Table 1's hip and for a shorter hip stride whose steady steps leave the polygon.
  GaitParams table1;
  table1.hip_motion = HipMotion::huang;
  GaitParams shorter = table1;
  shorter.x_ed = shorter.x_sd = 0.17;
  shorter.hip_height_min = 0.55;
  shorter.hip_height_max = 0.57;
  for (const GaitParams& params : {table1, shorter}) {
    const WalkEvaluator<double> walk = make_walk(table1_model(), params);
    const double lift_off = walk.plan().breakpoints().step_begin(0) + params.double_support_time;
    double lowest = 1e300;
    int samples = 0;
    run_walk(walk, [&](const WalkSample<double>& s) {
      if (s.plan.time >= lift_off) return;
      ASSERT_EQ(s.plan.phase, Phase::double_support);
      lowest = std::min(lowest, s.margin);
      ++samples;
    });
    SCOPED_TRACE("x_ed " + std::to_string(params.x_ed));
    EXPECT_EQ(samples, 900);  // T_c at 1 ms
    EXPECT_GT(lowest, 0.02);  // measured: 0.029 m (Table 1), 0.128 m (x_ed = x_sd = 0.17 m)
  }
}

TEST(Walk, HeelStrikeOfThePlanIsReportedForEveryStep) {
  const GaitParams params = scenario("level");
  const WalkSummary s = run_walk(make_walk(table1_model(), params), [](const auto&) {});
  ASSERT_EQ(static_cast<int>(s.impacts.size()), s.steps);
  for (const ImpactReport<double>& i : s.impacts) {
    EXPECT_GE(i.energy_lost, 0.0);
    EXPECT_LE(i.energy_lost, i.energy_before + 1e-12);
    // The plan lands the heel by the rigid rotation of the foot about it, so it arrives at rest
    // and suffers no jump.
    EXPECT_LT(i.heel_velocity.norm(), 1e-6);
    EXPECT_LT(i.max_joint_velocity_jump, 1e-5);
  }
}

TEST(Walk, SamplesAreStrictlyIncreasingAndCoverTheWalk) {
  const WalkEvaluator<double> walk = make_walk(table1_model(), GaitParams{});
  double last = -1;
  run_walk(walk, [&](const WalkSample<double>& s) {
    ASSERT_GT(s.plan.time, last);
    last = s.plan.time;
  });
  EXPECT_DOUBLE_EQ(last, walk.plan().duration());
}

}  // namespace
}  // namespace biped7

namespace biped7 {
namespace {

TEST(Walk, AnInfeasibleWalkNamesTheParameterToBlame) {
  GaitParams far;
  far.hip_motion = HipMotion::huang;
  far.step_length = 1.2;
  far.ankle_peak_distance = 1.0;
  GaitParams riser;
  riser.hip_motion = HipMotion::huang;
  riser.terrain = {TerrainSegment{TerrainType::stairs, 2, 0, 0.5, 0.15}};
  for (const auto& [params, message] : {std::pair{far, "step_length = 1.2 m is out of reach"},
                                        std::pair{riser, "terrain[0].riser = 0.5 m is out of reach"}}) {
    // With the balanced hip the fit meets the failure first and names it alike.
    GaitParams balanced = params;
    balanced.hip_motion = HipMotion::balanced;
    EXPECT_THAT([&] { make_walk(table1_model(), balanced); },
                ::testing::ThrowsMessage<InfeasibleError>(::testing::HasSubstr(message)));
    // Huang's plan is built; the walk finds the failure
    const WalkEvaluator<double> walk = make_walk(table1_model(), params);
    try {
      run_walk(walk, [](const WalkSample<double>&) {});
      ADD_FAILURE() << "walked: " << message;
    } catch (const InfeasibleError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
      EXPECT_EQ(e.kind(), ErrorKind::infeasible);
    }
  }
}

}  // namespace
}  // namespace biped7
