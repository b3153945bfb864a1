#pragma once
/// \file hip_balance.hpp
/// The balanced hip (hip_motion: balanced), a pass over the walk's evaluator: the hip's
/// horizontal motion is Huang's (eqs. (9)-(10), through x_ed and x_sd) plus an offset δ(t),
/// solved so that the whole-body ZMP of eq. (30) — every link, the legs through their IK — stays
/// inside the target region (zmp_region.hpp) at every sample. The hip height keeps eqs. (11)-(13)
/// and the torso its pitch.
///
/// δ(t) is a profile fitted over the whole walk (profile_fit.hpp: one C² cubic B-spline, at rest
/// at both ends, knots at every phase boundary and about hip_knot_spacing apart between). Each
/// sample's ZMP and its gradient with respect to (δ, δ̇, δ̈) come from the IK, the link
/// kinematics and eq. (30) evaluated on automatic-differentiation scalars (no finite
/// differences). Among the offsets that hold the region, the fit prefers the one closest to
/// Huang's hip (a pull of every control point towards zero) and the smoothest (∫ δ̈² dt), both
/// weighted less in each round until the region is held; so x_ed and x_sd still shape the walk.
///
/// Configuration time only (allocates). make_walk (walk.hpp) applies it when hip_motion is
/// balanced, before the fixed ZMP's torso.

#include <cstddef>

#include "biped7/model/model.hpp"
#include "biped7/motion/curve.hpp"
#include "biped7/walk/profile_fit.hpp"

namespace biped7 {

template <class Scalar>
class WalkEvaluator;

/// Target spacing of the hip offset's knots in [s].
inline constexpr double hip_knot_spacing = 0.03;
/// The longest hip-to-ankle span the fit lets the offset ask of a leg, as a fraction of the
/// leg's length: short of the straight knee, where the IK is singular.
inline constexpr double hip_reach_fraction = 0.995;
/// The spacing of the instants at which the offset is fitted for a walk sampled every
/// `sample_period`, in [s]: half of it, within [2 ms, 5 ms]. The fit is then checked at every
/// output sample and refitted where those find the ZMP outside. (Fitted every 5 ms and checked
/// every 1 ms, the ZMP left the region between the fit's instants at the hand-overs on every
/// bundled balanced scenario.)
inline double hip_fit_period(double sample_period) noexcept {
  return sample_period * 0.5 < 0.002 ? 0.002 : (sample_period * 0.5 > 0.005 ? 0.005 : sample_period * 0.5);
}

/// Where the offset asked a leg for more than its reach (the IK found no leg), the worst one.
struct ReachShortfall {
  bool found = false;
  double time = 0;  ///< [s]
  int step = 0;
  Phase phase = Phase::double_support;
  Side side = Side::left;
  double distance = 0;  ///< the hip-to-ankle span asked [m]
  double reach = 0;     ///< the leg's reach [m]
};

/// What the balanced hip came to, over the output samples: where the ZMP comes nearest the
/// region's ends (or stays farthest out of it), where a leg lacks reach, and the offset's
/// extremes. `held` is false when either the region or the reach was not kept.
struct HipBalanceReport : RegionExcursion {
  ReachShortfall out_of_reach;
  double offset_min = 0, offset_max = 0;  ///< the offset's extremes at the samples [m]
  int iterations = 0;                     ///< the fit's outer iterations, all passes
};

/// The hip offset and its report.
struct HipBalance {
  PiecewisePolynomial<double> offset;  ///< δ(t) [m] over the walk
  HipBalanceReport report;
};

/// The balanced hip offset of `walk` (its hip still Huang's, its torso constant), checked at
/// every output sample; where those find the ZMP outside, their instants join the fit and it
/// runs again (twice at most). Throws biped7::InfeasibleError only when a sample's contacts
/// cannot be evaluated; a region or reach not kept is in the report (`held` false), so that the
/// optimizer can measure such a walk.
HipBalance fit_balanced_hip(const WalkEvaluator<double>& walk);

/// Throws biped7::InfeasibleError (key zmp_region) when `balance` did not hold: naming the
/// step, the time and how far out the ZMP stays, or the leg and the reach it lacks.
void require_held(const WalkEvaluator<double>& walk, const HipBalance& balance);

/// fit_balanced_hip, then require_held.
HipBalance balanced_hip(const WalkEvaluator<double>& walk);

}  // namespace biped7
