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
/// The spacing of the instants at which the offset is fitted, in [s] (then checked at every
/// output sample). Coarser grids (5 ms) left the fit in local minima where the contacts change
/// in the first double support.
inline constexpr double hip_fit_period = 0.001;

/// What the balanced hip came to, over the output samples: where the ZMP comes nearest the
/// region's ends (or stays farthest out of it), and the offset's extremes.
struct HipBalanceReport : RegionExcursion {
  double offset_min = 0, offset_max = 0;  ///< the offset's extremes at the samples [m]
  int iterations = 0;                     ///< Levenberg–Marquardt iterations
};

/// The hip offset and its report.
struct HipBalance {
  PiecewisePolynomial<double> offset;  ///< δ(t) [m] over the walk
  HipBalanceReport report;
};

/// The balanced hip offset of `walk` (its hip still Huang's, its torso constant). Throws
/// biped7::InfeasibleError when a sample cannot be evaluated or no offset holds the ZMP in the
/// region (naming the step, the time and how far out the ZMP stays).
HipBalance balanced_hip(const WalkEvaluator<double>& walk);

}  // namespace biped7
