#pragma once
/// \file zmp_region.hpp
/// The target region of the ZMP at one sample of a walk, which the fixed ZMP's torso
/// (fixed_zmp.hpp) and the balanced hip (hip_balance.hpp) hold it in: a distance interval along
/// the support polygon's line, from its rear end.
/// - single support, `auto`: the central 80 % of the stance sole (auto_region_inset = 10 % of its
///   length left out at each end: on the 0.23 m foot a margin of at least 23 mm); `{min, max}`:
///   the interval [min, max] along the stance sole from the stance ankle's sole point, clipped
///   to the sole;
/// - over the first handover_time of single support the region widens linearly to the stance
///   heel, over the last to the stance toe. The plan's contacts make this necessary for any
///   continuous ZMP: the rear heel lifts at the very instant of the front heel's strike (the rear
///   foot then turns about its toe), so the ZMP must be at the stance toe when single support
///   ends, and the front foot lands flat as the rear toe lifts, so it must be at the new stance
///   heel when single support begins. The stability margin leaves the same stretches out
///   (stability.hpp);
/// - double support, `auto`: the whole support polygon (the ZMP travels from the rear foot to the
///   front foot); `{min, max}`: from the rear foot's sole point + min to the front foot's sole
///   point + max, clipped to the polygon.

#include <string>

#include "biped7/model/gait_params.hpp"
#include "biped7/walk/walk_evaluator.hpp"

namespace biped7 {

/// Fraction of the support polygon's length that the `auto` region leaves out at each end.
inline constexpr double auto_region_inset = 0.1;

/// The target region as messages and summaries name it: "auto (the central 80 % of the stance
/// sole)" or "{min: -0.05, max: 0.1} m".
std::string zmp_region_text(const ZmpRegion& region);

/// A target region along the support polygon's line, from its rear end, in [m].
struct ZmpTarget {
  double lo = 0;
  double hi = 0;
};

/// The target region of `sample` (evaluated by `walk` at least up to WalkStage::contacts).
/// Throws biped7::InfeasibleError when a `{min, max}` region lies outside the stance foot or the
/// support polygon.
ZmpTarget zmp_target(const WalkEvaluator<double>& walk, const WalkSample<double>& sample);

}  // namespace biped7
