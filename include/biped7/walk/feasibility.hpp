#pragma once
/// \file feasibility.hpp
/// Whether a walk can be walked as planned, a pass over its evaluator (walk_evaluator.hpp):
/// every pose within the legs' reach and no foot below the ground, checked every
/// feasibility_period (or sample_period, if shorter) and at every breakpoint; and the
/// InfeasibleError of a failure record, which names the parameter to blame, the time, the leg
/// and by how much, e.g. "step_length = 1.2 m is out of reach: at t = 0.52 s (step 0, single
/// support) the right leg is asked to span 0.7123 m, 0.0923 m beyond its reach of 0.62 m".

#include "biped7/walk/walk_evaluator.hpp"

namespace biped7 {

/// The longest spacing of the instants at which first_failure checks a plan, in [s].
inline constexpr double feasibility_period = 0.005;

/// The first instant, in time order, at which `walk` cannot be evaluated up to `last`: every
/// min(sample_period, feasibility_period) and at every breakpoint of the plan. failed() is false
/// when every instant can.
WalkFailure first_failure(const WalkEvaluator<double>& walk, WalkStage last = WalkStage::reach);

/// Throws the biped7::InfeasibleError that `failure` (failed()) of `walk` comes to: a leg out of
/// reach blames step_length (or the stair riser of its step; hip_height_min when the leg is
/// asked to fold tighter than it can), a foot below the ground ankle_peak_height.
[[noreturn]] void throw_infeasible(const WalkEvaluator<double>& walk, const WalkFailure& failure);

/// first_failure, thrown by throw_infeasible if there is one.
void require_feasible(const WalkEvaluator<double>& walk);

/// Throws the InfeasibleError of a sample that the walk could not evaluate. Where no ground
/// reaction or no contact holds the robot, the cause is usually a plan out of reach or into the
/// ground at some instant between the output samples: first_failure's record is thrown then,
/// if there is one, else `failure`'s.
[[noreturn]] void throw_walk_failure(const WalkEvaluator<double>& walk, const WalkFailure& failure);

}  // namespace biped7
