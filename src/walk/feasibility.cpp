/// \file feasibility.cpp
/// The feasibility pass over a walk and the errors of its failure records.
#include "biped7/walk/feasibility.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "biped7/core/error.hpp"

namespace biped7 {

namespace {

// A length rounded down to the millimetre's tenth, as the messages print it [m].
std::string mm(double v) { return format_value(std::floor(v * 10000 + 1e-9) / 10000); }

// The terrain segment to blame for a leg out of reach in step `step`: a stair flight with a
// riser that the step, or the one before or after it, climbs or descends; -1 if none.
int riser_segment(const WalkEvaluator<double>& walk, int step) {
  const Terrain<double>& terrain = walk.plan().terrain();
  const int n = terrain.step_count();
  for (int k : {step, step + 1, step - 1}) {
    if (k < 0 || k >= n) continue;
    const auto segment = static_cast<std::size_t>(terrain.segment_of_step(k));
    const TerrainSegment& s = walk.params().terrain[segment];
    if (s.type == TerrainType::stairs && s.riser != 0) return static_cast<int>(segment);
  }
  return -1;
}

}  // namespace

WalkFailure first_failure(const WalkEvaluator<double>& walk, WalkStage last) {
  const GaitPlan<double>& plan = walk.plan();
  const SampleTimes every(std::min(walk.params().sample_period, feasibility_period), plan.duration());
  std::vector<double> times;
  times.reserve(every.size());
  for (const double t : every) times.push_back(t);
  for (const auto& w : plan.breakpoints().swings) times.insert(times.end(), w.time.begin(), w.time.end());
  for (const auto& b : plan.breakpoints().hip) times.push_back(b.t_mid);
  std::sort(times.begin(), times.end());
  WalkSample<double> sample;
  for (const double t : times) {
    const WalkFailure f = walk.evaluate(t, sample, last);
    if (f.failed()) return f;
  }
  return {};
}

void throw_infeasible(const WalkEvaluator<double>& walk, const WalkFailure& f) {
  const GaitParams& p = walk.params();
  const std::string when = "at t = " + format_value(f.time) + " s (step " + std::to_string(f.step) + ", " +
                           phase_name(f.phase) + " support)";
  const std::string leg = std::string("the ") + side_name(f.side) + " leg";
  switch (f.what) {
    case WalkStatus::ik_failed: {
      const std::string asked = when + " " + leg + " is asked to span " + mm(f.distance) + " m, ";
      if (f.ik == IkStatus::too_close) {
        const std::string value = format_value(p.hip_height_min) + " m";
        throw InfeasibleError("hip_height_min", value,
                              "hip_height_min = " + value + " is too low: " + asked + mm(f.amount) +
                                  " m short of its shortest reach of " + mm(f.reach) + " m");
      }
      const int segment = riser_segment(walk, f.step);
      const std::string key =
          segment >= 0 ? "terrain[" + std::to_string(segment) + "].riser" : std::string("step_length");
      const std::string value =
          format_value(segment >= 0 ? p.terrain[static_cast<std::size_t>(segment)].riser : p.step_length) + " m";
      const std::string by = f.ik == IkStatus::out_of_reach
                                 ? mm(f.amount) + " m beyond its reach of " + mm(f.reach) + " m"
                                 : "against a reach of " + mm(f.reach) + " m (" + to_string(f.ik) + ")";
      throw InfeasibleError(key, value,
                            key + " = " + value + " is out of reach: " + asked + by + "; shorten " +
                                (segment >= 0 ? key : std::string("step_length")) + " or lower hip_height_max = " +
                                format_value(p.hip_height_max) + " m");
    }
    case WalkStatus::foot_below_ground: {
      const std::string value = format_value(p.ankle_peak_height) + " m";
      throw InfeasibleError(
          "ankle_peak_height", value,
          "ankle_peak_height = " + value + ": the " + side_name(f.side) + " foot would go " +
              format_value(f.amount) + " m into the ground " + when + "; " +
              (p.interpolation == Interpolation::vandermonde
                   ? std::string("the Vandermonde polynomials of this swing oscillate, use interpolation: spline")
                   : std::string("raise ankle_peak_height (or the stairs' clearance)")));
    }
    case WalkStatus::no_contact:
      throw InfeasibleError("walk", "t = " + format_value(f.time) + " s",
                            "no foot touches the ground " + when + ": the " + side_name(f.side) + " foot is " +
                                format_value(f.amount) + " m above it");
    case WalkStatus::not_finite:
      throw InfeasibleError("walk", "t = " + format_value(f.time) + " s",
                            std::string(f.quantity) + " would not be finite " + when +
                                ": this robot and gait are beyond what double precision evaluates");
    case WalkStatus::no_ground_reaction:
    case WalkStatus::ok:
      break;
  }
  throw InfeasibleError("walk", "t = " + format_value(f.time) + " s",
                        "the ground would have to pull the robot down " + when + " (no ZMP exists: the normal reaction is " +
                            format_value(f.amount) + " N)");
}

void require_feasible(const WalkEvaluator<double>& walk) {
  const WalkFailure f = first_failure(walk);
  if (f.failed()) throw_infeasible(walk, f);
}

void throw_walk_failure(const WalkEvaluator<double>& walk, const WalkFailure& failure) {
  if (failure.what == WalkStatus::no_ground_reaction || failure.what == WalkStatus::no_contact) require_feasible(walk);
  throw_infeasible(walk, failure);
}

}  // namespace biped7
