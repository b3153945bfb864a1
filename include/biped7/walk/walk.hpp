#pragma once
/// \file walk.hpp
/// The walk as biped7-cli plans it: the evaluator of a robot and a gait with, under
/// zmp_mode: fixed, the torso profile of the fixed ZMP pass; and the passes over it.

#include "biped7/walk/feasibility.hpp"
#include "biped7/walk/fixed_zmp.hpp"
#include "biped7/walk/hip_balance.hpp"
#include "biped7/walk/walk_evaluator.hpp"
#include "biped7/walk/walk_summary.hpp"

namespace biped7 {

/// What make_walk does when the balanced hip does not hold its region (or lacks reach).
enum class HipHold {
  require,  ///< throw its biped7::InfeasibleError (what biped7-cli walk reports)
  measure,  ///< keep the offset the fit came to, so that the walk's margin measures the shortfall
};

/// The walk of `model` and `params`, with the hip variables of `design`: the plan and the
/// dynamics (WalkEvaluator); with hip_motion balanced, the hip offset that holds the ZMP
/// (hip_balance.hpp); with zmp_mode fixed, then the torso that holds it (fixed_zmp.hpp). Both
/// passes run on the double-precision walk of the same design values. Throws biped7::Error for
/// invalid parameters and biped7::InfeasibleError where the region cannot be held (for the
/// hip, unless `hold` is measure).
template <class Scalar>
WalkEvaluator<Scalar> make_walk(const Model& model, const GaitParams& params, const HipDesign<Scalar>& design,
                                HipHold hold = HipHold::require) {
  WalkEvaluator<Scalar> walk(model, params, design);
  if (params.hip_motion != HipMotion::balanced && params.zmp_mode != ZmpMode::fixed) return walk;
  if constexpr (std::is_same_v<Scalar, double>) {
    if (params.hip_motion == HipMotion::balanced)
      walk.set_hip(hold == HipHold::require ? balanced_hip(walk) : fit_balanced_hip(walk));
    if (params.zmp_mode == ZmpMode::fixed) walk.set_torso(fixed_zmp_torso(walk));
  } else {
    // The passes run on the double-precision walk of the same design values; their profiles
    // carry no derivatives with respect to the design.
    const HipDesign<double> values{scalar_value(design.x_ed), scalar_value(design.x_sd),
                                   scalar_value(design.hip_height_min), scalar_value(design.hip_height_max),
                                   scalar_value(design.torso_pitch)};
    const WalkEvaluator<double> walk_double = make_walk(model, params, values, hold);
    if (walk_double.hip_balance()) walk.set_hip(HipBalance{walk_double.plan().hip_offset(), *walk_double.hip_balance()});
    if (walk_double.torso_balance())
      walk.set_torso(TorsoBalance{walk_double.plan().torso_pitch(), *walk_double.torso_balance()});
  }
  return walk;
}

/// make_walk with the hip variables of `params`.
inline WalkEvaluator<double> make_walk(const Model& model, const GaitParams& params) {
  return make_walk(model, params, HipDesign<double>::of(params));
}

/// The plan of make_walk(model, params), once require_feasible (feasibility.hpp) found every
/// pose within reach and no foot below the ground; throws biped7::InfeasibleError otherwise.
inline GaitPlan<double> feasible_plan(const Model& model, const GaitParams& params) {
  const WalkEvaluator<double> walk = make_walk(model, params);
  require_feasible(walk);
  return walk.plan();
}

}  // namespace biped7
