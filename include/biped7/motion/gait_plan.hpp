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
/// the design's constant torso_pitch, or a profile given by set_torso_pitch (the fixed ZMP's,
/// walk/fixed_zmp.hpp).
/// A cubic spline meets a condition on velocity and acceleration at one end with one extra knot
/// in the end interval (spline.hpp); the Vandermonde fit takes them as extra rows (degree 6 for
/// an ankle swing, 7 for a foot angle, like the chapter's "sixth-order polynomial").
///
/// The plan only plans: whether the legs reach every pose, whether a foot cuts into the ground
/// and where the ZMP lies are found by the walk's evaluator (walk/walk_evaluator.hpp) and its
/// passes (walk/feasibility.hpp, walk/fixed_zmp.hpp).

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
#include "biped7/motion/sample_times.hpp"
#include "biped7/model/model.hpp"
#include "biped7/core/planar.hpp"
#include "biped7/motion/spline.hpp"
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


/// The planned walk.
template <class Scalar>
class GaitPlan {
 public:
  /// Builds the plan from the gait's parameters; throws biped7::Error for an invalid parameter
  /// (validate(), or breakpoints no curve can be fitted through).
  GaitPlan(const Model& model, const GaitParams& params) : GaitPlan(model, params, HipDesign<Scalar>::of(params)) {}

  /// As above, with the hip variables from `design` instead of `params` (the optimizer seeds
  /// them with automatic-differentiation scalars).
  GaitPlan(const Model& model, const GaitParams& params, const HipDesign<Scalar>& design);

  const GaitParams& params() const noexcept { return params_; }
  const GaitBreakpoints<Scalar>& breakpoints() const noexcept { return bp_; }
  const Terrain<Scalar>& terrain() const noexcept { return bp_.terrain; }
  int step_count() const noexcept { return bp_.terrain.step_count(); }
  /// End of the walk, N T_c + T_d, in [s]; it starts at 0.
  Scalar duration() const noexcept { return bp_.t_end; }

  /// The torso pitch profile [rad] given by set_torso_pitch (the base pitch of evaluate());
  /// empty: the design's constant torso_pitch.
  const PiecewisePolynomial<Scalar>& torso_pitch() const noexcept { return torso_; }
  /// Replaces the constant torso pitch by `profile` over the walk [rad] (the fixed ZMP's).
  void set_torso_pitch(const PiecewisePolynomial<double>& profile) { torso_ = converted(profile); }

  /// The offset added to the hip's horizontal curve [m] (the balanced hip's, walk/hip_balance.hpp);
  /// empty: none, the hip follows eqs. (9)-(10).
  const PiecewisePolynomial<Scalar>& hip_offset() const noexcept { return hip_offset_; }
  /// Adds `offset` over the walk to the hip's horizontal motion [m]; the hip height is unchanged.
  void set_hip_offset(const PiecewisePolynomial<double>& offset) { hip_offset_ = converted(offset); }

  /// The hip (base) curves over the whole walk (without hip_offset()).
  const PiecewisePolynomial<Scalar>& hip_x() const noexcept { return hip_x_; }
  const PiecewisePolynomial<Scalar>& hip_z() const noexcept { return hip_z_; }
  /// The curves of swing k: foot angle θ_a over [t_0, t_flat], ankle x and z over [t_lift, t_strike].
  const PiecewisePolynomial<Scalar>& foot_angle(int k) const noexcept { return swing(k).theta; }
  /// The ankle z breakpoints of swing k: lift-off, the peak, strike and any stair-nosing
  /// crossings (breakpoints.hpp), in time order.
  const std::vector<TimedValue<Scalar>>& swing_z_points(int k) const noexcept { return swing(k).ankle_z_points; }
  /// The time at which swing k hands over from the toe curves to the heel curves (t_peak).
  const Scalar& swing_split(int k) const noexcept { return swing(k).split; }

  /// The times at which the support changes [s], in order: every step's end of double support
  /// and, from step 1 on, its start, and the final double support's start (step 0's double
  /// support starts at 0). Configuration time.
  std::vector<double> phase_bounds() const {
    std::vector<double> bounds;
    for (int k = 0; k < step_count(); ++k) {
      if (k > 0) bounds.push_back(scalar_value(bp_.step_begin(k)));
      bounds.push_back(scalar_value(bp_.lift_off(k)));
    }
    bounds.push_back(scalar_value(bp_.step_begin(step_count())));
    return bounds;
  }

  /// The output sample times: 0, sample_period, 2 sample_period, … and the end of the walk.
  SampleTimes sample_times() const { return SampleTimes(params_.sample_period, scalar_value(duration())); }

  /// The sample at `t` [s] (clamped to [0, duration()]). No allocation, never throws.
  void evaluate(const Scalar& t_in, GaitSample<Scalar>& out) const noexcept;

 private:
  // The curves of one swing: the foot angle; the toe (x, z) from lift-off to the split time
  // (the peak), the heel (x, z) from there to the strike; and the ankle z breakpoints used.
  struct SwingCurves {
    PiecewisePolynomial<Scalar> theta, toe_x, toe_z, heel_x, heel_z;
    Scalar split{0};
    std::vector<TimedValue<Scalar>> ankle_z_points;
    FootState<Scalar> landed;  // after the strike: flat at ankle[4], pitch −angle[3], at rest
  };

  const SwingCurves& swing(int k) const noexcept { return swings_[static_cast<std::size_t>(k)]; }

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
    // R(p) o and dR/dp o = ((R o)_z, −(R o)_x), as rotate_pitch_derivative.
    const Vector2<Scalar> r = rotate_pitch(cos_p, sin_p, offset);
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

  // A profile given in double precision (a pass's result) in this plan's scalar type.
  static PiecewisePolynomial<Scalar> converted(const PiecewisePolynomial<double>& profile);

  // First time in [t0, t1] at which an increasing curve reaches `target` (bisection), if any.
  static std::optional<Scalar> reach_time(const PiecewisePolynomial<Scalar>& c, const Scalar& target,
                                          Scalar t0, Scalar t1);

  void build(const Model& model);

  void evaluate_foot(Side side, int k, const Scalar& t, FootState<Scalar>& f) const noexcept;


  GaitParams params_;
  Scalar torso_pitch_{0};  // the design's, [rad]
  GaitBreakpoints<Scalar> bp_;
  std::vector<SwingCurves> swings_;
  PiecewisePolynomial<Scalar> hip_x_, hip_z_;
  std::array<FootState<Scalar>, 2> standing_{};  // each foot where the walk starts, at rest
  PiecewisePolynomial<Scalar> torso_;  // set_torso_pitch's profile; empty: the constant torso_pitch
  PiecewisePolynomial<Scalar> hip_offset_;  // set_hip_offset's; empty: none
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
    // The rear foot's lift-off, also the front foot's flat landing (breakpoints.hpp).
    out.phase = t < bp_.lift_off(k) ? Phase::double_support : Phase::single_support;
    out.support = other(bp_.swings[static_cast<std::size_t>(k)].side);
  }
  const int k_now = k >= n ? n - 1 : k;
  for (Side side : {Side::left, Side::right}) {
    const int parity = side == Side::left ? 0 : 1;
    const int ks = k_now % 2 == parity ? k_now : k_now - 1;
    evaluate_foot(side, ks, t, out.foot(side));
  }
  CurvePoint<Scalar> x = hip_x_.evaluate(t);
  if (!hip_offset_.empty()) {
    const CurvePoint<Scalar> d = hip_offset_.evaluate(t);
    x.value += d.value;
    x.first += d.first;
    x.second += d.second;
  }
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
GaitPlan<Scalar>::GaitPlan(const Model& model, const GaitParams& params, const HipDesign<Scalar>& design)
    : params_(params), torso_pitch_(design.torso_pitch) {
  validate(params);
  bp_ = make_breakpoints<Scalar>(model, params, design);
  build(model);
  for (Side side : {Side::left, Side::right}) {
    const Foothold<Scalar>& f = bp_.terrain.foothold(side == Side::left ? 0 : 1);
    FootState<Scalar>& standing = standing_[static_cast<std::size_t>(side)];
    standing.ankle = f.point(-model.leg(side).sole.cast<Scalar>());
    standing.set_pitch(Scalar(-f.angle));
  }
}

template <class Scalar>
PiecewisePolynomial<Scalar> GaitPlan<Scalar>::converted(const PiecewisePolynomial<double>& profile) {
  PiecewisePolynomial<Scalar> out;
  for (std::size_t i = 0; i < profile.piece_count(); ++i) {
    typename PiecewisePolynomial<Scalar>::Coefficients c;
    for (Eigen::Index j = 0; j < c.size(); ++j) c[j] = Scalar(profile.coefficients(i)[j]);
    out.append(Scalar(profile.breaks()[i]), Scalar(profile.breaks()[i + 1]), c);
  }
  return out;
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
  const CurvePoint<Scalar> th = c.theta.evaluate(t);
  f.set_pitch(-th.value);  // one sincos, which ankle_from's rotations below share
  f.pitch_d = -th.first;
  f.pitch_dd = -th.second;
  const Vector2<Scalar> zero = Vector2<Scalar>::Zero();
  if (t <= w.time[1]) {  // on the toe: rigid rotation about it
    // At t_0 itself θ_a is still the ground's angle (the curve's first breakpoint): flat.
    f.contact = t > w.time[0] ? FootContact::toe : FootContact::flat;
    ankle_from(th, f.pitch_cos, f.pitch_sin, w.ankle_from_toe, w.toe_pivot, zero, zero, f.ankle, f.ankle_d, f.ankle_dd);
    return;
  }
  if (t >= w.time[3]) {  // on the heel
    f.contact = FootContact::heel;
    ankle_from(th, f.pitch_cos, f.pitch_sin, w.ankle_from_heel, w.heel_pivot, zero, zero, f.ankle, f.ankle_d, f.ankle_dd);
    return;
  }
  f.contact = FootContact::free;
  const bool toe = t <= c.split;
  const CurvePoint<Scalar> x = (toe ? c.toe_x : c.heel_x).evaluate(t);
  const CurvePoint<Scalar> z = (toe ? c.toe_z : c.heel_z).evaluate(t);
  ankle_from(th, f.pitch_cos, f.pitch_sin, toe ? w.ankle_from_toe : w.ankle_from_heel, Vector2<Scalar>(x.value, z.value),
             Vector2<Scalar>(x.first, z.first), Vector2<Scalar>(x.second, z.second), f.ankle, f.ankle_d,
             f.ankle_dd);
}

// The double-precision plan is compiled once, in the library (src/motion/gait_plan.cpp); other scalar
// types (automatic differentiation) instantiate the definitions above.
extern template class GaitPlan<double>;

}  // namespace biped7
