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
#include "biped7/walk/zmp_region.hpp"

namespace biped7 {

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
    const ZmpTarget target = zmp_target(walk, s);
    tm.lo = target.lo;
    tm.hi = target.hi;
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
  TorsoBalance balance =
      solve_torso_balance(body, terms, torso_profile_breaks(plan.phase_bounds(), plan.duration()), range_lo, range_hi, p.torso_pitch);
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
