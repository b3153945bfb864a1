#pragma once
/// \file breakpoints.hpp
/// The gait breakpoints of the chapter (§2.1-2.5, eqs. (1)-(13)) for every step of a walk over
/// any terrain list, in world coordinates: per step the swing foot's five instants, foot angles
/// and ankle positions (eqs. (1)-(8)) and the hip's x and z breakpoints with their boundary
/// states (eqs. (9)-(13)), including the designed first and last steps. docs/method.md says how
/// each equation is read, where the printed ones are misprinted, and why. Interpolating the
/// breakpoints is GaitPlan's job (gait_plan.hpp).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <type_traits>
#include <vector>

#include "biped7/motion/curve.hpp"
#include "biped7/core/error.hpp"
#include "biped7/model/gait_params.hpp"
#include "biped7/model/model.hpp"
#include "biped7/core/planar.hpp"
#include "biped7/motion/spline.hpp"
#include "biped7/motion/terrain.hpp"

namespace biped7 {

/// The breakpoints of one swing (step k).
template <class Scalar>
struct SwingBreakpoints {
  int step = 0;
  Side side = Side::left;          ///< the swing foot
  Foothold<Scalar> start, end;     ///< f_k and f_(k+2)
  /// t_0, t_lift, t_peak, t_strike, t_flat in [s].
  std::array<Scalar, 5> time{};
  /// θ_a (chapter sense, positive toe-up) at t_0, t_lift, t_strike, t_flat in [rad].
  std::array<Scalar, 4> angle{};
  /// Ankle (x, z) at the five instants, in [m].
  std::array<Vector2<Scalar>, 5> ankle{};
  Vector2<Scalar> toe_pivot{Vector2<Scalar>::Zero()};   ///< the toe on the ground, [t_0, t_lift]
  Vector2<Scalar> heel_pivot{Vector2<Scalar>::Zero()};  ///< the heel on the ground, [t_strike, t_flat]
  Vector2<Scalar> ankle_from_toe{Vector2<Scalar>::Zero()};   ///< ankle − toe in the foot frame
  Vector2<Scalar> ankle_from_heel{Vector2<Scalar>::Zero()};  ///< ankle − heel in the foot frame
  /// The convex ground corners the stride passes over (stair nosings, crests), in walking
  /// order, and the ankle's height above each while the foot passes it, in [m]: H_st (the
  /// stairs' clearance) over a nosing, H_ao over a crest.
  std::vector<Vector2<Scalar>> nosings;
  std::vector<Scalar> nosing_clearance;
  Scalar clearance{0};  ///< H_st of the stairs the stride crosses (0 if none)

  /// Ankle position for foot angle θ_a while the foot turns about `pivot` (rigid rotation).
  static Vector2<Scalar> pivoted(const Vector2<Scalar>& pivot, const Vector2<Scalar>& offset,
                                 const Scalar& theta) {
    return pivot + rotate_pitch(Scalar(-theta), offset);
  }
};

/// A point on a curve: time, value, and optionally prescribed derivatives.
template <class Scalar>
struct TimedValue {
  Scalar time{0};
  Scalar value{0};
};

/// The breakpoints of one hip block (step k).
template <class Scalar>
struct HipBlock {
  int step = 0;
  Scalar t_begin{0}, t_end{0};  ///< [s]
  /// x breakpoints, first at t_begin, last at t_end (3, the middle one at lift-off, k T_c + T_d), in [m].
  std::vector<TimedValue<Scalar>> x;
  /// z breakpoints at t_begin and t_end, in [m].
  TimedValue<Scalar> z_begin{}, z_end{};
  /// The designed first step only: z still at its start value when the rear foot starts to
  /// turn (t_start), so that the long first block's curve cannot bulge (a Vandermonde
  /// polynomial over it otherwise lifts the hip out of reach on a slope).
  bool z_hold = false;
  /// The z breakpoint at t_mid = t_begin + (T_c + T_d)/2 (mid single support): z = plane(x_hip(t_mid)) + z_mid_height,
  /// the plane being the support foothold's surface.
  Scalar t_mid{0};
  Foothold<Scalar> support{};
  Scalar z_mid_height{0};  ///< H_max cos λ in [m]
  /// Velocity and acceleration at both ends (value unused).
  CurvePoint<Scalar> x_begin{}, x_end{}, z_begin_rate{}, z_end_rate{};

  /// Height of the support plane at world x, in [m].
  Scalar plane(const Scalar& x_world) const {
    using std::tan;
    return support.sole.y() + (x_world - support.sole.x()) * tan(support.angle);
  }
};

/// Huang's periodic hip state of a segment's steady step: velocity and acceleration at k T_c.
template <class Scalar>
struct SteadyHip {
  CurvePoint<Scalar> x{};  ///< value unused
  CurvePoint<Scalar> z{};
};

/// Every breakpoint of a walk.
template <class Scalar>
struct GaitBreakpoints {
  Terrain<Scalar> terrain;
  std::vector<SwingBreakpoints<Scalar>> swings;  ///< one per step
  std::vector<HipBlock<Scalar>> hip;             ///< one per step
  std::vector<SteadyHip<Scalar>> steady;         ///< one per terrain segment
  Scalar t_start{0};  ///< when step 0's swing foot starts turning about its toe, T_c − T_d, in [s]
  Scalar t_end{0};    ///< end of the walk, t_start + N T_c + T_d, in [s]

  /// Start of step k, t_start + k T_c, in [s] (step k's double support then lasts T_d).
  Scalar step_begin(int k) const noexcept { return t_start + Scalar(k) * tc; }
  /// Step k's lift-off, the end of its double support: step_begin(k) + T_d, in [s]. The feet,
  /// the hip, the plan's phase and the contact schedule all change at this one sum.
  Scalar lift_off(int k) const noexcept { return step_begin(k) + td; }
  Scalar tc{0};  ///< T_c in [s]
  Scalar td{0};  ///< T_d in [s]
};

/// The hip design variables of the optimizer (optimize.hpp) in the plan's scalar type: x_ed,
/// x_sd, H_min, H_max [m] and the torso pitch [rad]. By default the configuration's values; with
/// an automatic-differentiation Scalar they can be seeded, so that the whole walk carries its
/// derivatives with respect to them (the gradients of the optimizer). One exception: where the
/// designed start is limited by the legs' reach (its bisection below), the start position's
/// derivative is that of a fixed point between its bracket, not of the reach boundary.
template <class Scalar>
struct HipDesign {
  Scalar x_ed{0}, x_sd{0}, hip_height_min{0}, hip_height_max{0}, torso_pitch{0};

  static HipDesign of(const GaitParams& p) {
    return {Scalar(p.x_ed), Scalar(p.x_sd), Scalar(p.hip_height_min), Scalar(p.hip_height_max), Scalar(p.torso_pitch)};
  }
};

/// How far a leg may be stretched at the designed start, as a fraction of thigh + shank: the
/// knees stay bent, off the straight-knee singularity of the IK.
inline constexpr double start_reach_fraction = 0.95;

/// Huang's periodic hip state of the steady step of `segment` (see the file comment).
template <class Scalar>
SteadyHip<Scalar> steady_hip(const GaitParams& p, const TerrainSegment& segment,
                             const HipDesign<Scalar>& design) {
  using std::cos;
  using std::sin;
  using std::tan;
  const Scalar lambda = Scalar(segment.angle());
  const Scalar c = cos(lambda);
  const Scalar d = Scalar(p.step_length);
  const Scalar tc = Scalar(p.cycle_time);
  const Scalar td = Scalar(p.double_support_time);
  const Scalar xed = design.x_ed;
  const Scalar xsd = design.x_sd;
  // Eq. (9)/(10) for a rear sole at the origin, the support sole D_s further along the surface.
  const auto x = CubicSpline<Scalar>::periodic({Scalar(0), td, tc}, {xed * c, (d - xsd) * c, (d + xed) * c});
  const Scalar tmid = (tc + td) / Scalar(2);  // mid single support, see make_breakpoints
  const Scalar rise = segment.type == TerrainType::stairs ? Scalar(segment.riser) : Scalar(0);
  const Scalar hmin = design.hip_height_min * c;
  const Scalar hmax = design.hip_height_max * c;
  // Eqs. (11)-(13): H cos λ above the plane under the hip (the plane through both soles), on
  // stairs above the lower of the rear and front treads at k T_c (see make_breakpoints).
  const Scalar low = rise < Scalar(0) ? rise : Scalar(0);
  const auto z = CubicSpline<Scalar>::periodic(
      {Scalar(0), tmid, tc},
      {low + xed * sin(lambda) + hmin, rise + x.value(tmid) * tan(lambda) + hmax,
       rise + low + (d * c + xed * c) * tan(lambda) + hmin});
  SteadyHip<Scalar> s;
  const CurvePoint<Scalar> xs = x.evaluate(Scalar(0));
  const CurvePoint<Scalar> zs = z.evaluate(Scalar(0));
  s.x = {Scalar(0), xs.first, xs.second};
  s.z = {Scalar(0), zs.first, zs.second};
  return s;
}

/// Huang's periodic hip state at lift-off (k T_c + T_d) in a steady step, along the surface:
/// position from the rear sole [m], velocity [m/s], acceleration [m/s²]; the designed start
/// accelerates the hip to about that speed.
template <class Scalar>
CurvePoint<Scalar> steady_lift_off_state(const GaitParams& p, const HipDesign<Scalar>& design) {
  const Scalar d = Scalar(p.step_length);
  const Scalar td = Scalar(p.double_support_time);
  const Scalar xed = design.x_ed;
  const Scalar xsd = design.x_sd;
  const auto x = CubicSpline<Scalar>::periodic({Scalar(0), td, Scalar(p.cycle_time)}, {xed, d - xsd, d + xed});
  return x.evaluate(td);
}

namespace detail {

// The swing of step k (eqs. (1)-(8)): its five instants, foot angles, pivots and ankle
// breakpoints, the peak (eqs. (3)-(7)) and the ground corners it passes over.
template <class Scalar>
SwingBreakpoints<Scalar> swing_breakpoints(const Model& model, const GaitParams& p, const GaitBreakpoints<Scalar>& g,
                                           int k) {
  using std::cos;
  const Terrain<Scalar>& terrain = g.terrain;
  const int n = terrain.step_count();
  const Scalar tm = Scalar(p.ankle_peak_time);
  const Scalar d = Scalar(p.step_length);
  const Scalar qb = Scalar(p.lift_off_angle);
  const Scalar qf = Scalar(p.strike_angle);
  SwingBreakpoints<Scalar> w;
  w.step = k;
  w.side = k % 2 == 0 ? Side::left : Side::right;
  w.start = terrain.foothold(k);
  w.end = terrain.foothold(k + 2);
  const Foothold<Scalar>& support = terrain.foothold(k + 1);
  const Leg& leg = model.leg(w.side);
  const Vector2<Scalar> sole = leg.sole.cast<Scalar>();
  const Vector2<Scalar> toe = leg.toe.cast<Scalar>();
  const Vector2<Scalar> heel = leg.heel.cast<Scalar>();
  const Scalar t0 = g.step_begin(k);
  // The strike and the flat landing are step k + 1's start and its lift-off: the instants at
  // which the plan's support changes (gait_plan.hpp), so that it changes with the feet.
  w.time = {t0, g.lift_off(k), t0 + tm, g.step_begin(k + 1), g.lift_off(k + 1)};
  // Eqs. (1)-(2), θ_a positive toe-up.
  w.angle = {w.start.angle, w.start.angle - qb, w.end.angle + qf, w.end.angle};
  // The contact points of the rotations (eqs. (3)-(7) are these rotations).
  w.toe_pivot = w.start.point(toe - sole);
  w.heel_pivot = w.end.point(heel - sole);
  w.ankle_from_toe = -toe;
  w.ankle_from_heel = -heel;
  w.ankle[0] = w.start.point(-sole);
  w.ankle[1] = SwingBreakpoints<Scalar>::pivoted(w.toe_pivot, w.ankle_from_toe, w.angle[1]);
  w.ankle[3] = SwingBreakpoints<Scalar>::pivoted(w.heel_pivot, w.ankle_from_heel, w.angle[2]);
  w.ankle[4] = w.end.point(-sole);
  // The peak, eqs. (3)-(7): L_ao along the stride (scaled by stride / 2 D_s), H_ao cos λ up.
  const Scalar fraction = Scalar(p.ankle_peak_distance) / (Scalar(2) * d);
  const Vector2<Scalar> base = w.start.sole + (w.end.sole - w.start.sole) * fraction;
  // Over a crest (a slope change that bends down) the chord between the soles runs under the
  // ground: measure from whichever is higher.
  const Scalar ground = std::max(base.y(), terrain.height(base.x()));
  Scalar peak_z = ground + Scalar(p.ankle_peak_height) * cos(support.angle);
  // A stride over a riser: H_st above the highest tread it spans.
  for (int j : {k - 1, k}) {
    if (j < 0 || j >= n || terrain.riser_of_step(j) == Scalar(0)) continue;
    const TerrainSegment& stairs = p.terrain[static_cast<std::size_t>(terrain.segment_of_step(j))];
    const Scalar top = std::max({w.start.sole.y(), support.sole.y(), w.end.sole.y()});
    peak_z = std::max(peak_z, Scalar(top + Scalar(stairs.clearance)));
    w.clearance = std::max(w.clearance, Scalar(stairs.clearance));
  }
  // Corners the stride passes over: a stair nosing (H_st above it) or a crest (H_ao).
  for (const Vector2<Scalar>& corner : terrain.corners()) {
    if (!(corner.x() > w.start.sole.x() && corner.x() < w.end.sole.x())) continue;
    bool nosing = false;
    for (const Vector2<Scalar>& e : terrain.edges()) nosing = nosing || (e - corner).norm() < Scalar(1e-12);
    w.nosings.push_back(corner);
    w.nosing_clearance.push_back(nosing ? w.clearance : Scalar(p.ankle_peak_height));
  }
  w.ankle[2] = Vector2<Scalar>(base.x(), peak_z);
  return w;
}

// The hip blocks (eqs. (9)-(13)) of a walk whose swings and steady states are in `g`; see the
// file comment for the designed first and last steps.
template <class Scalar>
class HipBlocks {
 public:
  HipBlocks(const Model& model, const GaitParams& p, const HipDesign<Scalar>& design, const GaitBreakpoints<Scalar>& g)
      : model_(model), p_(p), g_(g), terrain_(g.terrain), xed_(design.x_ed), xsd_(design.x_sd),
        hmin_(design.hip_height_min), hmax_(design.hip_height_max),
        lift_(steady_lift_off_state<Scalar>(p, design)) {}

  // The block of step k.
  HipBlock<Scalar> block(int k) const {
    using std::cos;
    const int n = terrain_.step_count();
    const Scalar tc = Scalar(p_.cycle_time);
    const Scalar td = Scalar(p_.double_support_time);
    HipBlock<Scalar> b;
    b.step = k;
    const bool first = k == 0;
    const bool last = k == n - 1;  // the designed last step
    b.t_begin = first ? Scalar(0) : g_.step_begin(k);
    b.t_end = last ? g_.t_end : g_.step_begin(k + 1);
    const Scalar x0 = first ? start_x() : hip_x(k, xed_);
    b.x.push_back({b.t_begin, x0});
    b.x.push_back({g_.lift_off(k), hip_x(k + 1, -xsd_)});
    b.x.push_back({b.t_end, last ? hip_x(n, Scalar(0)) : hip_x(k + 1, xed_)});
    b.z_begin = {b.t_begin, first ? hip_z(0, (x0 - hip_x(0, Scalar(0))) / cos(terrain_.foothold(0).angle), hmin_)
                                  : boundary_z(k)};
    b.z_end = {b.t_end, last ? hip_z(n, Scalar(0), hmin_) : boundary_z(k + 1)};
    b.t_mid = g_.step_begin(k) + (tc + td) / Scalar(2);
    b.z_hold = first;
    b.support = terrain_.foothold(k + 1);
    b.z_mid_height = hmax_ * cos(b.support.angle);
    if (!first) {
      const SteadyHip<Scalar> s = boundary(k);
      b.x_begin = s.x;
      b.z_begin_rate = s.z;
    }
    if (!last) {
      const SteadyHip<Scalar> s = boundary(k + 1);
      b.x_end = s.x;
      b.z_end_rate = s.z;
    }
    return b;
  }

 private:
  // Hip x and z `along` the surface of foothold j from its sole point, `height` above it.
  Scalar hip_x(int j, const Scalar& along) const {
    using std::cos;
    const Foothold<Scalar>& f = terrain_.foothold(j);
    return f.sole.x() + along * cos(f.angle);
  }
  Scalar hip_z(int j, const Scalar& along, const Scalar& height) const {
    using std::cos;
    using std::sin;
    const Foothold<Scalar>& f = terrain_.foothold(j);
    return f.sole.y() + along * sin(f.angle) + height * cos(f.angle);
  }

  // Hip z at k T_c (k ≥ 1): H_min cos λ above the lower of the rear (f_k) and front (f_(k+1))
  // surfaces under the hip. Going up that is the rear one, as eq. (13) has it; going down it is
  // the front one: eq. (13) read literally for a descent keeps the hip a riser too high for the
  // front leg to reach the lower tread at heel strike. On a straight slope both planes agree.
  Scalar boundary_z(int k) const {
    using std::cos;
    using std::tan;
    const Scalar x = hip_x(k, xed_);
    Scalar best(0);
    for (int j : {k, k + 1}) {
      const Foothold<Scalar>& f = terrain_.foothold(j);
      const Scalar z = f.sole.y() + (x - f.sole.x()) * tan(f.angle) + hmin_ * cos(f.angle);
      if (j == k || z < best) best = z;
    }
    return best;
  }

  // The state at k T_c, 1 ≤ k ≤ N − 1: the segment's periodic one, or at a boundary between
  // two segments the mean of theirs.
  SteadyHip<Scalar> boundary(int k) const {
    const int a = terrain_.segment_of_step(k - 1);
    const int b = terrain_.segment_of_step(k);
    const SteadyHip<Scalar>& sa = g_.steady[static_cast<std::size_t>(a)];
    if (a == b) return sa;
    const SteadyHip<Scalar>& sb = g_.steady[static_cast<std::size_t>(b)];
    SteadyHip<Scalar> m;
    m.x = {Scalar(0), (sa.x.first + sb.x.first) / Scalar(2), (sa.x.second + sb.x.second) / Scalar(2)};
    m.z = {Scalar(0), (sa.z.first + sb.z.first) / Scalar(2), (sa.z.second + sb.z.second) / Scalar(2)};
    return m;
  }

  Vector2<Scalar> standing_ankle(Side side) const {
    return terrain_.foothold(side == Side::left ? 0 : 1).point(-model_.leg(side).sole.cast<Scalar>());
  }
  double start_reach(Side side) const {
    const Leg& leg = model_.leg(side);
    return start_reach_fraction * (leg.thigh_length() + leg.shank_length());
  }
  // The hip at the designed start x: H_min above the first foothold's surface.
  Vector2<Scalar> start_hip(const Scalar& x) const {
    using std::cos;
    const Foothold<Scalar>& f0 = terrain_.foothold(0);
    return Vector2<Scalar>(x, hip_z(0, (x - f0.sole.x()) / cos(f0.angle), hmin_));
  }
  bool reachable(const Scalar& x) const {
    const Vector2<Scalar> hip = start_hip(x);
    for (Side side : {Side::left, Side::right})
      if ((hip - standing_ankle(side)).norm() > Scalar(start_reach(side))) return false;
    return true;
  }

  // The designed start: the hip leaves rest with a steady acceleration over the first double
  // support, so it starts half the distance that its speed at lift-off would cover in that time
  // behind its position at lift-off, no farther back than both legs reach their flat feet with
  // the knees still bent (start_reach_fraction). The torso frame is at the hip joints.
  Scalar start_x() const {
    using std::cos;
    using std::tan;
    const Scalar td = Scalar(p_.double_support_time);
    const Scalar lift_scale = cos(terrain_.foothold(1).angle);  // along the surface to world x
    const Scalar lift_x = hip_x(1, -xsd_);
    const Scalar want = lift_x - lift_.first * lift_scale * (g_.t_start + td) / Scalar(2);
    if (reachable(want) || !reachable(lift_x)) return reachable(want) ? want : lift_x;
    Scalar behind = want, ahead = lift_x;  // bisect for the farthest reachable start
    for (int i = 0; i < 60; ++i) {
      const Scalar mid = (behind + ahead) / Scalar(2);
      (reachable(mid) ? ahead : behind) = mid;
    }
    if constexpr (std::is_floating_point_v<Scalar>) {
      return ahead;
    } else {
      // An automatic-differentiation Scalar (the optimizer's gradients): the bisection carries
      // no derivative of the reach boundary. The start x* solves F(x) = |hip(x) − ankle|² −
      // (0.95 L)² = 0 for the leg at its limit; one Newton step from x*'s value, with F in
      // Scalar, leaves the value (F ≈ 0) and gives dx*/dp = −F_p / F_x, the implicit
      // function's derivative. hip z is linear in x with slope tan λ (hip_z).
      const Scalar x(scalar_value(ahead));
      const Vector2<Scalar> hip = start_hip(x);
      Scalar f(0), fx(1);
      double worst = -1e300;
      for (Side side : {Side::left, Side::right}) {
        const double reach = start_reach(side);
        const Vector2<Scalar> v = hip - standing_ankle(side);
        if (scalar_value(Scalar(v.norm())) - reach > worst) {
          worst = scalar_value(Scalar(v.norm())) - reach;
          f = v.squaredNorm() - Scalar(reach * reach);
          fx = Scalar(2) * (v.x() + v.y() * tan(terrain_.foothold(0).angle));
        }
      }
      return Scalar(x - f / fx);
    }
  }

  const Model& model_;
  const GaitParams& p_;
  const GaitBreakpoints<Scalar>& g_;
  const Terrain<Scalar>& terrain_;
  Scalar xed_, xsd_, hmin_, hmax_;
  CurvePoint<Scalar> lift_;  // Huang's periodic hip state at lift-off
};

}  // namespace detail

/// Computes every breakpoint of the walk described by `params` for `model` (foot geometry from
/// the URDF's heel, toe and sole points; the legs may differ). Throws biped7::Error on a
/// parameter the breakpoints cannot be built from.
/// `design` replaces the hip variables of `p` (the overload below takes them from `p`).
template <class Scalar>
GaitBreakpoints<Scalar> make_breakpoints(const Model& model, const GaitParams& p, const HipDesign<Scalar>& design) {
  GaitBreakpoints<Scalar> g;
  g.terrain = Terrain<Scalar>(p);
  const int n = g.terrain.step_count();
  const Scalar td = Scalar(p.double_support_time);
  // The designed start (file comment): the first double support lasts T_c.
  g.tc = Scalar(p.cycle_time);
  g.td = td;
  g.t_start = g.tc - td;
  g.t_end = g.lift_off(n);
  for (const TerrainSegment& s : p.terrain) g.steady.push_back(steady_hip<Scalar>(p, s, design));
  for (int k = 0; k < n; ++k) g.swings.push_back(detail::swing_breakpoints(model, p, g, k));
  const detail::HipBlocks<Scalar> hip(model, p, design, g);
  for (int k = 0; k < n; ++k) g.hip.push_back(hip.block(k));
  return g;
}

/// The breakpoints with the hip variables of `p`.
template <class Scalar>
GaitBreakpoints<Scalar> make_breakpoints(const Model& model, const GaitParams& p) {
  return make_breakpoints<Scalar>(model, p, HipDesign<Scalar>::of(p));
}

}  // namespace biped7
