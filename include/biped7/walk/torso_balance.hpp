#pragma once
/// \file torso_balance.hpp
/// The fixed ZMP (zmp_mode: fixed): the chapter's "auto detector" (§3, Figs. 1.12–1.14), which
/// finds the torso pitch motion that keeps the ZMP of eq. (30) inside a target region for the
/// whole walk.
///
/// Why this works: the hip (the torso frame's origin, docs/conventions.md) is prescribed by the plan,
/// so the legs' IK and every leg link's world motion do not depend on the torso pitch θ. In
/// eq. (30) only the torso's centre of mass c_T = hip + R(θ) r_c, its acceleration
/// a_T = ä_hip + R'(θ) r_c θ̈ − R(θ) r_c θ̇² and its own angular acceleration θ̈ change with θ, so
/// at each sample the ZMP along the support line is a known smooth function s(θ, θ̇, θ̈)
/// (torso_zmp, with its analytic gradient).
///
/// Inverting s(θ, θ̇, θ̈) = target instant by instant is an unstable second-order ODE (the torso
/// would run away). Instead θ(t) is a profile fitted over the whole walk (profile_fit.hpp: one
/// C² cubic B-spline, at rest at both ends, knots at every phase boundary and about
/// torso_knot_spacing apart between) so that the ZMP stays inside the target region
/// (zmp_region.hpp) at every output sample, with the torso range as the bounds on its control
/// points and a falling sequence of smoothness weights that picks the calmest such profile.
///
/// The torso range: the pitches for which both hip joints stay within their URDF limits at every
/// sample (hip = thigh pitch − θ), intersected with ±torso_pitch_limit.
///
/// Configuration time only (allocates; not on the real-time path). The result is the profile as
/// a piecewise polynomial and a report; fixed_zmp.hpp's pass calls it when zmp_mode is fixed.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "biped7/motion/curve.hpp"
#include "biped7/core/error.hpp"
#include "biped7/model/gait_params.hpp"
#include "biped7/motion/gait_sample.hpp"
#include "biped7/model/model.hpp"
#include "biped7/core/planar.hpp"
#include "biped7/walk/profile_fit.hpp"

namespace biped7 {

/// Target spacing of the torso profile's knots in [s]: fine enough to follow the hip's
/// accelerations, which change over a few hundredths of a second at the phase boundaries.
inline constexpr double torso_knot_spacing = 0.03;
/// Largest torso pitch the auto detector may use, either way, in [rad] (20°). The chapter gives
/// no range; a person sways the trunk a few degrees in a walk and leans up to about 20° to catch
/// balance, and a larger swing would be a bow, not a walk with an upright torso. The URDF hip
/// limits may narrow it further.
inline constexpr double torso_pitch_limit = 0.35;
/// The torso's share in eq. (30): its mass, pitch inertia and centre of mass (torso frame).
struct TorsoBody {
  double mass = 0;          ///< [kg]
  double inertia = 0;       ///< about its centre of mass [kg·m²]
  Vector2d com{0, 0};       ///< in the torso frame [m]
  double gravity = 9.81;    ///< [m/s²]
};

/// What the ZMP of one sample is made of apart from the torso pitch: the ground line, the legs'
/// share of eq. (30), the hip's motion and the target region.
struct TorsoZmpTerms {
  double time = 0;  ///< [s]
  int step = 0;
  Phase phase = Phase::double_support;
  Vector2d line_point{0, 0};          ///< rear end of the support polygon, world [m]
  Vector2d line_tangent{1, 0};        ///< unit vector along the polygon line
  Vector2d legs_force{0, 0};          ///< Σ m (a − g⃗) over the six leg links [N]
  double legs_moment = 0;             ///< their moment about the world origin, with Σ I α [N·m]
  Vector2d hip{0, 0};                 ///< torso frame origin [m]
  Vector2d hip_acceleration{0, 0};    ///< [m/s²]
  double lo = 0, hi = 0;              ///< target region along the line from line_point [m]
  double polygon_length = 0;          ///< [m]
};

/// The ZMP along the line of `terms` for torso pitch θ [rad], rate θ̇ [rad/s] and acceleration
/// θ̈ [rad/s²], eq. (30); with its gradient d s / d(θ, θ̇, θ̈) when `gradient` is not null.
/// Returns false when the ground reaction has no positive normal component (no ZMP).
inline bool torso_zmp(const TorsoBody& body, const TorsoZmpTerms& terms, double theta, double theta_d,
                      double theta_dd, double& along, Eigen::Vector3d* gradient = nullptr) noexcept {
  const Vector2d r = rotate_pitch(theta, body.com);              // R(θ) r_c
  const Vector2d rp = rotate_pitch_derivative(theta, body.com);  // R'(θ) r_c; R'' = −R
  const Vector2d c = terms.hip + r;
  const Vector2d a = terms.hip_acceleration + rp * theta_dd - r * (theta_d * theta_d);
  const Vector2d f(body.mass * a.x(), body.mass * (a.y() + body.gravity));  // m (a − g⃗)
  const Vector2d force = terms.legs_force + f;
  const double moment = terms.legs_moment + c.y() * f.x() - c.x() * f.y() + body.inertia * theta_dd;
  const Vector2d& t = terms.line_tangent;
  const Vector2d& p0 = terms.line_point;
  // As zmp.hpp: normal N = n·F with n = (−t_z, t_x); moment about p0; s = −m0 / N.
  const double normal = -t.y() * force.x() + t.x() * force.y();
  if (!(normal > 0)) return false;
  const double m0 = moment - p0.y() * force.x() + p0.x() * force.y();
  along = -m0 / normal;
  if (gradient) {
    // d/du of c, a for u = θ, θ̇, θ̈ (the torso's only dependence on the pitch).
    const Vector2d dc[3] = {rp, Vector2d::Zero(), Vector2d::Zero()};
    const Vector2d da[3] = {-r * theta_dd - rp * (theta_d * theta_d), -2.0 * theta_d * r, rp};
    for (int u = 0; u < 3; ++u) {
      const Vector2d df = body.mass * da[u];
      const double dm = dc[u].y() * f.x() + c.y() * df.x() - dc[u].x() * f.y() - c.x() * df.y() +
                        (u == 2 ? body.inertia : 0.0);
      const double dn = -t.y() * df.x() + t.x() * df.y();
      const double dm0 = dm - p0.y() * df.x() + p0.x() * df.y();
      (*gradient)[u] = (-dm0 - along * dn) / normal;
    }
  }
  return true;
}

/// The outcome of the auto detector: where the ZMP comes nearest the region's ends (or stays
/// farthest out of it) at the samples, and the profile's extremes.
struct TorsoBalanceReport : RegionExcursion {
  double pitch_min = 0, pitch_max = 0;  ///< the profile's extreme pitches [rad]
  double peak_pitch_acceleration = 0;   ///< largest |θ̈| at the samples [rad/s²]
  double range_lo = 0, range_hi = 0;    ///< the torso range used [rad]
  int iterations = 0;          ///< the fit's outer iterations
};

/// The torso profile and its report.
struct TorsoBalance {
  PiecewisePolynomial<double> pitch;  ///< θ(t) [rad] over the walk
  TorsoBalanceReport report;
};

/// The breaks of the torso profile over [0, t_end]: every time in `phase_bounds` (sorted, within
/// the walk) and evenly spaced ones between, about torso_knot_spacing apart.
inline std::vector<double> torso_profile_breaks(const std::vector<double>& phase_bounds, double t_end) {
  return profile_breaks(phase_bounds, t_end, torso_knot_spacing);
}

/// The auto detector: the torso pitch profile over the breaks that keeps the ZMP of every
/// sample inside its region (see the file comment), within [range_lo, range_hi] [rad], pulled
/// faintly towards `reference` [rad]. Never throws for an unreachable region: the report says
/// whether the region was held and, if not, where the ZMP stays farthest out.
inline TorsoBalance solve_torso_balance(const TorsoBody& body, const std::vector<TorsoZmpTerms>& terms,
                                        const std::vector<double>& breaks, double range_lo, double range_hi,
                                        double reference) {
  const CubicBSplineBasis spline(breaks);
  const auto zmp = [&](std::size_t i, const double (&u)[3], double& s, Eigen::Vector3d* gradient) {
    return torso_zmp(body, terms[i], u[0], u[1], u[2], s, gradient);
  };
  ProfileFitSettings settings;
  settings.lower = range_lo;
  settings.upper = range_hi;
  settings.pin_value = reference;
  // Smoothness weights [m² s³/rad²], from firm to faint: the first picks a calm profile, the
  // later ones give the region priority when the first leaves the ZMP outside it. The pin
  // (1e-9 m²/rad² per control point) is a faint pull towards `reference`.
  for (double smooth : {1e-4, 1e-6, 1e-8, 1e-10}) settings.rounds.push_back({smooth, 1e-9});
  const ProfileFit fit = fit_profile(spline, terms, zmp, settings);

  TorsoBalance out;
  const Eigen::VectorXd& c = fit.control;
  out.pitch = spline.curve(c);
  TorsoBalanceReport& r = out.report;
  r.iterations = fit.iterations;
  r.range_lo = range_lo;
  r.range_hi = range_hi;
  r.pitch_min = c.minCoeff();
  r.pitch_max = c.maxCoeff();
  double pmin = std::numeric_limits<double>::infinity(), pmax = -pmin;
  for (std::size_t i = 0; i < terms.size(); ++i) {
    const CurvePoint<double> u = out.pitch.evaluate(terms[i].time);
    pmin = std::min(pmin, u.value);
    pmax = std::max(pmax, u.value);
    r.peak_pitch_acceleration = std::max(r.peak_pitch_acceleration, std::abs(u.second));
    double s = 0;
    const bool exists = torso_zmp(body, terms[i], u.value, u.first, u.second, s);
    r.add(terms[i].time, terms[i].step, terms[i].phase, exists, s, terms[i].lo, terms[i].hi);
  }
  if (!terms.empty()) {
    r.pitch_min = pmin;
    r.pitch_max = pmax;
  }
  return out;
}

}  // namespace biped7
