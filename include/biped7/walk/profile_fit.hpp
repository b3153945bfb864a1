#pragma once
/// \file profile_fit.hpp
/// A profile fitted so that the ZMP stays inside a target region at every sample: one clamped
/// cubic B-spline u(t) over the whole walk (C² everywhere), at rest at both ends (its first
/// three and last three control points tied), whose control points minimize
///   Σ_i e_i² + smooth Σ_i w_i ü(t_i)² + pin Σ_j (c_j − pin_value)²,
/// where e_i is how far the ZMP of sample i lies outside its region (shrunk by balance_inset, so
/// that a converged fit lies strictly inside; zero inside), w_i the sample's share of the walk's
/// time (a quadrature of ∫ ü² dt), within bounds on the control points (a B-spline lies in the
/// hull of its control points, so the whole profile respects them). The solver (fit_profile) is
/// prox-linear on the analytic Jacobian (the ZMP's gradient with respect to u, u̇, ü times the
/// B-spline basis and its derivatives; no finite differences), run for a falling sequence of
/// weights until the region is held.
///
/// Two passes fit such a profile: the fixed ZMP's torso pitch (torso_balance.hpp) and the
/// balanced hip's horizontal offset (hip_balance.hpp). Configuration time only (allocates).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "biped7/core/error.hpp"
#include "biped7/motion/curve.hpp"
#include "biped7/motion/gait_sample.hpp"

namespace biped7 {

/// How far inside the region a profile fit aims, in [m] (at most a quarter of the region's
/// width), so that the small regularization cannot leave a converged profile just outside it.
inline constexpr double balance_inset = 1e-3;

/// The weight of a profile's excursion outside its value bounds, as a factor on the metres of
/// excursion in the residual: 1 cm out costs as much as a sample without a ZMP, so that the
/// fit's steps stop short of the bounds (for the hip: where the IK would find no leg).
inline constexpr double value_bound_scale = 100;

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

/// The breaks of a profile over [0, t_end]: every time in `phase_bounds` (sorted, within the
/// walk) and evenly spaced ones between, about `spacing` [s] apart.
inline std::vector<double> profile_breaks(const std::vector<double>& phase_bounds, double t_end, double spacing) {
  std::vector<double> b{0.0};
  std::vector<double> bounds = phase_bounds;
  bounds.push_back(t_end);
  for (double next : bounds) {
    const double from = b.back();
    if (!(next > from + 1e-9)) continue;
    const int n = std::max(1, static_cast<int>(std::ceil((next - from) / spacing - 1e-9)));
    for (int k = 1; k < n; ++k) b.push_back(from + (next - from) * k / n);
    b.push_back(next);
  }
  return b;
}

/// Where a profile leaves the ZMP farthest outside its region (when not held) or nearest its
/// ends (when held), over the samples checked.
struct RegionExcursion {
  bool held = true;          ///< the ZMP is inside the target region at every sample checked
  std::size_t samples = 0;   ///< samples checked
  double worst_time = 0;     ///< [s]
  int worst_step = 0;
  Phase worst_phase = Phase::double_support;
  /// The signed distance [m] from the ZMP to the nearer end of the region (positive inside).
  double worst_distance = 1e300;
  double worst_zmp = 0;               ///< the ZMP there, along the support line from its rear end [m]
  double worst_lo = 0, worst_hi = 0;  ///< the region there, same measure [m]

  /// Adds one sample: its ZMP `along` the line (if `exists`) and its region [lo, hi].
  void add(double time, int step, Phase phase, bool exists, double along, double lo, double hi) noexcept {
    ++samples;
    const double distance = exists ? std::min(along - lo, hi - along) : -1e300;
    if (distance < 0) held = false;
    if (distance < worst_distance) {
      worst_time = time;
      worst_step = step;
      worst_phase = phase;
      worst_distance = distance;
      worst_zmp = along;
      worst_lo = lo;
      worst_hi = hi;
    }
  }
};

/// The weights of one round of a profile fit (see the file comment).
struct ProfileFitWeights {
  double smooth = 0;  ///< on ∫ ü² dt
  double pin = 0;     ///< per control point, on (c − pin_value)²
};

/// The bounds, the faint preference and the rounds of a profile fit.
struct ProfileFitSettings {
  double lower = -1e300, upper = 1e300;  ///< bounds on every control point
  /// Bounds [lo, hi] on the profile's value at each sample, kept by a penalty like the region's
  /// (empty: none).
  std::vector<std::pair<double, double>> value_bounds;
  double pin_value = 0;                  ///< the value the pin pulls towards (and the start)
  /// Control points to start from instead (as ProfileFit::control; ignored unless sized so).
  Eigen::VectorXd initial;
  std::vector<ProfileFitWeights> rounds; ///< from firm to faint; the fit stops at the first that holds
  /// A round ends after three steps in a row that lower the objective by at most this fraction
  /// of it (or at 200 iterations).
  double quiet_decrease = 1e-10;
  /// Whether a round also ends at the first step that holds the region and lowers the objective
  /// by at most quiet_decrease.
  bool stop_when_held = false;
  /// Semismooth Newton steps on each linearized model (1: one Gauss–Newton step, as cheap as the
  /// ZMP's own pass; more where the ZMP costs many model passes, as the hip's IK does).
  int model_steps = 1;
  /// Outer steps between fresh gradients (1: every step; more: chord steps between, where the
  /// gradient costs several times the ZMP's value).
  int gradient_every = 1;
};

/// The control points found and the work it took.
struct ProfileFit {
  Eigen::VectorXd control;
  int iterations = 0;  ///< outer (linearization) iterations over all rounds
};

namespace detail {
/// A symmetric matrix whose non-zeros lie within `width` of the diagonal, stored by its lower
/// band: band(i, d) = A(i, i − d), d = 0 … width.
struct BandMatrix {
  Eigen::MatrixXd band;

  BandMatrix(Eigen::Index n, Eigen::Index width) : band(Eigen::MatrixXd::Zero(n, width + 1)) {}
  Eigen::Index size() const noexcept { return band.rows(); }
  Eigen::Index width() const noexcept { return band.cols() - 1; }
  void set_zero() noexcept { band.setZero(); }
  /// A(i, j) += v and A(j, i) += v for i > j; A(i, i) += v for i == j; nothing for i < j (its
  /// mirror is added as (j, i)).
  void add(Eigen::Index i, Eigen::Index j, double v) noexcept {
    if (i >= j) band(i, i - j) += v;
  }
  /// Replaces row and column j by those of the identity (a variable held fixed).
  void fix(Eigen::Index j) noexcept {
    band.row(j).setZero();
    band(j, 0) = 1;
    for (Eigen::Index d = 1; d <= width() && j + d < size(); ++d) band(j + d, d) = 0;
  }
  Eigen::MatrixXd dense() const {
    const Eigen::Index n = size();
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index d = 0; d <= width() && d <= i; ++d) a(i, i - d) = a(i - d, i) = band(i, d);
    return a;
  }
};

struct BalanceSampleBasis {
  std::size_t span = 0;
  double d[3][4] = {};  // value, first and second derivative of the four basis functions

  // The profile's u, u̇ and ü at this sample from the control points.
  void evaluate(const Eigen::VectorXd& control, double (&u)[3]) const noexcept {
    u[0] = u[1] = u[2] = 0;
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 4; ++j) u[k] += d[k][j] * control[static_cast<Eigen::Index>(span - 3) + j];
  }
};

// The fit's objective (see the file comment) for samples with .lo and .hi (the region, along the
// support line) and `zmp(i, u, s, gradient)`, which sets the ZMP s of sample i for the profile's
// u[3] = (u, u̇, ü) and, when `gradient` is not null, ds/du; it returns false where no ZMP exists.
// Fills, when `normal` is given, the Gauss–Newton normal matrix (band width 3: each sample
// touches four neighbouring control points) and gradient.
template <class Sample, class Zmp>
double balance_objective(const std::vector<Sample>& samples, Zmp&& zmp, const std::vector<BalanceSampleBasis>& basis,
                         const std::vector<double>& weight, const Eigen::VectorXd& control,
                         const std::vector<Eigen::Index>& to_param, double smooth, double pin, double pin_value,
                         const std::vector<std::pair<double, double>>& value_bounds, BandMatrix* normal,
                         Eigen::VectorXd* gradient) {
  if (normal) {
    normal->set_zero();
    gradient->setZero();
  }
  double phi = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const BalanceSampleBasis& b = basis[i];
    double u[3];
    b.evaluate(control, u);
    double s = 0;
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    const Sample& tm = samples[i];
    const double width = tm.hi - tm.lo;
    const double inset = std::min(balance_inset, 0.25 * width);
    double e = 0;
    bool outside = false;
    if (!zmp(i, u, s, normal ? &g : nullptr)) {
      e = 1;  // no ground reaction: far from any region
    } else if (s < tm.lo + inset) {
      e = s - (tm.lo + inset);
      outside = true;
    } else if (s > tm.hi - inset) {
      e = s - (tm.hi - inset);
      outside = true;
    }
    // Smoothness: sqrt(smooth · w) ü per sample, a quadrature of smooth ∫ ü² dt.
    const double rs = std::sqrt(smooth * weight[i]);
    // The value's excursion outside its bounds, if any.
    double ev = 0;
    if (!value_bounds.empty()) {
      if (u[0] < value_bounds[i].first) ev = u[0] - value_bounds[i].first;
      if (u[0] > value_bounds[i].second) ev = u[0] - value_bounds[i].second;
    }
    ev *= value_bound_scale;
    phi += e * e + rs * rs * u[2] * u[2] + ev * ev;
    if (!normal) continue;
    double je[4], js[4], jv[4];
    for (int j = 0; j < 4; ++j) {
      je[j] = outside ? g[0] * b.d[0][j] + g[1] * b.d[1][j] + g[2] * b.d[2][j] : 0.0;
      js[j] = rs * b.d[2][j];
      jv[j] = ev != 0 ? value_bound_scale * b.d[0][j] : 0.0;
    }
    for (int j = 0; j < 4; ++j) {
      const Eigen::Index pj = to_param[b.span - 3 + static_cast<std::size_t>(j)];
      (*gradient)[pj] += je[j] * e + js[j] * rs * u[2] + jv[j] * ev;
      for (int l = 0; l < 4; ++l) {
        const Eigen::Index pl = to_param[b.span - 3 + static_cast<std::size_t>(l)];
        normal->add(pj, pl, je[j] * je[l] + js[j] * js[l] + jv[j] * jv[l]);
      }
    }
  }
  // The pull of every control point towards pin_value fixes the profile where nothing else does.
  for (Eigen::Index j = 0; j < control.size(); ++j) {
    const double d = control[j] - pin_value;
    phi += pin * d * d;
    if (normal) {
      (*gradient)[to_param[static_cast<std::size_t>(j)]] += pin * d;
      normal->add(to_param[static_cast<std::size_t>(j)], to_param[static_cast<std::size_t>(j)], pin);
    }
  }
  return phi;
}

// Solves A x = b for a symmetric positive definite band matrix A by a banded Cholesky
// factorization: O(n width²) instead of the dense O(n³).
inline Eigen::VectorXd solve_banded_spd(const BandMatrix& a, const Eigen::VectorXd& b) {
  const Eigen::Index n = a.size(), width = a.width();
  Eigen::MatrixXd l = Eigen::MatrixXd::Zero(n, width + 1);  // l(i, d) = L(i, i − d)
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = j; i <= std::min(n - 1, j + width); ++i) {
      double sum = a.band(i, i - j);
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

/// The profile fit of the file comment over `spline`, for `samples` (each with .time, .lo and
/// .hi) and `zmp(i, u, s, gradient)` as balance_objective takes it. Never throws for a region
/// that cannot be held: the caller checks the result.
///
/// The solver is prox-linear (a Levenberg–Marquardt whose model keeps the region's kinks): at
/// each outer step the ZMP of every sample is linearized in (u, u̇, ü), and the convex
/// piecewise-quadratic model that results (the exact region penalty of the linear ZMP, the
/// exact smoothness, bound and pin terms, and a proximal damping) is minimized by a semismooth
/// Newton iteration on the banded normal equations. The model's minimizer is taken when the
/// true objective falls; otherwise the damping rises. A change of which samples lie outside the
/// region costs no outer step; and the gradient, four times the cost of the ZMP's value for the
/// hip, is taken again only when the model stops predicting well (a chord step otherwise).
template <class Sample, class Zmp>
ProfileFit fit_profile(const CubicBSplineBasis& spline, const std::vector<Sample>& samples, Zmp&& zmp,
                       const ProfileFitSettings& settings) {
  const std::size_t n = spline.size();
  if (n < 7) throw Error("profile", "", "internal: too few knots for a profile");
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
  std::vector<detail::BalanceSampleBasis> basis(samples.size());
  std::vector<double> weight(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    double d[4][4];
    basis[i].span = spline.evaluate(samples[i].time, d);
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 4; ++j) basis[i].d[k][j] = d[k][j];
    const double before = i > 0 ? samples[i].time - samples[i - 1].time : 0.0;
    const double after = i + 1 < samples.size() ? samples[i + 1].time - samples[i].time : 0.0;
    weight[i] = 0.5 * (before + after);
  }
  const double lo = settings.lower, hi = settings.upper;
  const double start = std::clamp(settings.pin_value, lo, hi);
  Eigen::VectorXd p = Eigen::VectorXd::Constant(np, start);
  if (settings.initial.size() == static_cast<Eigen::Index>(n))
    for (std::size_t j = 0; j < n; ++j)
      p[to_param[j]] = std::clamp(settings.initial[static_cast<Eigen::Index>(j)], lo, hi);
  int iterations = 0;

  // The ZMP of each sample linearized at the outer iterate: s ≈ offset + slope · (u, u̇, ü).
  struct Linear {
    bool exists = false;
    double offset = 0;
    Eigen::Vector3d slope = Eigen::Vector3d::Zero();
  };
  std::vector<Linear> linear(samples.size());
  // The true ZMP of the last pass, at (u, u̇, ü) = at.
  struct Value {
    bool exists = false;
    double s = 0, at[3] = {0, 0, 0};
  };
  std::vector<Value> last(samples.size());
  // The true ZMP, recording its linearization (with `record`), its value and whether it lies
  // in its region.
  bool record = false, held = true;
  const auto true_zmp = [&](std::size_t i, const double (&u)[3], double& s, Eigen::Vector3d*) {
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    const bool exists = zmp(i, u, s, record ? &g : nullptr);
    if (!exists || s < samples[i].lo || s > samples[i].hi) held = false;
    if (record) linear[i] = {exists, exists ? s - (g[0] * u[0] + g[1] * u[1] + g[2] * u[2]) : 0.0, g};
    last[i] = {exists, s, {u[0], u[1], u[2]}};
    return exists;
  };
  // The linearization moved to the last pass's values, with the slopes of the last gradient
  // pass (a chord step: the gradient, four times the cost of a value, is not taken again while
  // the model keeps predicting well).
  const auto move_linearization = [&]() {
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const Value& v = last[i];
      Linear& l = linear[i];
      l.exists = v.exists;
      l.offset = v.exists ? v.s - (l.slope[0] * v.at[0] + l.slope[1] * v.at[1] + l.slope[2] * v.at[2]) : 0.0;
    }
  };
  const auto linear_zmp = [&](std::size_t i, const double (&u)[3], double& s, Eigen::Vector3d* gradient) {
    const Linear& l = linear[i];
    if (!l.exists) return false;
    s = l.offset + l.slope[0] * u[0] + l.slope[1] * u[1] + l.slope[2] * u[2];
    if (gradient) *gradient = l.slope;
    return true;
  };

  for (const ProfileFitWeights& round : settings.rounds) {
    const auto true_objective = [&](const Eigen::VectorXd& q, bool linearize) {
      record = linearize;
      held = true;
      return detail::balance_objective(samples, true_zmp, basis, weight, controls(q), to_param, round.smooth,
                                       round.pin, start, settings.value_bounds, nullptr, nullptr);
    };
    // The model at the outer iterate `centre`, with its proximal damping lambda · diag · (q − centre)².
    Eigen::VectorXd centre = p, damping = Eigen::VectorXd::Zero(np);
    const auto model = [&](const Eigen::VectorXd& q, detail::BandMatrix* nm, Eigen::VectorXd* gr) {
      double m = detail::balance_objective(samples, linear_zmp, basis, weight, controls(q), to_param, round.smooth,
                                           round.pin, start, settings.value_bounds, nm, gr);
      const Eigen::VectorXd dq = q - centre;
      m += dq.dot(damping.cwiseProduct(dq));
      if (nm) {
        nm->band.col(0) += damping;
        *gr += damping.cwiseProduct(dq);
      }
      return m;
    };
    // Semismooth Newton on the model from `centre`: each step solves the model's quadratic for
    // the samples outside their regions now, projected onto the bounds (variables on a bound
    // that the gradient pushes outward stay there), halved until the model falls.
    detail::BandMatrix normal(np, 3);
    Eigen::VectorXd gradient(np);
    // The model's normal matrix and gradient at the centre without damping (the damping adds
    // only its diagonal there), kept for every attempt of an outer step.
    detail::BandMatrix centre_normal(np, 3);
    Eigen::VectorXd centre_gradient(np);
    double centre_model = 0;
    const auto minimize_model = [&]() {
      Eigen::VectorXd q = centre;
      double m = centre_model;
      normal = centre_normal;
      normal.band.col(0) += damping;
      gradient = centre_gradient;
      for (int step = 0; step < settings.model_steps; ++step) {
        detail::BandMatrix a = normal;
        Eigen::VectorXd rhs = -gradient;
        for (Eigen::Index j = 0; j < np; ++j)
          if ((q[j] <= lo && gradient[j] > 0) || (q[j] >= hi && gradient[j] < 0)) {
            a.fix(j);
            rhs[j] = 0;
          }
        a.band.col(0).array() += 1e-14 * (1 + a.band.col(0).array().abs());
        const Eigen::VectorXd dq = detail::solve_banded_spd(a, rhs);
        // One step: the projected Gauss–Newton step itself (the true objective judges it).
        if (settings.model_steps == 1) return Eigen::VectorXd((q + dq).cwiseMax(lo).cwiseMin(hi));
        // The decrease the quadratic of this piece predicts for the full step: none left, done.
        if (!(0.5 * rhs.dot(dq) > 1e-12 * m)) break;
        double t = 1, m_trial = m;
        Eigen::VectorXd trial;
        for (int half = 0; half < 8; ++half, t *= 0.5) {
          trial = (q + t * dq).cwiseMax(lo).cwiseMin(hi);
          m_trial = model(trial, nullptr, nullptr);
          if (m_trial < m) break;
        }
        if (!(m_trial < m)) break;
        const double decrease = m - m_trial;
        q = trial;
        if (step + 1 == settings.model_steps) break;
        m = model(q, &normal, &gradient);
        if (decrease <= 1e-12 * m) break;
      }
      return q;
    };

    double phi = true_objective(p, true);
    bool p_held = held;
    double lambda = 1e-3;
    int quiet = 0, since_gradient = 0;
    for (int it = 0; it < 200; ++it, ++iterations) {
      centre = p;
      damping.setZero();
      centre_model = model(p, &centre_normal, &centre_gradient);
      const Eigen::VectorXd scale = centre_normal.band.col(0).cwiseAbs();
      bool improved = false;
      double phi_trial = phi;
      Eigen::VectorXd trial;
      // On a chord linearization two rejections are enough to ask for a fresh gradient.
      int attempt = 0;
      for (; attempt < (since_gradient == 0 ? 12 : 2) && !improved; ++attempt) {
        damping = lambda * scale;
        trial = minimize_model();
        phi_trial = true_objective(trial, false);
        if (phi_trial < phi) {
          improved = true;
          if (attempt == 0) lambda = std::max(lambda / 3, 1e-9);  // keep what a rejection taught
        } else {
          lambda *= 4;
        }
      }
      if (!improved && since_gradient > 0) {
        phi = true_objective(p, true);
        since_gradient = 0;
        continue;
      }
      if (!improved) break;
      const bool trial_held = held;
      const double decrease = phi - phi_trial;
      p = trial;
      p_held = trial_held;
      quiet = decrease <= settings.quiet_decrease * phi_trial ? quiet + 1 : 0;
      if (settings.stop_when_held && quiet > 0 && p_held) break;
      if (quiet >= 3 || phi_trial <= 0) break;
      // A fresh gradient when the model needed more damping than last time, or every
      // gradient_every steps; otherwise the chord step from the trial's values.
      ++since_gradient;
      if (attempt > 1 || since_gradient >= settings.gradient_every) {
        phi = true_objective(p, true);
        since_gradient = 0;
      } else {
        phi = phi_trial;
        move_linearization();
      }
    }
    if (p_held) break;
  }
  return {controls(p), iterations};
}

}  // namespace biped7
