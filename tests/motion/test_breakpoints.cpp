// Tests of breakpoints.hpp: the swing and hip breakpoints of make_breakpoints against the
// chapter's closed forms (eqs. (2)-(4), (6), (7), (9)-(12)) as an independent witness of the
// rotation geometry, and the stair treads of eq. (13); and the footholds and ground of a combined
// path (terrain.hpp) the breakpoints stand on. The plan through them is tested in
// test_gait_plan.cpp.
#include <cmath>
#include <cstddef>

#include <gtest/gtest.h>

#include "biped7/motion/breakpoints.hpp"
#include "support/motion_fixtures.hpp"

namespace {

using namespace biped7;
using biped7::testing::table1_model;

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
