// Tests of gait_plan.hpp: the curves through the breakpoints of breakpoints.hpp hit every
// breakpoint exactly, eq. (8) and the standing start and stop, C² continuity at every knot (both
// sides), Huang's periodic hip on steady steps (the periodic spline through the block's
// breakpoints, built here), spline vs Vandermonde, no foot below the ground and the stair edges
// cleared (measured from the feet's own points), long double against double, the phase and the
// feet's contacts changing at the same instants over 100 steps; and the torso pitch,
// constant or the profile given by set_torso_pitch (against the profile's polynomials written out
// here).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "biped7/motion/gait_plan.hpp"
#include "support/motion_fixtures.hpp"

namespace {

using namespace biped7;
using biped7::testing::all_walks;
using biped7::testing::table1_model;

GaitSample<double> at(const GaitPlan<double>& plan, double t) {
  GaitSample<double> s;
  plan.evaluate(t, s);
  return s;
}

TEST(GaitPlan, EveryBreakpointIsHitExactly) {
  for (const auto& [name, params] : all_walks()) {
    SCOPED_TRACE(name);
    const GaitPlan<double> plan(table1_model(), params);
    const GaitBreakpoints<double>& bp = plan.breakpoints();
    for (const SwingBreakpoints<double>& w : bp.swings) {
      const std::array<int, 4> angle_at{0, 1, 3, 4};
      for (int i = 0; i < 4; ++i) {
        const FootState<double> f = at(plan, w.time[static_cast<std::size_t>(angle_at[static_cast<std::size_t>(i)])]).foot(w.side);
        EXPECT_NEAR(-f.pitch, w.angle[static_cast<std::size_t>(i)], 1e-12) << "step " << w.step << " angle " << i;
      }
      for (std::size_t i = 0; i < 5; ++i) {
        const FootState<double> f = at(plan, w.time[i]).foot(w.side);
        EXPECT_NEAR(f.ankle.x(), w.ankle[i].x(), 1e-12) << "step " << w.step << " ankle x " << i;
        EXPECT_NEAR(f.ankle.y(), w.ankle[i].y(), 1e-12) << "step " << w.step << " ankle z " << i;
      }
      for (const TimedValue<double>& q : plan.swing_z_points(w.step))
        EXPECT_NEAR(at(plan, q.time).foot(w.side).ankle.y(), q.value, 1e-12) << "step " << w.step;
    }
    for (const HipBlock<double>& b : bp.hip) {
      for (const TimedValue<double>& q : b.x) EXPECT_NEAR(at(plan, q.time).base.position.x(), q.value, 1e-12);
      EXPECT_NEAR(at(plan, b.z_begin.time).base.position.y(), b.z_begin.value, 1e-12);
      EXPECT_NEAR(at(plan, b.z_end.time).base.position.y(), b.z_end.value, 1e-12);
      const GaitSample<double> mid = at(plan, b.t_mid);
      EXPECT_NEAR(mid.base.position.y(), b.plane(mid.base.position.x()) + b.z_mid_height, 1e-12);
    }
  }
}

TEST(GaitPlan, Eq8FootVelocitiesVanishAndTheWalkStartsAndEndsAtRest) {
  for (const auto& [name, params] : all_walks()) {
    SCOPED_TRACE(name);
    const GaitPlan<double> plan(table1_model(), params);
    for (const SwingBreakpoints<double>& w : plan.breakpoints().swings)
      for (double t : {w.time[0], w.time[4]}) {
        const FootState<double> f = at(plan, t).foot(w.side);
        EXPECT_NEAR(f.ankle_d.norm(), 0, 1e-12);  // eq. (8)
        EXPECT_NEAR(f.pitch_d, 0, 1e-12);
        EXPECT_NEAR(f.ankle_dd.norm(), 0, 1e-10);  // and zero acceleration (designed)
        EXPECT_NEAR(f.pitch_dd, 0, 1e-10);
      }
    for (double t : {0.0, plan.duration()}) {
      const GaitSample<double> s = at(plan, t);
      EXPECT_NEAR(s.base.velocity.norm(), 0, 1e-12);
      EXPECT_NEAR(s.base.acceleration.norm(), 0, 1e-10);
      for (const FootState<double>& f : s.feet) {
        EXPECT_EQ(f.contact, FootContact::flat);
        EXPECT_NEAR(f.ankle_d.norm(), 0, 1e-12);
      }
    }
  }
}

// Position, velocity and acceleration of everything the plan outputs, just before and just
// after `t`: a jump of any of them is a discontinuity at a knot.
void expect_continuous_at(const GaitPlan<double>& plan, double t, const std::string& what) {
  const double e = 1e-9;
  if (t - e < 0 || t + e > plan.duration()) return;
  const GaitSample<double> a = at(plan, t - e);
  const GaitSample<double> b = at(plan, t + e);
  const auto near = [&](double x, double y, double tol, const char* q) {
    EXPECT_NEAR(x, y, tol) << what << " at t = " << t << ": " << q;
  };
  near(a.base.position.x(), b.base.position.x(), 1e-7, "hip x");
  near(a.base.position.y(), b.base.position.y(), 1e-7, "hip z");
  near(a.base.velocity.x(), b.base.velocity.x(), 1e-6, "hip xd");
  near(a.base.velocity.y(), b.base.velocity.y(), 1e-6, "hip zd");
  near(a.base.acceleration.x(), b.base.acceleration.x(), 1e-4, "hip xdd");
  near(a.base.acceleration.y(), b.base.acceleration.y(), 1e-4, "hip zdd");
  for (std::size_t i = 0; i < 2; ++i) {
    const FootState<double>& fa = a.feet[i];
    const FootState<double>& fb = b.feet[i];
    near(fa.ankle.x(), fb.ankle.x(), 1e-7, "ankle x");
    near(fa.ankle.y(), fb.ankle.y(), 1e-7, "ankle z");
    near(fa.pitch, fb.pitch, 1e-7, "foot pitch");
    near(fa.ankle_d.x(), fb.ankle_d.x(), 1e-6, "ankle xd");
    near(fa.ankle_d.y(), fb.ankle_d.y(), 1e-6, "ankle zd");
    near(fa.pitch_d, fb.pitch_d, 1e-6, "foot pitch rate");
    near(fa.ankle_dd.x(), fb.ankle_dd.x(), 1e-4, "ankle xdd");
    near(fa.ankle_dd.y(), fb.ankle_dd.y(), 1e-4, "ankle zdd");
    near(fa.pitch_dd, fb.pitch_dd, 1e-4, "foot pitch acceleration");
  }
}

TEST(GaitPlan, PositionVelocityAccelerationContinuousAtEveryKnot) {
  for (const auto& [name, params] : all_walks()) {
    SCOPED_TRACE(name);
    const GaitPlan<double> plan(table1_model(), params);
    std::vector<double> knots;
    for (double t : plan.hip_x().breaks()) knots.push_back(t);
    for (double t : plan.hip_z().breaks()) knots.push_back(t);
    for (const SwingBreakpoints<double>& w : plan.breakpoints().swings) {
      for (double t : plan.foot_angle(w.step).breaks()) knots.push_back(t);
      for (double t : w.time) knots.push_back(t);
      for (const auto& q : plan.swing_z_points(w.step)) knots.push_back(q.time);
      knots.push_back(plan.swing_split(w.step));
    }
    // Step boundaries and terrain-segment transitions are among these (t_start + k T_c, and
    // T_d later).
    ASSERT_GT(knots.size(), 20u);
    for (double t : knots) expect_continuous_at(plan, t, name);
  }
}

TEST(GaitPlan, HipMeetsHuangsPeriodicConditionsOnSteadySteps) {
  const GaitParams p = biped7::testing::walk_on({biped7::testing::level(8)});
  const GaitPlan<double> plan(table1_model(), p);
  const double tc = p.cycle_time;
  for (int k = 1; k + 2 < 8; ++k) {
    const double t_k = plan.breakpoints().step_begin(k);  // t_start + k T_c
    const auto a = plan.hip_x().evaluate(t_k);
    const auto b = plan.hip_x().evaluate(t_k + tc);
    EXPECT_NEAR(a.first, b.first, 1e-12) << "step " << k;
    EXPECT_NEAR(a.second, b.second, 1e-11) << "step " << k;
    // A steady block is exactly the periodic spline through its three breakpoints.
    const HipBlock<double>& h = plan.breakpoints().hip[static_cast<std::size_t>(k)];
    const auto periodic = CubicSpline<double>::periodic({h.x[0].time, h.x[1].time, h.x[2].time},
                                                         {h.x[0].value, h.x[1].value, h.x[2].value});
    for (int i = 0; i <= 20; ++i) {
      const double t = t_k + tc * i / 20.0;
      EXPECT_NEAR(plan.hip_x().evaluate(t).value, periodic.value(t), 1e-12);
    }
  }
}

TEST(GaitPlan, SplineAndVandermondeAgreeClosely) {
  for (const auto& [name, params] : biped7::testing::vandermonde_walks()) {
    SCOPED_TRACE(name);
    GaitParams sp = params;
    sp.interpolation = Interpolation::spline;
    const GaitPlan<double> v(table1_model(), params);
    const GaitPlan<double> s(table1_model(), sp);
    double hip = 0, ankle = 0, angle = 0;
    for (double t : s.sample_times()) {
      const GaitSample<double> a = at(s, t);
      const GaitSample<double> b = at(v, t);
      hip = std::max(hip, (a.base.position - b.base.position).norm());
      for (std::size_t i = 0; i < 2; ++i) {
        ankle = std::max(ankle, (a.feet[i].ankle - b.feet[i].ankle).norm());
        angle = std::max(angle, std::abs(a.feet[i].pitch - b.feet[i].pitch));
      }
    }
    // The same breakpoints and end conditions; the curves differ only between breakpoints.
    // Measured with Table 1: hip 1.6-2.1 cm (the most in the long designed first block), ankle
    // 5.7-8.9 cm, foot angle 0.16 rad, the largest where the degree-7 foot-angle polynomial
    // (zero velocity and acceleration at both ends) bulges between lift-off and strike, which
    // the spline's extra end knots avoid.
    EXPECT_LT(hip, 0.025);
    EXPECT_LT(ankle, 0.1);
    EXPECT_LT(angle, 0.2);
  }
}

TEST(GaitPlan, NoPartOfAFootBelowTheGroundAndStairEdgesCleared) {
  const Model& m = table1_model();
  for (const auto& [name, params] : all_walks()) {
    SCOPED_TRACE(name);
    const GaitPlan<double> plan(m, params);
    double worst = 1;
    double worst_edge = 1;
    for (double t : plan.sample_times()) {
      const GaitSample<double> s = at(plan, t);
      for (Side side : {Side::left, Side::right}) {
        const Leg& leg = m.leg(side);
        const Vector2<double> heel = s.foot(side).ankle + rotate_pitch(s.foot(side).pitch, Vector2<double>(leg.heel));
        const Vector2<double> toe = s.foot(side).ankle + rotate_pitch(s.foot(side).pitch, Vector2<double>(leg.toe));
        worst = std::min(worst, plan.terrain().clearance(heel, toe));
        // Over a stair nosing, the whole sole is above it (clearance() also checks that, here
        // measured directly): the height of the sole line above each nosing under the foot.
        for (const Vector2<double>& e : plan.terrain().edges()) {
          if (e.x() <= heel.x() || e.x() >= toe.x()) continue;
          const double z = heel.y() + (toe.y() - heel.y()) * (e.x() - heel.x()) / (toe.x() - heel.x());
          worst_edge = std::min(worst_edge, z - e.y());
        }
      }
    }
    EXPECT_GE(worst, -1e-9) << "a foot goes below the ground";
    EXPECT_GT(worst_edge, 0.01) << "a sole passes within 1 cm of a stair nosing";
  }
}

TEST(GaitPlan, LongDoubleAgreesWithDouble) {
  const GaitParams p = biped7::testing::walk_on({biped7::testing::level(2), biped7::testing::slope(8, 2)});
  const GaitPlan<double> d(table1_model(), p);
  const GaitPlan<long double> l(table1_model(), p);
  GaitSample<long double> s;
  for (double t : d.sample_times()) {
    const GaitSample<double> a = at(d, t);
    l.evaluate(static_cast<long double>(t), s);
    EXPECT_NEAR(a.base.position.x(), static_cast<double>(s.base.position.x()), 1e-12);
    EXPECT_NEAR(a.feet[0].ankle.y(), static_cast<double>(s.feet[0].ankle.y()), 1e-12);
    EXPECT_NEAR(a.feet[1].ankle_dd.x(), static_cast<double>(s.feet[1].ankle_dd.x()), 1e-9);
  }
}

// θ(t) = a_0 + a_1 s + a_2 s² + a_3 s³ with s = t − t_0 on [t_0, t_1], and its two rates, written
// out (PiecewisePolynomial's local coordinate is the time since the start of the piece).
struct Cubic {
  double t0, t1;
  std::array<double, 4> a;
  CurvePoint<double> at(double t) const {
    const double s = t - t0;
    return {a[0] + a[1] * s + a[2] * s * s + a[3] * s * s * s, a[1] + 2 * a[2] * s + 3 * a[3] * s * s,
            2 * a[2] + 6 * a[3] * s};
  }
};

PiecewisePolynomial<double> profile_of(const std::vector<Cubic>& pieces) {
  PiecewisePolynomial<double> p;
  for (const Cubic& c : pieces) {
    PiecewisePolynomial<double>::Coefficients k = PiecewisePolynomial<double>::Coefficients::Zero();
    for (Eigen::Index j = 0; j < 4; ++j) k[j] = c.a[static_cast<std::size_t>(j)];
    p.append(c.t0, c.t1, k);
  }
  return p;
}

CurvePoint<double> pitch_of(const std::vector<Cubic>& pieces, double t) {
  for (const Cubic& c : pieces)
    if (t < c.t1) return c.at(t);
  return pieces.back().at(t);
}

TEST(GaitPlan, TheBasePitchIsTheConstantTorsoPitchOrFollowsTheProfileGivenBySetTorsoPitch) {
  GaitParams p = biped7::testing::walk_on({biped7::testing::level(3)});
  p.torso_pitch = 0.05;
  const GaitPlan<double> constant(table1_model(), p);
  GaitPlan<double> plan(table1_model(), p);
  GaitPlan<long double> plan_l(table1_model(), p);
  const double d = plan.duration();
  std::vector<double> times;
  for (int i = 0; i <= 40; ++i) times.push_back(d * i / 40.0);

  // Without a profile: the design's constant pitch, at rest.
  EXPECT_TRUE(plan.torso_pitch().empty());
  for (double t : times) {
    const GaitSample<double> s = at(plan, t);
    EXPECT_EQ(s.base.pitch, 0.05) << "t = " << t;
    EXPECT_EQ(s.base.pitch_d, 0.0) << "t = " << t;
    EXPECT_EQ(s.base.pitch_dd, 0.0) << "t = " << t;
  }

  // Two cubic pieces that meet with a kink in the rates, so that each piece is seen on its own.
  const double m = 0.4 * d;
  const std::vector<Cubic> two{{0.0, m, {0.05, 0.2, -0.3, 0.1}}, {m, d, {-0.02, -0.1, 0.4, -0.15}}};
  plan.set_torso_pitch(profile_of(two));
  plan_l.set_torso_pitch(profile_of(two));
  ASSERT_EQ(plan.torso_pitch().piece_count(), 2u);
  EXPECT_EQ(plan.torso_pitch().breaks(), (std::vector<double>{0.0, m, d}));
  times.push_back(m);
  GaitSample<long double> sl;
  for (double t : times) {
    SCOPED_TRACE(t);
    const GaitSample<double> s = at(plan, t);
    const CurvePoint<double> want = pitch_of(two, t);
    EXPECT_NEAR(s.base.pitch, want.value, 1e-14);
    EXPECT_NEAR(s.base.pitch_d, want.first, 1e-13);
    EXPECT_NEAR(s.base.pitch_dd, want.second, 1e-12);
    plan_l.evaluate(static_cast<long double>(t), sl);
    EXPECT_NEAR(static_cast<double>(sl.base.pitch), want.value, 1e-14);
    EXPECT_NEAR(static_cast<double>(sl.base.pitch_d), want.first, 1e-13);
    EXPECT_NEAR(static_cast<double>(sl.base.pitch_dd), want.second, 1e-12);
    // Only the pitch changes: the hip and the feet are the constant-pitch plan's.
    const GaitSample<double> c = at(constant, t);
    EXPECT_EQ(s.base.position, c.base.position);
    EXPECT_EQ(s.base.velocity, c.base.velocity);
    EXPECT_EQ(s.base.acceleration, c.base.acceleration);
    for (std::size_t i = 0; i < 2; ++i) {
      EXPECT_EQ(s.feet[i].ankle, c.feet[i].ankle);
      EXPECT_EQ(s.feet[i].pitch, c.feet[i].pitch);
    }
  }

  // A second profile replaces the first.
  const std::vector<Cubic> one{{0.0, d, {-0.1, 0.05, 0.0, 0.01}}};
  plan.set_torso_pitch(profile_of(one));
  ASSERT_EQ(plan.torso_pitch().piece_count(), 1u);
  for (double t : times) {
    const GaitSample<double> s = at(plan, t);
    EXPECT_NEAR(s.base.pitch, one[0].at(t).value, 1e-14) << "t = " << t;
    EXPECT_NEAR(s.base.pitch_d, one[0].at(t).first, 1e-13) << "t = " << t;
    EXPECT_NEAR(s.base.pitch_dd, one[0].at(t).second, 1e-12) << "t = " << t;
  }
}

// The support changes when the feet do, on every step of a long walk: at each lift-off (step k's
// start plus T_d, the same sum the plan's phase uses) the front foot (swing k − 1) has just
// landed flat and the rear one (swing k) is on its toe; one ulp before it the robot is still in
// double support with the front foot on its heel, one ulp after in single support on a flat
// stance foot with the rear one in the air. Different sums of T_c and T_d for the same instant
// round apart on some steps (the 5th, 7th, 14th, …): the witness is each foot's own contact state.
TEST(GaitPlan, PhaseAndFeetChangeTogetherAtEveryLiftOff) {
  const GaitParams p = biped7::testing::walk_on({biped7::testing::level(100)});
  const GaitPlan<double> plan(table1_model(), p);
  const GaitBreakpoints<double>& bp = plan.breakpoints();
  ASSERT_EQ(plan.step_count(), 100);
  for (int k = 1; k < plan.step_count(); ++k) {
    SCOPED_TRACE("step " + std::to_string(k));
    const SwingBreakpoints<double>& rear = bp.swings[static_cast<std::size_t>(k)];
    const SwingBreakpoints<double>& front = bp.swings[static_cast<std::size_t>(k - 1)];
    const double lift_off = bp.step_begin(k) + p.double_support_time;
    EXPECT_EQ(rear.time[1], lift_off);
    EXPECT_EQ(front.time[4], lift_off);
    EXPECT_EQ(front.time[3], bp.step_begin(k));

    const GaitSample<double> before = at(plan, std::nextafter(lift_off, 0.0));
    EXPECT_EQ(before.phase, Phase::double_support);
    EXPECT_EQ(before.foot(front.side).contact, FootContact::heel);
    EXPECT_EQ(before.foot(rear.side).contact, FootContact::toe);

    const GaitSample<double> at_lift_off = at(plan, lift_off);
    EXPECT_EQ(at_lift_off.phase, Phase::single_support);
    EXPECT_EQ(at_lift_off.support, front.side);
    EXPECT_EQ(at_lift_off.foot(front.side).contact, FootContact::flat);
    EXPECT_EQ(at_lift_off.foot(rear.side).contact, FootContact::toe);

    const GaitSample<double> after = at(plan, std::nextafter(lift_off, 1e300));
    EXPECT_EQ(after.phase, Phase::single_support);
    EXPECT_EQ(after.foot(front.side).contact, FootContact::flat);
    EXPECT_EQ(after.foot(rear.side).contact, FootContact::free);

    // The strike: step k begins as the front foot's heel touches down.
    const GaitSample<double> strike = at(plan, bp.step_begin(k));
    EXPECT_EQ(strike.phase, Phase::double_support);
    EXPECT_EQ(strike.foot(front.side).contact, FootContact::heel);
    EXPECT_EQ(at(plan, std::nextafter(bp.step_begin(k), 0.0)).foot(front.side).contact, FootContact::free);
  }
}

TEST(GaitPlan, SampleTimesRunEverySamplePeriodToTheEndOfTheWalk) {
  const GaitParams p = biped7::testing::walk_on({biped7::testing::level(2)});
  const GaitPlan<double> plan(table1_model(), p);
  const SampleTimes times = plan.sample_times();
  EXPECT_EQ(times.period(), p.sample_period);
  EXPECT_EQ(times.duration(), plan.duration());
  // The walk of N steps lasts t_start + N T_c + T_d = (N + 1) T_c (breakpoints.hpp).
  EXPECT_NEAR(plan.duration(), 3 * p.cycle_time, 1e-12);
  EXPECT_EQ(times[0], 0.0);
  EXPECT_EQ(times[times.size() - 1], plan.duration());
}

}  // namespace
