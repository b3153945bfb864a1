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
/// would run away). Instead θ(t) is one cubic B-spline over the whole walk (C² everywhere; every
/// phase boundary is a knot, with knots about torso_knot_spacing apart between), at rest at both
/// ends (its first and last three control points equal), and its control points are solved so
/// that the ZMP stays inside the target region at every output sample: a least-squares fit of
/// the ZMP's excursion outside the region (aimed at the region shrunk by balance_inset, so that a
/// converged fit lies strictly inside), plus a small ∫ θ̈² dt smoothness term that picks the
/// calmest such profile, with the torso range as bounds on the control points (a B-spline lies
/// in the hull of its control points, so the whole profile respects the range). The solver is a
/// projected Levenberg–Marquardt on the analytic Jacobian (torso_zmp's gradient times the
/// B-spline basis and its derivatives; no finite differences), run for a falling sequence of
/// smoothness weights until the region is held.
///
/// The target region at each sample (a distance interval along the support polygon's line):
/// - single support, `auto`: the central 80 % of the stance sole (auto_region_inset = 10 % of its
///   length left out at each end: on the 0.23 m foot a margin of at least 23 mm, above the
///   optimizer's default minimum margin of 0.02 m); `{min, max}`: the interval [min, max] along
///   the stance sole from the stance ankle's sole point, clipped to the sole;
/// - near the hand-overs the single-support region widens linearly to the stance heel over the
///   first zmp_handover_time of the phase and to the stance toe over the last (see there: the
///   plan's contact timing puts any continuous ZMP at the heel as single support begins and at
///   the toe as it ends);
/// - double support, `auto`: the whole support polygon (the ZMP travels from the rear foot to the
///   front foot); `{min, max}`: from the rear foot's sole point + min to the front foot's sole
///   point + max, clipped to the polygon.
///
/// The torso range: the pitches for which both hip joints stay within their URDF limits at every
/// sample (hip = thigh pitch − θ), intersected with ±torso_pitch_limit.
///
/// Configuration time only (allocates; not on the real-time path). The result is the profile as
/// a piecewise polynomial and a report; GaitPlan (trajectory.hpp) calls it when zmp_mode is fixed.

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

namespace biped7 {

/// Fraction of the support polygon's length that the `auto` region leaves out at each end.
inline constexpr double auto_region_inset = 0.1;
/// Target spacing of the torso profile's knots in [s]: fine enough to follow the hip's
/// accelerations, which change over a few hundredths of a second at the phase boundaries.
inline constexpr double torso_knot_spacing = 0.03;
/// Largest torso pitch the auto detector may use, either way, in [rad] (20°). The chapter gives
/// no range; a person sways the trunk a few degrees in a walk and leans up to about 20° to catch
/// balance, and a larger swing would be a bow, not a walk with an upright torso. The URDF hip
/// limits may narrow it further.
inline constexpr double torso_pitch_limit = 0.35;
/// How long the single-support region takes to narrow from the stance heel to its full size
/// after the rear toe lifts off, and to widen to the stance toe again before the other heel
/// strikes, in [s] (at most a quarter of the single support). The plan's contacts make this
/// necessary for any continuous ZMP: the rear heel lifts at the very instant of the front heel's
/// strike (the rear foot then turns about its toe), so the ZMP must be at the stance toe when
/// single support ends, and the front foot lands flat as the rear toe lifts, so it must be at
/// the new stance heel when single support begins.
inline constexpr double zmp_handover_time = 0.1;
/// How far inside the region the fit aims, in [m] (at most a quarter of the region's width), so
/// that the small smoothness term cannot leave a converged profile just outside it.
inline constexpr double balance_inset = 1e-3;

/// The target region as messages and summaries name it: "auto (the central 80 % of the stance
/// sole)" or "{min: -0.05, max: 0.1} m".
inline std::string zmp_region_text(const ZmpRegion& region) {
  if (region.automatic)
    return "auto (the central " + format_value(100 * (1 - 2 * auto_region_inset)) + " % of the stance sole)";
  return "{min: " + format_value(region.min) + ", max: " + format_value(region.max) + "} m";
}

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

/// A clamped cubic B-spline basis over a knot vector (end knots repeated four times).
class CubicBSplineBasis {
 public:
  /// \param breaks strictly increasing times [s], at least two; they become the distinct knots.
  explicit CubicBSplineBasis(const std::vector<double>& breaks) {
    if (breaks.size() < 2) throw Error("torso profile", "", "internal: a B-spline needs at least two breaks");
    knots_.assign(3, breaks.front());
    knots_.insert(knots_.end(), breaks.begin(), breaks.end());
    knots_.insert(knots_.end(), 3, breaks.back());
  }

  /// Number of control points.
  std::size_t size() const noexcept { return knots_.size() - 4; }
  const std::vector<double>& knots() const noexcept { return knots_; }

  /// The span i (knots_[i] ≤ t < knots_[i+1], the last span at the end) whose four basis
  /// functions N_{i−3} … N_i are non-zero at t; `d[k][j]` receives the k-th derivative
  /// (k = 0 … 3) of N_{i−3+j} at t (the NURBS Book's algorithm A2.3).
  std::size_t evaluate(double t, double (&d)[4][4]) const noexcept {
    const std::size_t n = size();
    std::size_t i;
    if (t >= knots_[n]) {
      i = n - 1;
    } else if (t <= knots_[3]) {
      i = 3;
    } else {
      i = static_cast<std::size_t>(std::upper_bound(knots_.begin() + 3, knots_.begin() + static_cast<long>(n) + 1, t) -
                                   knots_.begin()) - 1;
    }
    constexpr int p = 3;
    double ndu[p + 1][p + 1], left[p + 1], right[p + 1], a[2][p + 1];
    ndu[0][0] = 1;
    for (int j = 1; j <= p; ++j) {
      left[j] = t - knots_[i + 1 - static_cast<std::size_t>(j)];
      right[j] = knots_[i + static_cast<std::size_t>(j)] - t;
      double saved = 0;
      for (int r = 0; r < j; ++r) {
        ndu[j][r] = right[r + 1] + left[j - r];
        const double temp = ndu[r][j - 1] / ndu[j][r];
        ndu[r][j] = saved + right[r + 1] * temp;
        saved = left[j - r] * temp;
      }
      ndu[j][j] = saved;
    }
    for (int j = 0; j <= p; ++j) d[0][j] = ndu[j][p];
    for (int r = 0; r <= p; ++r) {
      int s1 = 0, s2 = 1;
      a[0][0] = 1;
      for (int k = 1; k <= p; ++k) {
        double v = 0;
        const int rk = r - k, pk = p - k;
        if (r >= k) {
          a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
          v = a[s2][0] * ndu[rk][pk];
        }
        const int j1 = rk >= -1 ? 1 : -rk;
        const int j2 = r - 1 <= pk ? k - 1 : p - r;
        for (int j = j1; j <= j2; ++j) {
          a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][rk + j];
          v += a[s2][j] * ndu[rk + j][pk];
        }
        if (r <= pk) {
          a[s2][k] = -a[s1][k - 1] / ndu[pk + 1][r];
          v += a[s2][k] * ndu[r][pk];
        }
        d[k][r] = v;
        std::swap(s1, s2);
      }
    }
    double factor = p;
    for (int k = 1; k <= p; ++k) {
      for (int j = 0; j <= p; ++j) d[k][j] *= factor;
      factor *= p - k;
    }
    return i;
  }

  /// The spline with control points `control` as a piecewise polynomial (one cubic per span).
  PiecewisePolynomial<double> curve(const Eigen::VectorXd& control) const {
    PiecewisePolynomial<double> out;
    const std::size_t n = size();
    for (std::size_t i = 3; i < n; ++i) {
      if (!(knots_[i + 1] > knots_[i])) continue;
      double d[4][4];
      evaluate(knots_[i], d);
      PiecewisePolynomial<double>::Coefficients c = PiecewisePolynomial<double>::Coefficients::Zero();
      const double scale[4] = {1, 1, 0.5, 1.0 / 6.0};  // Taylor coefficients at the span start
      for (int k = 0; k < 4; ++k)
        for (int j = 0; j < 4; ++j) c[k] += scale[k] * d[k][j] * control[static_cast<Eigen::Index>(i - 3) + j];
      out.append(knots_[i], knots_[i + 1], c);
    }
    return out;
  }

 private:
  std::vector<double> knots_;
};

/// The outcome of the auto detector.
struct TorsoBalanceReport {
  bool held = false;           ///< the ZMP is inside the target region at every sample
  std::size_t samples = 0;     ///< samples checked
  /// The sample where the ZMP is farthest outside its region (when not held), or nearest its
  /// ends (when held): time [s], step, phase, and the signed distance [m] from the ZMP to the
  /// nearer end of the region (positive inside, negative outside).
  double worst_time = 0;
  int worst_step = 0;
  Phase worst_phase = Phase::double_support;
  double worst_distance = 0;
  double worst_zmp = 0;        ///< the ZMP there, along the support line from its rear end [m]
  double worst_lo = 0, worst_hi = 0;  ///< the region there, same measure [m]
  double pitch_min = 0, pitch_max = 0;  ///< the profile's extreme pitches [rad]
  double peak_pitch_acceleration = 0;   ///< largest |θ̈| at the samples [rad/s²]
  double range_lo = 0, range_hi = 0;    ///< the torso range used [rad]
  int iterations = 0;          ///< Gauss–Newton iterations
};

/// The torso profile and its report.
struct TorsoBalance {
  PiecewisePolynomial<double> pitch;  ///< θ(t) [rad] over the walk
  TorsoBalanceReport report;
};

namespace detail {
struct BalanceSampleBasis {
  std::size_t span = 0;
  double d[3][4] = {};  // value, first and second derivative of the four basis functions

  // The profile's θ, θ̇ and θ̈ at this sample from the control points.
  void evaluate(const Eigen::VectorXd& control, double (&u)[3]) const noexcept {
    u[0] = u[1] = u[2] = 0;
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 4; ++j) u[k] += d[k][j] * control[static_cast<Eigen::Index>(span - 3) + j];
  }
};

// Squared hinge excursion objective of the fit (see the file comment); fills the residual
// excursions and, when `normal` is given, the Gauss–Newton normal matrix and gradient.
inline double balance_objective(const TorsoBody& body, const std::vector<TorsoZmpTerms>& terms,
                                const std::vector<BalanceSampleBasis>& basis, const std::vector<double>& weight,
                                const Eigen::VectorXd& control, const std::vector<Eigen::Index>& to_param,
                                double smooth, double pin, double pin_value, Eigen::MatrixXd* normal,
                                Eigen::VectorXd* gradient) {
  if (normal) {
    normal->setZero();
    gradient->setZero();
  }
  double phi = 0;
  for (std::size_t i = 0; i < terms.size(); ++i) {
    const BalanceSampleBasis& b = basis[i];
    double u[3];
    b.evaluate(control, u);
    double s = 0;
    Eigen::Vector3d g;
    const TorsoZmpTerms& tm = terms[i];
    const double width = tm.hi - tm.lo;
    const double inset = std::min(balance_inset, 0.25 * width);
    double e = 0;
    bool outside = false;
    if (!torso_zmp(body, tm, u[0], u[1], u[2], s, normal ? &g : nullptr)) {
      e = 1;  // no ground reaction: far from any region
    } else if (s < tm.lo + inset) {
      e = s - (tm.lo + inset);
      outside = true;
    } else if (s > tm.hi - inset) {
      e = s - (tm.hi - inset);
      outside = true;
    }
    // Smoothness: sqrt(smooth · w) θ̈ per sample, a quadrature of smooth ∫ θ̈² dt.
    const double rs = std::sqrt(smooth * weight[i]);
    phi += e * e + rs * rs * u[2] * u[2];
    if (!normal) continue;
    double je[4], js[4];
    for (int j = 0; j < 4; ++j) {
      je[j] = outside ? g[0] * b.d[0][j] + g[1] * b.d[1][j] + g[2] * b.d[2][j] : 0.0;
      js[j] = rs * b.d[2][j];
    }
    for (int j = 0; j < 4; ++j) {
      const Eigen::Index pj = to_param[b.span - 3 + static_cast<std::size_t>(j)];
      (*gradient)[pj] += je[j] * e + js[j] * rs * u[2];
      for (int l = 0; l < 4; ++l) {
        const Eigen::Index pl = to_param[b.span - 3 + static_cast<std::size_t>(l)];
        (*normal)(pj, pl) += je[j] * je[l] + js[j] * js[l];
      }
    }
  }
  // A faint pull of every control point towards the configured torso_pitch fixes the profile
  // where nothing else does.
  for (Eigen::Index j = 0; j < control.size(); ++j) {
    const double d = control[j] - pin_value;
    phi += pin * d * d;
    if (normal) {
      (*gradient)[to_param[static_cast<std::size_t>(j)]] += pin * d;
      (*normal)(to_param[static_cast<std::size_t>(j)], to_param[static_cast<std::size_t>(j)]) += pin;
    }
  }
  return phi;
}
}  // namespace detail

namespace detail {
// Solves A x = b for a symmetric positive definite A whose non-zeros lie within `width` of the
// diagonal (the normal matrix of the fit: each sample touches four neighbouring control points),
// by a banded Cholesky factorization: O(n width²) instead of the dense O(n³).
inline Eigen::VectorXd solve_banded_spd(const Eigen::MatrixXd& a, const Eigen::VectorXd& b, Eigen::Index width) {
  const Eigen::Index n = a.rows();
  Eigen::MatrixXd l = Eigen::MatrixXd::Zero(n, width + 1);  // l(i, d) = L(i, i − d)
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = j; i <= std::min(n - 1, j + width); ++i) {
      double sum = a(i, j);
      for (Eigen::Index k = std::max<Eigen::Index>(0, i - width); k < j; ++k) sum -= l(i, i - k) * l(j, j - k);
      if (i == j) {
        l(j, 0) = std::sqrt(std::max(sum, 1e-300));
      } else {
        l(i, i - j) = sum / l(j, 0);
      }
    }
  }
  Eigen::VectorXd x = b;
  for (Eigen::Index i = 0; i < n; ++i) {  // L y = b
    for (Eigen::Index k = std::max<Eigen::Index>(0, i - width); k < i; ++k) x[i] -= l(i, i - k) * x[k];
    x[i] /= l(i, 0);
  }
  for (Eigen::Index i = n - 1; i >= 0; --i) {  // Lᵀ x = y
    for (Eigen::Index k = i + 1; k <= std::min(n - 1, i + width); ++k) x[i] -= l(k, k - i) * x[k];
    x[i] /= l(i, 0);
  }
  return x;
}
}  // namespace detail

/// The breaks of the torso profile over [0, t_end]: every time in `phase_bounds` (sorted, within
/// the walk) and evenly spaced ones between, about torso_knot_spacing apart.
inline std::vector<double> torso_profile_breaks(const std::vector<double>& phase_bounds, double t_end) {
  std::vector<double> b{0.0};
  std::vector<double> bounds = phase_bounds;
  bounds.push_back(t_end);
  for (double next : bounds) {
    const double from = b.back();
    if (!(next > from + 1e-9)) continue;
    const int n = std::max(1, static_cast<int>(std::ceil((next - from) / torso_knot_spacing - 1e-9)));
    for (int k = 1; k < n; ++k) b.push_back(from + (next - from) * k / n);
    b.push_back(next);
  }
  return b;
}

/// The auto detector: the torso pitch profile over the breaks that keeps the ZMP of every
/// sample inside its region (see the file comment), within [range_lo, range_hi] [rad], pulled
/// faintly towards `reference` [rad]. Never throws for an unreachable region: the report says
/// whether the region was held and, if not, where the ZMP stays farthest out.
inline TorsoBalance solve_torso_balance(const TorsoBody& body, const std::vector<TorsoZmpTerms>& terms,
                                        const std::vector<double>& breaks, double range_lo, double range_hi,
                                        double reference) {
  const CubicBSplineBasis spline(breaks);
  const std::size_t n = spline.size();
  if (n < 7) throw Error("torso profile", "", "internal: too few knots for the torso profile");
  // Parameters: the control points, with the first three and the last three tied (at rest).
  const Eigen::Index np = static_cast<Eigen::Index>(n) - 4;
  std::vector<Eigen::Index> to_param(n);
  for (std::size_t j = 0; j < n; ++j)
    to_param[j] = std::clamp(static_cast<Eigen::Index>(j) - 2, Eigen::Index(0), np - 1);
  const auto controls = [&](const Eigen::VectorXd& p) {
    Eigen::VectorXd c(static_cast<Eigen::Index>(n));
    for (std::size_t j = 0; j < n; ++j) c[static_cast<Eigen::Index>(j)] = p[to_param[j]];
    return c;
  };
  std::vector<detail::BalanceSampleBasis> basis(terms.size());
  std::vector<double> weight(terms.size());
  for (std::size_t i = 0; i < terms.size(); ++i) {
    double d[4][4];
    basis[i].span = spline.evaluate(terms[i].time, d);
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 4; ++j) basis[i].d[k][j] = d[k][j];
    const double before = i > 0 ? terms[i].time - terms[i - 1].time : 0.0;
    const double after = i + 1 < terms.size() ? terms[i + 1].time - terms[i].time : 0.0;
    weight[i] = 0.5 * (before + after);
  }
  const double lo = range_lo, hi = range_hi;
  const double start = std::clamp(reference, lo, hi);
  Eigen::VectorXd p = Eigen::VectorXd::Constant(np, start);
  const double pin = 1e-9;  // the pull towards `reference`, per control point [m²/rad²]
  int iterations = 0;
  Eigen::MatrixXd normal(np, np);
  Eigen::VectorXd gradient(np);
  const auto objective = [&](const Eigen::VectorXd& q, double smooth, Eigen::MatrixXd* nm, Eigen::VectorXd* gr) {
    return detail::balance_objective(body, terms, basis, weight, controls(q), to_param, smooth, pin, start, nm, gr);
  };
  const auto held = [&](const Eigen::VectorXd& q) {
    const Eigen::VectorXd c = controls(q);
    for (std::size_t i = 0; i < terms.size(); ++i) {
      double u[3];
      basis[i].evaluate(c, u);
      double s = 0;
      if (!torso_zmp(body, terms[i], u[0], u[1], u[2], s) || s < terms[i].lo || s > terms[i].hi) return false;
    }
    return true;
  };
  // Smoothness weights [m² s³/rad²], from firm to faint: the first picks a calm profile, the
  // later ones give the region priority when the first leaves the ZMP outside it; the fit stops
  // at the first that holds the region.
  for (double smooth : {1e-4, 1e-6, 1e-8, 1e-10}) {
    double phi = objective(p, smooth, &normal, &gradient);
    double lambda = 1e-3;
    int quiet = 0;
    for (int it = 0; it < 200; ++it, ++iterations) {
      // Projected Levenberg–Marquardt: variables on a bound that the gradient pushes outward
      // stay there, the rest take the damped Gauss–Newton step, projected onto the range; the
      // damping falls after a step that lowers the objective and rises after one that does not.
      std::vector<bool> fixed(static_cast<std::size_t>(np));
      for (Eigen::Index j = 0; j < np; ++j)
        fixed[static_cast<std::size_t>(j)] = (p[j] <= lo && gradient[j] > 0) || (p[j] >= hi && gradient[j] < 0);
      bool improved = false;
      double phi_trial = phi;
      Eigen::VectorXd trial;
      for (int attempt = 0; attempt < 12 && !improved; ++attempt) {
        Eigen::MatrixXd a = normal;
        Eigen::VectorXd rhs = -gradient;
        for (Eigen::Index j = 0; j < np; ++j)
          if (fixed[static_cast<std::size_t>(j)]) {
            a.row(j).setZero();
            a.col(j).setZero();
            a(j, j) = 1;
            rhs[j] = 0;
          }
        a.diagonal().array() += 1e-14 + lambda * a.diagonal().array().abs();
        trial = (p + detail::solve_banded_spd(a, rhs, 3)).cwiseMax(lo).cwiseMin(hi);
        phi_trial = objective(trial, smooth, nullptr, nullptr);
        if (phi_trial < phi) {
          improved = true;
          lambda = std::max(lambda / 3, 1e-9);
        } else {
          lambda *= 4;
        }
      }
      if (!improved) break;
      const double decrease = phi - phi_trial;
      p = trial;
      phi = objective(p, smooth, &normal, &gradient);
      quiet = decrease <= 1e-10 * phi ? quiet + 1 : 0;
      if (quiet >= 3 || phi <= 0) break;
    }
    if (held(p)) break;
  }

  TorsoBalance out;
  const Eigen::VectorXd c = controls(p);
  out.pitch = spline.curve(c);
  TorsoBalanceReport& r = out.report;
  r.iterations = iterations;
  r.range_lo = lo;
  r.range_hi = hi;
  r.samples = terms.size();
  r.pitch_min = c.minCoeff();
  r.pitch_max = c.maxCoeff();
  r.held = true;
  double worst = std::numeric_limits<double>::infinity();
  double pmin = std::numeric_limits<double>::infinity(), pmax = -pmin;
  for (std::size_t i = 0; i < terms.size(); ++i) {
    const CurvePoint<double> u = out.pitch.evaluate(terms[i].time);
    pmin = std::min(pmin, u.value);
    pmax = std::max(pmax, u.value);
    r.peak_pitch_acceleration = std::max(r.peak_pitch_acceleration, std::abs(u.second));
    double s = 0;
    const bool exists = torso_zmp(body, terms[i], u.value, u.first, u.second, s);
    const double distance = exists ? std::min(s - terms[i].lo, terms[i].hi - s) : -1e300;
    if (distance < 0) r.held = false;
    if (distance < worst) {
      worst = distance;
      r.worst_time = terms[i].time;
      r.worst_step = terms[i].step;
      r.worst_phase = terms[i].phase;
      r.worst_distance = distance;
      r.worst_zmp = s;
      r.worst_lo = terms[i].lo;
      r.worst_hi = terms[i].hi;
    }
  }
  if (!terms.empty()) {
    r.pitch_min = pmin;
    r.pitch_max = pmax;
  }
  return out;
}

}  // namespace biped7
