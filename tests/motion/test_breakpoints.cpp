// Tests of breakpoints.hpp, terrain.hpp and trajectory.hpp (the gait plan): every breakpoint hit
// exactly, the chapter's closed forms (eqs. (3), (4), (6), (7)) as an independent witness of the
// rotation geometry, eq. (8), C² continuity at every knot (both sides), Huang's periodic hip,
// standing start and stop, spline vs Vandermonde, the ground and stair edges, and the
// configuration-time refusals of an unreachable step or riser.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "biped7/motion/breakpoints.hpp"
#include "biped7/core/error.hpp"
#include "biped7/motion/gait_plan.hpp"
#include "support/motion_fixtures.hpp"

namespace {

using namespace biped7;
using biped7::testing::table1_model;

std::vector<std::pair<std::string, GaitParams>> all_walks() {
  auto walks = biped7::testing::terrain_walks();
  for (auto& w : biped7::testing::vandermonde_walks()) walks.push_back({"vandermonde_" + w.first, w.second});
  return walks;
}

GaitSample<double> at(const GaitPlan<double>& plan, double t) {
  GaitSample<double> s;
  plan.evaluate(t, s);
  return s;
}

TEST(Breakpoints, EveryBreakpointIsHitExactly) {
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

TEST(Breakpoints, MatchTheChaptersClosedFormsOnLevelGroundAndSlopes) {
  // Independent witness of the rotation geometry: eqs. (3)-(4) and (6)-(7) as printed (with the
  // OCR fixes documented in breakpoints.hpp), for a steady step k (rear sole at k D_s along the
  // surface: here f_k is at (k − 1) D_s, the walk starting with f_1 at the origin).
  const Model& m = table1_model();
  const Leg& leg = m.leg(Side::left);
  const double lan = leg.ankle_height(), lab = leg.ankle_to_heel(), laf = leg.ankle_to_toe();
  for (double deg : {0.0, 10.0, -6.0}) {
    SCOPED_TRACE(deg);
    const GaitParams p = biped7::testing::walk_on({deg == 0 ? biped7::testing::level(5) : biped7::testing::slope(deg, 5)});
    const GaitBreakpoints<double> bp = make_breakpoints<double>(m, p);
    const double l = deg * M_PI / 180, qb = p.lift_off_angle, qf = p.strike_angle, d = p.step_length;
    const SwingBreakpoints<double>& w = bp.swings[2];  // steady: f_2 → f_4
    const double kd = (w.step - 1) * d;                // the chapter's k D_s for this step
    EXPECT_NEAR(w.angle[1], l - qb, 1e-15);            // eq. (2)
    EXPECT_NEAR(w.angle[2], l + qf, 1e-15);
    EXPECT_NEAR(w.ankle[0].x(), kd * std::cos(l) - lan * std::sin(l), 1e-12);  // eq. (6)
    EXPECT_NEAR(w.ankle[0].y(), kd * std::sin(l) + lan * std::cos(l), 1e-12);  // eq. (7)
    EXPECT_NEAR(w.ankle[1].x(), (kd + laf) * std::cos(l) + lan * std::sin(qb - l) - laf * std::cos(qb - l), 1e-12);
    EXPECT_NEAR(w.ankle[1].y(), (kd + laf) * std::sin(l) + lan * std::cos(qb - l) + laf * std::sin(qb - l), 1e-12);
    EXPECT_NEAR(w.ankle[2].x(), (kd + p.ankle_peak_distance) * std::cos(l), 1e-12);
    EXPECT_NEAR(w.ankle[2].y(), (kd + p.ankle_peak_distance) * std::sin(l) + p.ankle_peak_height * std::cos(l), 1e-12);
    const double k2 = kd + 2 * d;
    EXPECT_NEAR(w.ankle[3].x(), (k2 - lab) * std::cos(l) - lan * std::sin(qf + l) + lab * std::cos(qf + l), 1e-12);
    EXPECT_NEAR(w.ankle[3].y(), (k2 - lab) * std::sin(l) + lan * std::cos(qf + l) + lab * std::sin(qf + l), 1e-12);
    EXPECT_NEAR(w.ankle[4].x(), k2 * std::cos(l) - lan * std::sin(l), 1e-12);
    if (deg == 0) {  // eqs. (3)-(4) on level ground
      EXPECT_NEAR(w.ankle[1].x(), kd + lan * std::sin(qb) + laf * (1 - std::cos(qb)), 1e-12);
      EXPECT_NEAR(w.ankle[1].y(), laf * std::sin(qb) + lan * std::cos(qb), 1e-12);
      EXPECT_NEAR(w.ankle[3].x(), k2 - lan * std::sin(qf) - lab * (1 - std::cos(qf)), 1e-12);
      EXPECT_NEAR(w.ankle[3].y(), lab * std::sin(qf) + lan * std::cos(qf), 1e-12);
    }
    // Eqs. (9)-(12), hip of step k: x = (k D_s + x_ed) cos λ, z = H_min cos λ + (k D_s + x_ed) sin λ.
    const HipBlock<double>& h = bp.hip[2];
    EXPECT_NEAR(h.x[0].value, (kd + p.x_ed) * std::cos(l), 1e-12);
    EXPECT_NEAR(h.x[1].value, (kd + d - p.x_sd) * std::cos(l), 1e-12);
    EXPECT_NEAR(h.x[2].value, (kd + d + p.x_ed) * std::cos(l), 1e-12);
    EXPECT_NEAR(h.z_begin.value, p.hip_height_min * std::cos(l) + (kd + p.x_ed) * std::sin(l), 1e-12);
  }
}

TEST(Breakpoints, StairsFollowEq13) {
  const GaitParams p = biped7::testing::walk_on({biped7::testing::stairs(0.1, 5)});
  const GaitBreakpoints<double> bp = make_breakpoints<double>(table1_model(), p);
  for (int k = 1; k < 4; ++k) {
    // Eq. (13): the rear tread (k − 1) h_s + H_min at k T_c going up; treads one riser apart.
    EXPECT_NEAR(bp.hip[static_cast<std::size_t>(k)].z_begin.value, bp.terrain.foothold(k).sole.y() + p.hip_height_min, 1e-12);
    EXPECT_NEAR(bp.terrain.foothold(k + 1).sole.y() - bp.terrain.foothold(k).sole.y(), 0.1, 1e-12);
    EXPECT_NEAR(bp.hip[static_cast<std::size_t>(k)].z_mid_height, p.hip_height_max, 1e-12);
  }
}

TEST(Breakpoints, Eq8FootVelocitiesVanishAndTheWalkStartsAndEndsAtRest) {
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
        EXPECT_TRUE(f.on_ground);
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

TEST(Trajectory, PositionVelocityAccelerationContinuousAtEveryKnot) {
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

TEST(Trajectory, HipMeetsHuangsPeriodicConditionsOnSteadySteps) {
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

TEST(Trajectory, SplineAndVandermondeAgreeClosely) {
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

TEST(Trajectory, NoPartOfAFootBelowTheGroundAndStairEdgesCleared) {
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

TEST(Trajectory, LongDoubleAgreesWithDouble) {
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

TEST(Terrain, FootholdsAndGroundOfACombinedPath) {
  const GaitParams p = biped7::testing::walk_on(
      {biped7::testing::level(2), biped7::testing::slope(8, 2), biped7::testing::stairs(0.1, 2)});
  const Terrain<double> t(p);
  ASSERT_EQ(t.step_count(), 6);
  EXPECT_NEAR(t.foothold(1).sole.norm(), 0, 0);                      // origin under the right foot
  EXPECT_NEAR(t.foothold(0).sole.x(), -0.5, 1e-15);                   // left foot one step behind
  EXPECT_NEAR(t.foothold(7).sole.x(), t.foothold(6).sole.x(), 0);     // feet together at the end
  for (int j = 0; j < 8; ++j) EXPECT_NEAR(t.height(t.foothold(j).sole.x()), t.foothold(j).sole.y(), 1e-12);
  EXPECT_NEAR(t.foothold(4).angle, 8 * M_PI / 180, 1e-15);            // on the slope
  EXPECT_EQ(t.edges().size(), 1u);                                    // step 4 climbs one riser (step 5 is the last)
  // Each foothold is D_s from the last along the ground (a riser adds its height).
  EXPECT_NEAR((t.foothold(3).sole - t.foothold(2).sole).norm(), 0.5, 1e-12);
}

}  // namespace
