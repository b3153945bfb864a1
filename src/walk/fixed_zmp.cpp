/// \file fixed_zmp.cpp
/// The fixed ZMP's torso: the per-sample terms of eq. (30) apart from the torso pitch, the target
/// regions and the torso's range, from the walk's evaluator; then torso_balance.hpp's solve.
#include "biped7/walk/fixed_zmp.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "biped7/core/error.hpp"
#include "biped7/walk/feasibility.hpp"

namespace biped7 {

namespace {

// The target region along the polygon line of one sample (torso_balance.hpp): in single
// support the region on the stance foot, widening to the heel over the first and to the toe
// over the last zmp_handover_time of the phase; in double support the span between the feet.
void target_region(const WalkEvaluator<double>& walk, const WalkSample<double>& s, TorsoZmpTerms& tm) {
  const GaitParams& p = walk.params();
  const Model& model = walk.model();
  const ZmpRegion& want = p.zmp_region;
  const RobotKinematics<double>& kin = s.kinematics;
  const double length = tm.polygon_length;
  const double t = s.plan.time;
  if (s.plan.phase == Phase::single_support) {
    const double sole = along_polygon(s.polygon, kin.sole[static_cast<std::size_t>(s.plan.support)]);
    const double lo = want.automatic ? auto_region_inset * length : std::max(0.0, sole + want.min);
    const double hi = want.automatic ? (1 - auto_region_inset) * length : std::min(length, sole + want.max);
    if (!(lo < hi)) {
      const Leg& leg = model.leg(s.plan.support);
      const std::string region = zmp_region_text(want);
      throw InfeasibleError("zmp_region", region,
                            "zmp_region = " + region + " lies outside the stance foot at t = " + format_value(t) +
                                " s (step " + std::to_string(s.plan.step) + ", single support): the sole spans " +
                                format_value(leg.heel.x() - leg.sole.x()) + " m to " +
                                format_value(leg.toe.x() - leg.sole.x()) + " m from the ankle");
    }
    const GaitBreakpoints<double>& bp = walk.plan().breakpoints();
    const double t_single = t - (bp.step_begin(s.plan.step) + p.double_support_time);
    const double t_left = bp.step_begin(s.plan.step + 1) - t;
    const double handover = std::min(zmp_handover_time, 0.25 * (p.cycle_time - p.double_support_time));
    tm.lo = lo * std::clamp(t_single / handover, 0.0, 1.0);
    tm.hi = length - (length - hi) * std::clamp(t_left / handover, 0.0, 1.0);
  } else if (want.automatic) {
    tm.lo = 0;
    tm.hi = length;
  } else {
    double foot_rear[2] = {0, 0};
    for (std::size_t k = 0; k < 2; ++k)
      foot_rear[k] = std::min(along_polygon(s.polygon, kin.heel[k]), along_polygon(s.polygon, kin.toe[k]));
    const bool contact[2] = {s.feet[0].in_contact, s.feet[1].in_contact};
    const bool both = contact[0] && contact[1];
    const std::size_t rear = both ? (foot_rear[0] <= foot_rear[1] ? 0 : 1) : (contact[0] ? 0 : 1);
    const std::size_t front = both ? 1 - rear : rear;
    tm.lo = std::max(0.0, along_polygon(s.polygon, kin.sole[rear]) + want.min);
    tm.hi = std::min(length, along_polygon(s.polygon, kin.sole[front]) + want.max);
    if (!(tm.lo <= tm.hi))
      throw InfeasibleError("zmp_region", zmp_region_text(want),
                            "zmp_region = " + zmp_region_text(want) + " lies outside the support polygon at t = " + format_value(t) +
                                " s (step " + std::to_string(s.plan.step) + ", double support)");
  }
}

}  // namespace

TorsoBalance fixed_zmp_torso(const WalkEvaluator<double>& walk) {
  const Model& model = walk.model();
  const GaitParams& p = walk.params();
  const GaitPlan<double>& plan = walk.plan();
  for (Side side : {Side::left, Side::right})
    if (!model.leg(side).hip_origin.isZero())
      throw Error("zmp_mode", "fixed",
                  std::string("zmp_mode = fixed needs the hip joints at the torso frame's origin "
                              "(docs/conventions.md), so that the legs' motion does not depend on the torso "
                              "pitch; the URDF puts ") +
                      side_name(side) + "_hip at (" + format_value(model.leg(side).hip_origin.x()) + ", " +
                      format_value(model.leg(side).hip_origin.y()) + ") m");
  const TorsoBody body{model.torso.mass, model.torso.inertia, model.torso.com, p.gravity};
  const SampleTimes times = plan.sample_times();
  std::vector<TorsoZmpTerms> terms;
  terms.reserve(times.size());
  WalkSample<double> s;
  double range_lo = -torso_pitch_limit, range_hi = torso_pitch_limit;
  for (const double t : times) {
    // With the torso at its constant pitch: the legs' motion does not depend on it.
    const WalkFailure failure = walk.evaluate(t, s, WalkStage::contacts);
    if (failure.failed()) throw_infeasible(walk, failure);
    TorsoZmpTerms tm;
    tm.time = s.plan.time;
    tm.step = s.plan.step;
    tm.phase = s.plan.phase;
    tm.line_point = s.polygon.rear;
    tm.line_tangent = s.line_tangent;
    tm.polygon_length = s.polygon.length();
    // The legs' share of eq. (30) (zmp.hpp): Σ m (a − g⃗) and its moment with Σ I α.
    for (std::size_t k = 1; k < link_count; ++k) {
      const LinkState<double>& l = s.kinematics.links[k];
      add_link_reaction(link_inertia(model, static_cast<LinkId>(k)), l.com, l.com_acceleration, l.alpha, p.gravity,
                        tm.legs_force, tm.legs_moment);
    }
    tm.hip = s.plan.base.position;
    tm.hip_acceleration = s.plan.base.acceleration;
    target_region(walk, s, tm);
    // The torso range: both hip joints within their URDF limits (hip = thigh pitch − θ).
    for (Side side : {Side::left, Side::right}) {
      const JointLimits& hip = model.leg(side).limits[0];
      const double thigh = s.joints.legs[static_cast<std::size_t>(side)].thigh_pitch;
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
  const GaitBreakpoints<double>& bp = plan.breakpoints();
  std::vector<double> bounds;
  for (int k = 0; k < plan.step_count(); ++k) {
    if (k > 0) bounds.push_back(bp.step_begin(k));  // step 0's double support starts at 0
    bounds.push_back(bp.step_begin(k) + p.double_support_time);
  }
  bounds.push_back(bp.step_begin(plan.step_count()));
  TorsoBalance balance =
      solve_torso_balance(body, terms, torso_profile_breaks(bounds, plan.duration()), range_lo, range_hi, p.torso_pitch);
  const TorsoBalanceReport& r = balance.report;
  if (!r.held) {
    const std::string region = zmp_region_text(p.zmp_region);
    const double out = -r.worst_distance;
    const char* where = r.worst_zmp < r.worst_lo ? "behind" : "ahead of";
    throw InfeasibleError(
        "zmp_region", region,
        "zmp_mode = fixed: no torso motion within [" + format_value(std::round(r.range_lo * 1000) / 1000) + ", " +
            format_value(std::round(r.range_hi * 1000) / 1000) + "] rad holds the ZMP in zmp_region = " + region +
            ": at t = " + format_value(std::round(r.worst_time * 1e6) / 1e6) + " s (step " +
            std::to_string(r.worst_step) + ", " + phase_name(r.worst_phase) + " support) it stays " +
            format_value(std::round(out * 10000) / 10000) + " m " + where + " the region (" +
            format_value(std::round(r.worst_lo * 10000) / 10000) + " to " +
            format_value(std::round(r.worst_hi * 10000) / 10000) +
            " m from the polygon's rear end); slow the hip down (x_ed, x_sd, hip heights) or widen the region");
  }
  return balance;
}

}  // namespace biped7
