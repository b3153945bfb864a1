#pragma once
/// \file stability.hpp
/// The stability margin of a walk, one definition for the walk's summary, the fixed ZMP, the
/// optimizer and the plots (docs/conventions.md): the least zmp_margin over the single-support
/// samples, leaving out the first and last handover_time of each single support. There any
/// continuous ZMP must cross an end of the support polygon (the stance toe as the other heel
/// strikes, the new stance heel as the rear toe lifts), so no margin is possible. A walk is
/// balanced when, in addition, zmp_margin ≥ −zmp_tolerance at every sample.

#include "biped7/core/planar.hpp"
#include "biped7/model/gait_params.hpp"
#include "biped7/motion/breakpoints.hpp"
#include "biped7/motion/gait_sample.hpp"

namespace biped7 {

/// Whether `sample` of the walk with `params` and breakpoints `bp` counts toward the stability
/// margin: single support, at least handover_time from both its ends.
template <class Scalar>
bool counts_toward_stability_margin(const GaitParams& params, const GaitBreakpoints<Scalar>& bp,
                                    const GaitSample<Scalar>& sample) noexcept {
  if (sample.phase != Phase::single_support) return false;
  const double t = scalar_value(sample.time);
  const double since = t - scalar_value(bp.lift_off(sample.step));
  const double until = scalar_value(bp.step_begin(sample.step + 1)) - t;
  return since >= params.handover_time && until >= params.handover_time;
}

}  // namespace biped7
