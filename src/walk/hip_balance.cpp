/// \file hip_balance.cpp
/// The balanced hip: the per-sample ZMP as a function of the hip offset (through the IK, the
/// link kinematics and eq. (30), on automatic-differentiation scalars for its gradient), the
/// target regions, and profile_fit.hpp's fit.
#include "biped7/walk/hip_balance.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include <unsupported/Eigen/AutoDiff>

#include "biped7/core/error.hpp"
#include "biped7/walk/feasibility.hpp"
#include "biped7/walk/walk_evaluator.hpp"
#include "biped7/walk/zmp_region.hpp"

namespace biped7 {

namespace {

using Ad3 = Eigen::AutoDiffScalar<Eigen::Vector3d>;

// One instant of the fit: the plan's sample with Huang's hip, the support line and the region.
struct HipFitSample {
  double time = 0;
  double lo = 0, hi = 0;
  GaitSample<double> plan;
  Vector2d line_point{0, 0}, line_tangent{1, 0};
};

template <class To>
GaitSample<To> cast_sample(const GaitSample<double>& s) {
  GaitSample<To> out;
  out.time = To(s.time);
  out.step = s.step;
  out.phase = s.phase;
  out.support = s.support;
  for (std::size_t k = 0; k < 2; ++k) {
    const FootState<double>& f = s.feet[k];
    FootState<To>& g = out.feet[k];
    g.ankle = f.ankle.cast<To>();
    g.ankle_d = f.ankle_d.cast<To>();
    g.ankle_dd = f.ankle_dd.cast<To>();
    g.set_pitch(To(f.pitch), To(f.pitch_cos), To(f.pitch_sin));
    g.pitch_d = To(f.pitch_d);
    g.pitch_dd = To(f.pitch_dd);
    g.contact = f.contact;
  }
  out.base.position = s.base.position.cast<To>();
  out.base.velocity = s.base.velocity.cast<To>();
  out.base.acceleration = s.base.acceleration.cast<To>();
  out.base.pitch = To(s.base.pitch);
  out.base.pitch_d = To(s.base.pitch_d);
  out.base.pitch_dd = To(s.base.pitch_dd);
  return out;
}

// The ZMP of eq. (30) along the sample's support line with the hip moved by (δ, δ̇, δ̈) = u.
template <class Scalar>
bool offset_zmp(const Model& model, double gravity, const HipFitSample& h, const Scalar (&u)[3],
                Scalar& along) noexcept {
  GaitSample<Scalar> s = cast_sample<Scalar>(h.plan);
  s.base.position.x() += u[0];
  s.base.velocity.x() += u[1];
  s.base.acceleration.x() += u[2];
  JointMotion<Scalar> joints;
  if (solve_ik(model, s, joints) != IkStatus::ok) return false;
  RobotKinematics<Scalar> kin;
  forward_kinematics(model, s, joints, kin);
  ZmpPoint<Scalar> zmp;
  if (!zmp_from_links(model, link_accelerations(kin), Scalar(gravity), Vector2<Scalar>(h.line_point.cast<Scalar>()),
                      Vector2<Scalar>(h.line_tangent.cast<Scalar>()), zmp))
    return false;
  along = zmp.along;
  return true;
}

}  // namespace

HipBalance fit_balanced_hip(const WalkEvaluator<double>& walk) {
  const Model& model = walk.model();
  const GaitParams& p = walk.params();
  const GaitPlan<double>& plan = walk.plan();
  const double gravity = p.gravity;

  WalkSample<double> s;
  std::vector<HipFitSample> samples;
  ProfileFitSettings settings;
  // One instant of the fit: the contacts and the support polygon follow from the feet alone, not
  // from the hip; the value bounds keep both hip-to-ankle spans within hip_reach_fraction of the
  // legs' length (the hip joints ride with the base at the torso's constant pitch).
  const auto fit_instant = [&](double t) {
    const WalkFailure failure = walk.evaluate(t, s, WalkStage::contacts);
    if (failure.failed()) throw_infeasible(walk, failure);
    HipFitSample h;
    h.time = s.plan.time;
    h.plan = s.plan;
    h.line_point = s.polygon.rear;
    h.line_tangent = s.line_tangent;
    const ZmpTarget target = zmp_target(walk, s);
    h.lo = target.lo;
    h.hi = target.hi;
    double lo = -1e300, hi = 1e300;
    for (Side side : {Side::left, Side::right}) {
      const Leg& leg = model.leg(side);
      Vector2d hip, hip_velocity, hip_acceleration;
      hip_joint_motion(leg, s.plan.base, hip, hip_velocity, hip_acceleration);
      const Vector2d& ankle = s.plan.foot(side).ankle;
      const double reach = hip_reach_fraction * (leg.thigh_length() + leg.shank_length());
      const double dz = hip.y() - ankle.y();
      if (!(reach > std::abs(dz))) continue;
      const double dx = std::sqrt(reach * reach - dz * dz);
      lo = std::max(lo, ankle.x() - dx - hip.x());
      hi = std::min(hi, ankle.x() + dx - hip.x());
    }
    return std::make_pair(h, std::make_pair(lo, hi));
  };
  for (const double t : SampleTimes(hip_fit_period(p.sample_period), plan.duration())) {
    auto [h, bounds] = fit_instant(t);
    samples.push_back(h);
    settings.value_bounds.push_back(bounds);
  }
  const auto zmp = [&](std::size_t i, const double (&u)[3], double& along, Eigen::Vector3d* gradient) {
    if (!gradient) return offset_zmp<double>(model, gravity, samples[i], u, along);
    const Ad3 v[3] = {Ad3(u[0], 3, 0), Ad3(u[1], 3, 1), Ad3(u[2], 3, 2)};
    Ad3 a;
    if (!offset_zmp<Ad3>(model, gravity, samples[i], v, a)) return false;
    along = a.value();
    *gradient = a.derivatives();
    return true;
  };
  const CubicBSplineBasis spline(profile_breaks(plan.phase_bounds(), plan.duration(), hip_knot_spacing));
  // From firm to faint: the smoothness [s³] and the pull towards Huang's hip [per control
  // point]; the fit stops at the first round that holds the region.
  settings.rounds = {{1e-6, 1e-6}, {1e-8, 1e-8}, {1e-10, 1e-10}};
  settings.quiet_decrease = 1e-3;
  settings.stop_when_held = true;
  // The ZMP's value costs an IK per sample, its gradient four times that: several Newton steps
  // on each model, and chord steps between gradients.
  settings.model_steps = 6;
  settings.gradient_every = 4;

  HipBalance out;
  for (int pass = 0;; ++pass) {
    const ProfileFit fit = fit_profile(spline, samples, zmp, settings);
    out.offset = spline.curve(fit.control);
    HipBalanceReport r;
    r.iterations = out.report.iterations + fit.iterations;
    // The region checked at every output sample of the balanced walk.
    WalkEvaluator<double> balanced = walk;
    balanced.set_hip(out);
    std::vector<double> missed;
    for (const double t : plan.sample_times()) {
      const WalkFailure failure = balanced.evaluate(t, s, WalkStage::zmp);
      const double d = out.offset.evaluate(t).value;
      r.offset_min = std::min(r.offset_min, d);
      r.offset_max = std::max(r.offset_max, d);
      if (failure.what == WalkStatus::ik_failed) {
        ReachShortfall& o = r.out_of_reach;
        if (!o.found || failure.distance - failure.reach > o.distance - o.reach)
          o = {true, failure.time, failure.step, failure.phase, failure.side, failure.distance, failure.reach};
        missed.push_back(t);
        continue;
      }
      if (failure.failed() && failure.what != WalkStatus::no_ground_reaction) throw_infeasible(balanced, failure);
      const ZmpTarget target = zmp_target(balanced, s);
      const bool inside = !failure.failed() && s.zmp.along >= target.lo && s.zmp.along <= target.hi;
      r.add(s.plan.time, s.plan.step, s.plan.phase, !failure.failed(), s.zmp.along, target.lo, target.hi);
      if (!inside) missed.push_back(t);
    }
    if (r.out_of_reach.found) r.held = false;
    out.report = r;
    // Where the output samples, finer than the fit's, found the ZMP outside: those instants
    // join the fit, which starts again from where it ended (twice at most).
    if (r.held || pass == 2 || missed.empty()) break;
    settings.initial = fit.control;
    for (const double t : missed) {
      auto [h, bounds] = fit_instant(t);
      const auto at = std::lower_bound(samples.begin(), samples.end(), h.time,
                                       [](const HipFitSample& a, double time) { return a.time < time; });
      if (at != samples.end() && std::abs(at->time - h.time) < 1e-9) continue;
      settings.value_bounds.insert(settings.value_bounds.begin() + (at - samples.begin()), bounds);
      samples.insert(at, h);
    }
  }
  return out;
}

void require_held(const WalkEvaluator<double>& walk, const HipBalance& balance) {
  const HipBalanceReport& r = balance.report;
  if (r.held) return;
  const std::string region = zmp_region_text(walk.params().zmp_region);
  const auto mm = [](double x) { return format_value(std::round(x * 10000) / 10000); };
  if (r.out_of_reach.found) {
    const ReachShortfall& f = r.out_of_reach;
    throw InfeasibleError(
        "zmp_region", region,
        "hip_motion = balanced: holding the ZMP in zmp_region = " + region + " asks for more reach than the legs " +
            "have: at t = " + format_value(std::round(f.time * 1e6) / 1e6) + " s (step " + std::to_string(f.step) +
            ", " + phase_name(f.phase) + " support) the " + side_name(f.side) + " leg would span " + mm(f.distance) +
            " m against a reach of " + mm(f.reach) + " m; lower the hip (hip_height_min, hip_height_max), " +
            "shorten the step (step_length) or widen the region");
  }
  const char* where = r.worst_zmp < r.worst_lo ? "behind" : "ahead of";
  throw InfeasibleError(
      "zmp_region", region,
      "hip_motion = balanced: no hip motion holds the ZMP in zmp_region = " + region + ": at t = " +
          format_value(std::round(r.worst_time * 1e6) / 1e6) + " s (step " + std::to_string(r.worst_step) + ", " +
          phase_name(r.worst_phase) + " support) it stays " + mm(-r.worst_distance) + " m " + where +
          " the region (" + mm(r.worst_lo) + " to " + mm(r.worst_hi) +
          " m from the polygon's rear end); widen the region, or change the step (step_length, cycle_time) "
          "or the hip heights");
}

HipBalance balanced_hip(const WalkEvaluator<double>& walk) {
  HipBalance balance = fit_balanced_hip(walk);
  require_held(walk, balance);
  return balance;
}

}  // namespace biped7
