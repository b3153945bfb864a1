#pragma once
/// \file gait_plan.hpp
/// The gait plan: the breakpoints of breakpoints.hpp interpolated by cubic splines or
/// Vandermonde polynomials (GaitParams::interpolation, chapter §2.4), built once at
/// configuration time and evaluated per sample without allocation.
///
/// Per swing (step k, see breakpoints.hpp):
/// - the foot angle θ_a is one curve over [t_0, t_flat] through its four breakpoints, with zero
///   velocity (eq. (8)) and zero acceleration at both ends;
/// - while the toe (from t_0 to t_lift) or the heel (from t_strike to t_flat) is on the ground,
///   the ankle follows from θ_a by the rigid rotation of the foot about that point, so the
///   contact point does not slide and eq. (8)'s zero ankle velocities hold where θ̇_a = 0;
/// - in the air (t_lift to t_strike) ankle x and z are curves through lift-off, peak and strike,
///   with the velocity and acceleration of the rotations at both ends, so the ankle is C².
/// The hip x and z are one curve each over the whole walk, built block by block with the
/// boundary states of breakpoints.hpp (C² across steps and terrain segments). The torso pitch is
/// the configured constant torso_pitch (moving ZMP), or with zmp_mode: fixed the profile that the
/// auto detector of torso_balance.hpp finds so that the ZMP stays in zmp_region; where none
/// within the torso's range does, the plan throws biped7::InfeasibleError naming the step, the
/// time and how far out the ZMP stays.
/// A cubic spline meets a condition on velocity and acceleration at one end with one extra knot
/// in the end interval (spline.hpp); the Vandermonde fit takes them as extra rows (degree 6 for
/// an ankle swing, 7 for a foot angle, like the chapter's "sixth-order polynomial").
///
/// At construction the plan is sampled (every sample_period, at most 5 ms apart, and at every
/// breakpoint) and every sample's IK is solved: a step the legs cannot reach throws
/// biped7::InfeasibleError naming the parameter to blame, its value and the largest value the
/// legs reach, e.g. "step_length = 1.2 m is out of reach: the leg reaches at most 0.62 m at
/// hip_height_min = 0.6 m". A swing foot that would cut into the ground (a too low
/// ankle_peak_height or stair clearance) is refused the same way.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "biped7/motion/breakpoints.hpp"
#include "biped7/motion/curve.hpp"
#include "biped7/core/error.hpp"
#include "biped7/model/gait_params.hpp"
#include "biped7/motion/gait_sample.hpp"
#include "biped7/motion/ik.hpp"
#include "biped7/motion/kinematics.hpp"
#include "biped7/model/model.hpp"
#include "biped7/core/planar.hpp"
#include "biped7/motion/spline.hpp"
#include "biped7/walk/support_polygon.hpp"
#include "biped7/walk/torso_balance.hpp"
#include "biped7/motion/vandermonde.hpp"

namespace biped7 {

/// Fits one curve through `points` with velocity and acceleration `begin` / `end` (their
/// .value unused) at its ends, by the chosen interpolation. Configuration time.
template <class Scalar>
PiecewisePolynomial<Scalar> fit_with_ends(Interpolation interpolation,
                                          const std::vector<TimedValue<Scalar>>& points,
                                          const CurvePoint<Scalar>& begin, const CurvePoint<Scalar>& end,
                                          const std::string& what) {
  if (interpolation == Interpolation::spline) {
    std::vector<Scalar> t, y;
    for (const auto& p : points) {
      t.push_back(p.time);
      y.push_back(p.value);
    }
    return CubicSpline<Scalar>(t, y, SplineEnd<Scalar>::clamped2(begin.first, begin.second),
                               SplineEnd<Scalar>::clamped2(end.first, end.second), what)
        .curve();
  }
  std::vector<FitCondition<Scalar>> c;
  for (const auto& p : points) c.push_back({p.time, 0, p.value});
  const Scalar t0 = points.front().time;
  const Scalar t1 = points.back().time;
  c.push_back({t0, 1, begin.first});
  c.push_back({t0, 2, begin.second});
  c.push_back({t1, 1, end.first});
  c.push_back({t1, 2, end.second});
  return VandermondeFit<Scalar>(c, t0, t1, what).curve();
}

/// The first sample at which a plan fails, if any (see GaitPlan::check).
template <class Scalar>
struct PlanFailure {
  enum class Kind { reach, ground } kind = Kind::reach;
  LegIk<Scalar> ik{};      ///< for reach: the failing leg's report
  Side side = Side::left;  ///< for ground: the foot
  Scalar time{0};          ///< [s]
  Scalar depth{0};         ///< for ground: how far below the ground, [m]
};

/// How far below the ground a foot may be at a sample before the plan is refused, in [m]: 1 µm,
/// far below any physical meaning, above the rounding of the contact geometry (1e-16 m) and the
/// sub-micrometre third-order lift of a polynomial toe (Vandermonde) at lift-off.
inline constexpr double ground_tolerance = 1e-6;

/// The planned walk.
template <class Scalar>
class GaitPlan {
 public:
  /// Builds the plan; throws biped7::Error (invalid parameter) or biped7::InfeasibleError.
  GaitPlan(const Model& model, const GaitParams& params)
      : GaitPlan(model, params, true, HipDesign<Scalar>::of(params)) {}

  /// Builds without the feasibility check (used by it, and by tests that probe limits).
  static GaitPlan unchecked(const Model& model, const GaitParams& params) {
    return GaitPlan(model, params, false, HipDesign<Scalar>::of(params));
  }
  /// As unchecked, with the hip variables from `design` instead of `params` (optimize.hpp seeds
  /// them with automatic-differentiation scalars).
  static GaitPlan unchecked(const Model& model, const GaitParams& params, const HipDesign<Scalar>& design) {
    return GaitPlan(model, params, false, design);
  }

  const GaitParams& params() const noexcept { return params_; }
  const GaitBreakpoints<Scalar>& breakpoints() const noexcept { return bp_; }
  const Terrain<Scalar>& terrain() const noexcept { return bp_.terrain; }
  int step_count() const noexcept { return bp_.terrain.step_count(); }
  /// End of the walk, N T_c + T_d, in [s]; it starts at 0.
  Scalar duration() const noexcept { return bp_.t_end; }

  /// With zmp_mode fixed: the torso pitch profile [rad] that the auto detector found (the base
  /// pitch of evaluate()), and its report; empty with the moving ZMP.
  const PiecewisePolynomial<Scalar>& torso_pitch() const noexcept { return torso_; }
  const std::optional<TorsoBalanceReport>& torso_balance() const noexcept { return balance_report_; }

  /// The hip (base) curves over the whole walk.
  const PiecewisePolynomial<Scalar>& hip_x() const noexcept { return hip_x_; }
  const PiecewisePolynomial<Scalar>& hip_z() const noexcept { return hip_z_; }
  /// The curves of swing k: foot angle θ_a over [t_0, t_flat], ankle x and z over [t_lift, t_strike].
  const PiecewisePolynomial<Scalar>& foot_angle(int k) const noexcept { return swing(k).theta; }
  /// The ankle z breakpoints of swing k: lift-off, the peak, strike and any stair-nosing
  /// crossings (breakpoints.hpp), in time order.
  const std::vector<TimedValue<Scalar>>& swing_z_points(int k) const noexcept { return swing(k).ankle_z_points; }
  /// The time at which swing k hands over from the toe curves to the heel curves (t_peak).
  const Scalar& swing_split(int k) const noexcept { return swing(k).split; }

  /// The output sample times: 0, sample_period, 2 sample_period, … and the end of the walk.
  std::vector<Scalar> sample_times() const { return times_every(Scalar(params_.sample_period)); }

  /// The sample at `t` [s] (clamped to [0, duration()]). No allocation, never throws.
  void evaluate(const Scalar& t_in, GaitSample<Scalar>& out) const noexcept;

  /// Samples the plan (every `period`, and at every breakpoint) and returns the first sample
  /// whose IK fails or where a foot is more than ground_tolerance below the ground.
  std::optional<PlanFailure<Scalar>> check(const Model& model, const Scalar& period) const;

  /// How far the sole (heel to toe) of a foot in state `foot` is above the ground, in [m].
  Scalar foot_clearance(const Model& model, const FootState<Scalar>& foot, Side side) const noexcept;

 private:
  // The curves of one swing: the foot angle; the toe (x, z) from lift-off to the split time
  // (the peak), the heel (x, z) from there to the strike; and the ankle z breakpoints used.
  struct SwingCurves {
    PiecewisePolynomial<Scalar> theta, toe_x, toe_z, heel_x, heel_z;
    Scalar split{0};
    std::vector<TimedValue<Scalar>> ankle_z_points;
    FootState<Scalar> landed;  // after the strike: flat at ankle[4], pitch −angle[3], at rest
  };

  // `design`: the hip variables (HipDesign::of(params), or seeded for gradients). `balance`: with
  // zmp_mode fixed, find the torso profile (the feasibility bisection of require_feasible builds
  // its probe plans without it: the torso does not move the legs).
  GaitPlan(const Model& model, const GaitParams& params, bool checked, const HipDesign<Scalar>& design,
           bool balance = true);

  const SwingCurves& swing(int k) const noexcept { return swings_[static_cast<std::size_t>(k)]; }

  std::vector<Scalar> times_every(const Scalar& period) const;

  // The ankle from a point of the foot: ankle = c + R(p) o with o the ankle's offset from that
  // point in the foot frame and p = −θ_a the foot pitch; c (with its rates) is the point's
  // world motion (zero rates for a contact point on the ground).
  static void ankle_from(const CurvePoint<Scalar>& theta, const Vector2<Scalar>& offset, const Vector2<Scalar>& c,
                         const Vector2<Scalar>& cv, const Vector2<Scalar>& ca, Vector2<Scalar>& pos,
                         Vector2<Scalar>& vel, Vector2<Scalar>& acc) noexcept {
    using std::cos;
    using std::sin;
    const Scalar p = -theta.value;
    ankle_from(theta, cos(p), sin(p), offset, c, cv, ca, pos, vel, acc);
  }
  // The same with cos p and sin p given (the foot state has them: one sincos a foot).
  static void ankle_from(const CurvePoint<Scalar>& theta, const Scalar& cos_p, const Scalar& sin_p,
                         const Vector2<Scalar>& offset, const Vector2<Scalar>& c, const Vector2<Scalar>& cv,
                         const Vector2<Scalar>& ca, Vector2<Scalar>& pos, Vector2<Scalar>& vel,
                         Vector2<Scalar>& acc) noexcept {
    const Scalar pd = -theta.first;
    const Scalar pdd = -theta.second;
    // R(p) o and dR/dp o = ((R o)_z, −(R o)_x), as rotate_pitch and rotate_pitch_derivative.
    const Vector2<Scalar> r(offset.x() * cos_p + offset.y() * sin_p, -offset.x() * sin_p + offset.y() * cos_p);
    const Vector2<Scalar> rd(r.y(), -r.x());
    pos = c + r;
    vel = cv + rd * pd;
    acc = ca + rd * pdd - r * (pd * pd);
  }
  // The inverse: the motion of the foot point at offset −o from the ankle.
  static void point_from(const CurvePoint<Scalar>& theta, const Vector2<Scalar>& offset, const Vector2<Scalar>& a,
                         const Vector2<Scalar>& av, const Vector2<Scalar>& aa, Vector2<Scalar>& pos,
                         Vector2<Scalar>& vel, Vector2<Scalar>& acc) noexcept {
    Vector2<Scalar> r, rv, ra;
    const Vector2<Scalar> zero = Vector2<Scalar>::Zero();
    ankle_from(theta, offset, zero, zero, zero, r, rv, ra);  // R(p) o and its rates
    pos = a - r;
    vel = av - rv;
    acc = aa - ra;
  }

  // First time in [t0, t1] at which an increasing curve reaches `target` (bisection), if any.
  static std::optional<Scalar> reach_time(const PiecewisePolynomial<Scalar>& c, const Scalar& target,
                                          Scalar t0, Scalar t1);

  void build(const Model& model);

  void evaluate_foot(Side side, int k, const Scalar& t, FootState<Scalar>& f) const noexcept;

  // Feasibility at configuration time (see the file comment).
  void require_feasible(const Model& model) const;

  // The fixed ZMP: the torso profile of torso_balance.hpp (zmp_mode fixed).
  void balance_torso(const Model& model);

  GaitParams params_;
  Scalar torso_pitch_{0};  // the design's, [rad]
  GaitBreakpoints<Scalar> bp_;
  std::vector<SwingCurves> swings_;
  PiecewisePolynomial<Scalar> hip_x_, hip_z_;
  std::array<FootState<Scalar>, 2> standing_{};  // each foot where the walk starts, at rest
  PiecewisePolynomial<Scalar> torso_;  // the fixed-ZMP torso pitch; empty: the constant torso_pitch
  std::optional<TorsoBalanceReport> balance_report_;
};

template <class Scalar>
void GaitPlan<Scalar>::evaluate(const Scalar& t_in, GaitSample<Scalar>& out) const noexcept {
  using std::floor;
  const Scalar t = t_in < Scalar(0) ? Scalar(0) : (t_in > bp_.t_end ? bp_.t_end : t_in);
  out.time = t;
  const int n = step_count();
  const Scalar tc = Scalar(params_.cycle_time);
  // Step k begins at t_start + k T_c; the designed first double support runs from t = 0.
  int k = static_cast<int>(floor(scalar_value(Scalar((t - bp_.t_start) / tc))));
  if (k < 0) k = 0;
  if (k > 0 && bp_.step_begin(k) > t) --k;  // guard the rounding of (t − t_start) / T_c
  if (k >= n) {
    out.step = n;
    out.phase = Phase::double_support;
    out.support = bp_.swings.back().side;
  } else {
    out.step = k;
    out.phase = t - bp_.step_begin(k) < Scalar(params_.double_support_time) ? Phase::double_support
                                                                        : Phase::single_support;
    out.support = other(bp_.swings[static_cast<std::size_t>(k)].side);
  }
  const int k_now = k >= n ? n - 1 : k;
  for (Side side : {Side::left, Side::right}) {
    const int parity = side == Side::left ? 0 : 1;
    const int ks = k_now % 2 == parity ? k_now : k_now - 1;
    evaluate_foot(side, ks, t, out.foot(side));
  }
  const CurvePoint<Scalar> x = hip_x_.evaluate(t);
  const CurvePoint<Scalar> z = hip_z_.evaluate(t);
  out.base.position = Vector2<Scalar>(x.value, z.value);
  out.base.velocity = Vector2<Scalar>(x.first, z.first);
  out.base.acceleration = Vector2<Scalar>(x.second, z.second);
  if (torso_.empty()) {
    out.base.pitch = torso_pitch_;
    out.base.pitch_d = Scalar(0);
    out.base.pitch_dd = Scalar(0);
  } else {
    const CurvePoint<Scalar> p = torso_.evaluate(t);
    out.base.pitch = p.value;
    out.base.pitch_d = p.first;
    out.base.pitch_dd = p.second;
  }
}

template <class Scalar>
std::optional<PlanFailure<Scalar>> GaitPlan<Scalar>::check(const Model& model, const Scalar& period) const {
  std::vector<Scalar> times = times_every(period);
  for (const auto& w : bp_.swings) times.insert(times.end(), w.time.begin(), w.time.end());
  for (const auto& b : bp_.hip) times.push_back(b.t_mid);
  std::sort(times.begin(), times.end());
  GaitSample<Scalar> s;
  JointMotion<Scalar> j;
  for (const Scalar& t : times) {
    evaluate(t, s);
    if (solve_ik(model, s, j) != IkStatus::ok) {
      PlanFailure<Scalar> f;
      f.kind = PlanFailure<Scalar>::Kind::reach;
      f.ik = j.legs[0].status != IkStatus::ok ? j.legs[0] : j.legs[1];
      f.time = t;
      return f;
    }
    for (Side side : {Side::left, Side::right}) {
      const Scalar gap = foot_clearance(model, s.foot(side), side);
      if (gap < -Scalar(ground_tolerance)) {
        PlanFailure<Scalar> f;
        f.kind = PlanFailure<Scalar>::Kind::ground;
        f.side = side;
        f.time = t;
        f.depth = -gap;
        return f;
      }
    }
  }
  return std::nullopt;
}

template <class Scalar>
Scalar GaitPlan<Scalar>::foot_clearance(const Model& model, const FootState<Scalar>& foot, Side side) const noexcept {
  const Leg& leg = model.leg(side);
  const Vector2<Scalar> heel = foot.ankle + rotate_pitch(foot.pitch, Vector2<Scalar>(leg.heel.cast<Scalar>()));
  const Vector2<Scalar> toe = foot.ankle + rotate_pitch(foot.pitch, Vector2<Scalar>(leg.toe.cast<Scalar>()));
  return bp_.terrain.clearance(heel, toe);
}

template <class Scalar>
GaitPlan<Scalar>::GaitPlan(const Model& model, const GaitParams& params, bool checked,
                           const HipDesign<Scalar>& design, bool balance)
    : params_(params), torso_pitch_(design.torso_pitch) {
  validate(params);
  bp_ = make_breakpoints<Scalar>(model, params, design);
  build(model);
  for (Side side : {Side::left, Side::right}) {
    const Foothold<Scalar>& f = bp_.terrain.foothold(side == Side::left ? 0 : 1);
    const Vector2<Scalar> sole = model.leg(side).sole.cast<Scalar>();
    FootState<Scalar>& standing = standing_[static_cast<std::size_t>(side)];
    standing.ankle = f.sole + rotate_pitch(Scalar(-f.angle), Vector2<Scalar>(-sole));
    standing.set_pitch(Scalar(-f.angle));
  }
  if (checked) require_feasible(model);
  if (balance && params_.zmp_mode == ZmpMode::fixed) balance_torso(model);
}

template <class Scalar>
std::vector<Scalar> GaitPlan<Scalar>::times_every(const Scalar& period) const {
  std::vector<Scalar> t;
  for (long i = 0;; ++i) {
    const Scalar ti = Scalar(static_cast<double>(i)) * period;
    if (ti > bp_.t_end - period * Scalar(1e-9)) break;
    t.push_back(ti);
  }
  t.push_back(bp_.t_end);
  return t;
}

template <class Scalar>
std::optional<Scalar> GaitPlan<Scalar>::reach_time(const PiecewisePolynomial<Scalar>& c, const Scalar& target,
                                        Scalar t0, Scalar t1) {
  if (c.evaluate(t0).value > target || c.evaluate(t1).value < target) return std::nullopt;
  for (int i = 0; i < 80; ++i) {
    const Scalar mid = (t0 + t1) / Scalar(2);
    (c.evaluate(mid).value < target ? t0 : t1) = mid;
  }
  return (t0 + t1) / Scalar(2);
}

template <class Scalar>
void GaitPlan<Scalar>::build(const Model& model) {
  const Interpolation interp = params_.interpolation;
  const CurvePoint<Scalar> rest{};
  for (const SwingBreakpoints<Scalar>& w : bp_.swings) {
    SwingCurves c;
    const std::string name = std::string(side_name(w.side)) + " foot, step " + std::to_string(w.step);
    c.theta = fit_with_ends<Scalar>(interp,
                                    {{w.time[0], w.angle[0]}, {w.time[1], w.angle[1]},
                                     {w.time[3], w.angle[2]}, {w.time[4], w.angle[3]}},
                                    rest, rest, name + " angle");
    const CurvePoint<Scalar> th_lift = c.theta.evaluate(w.time[1]);
    const CurvePoint<Scalar> th_strike = c.theta.evaluate(w.time[3]);
    const Vector2<Scalar> zero = Vector2<Scalar>::Zero();
    // The ankle's motion at lift-off and strike: rigid rotation about toe and heel.
    Vector2<Scalar> p_lift, v_lift, a_lift, p_strike, v_strike, a_strike;
    ankle_from(th_lift, w.ankle_from_toe, w.toe_pivot, zero, zero, p_lift, v_lift, a_lift);
    ankle_from(th_strike, w.ankle_from_heel, w.heel_pivot, zero, zero, p_strike, v_strike, a_strike);
    const auto rate = [](const Vector2<Scalar>& v, const Vector2<Scalar>& a, int axis) {
      return CurvePoint<Scalar>{Scalar(0), v[axis], a[axis]};
    };
    // A first ankle fit through lift-off, peak and strike (eqs. (3)-(7)).
    const PiecewisePolynomial<Scalar> ankle_x = fit_with_ends<Scalar>(
        interp, {{w.time[1], w.ankle[1].x()}, {w.time[2], w.ankle[2].x()}, {w.time[3], w.ankle[3].x()}},
        rate(v_lift, a_lift, 0), rate(v_strike, a_strike, 0), name + " ankle x");
    c.ankle_z_points = {{w.time[1], w.ankle[1].y()}, {w.time[2], w.ankle[2].y()}, {w.time[3], w.ankle[3].y()}};
    // Stair nosings: H_st above each when the toe reaches it and when the heel leaves it.
    const Leg& leg = model.leg(w.side);
    for (std::size_t e = 0; e < w.nosings.size(); ++e) {
      const Vector2<Scalar>& nose = w.nosings[e];
      for (const Scalar& target : {Scalar(nose.x() - Scalar(leg.toe.x())), Scalar(nose.x() - Scalar(leg.heel.x()))}) {
        const std::optional<Scalar> t = reach_time(ankle_x, target, w.time[1], w.time[3]);
        if (!t) continue;
        bool near = false;
        for (const auto& q : c.ankle_z_points) near = near || std::abs(scalar_value(Scalar(q.time - *t))) < 0.02;
        if (!near) c.ankle_z_points.push_back({*t, nose.y() + w.nosing_clearance[e]});
      }
    }
    std::sort(c.ankle_z_points.begin(), c.ankle_z_points.end(),
              [](const TimedValue<Scalar>& a, const TimedValue<Scalar>& b) { return a.time < b.time; });
    const PiecewisePolynomial<Scalar> ankle_z = fit_with_ends<Scalar>(
        interp, c.ankle_z_points, rate(v_lift, a_lift, 1), rate(v_strike, a_strike, 1), name + " ankle z");
    // Refit as the toe before the split and the heel after it, so that the point leaving or
    // joining the ground starts or ends as a pure cubic (zero velocity and acceleration) and
    // rises from the ground rather than dipping into it; the ankle is unchanged at every
    // breakpoint and C² at the split, where it takes the first fit's motion.
    c.split = w.time[2];
    const CurvePoint<Scalar> th_split = c.theta.evaluate(c.split);
    const CurvePoint<Scalar> ax = ankle_x.evaluate(c.split);
    const CurvePoint<Scalar> az = ankle_z.evaluate(c.split);
    const Vector2<Scalar> ap(ax.value, az.value), av(ax.first, az.first), aa(ax.second, az.second);
    for (int half = 0; half < 2; ++half) {
      const Vector2<Scalar>& offset = half == 0 ? w.ankle_from_toe : w.ankle_from_heel;
      const Vector2<Scalar>& pivot = half == 0 ? w.toe_pivot : w.heel_pivot;
      Vector2<Scalar> cp, cv, ca;
      point_from(th_split, offset, ap, av, aa, cp, cv, ca);
      const Scalar t_ground = half == 0 ? w.time[1] : w.time[3];
      const CurvePoint<Scalar> rest_point{};
      for (int axis = 0; axis < 2; ++axis) {
        std::vector<TimedValue<Scalar>> pts;
        pts.push_back({t_ground, pivot[axis]});
        if (axis == 1)
          for (const auto& q : c.ankle_z_points) {
            if (!(q.time > std::min(t_ground, c.split) && q.time < std::max(t_ground, c.split))) continue;
            // The ankle breakpoint, carried to the toe or heel with the foot's pitch then.
            const Scalar pitch = -c.theta.evaluate(q.time).value;
            pts.push_back({q.time, q.value - rotate_pitch(pitch, offset).y()});
          }
        pts.push_back({c.split, cp[axis]});
        if (half == 1) std::reverse(pts.begin(), pts.end());
        std::sort(pts.begin(), pts.end(),
                  [](const TimedValue<Scalar>& a, const TimedValue<Scalar>& b) { return a.time < b.time; });
        const CurvePoint<Scalar> at_split{Scalar(0), cv[axis], ca[axis]};
        PiecewisePolynomial<Scalar> curve =
            half == 0 ? fit_with_ends<Scalar>(interp, pts, rest_point, at_split,
                                              name + (axis == 0 ? " toe x" : " toe z"))
                      : fit_with_ends<Scalar>(interp, pts, at_split, rest_point,
                                              name + (axis == 0 ? " heel x" : " heel z"));
        (half == 0 ? (axis == 0 ? c.toe_x : c.toe_z) : (axis == 0 ? c.heel_x : c.heel_z)) = std::move(curve);
      }
    }
    c.landed.ankle = w.ankle[4];
    c.landed.set_pitch(-w.angle[3]);
    swings_.push_back(std::move(c));
  }
  for (const HipBlock<Scalar>& b : bp_.hip) {
    const std::string name = "hip, step " + std::to_string(b.step);
    const PiecewisePolynomial<Scalar> x = fit_with_ends<Scalar>(interp, b.x, b.x_begin, b.x_end, name + " x");
    hip_x_.append(x);
    const Scalar z_mid = b.plane(x.evaluate(b.t_mid).value) + b.z_mid_height;
    std::vector<TimedValue<Scalar>> z{b.z_begin, {b.t_mid, z_mid}, b.z_end};
    if (b.z_hold) z.insert(z.begin() + 1, {bp_.t_start, b.z_begin.value});
    hip_z_.append(fit_with_ends<Scalar>(interp, z, b.z_begin_rate, b.z_end_rate, name + " z"));
  }
}

template <class Scalar>
void GaitPlan<Scalar>::evaluate_foot(Side side, int k, const Scalar& t, FootState<Scalar>& f) const noexcept {
  if (k < 0 || t < bp_.swings[static_cast<std::size_t>(k)].time[0]) {
    // before its first swing (or, in the designed first double support, before it starts to
    // turn about its toe): standing where it started
    f = standing_[static_cast<std::size_t>(side)];
    return;
  }
  const SwingBreakpoints<Scalar>& w = bp_.swings[static_cast<std::size_t>(k)];
  const SwingCurves& c = swings_[static_cast<std::size_t>(k)];
  if (t >= w.time[4]) {  // landed and flat
    f = c.landed;
    return;
  }
  // Turning on the toe, swinging or turning on the heel: ankle_from sets the ankle's motion.
  f.on_ground = true;
  const CurvePoint<Scalar> th = c.theta.evaluate(t);
  f.set_pitch(-th.value);  // one sincos, which ankle_from's rotations below share
  f.pitch_d = -th.first;
  f.pitch_dd = -th.second;
  const Vector2<Scalar> zero = Vector2<Scalar>::Zero();
  if (t <= w.time[1]) {  // on the toe: rigid rotation about it
    ankle_from(th, f.pitch_cos, f.pitch_sin, w.ankle_from_toe, w.toe_pivot, zero, zero, f.ankle, f.ankle_d, f.ankle_dd);
    return;
  }
  if (t >= w.time[3]) {  // on the heel
    ankle_from(th, f.pitch_cos, f.pitch_sin, w.ankle_from_heel, w.heel_pivot, zero, zero, f.ankle, f.ankle_d, f.ankle_dd);
    return;
  }
  f.on_ground = false;
  const bool toe = t <= c.split;
  const CurvePoint<Scalar> x = (toe ? c.toe_x : c.heel_x).evaluate(t);
  const CurvePoint<Scalar> z = (toe ? c.toe_z : c.heel_z).evaluate(t);
  ankle_from(th, f.pitch_cos, f.pitch_sin, toe ? w.ankle_from_toe : w.ankle_from_heel, Vector2<Scalar>(x.value, z.value),
             Vector2<Scalar>(x.first, z.first), Vector2<Scalar>(x.second, z.second), f.ankle, f.ankle_d,
             f.ankle_dd);
}

template <class Scalar>
void GaitPlan<Scalar>::require_feasible(const Model& model) const {
  const Scalar period = std::min(Scalar(params_.sample_period), Scalar(0.005));
  const std::optional<PlanFailure<Scalar>> failure = check(model, period);
  if (!failure) return;
  const auto feasible = [&](const GaitParams& p) {
    try {
      validate(p);
      return !GaitPlan(model, p, false, HipDesign<Scalar>::of(p), false).check(model, period).has_value();
    } catch (const Error&) {
      return false;
    }
  };
  // Largest value of a parameter in [lo, hi] that is feasible (lo feasible, hi not).
  const auto largest = [&](double lo, double hi, auto&& with) {
    for (int i = 0; i < 40 && hi - lo > 1e-4; ++i) {
      const double mid = (lo + hi) / 2;
      (feasible(with(mid)) ? lo : hi) = mid;
    }
    return lo;
  };
  const auto mm = [](double v) { return format_value(std::floor(v * 1000 + 1e-9) / 1000); };
  const std::string at_hip = " at hip_height_min = " + format_value(params_.hip_height_min) + " m";
  if (failure->kind == PlanFailure<Scalar>::Kind::reach) {
    // A stair riser the legs cannot climb: blame it if the same walk on flat treads works.
    for (std::size_t i = 0; i < params_.terrain.size(); ++i) {
      const TerrainSegment& s = params_.terrain[i];
      if (s.type != TerrainType::stairs || s.riser == 0) continue;
      const auto with = [&](double h) {
        GaitParams q = params_;
        q.terrain[i].riser = s.riser > 0 ? h : -h;
        return q;
      };
      if (!feasible(with(0))) continue;
      const double best = largest(0, std::abs(s.riser), with);
      const std::string key = "terrain[" + std::to_string(i) + "].riser";
      throw InfeasibleError(key, format_value(s.riser) + " m",
                            key + " = " + format_value(s.riser) +
                                " m is out of reach: the leg reaches at most " + mm(best) + " m" + at_hip);
    }
    // The step length, down to the shortest that validate() allows.
    const double shortest = params_.x_ed + params_.x_sd + 1e-3;
    const auto with_d = [&](double d) {
      GaitParams q = params_;
      q.step_length = d;
      q.ankle_peak_distance = params_.ankle_peak_distance * d / params_.step_length;
      return q;
    };
    if (shortest < params_.step_length && feasible(with_d(shortest))) {
      const double best = largest(shortest, params_.step_length, with_d);
      throw InfeasibleError("step_length", format_value(params_.step_length) + " m",
                            "step_length = " + format_value(params_.step_length) +
                                " m is out of reach: the leg reaches at most " + mm(best) + " m" + at_hip);
    }
    const LegIk<Scalar>& ik = failure->ik;
    throw InfeasibleError(
        "hip_height_max", format_value(params_.hip_height_max) + " m",
        "the gait is out of reach at t = " + format_value(scalar_value(failure->time)) + " s: the " +
            side_name(ik.side) + " leg is asked to span " + mm(scalar_value(ik.distance)) + " m (" +
            to_string(ik.status) + "), its reach is " + mm(scalar_value(ik.reach)) +
            " m; check hip_height_min = " + format_value(params_.hip_height_min) + " m, hip_height_max = " +
            format_value(params_.hip_height_max) + " m, x_ed and x_sd");
  }
  throw InfeasibleError(
      "ankle_peak_height", format_value(params_.ankle_peak_height) + " m",
      "ankle_peak_height = " + format_value(params_.ankle_peak_height) + " m: the " + side_name(failure->side) +
          " foot would go " + format_value(scalar_value(failure->depth)) + " m into the ground at t = " +
          format_value(scalar_value(failure->time)) +
          " s; " +
          (params_.interpolation == Interpolation::vandermonde
               ? std::string("the Vandermonde polynomials of this swing oscillate, use interpolation: spline")
               : std::string("raise ankle_peak_height (or the stairs' clearance)")));
}

// The fixed ZMP (torso_balance.hpp): the per-sample terms of eq. (30) apart from the torso
// pitch, the target regions and the torso range, then the auto detector.
template <class Scalar>
void GaitPlan<Scalar>::balance_torso(const Model& model) {
  for (Side side : {Side::left, Side::right})
    if (!model.leg(side).hip_origin.isZero())
      throw Error("zmp_mode", "fixed",
                  std::string("zmp_mode = fixed needs the hip joints at the torso frame's origin (CONVENTIONS.md), so "
                              "that the legs' motion does not depend on the torso pitch; the URDF puts ") +
                      side_name(side) + "_hip at (" + format_value(model.leg(side).hip_origin.x()) + ", " +
                      format_value(model.leg(side).hip_origin.y()) + ") m");
  const auto d = [](const Scalar& v) { return scalar_value(v); };
  const auto d2 = [&](const Vector2<Scalar>& v) { return Vector2d(d(v.x()), d(v.y())); };
  const TorsoBody body{model.torso.mass, model.torso.inertia, model.torso.com, params_.gravity};
  std::vector<TorsoZmpTerms> terms;
  GaitSample<Scalar> s;
  JointMotion<Scalar> joints;
  RobotKinematics<Scalar> kin;
  double range_lo = -torso_pitch_limit, range_hi = torso_pitch_limit;
  const std::string region = zmp_region_text(params_.zmp_region);
  for (const Scalar& t : sample_times()) {
    evaluate(t, s);  // constant torso pitch: the legs' motion does not depend on it
    if (solve_ik(model, s, joints) != IkStatus::ok) {
      require_feasible(model);  // names the parameter to blame
      throw InfeasibleError("walk", "t = " + format_value(d(t)) + " s",
                            "a leg cannot reach at t = " + format_value(d(t)) + " s");
    }
    forward_kinematics(model, s, joints, kin);
    TorsoZmpTerms tm;
    tm.time = d(t);
    tm.step = s.step;
    tm.phase = s.phase;
    // Contacts as the walk finds them (walk.hpp): the heel and toe on the terrain; in single
    // support only the stance foot.
    Vector2d points[4];
    int n = 0;
    bool contact[2] = {false, false};
    double foot_rear[2] = {0, 0};
    for (Side side : {Side::left, Side::right}) {
      const auto k = static_cast<std::size_t>(side);
      if (!s.foot(side).on_ground) continue;
      if (s.phase == Phase::single_support && side != s.support) continue;
      for (const Vector2<Scalar>* p : {&kin.heel[k], &kin.toe[k]})
        if (std::abs(d(p->y() - bp_.terrain.height(p->x()))) < 1e-7) {
          points[n++] = d2(*p);
          contact[k] = true;
        }
    }
    if (n == 0) {
      throw InfeasibleError("walk", "t = " + format_value(d(t)) + " s",
                            "no foot touches the ground at t = " + format_value(d(t)) + " s");
    }
    const SupportPolygon<double> polygon = hull_along(points, n, Vector2d(1, 0));
    const double length = polygon.length();
    tm.line_point = polygon.rear;
    tm.line_tangent = length > 0 ? Vector2d((polygon.front - polygon.rear) / length) : Vector2d(1, 0);
    tm.polygon_length = length;
    // The legs' share of eq. (30) (zmp.hpp): Σ m (a − g⃗) and its moment with Σ I α.
    for (std::size_t i = 1; i < link_count; ++i) {
      const LinkInertia& b = link_inertia(model, static_cast<LinkId>(i));
      const LinkState<Scalar>& l = kin.links[i];
      const Vector2d f(b.mass * d(l.com_acceleration.x()), b.mass * (d(l.com_acceleration.y()) + params_.gravity));
      tm.legs_force += f;
      tm.legs_moment += d(l.com.y()) * f.x() - d(l.com.x()) * f.y() + b.inertia * d(l.alpha);
    }
    tm.hip = d2(s.base.position);
    tm.hip_acceleration = d2(s.base.acceleration);
    // The target region along the polygon line (torso_balance.hpp): in single support the
    // region on the stance foot, widening to the heel over the first and to the toe over the
    // last zmp_handover_time of the phase; in double support the span between the feet.
    const ZmpRegion& want = params_.zmp_region;
    if (s.phase == Phase::single_support) {
      const double sole = along_polygon(polygon, d2(kin.sole[static_cast<std::size_t>(s.support)]));
      const double lo = want.automatic ? auto_region_inset * length : std::max(0.0, sole + want.min);
      const double hi = want.automatic ? (1 - auto_region_inset) * length : std::min(length, sole + want.max);
      if (!(lo < hi)) {
        const Leg& leg = model.leg(s.support);
        throw InfeasibleError("zmp_region", region,
                              "zmp_region = " + region + " lies outside the stance foot at t = " +
                                  format_value(d(t)) + " s (step " + std::to_string(s.step) +
                                  ", single support): the sole spans " +
                                  format_value(leg.heel.x() - leg.sole.x()) + " m to " +
                                  format_value(leg.toe.x() - leg.sole.x()) + " m from the ankle");
      }
      const double t_single = d(t) - (d(bp_.step_begin(s.step)) + params_.double_support_time);
      const double t_left = d(bp_.step_begin(s.step + 1)) - d(t);
      const double handover = std::min(zmp_handover_time, 0.25 * (params_.cycle_time - params_.double_support_time));
      tm.lo = lo * std::clamp(t_single / handover, 0.0, 1.0);
      tm.hi = length - (length - hi) * std::clamp(t_left / handover, 0.0, 1.0);
    } else if (want.automatic) {
      tm.lo = 0;
      tm.hi = length;
    } else {
      for (std::size_t k = 0; k < 2; ++k)
        foot_rear[k] = std::min(along_polygon(polygon, d2(kin.heel[k])), along_polygon(polygon, d2(kin.toe[k])));
      const bool both = contact[0] && contact[1];
      const std::size_t rear = both ? (foot_rear[0] <= foot_rear[1] ? 0 : 1) : (contact[0] ? 0 : 1);
      const std::size_t front = both ? 1 - rear : rear;
      tm.lo = std::max(0.0, along_polygon(polygon, d2(kin.sole[rear])) + want.min);
      tm.hi = std::min(length, along_polygon(polygon, d2(kin.sole[front])) + want.max);
      if (!(tm.lo <= tm.hi))
        throw InfeasibleError("zmp_region", region,
                              "zmp_region = " + region + " lies outside the support polygon at t = " +
                                  format_value(d(t)) + " s (step " + std::to_string(s.step) +
                                  ", double support)");
    }
    // The torso range: both hip joints within their URDF limits (hip = thigh pitch − θ).
    for (Side side : {Side::left, Side::right}) {
      const JointLimits& hip = model.leg(side).limits[0];
      const double thigh = d(joints.legs[static_cast<std::size_t>(side)].thigh_pitch);
      range_lo = std::max(range_lo, thigh - hip.upper);
      range_hi = std::min(range_hi, thigh - hip.lower);
    }
    terms.push_back(tm);
  }
  if (!(range_lo <= range_hi))
    throw InfeasibleError("zmp_mode", "fixed",
                          "zmp_mode = fixed: the hip joint limits leave the torso no pitch that suits the whole "
                          "walk (it would need at least " + format_value(range_lo) + " rad and at most " +
                              format_value(range_hi) + " rad)");
  std::vector<double> bounds;
  for (int k = 0; k < step_count(); ++k) {
    if (k > 0) bounds.push_back(d(bp_.step_begin(k)));  // step 0's double support starts at 0
    bounds.push_back(d(bp_.step_begin(k)) + params_.double_support_time);
  }
  bounds.push_back(d(bp_.step_begin(step_count())));
  TorsoBalance balance = solve_torso_balance(body, terms, torso_profile_breaks(bounds, d(duration())), range_lo,
                                             range_hi, params_.torso_pitch);
  const TorsoBalanceReport& r = balance.report;
  if (!r.held) {
    const double out = -r.worst_distance;
    const char* where = r.worst_zmp < r.worst_lo ? "behind" : "ahead of";
    throw InfeasibleError(
        "zmp_region", region,
        "zmp_mode = fixed: no torso motion within [" + format_value(std::round(r.range_lo * 1000) / 1000) + ", " +
            format_value(std::round(r.range_hi * 1000) / 1000) + "] rad holds the ZMP in zmp_region = " + region +
            ": at t = " + format_value(std::round(r.worst_time * 1e6) / 1e6) + " s (step " + std::to_string(r.worst_step) + ", " +
            phase_name(r.worst_phase) + " support) it stays " + format_value(std::round(out * 10000) / 10000) +
            " m " + where + " the region (" + format_value(std::round(r.worst_lo * 10000) / 10000) + " to " +
            format_value(std::round(r.worst_hi * 10000) / 10000) +
            " m from the polygon's rear end); slow the hip down (x_ed, x_sd, hip heights) or widen the region");
  }
  for (std::size_t i = 0; i < balance.pitch.piece_count(); ++i) {
    typename PiecewisePolynomial<Scalar>::Coefficients c;
    for (Eigen::Index j = 0; j < c.size(); ++j) c[j] = Scalar(balance.pitch.coefficients(i)[j]);
    torso_.append(Scalar(balance.pitch.breaks()[i]), Scalar(balance.pitch.breaks()[i + 1]), c);
  }
  balance_report_ = r;
}

// The double-precision plan is compiled once, in the library (src/motion/gait_plan.cpp); other scalar
// types (automatic differentiation) instantiate the definitions above.
extern template class GaitPlan<double>;

}  // namespace biped7
