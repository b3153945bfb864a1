// The hip optimization (optimize.hpp) on NLopt's C++ API. NLopt stays in this file, out of the
// public headers.
#include "biped7/optimize/optimize.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <nlopt.hpp>
#include <unsupported/Eigen/AutoDiff>

#include "biped7/core/error.hpp"
#include "biped7/walk/walk.hpp"

namespace biped7 {

namespace {

constexpr const char* variable_keys[design_variable_count] = {"x_ed", "x_sd", "hip_height_min", "hip_height_max",
                                                              "torso_pitch"};
constexpr const char* algorithm_names[] = {"direct-cobyla", "multistart", "cobyla", "isres",
                                           "direct-slsqp", "slsqp", "mma"};
constexpr const char* objective_names[] = {"knee-peak", "knee-rms", "energy", "margin"};

}  // namespace

const char* to_string(DesignVariable variable) noexcept { return variable_keys[static_cast<int>(variable)]; }

DesignVariable parse_design_variable(const std::string& key) {
  for (std::size_t i = 0; i < design_variable_count; ++i)
    if (key == variable_keys[i]) return static_cast<DesignVariable>(i);
  throw Error("bounds", key,
              "bounds: unknown variable '" + key +
                  "', must be one of x_ed, x_sd, hip_height_min, hip_height_max, torso_pitch");
}

double get(const GaitParams& p, DesignVariable v) noexcept {
  switch (v) {
    case DesignVariable::x_ed: return p.x_ed;
    case DesignVariable::x_sd: return p.x_sd;
    case DesignVariable::hip_height_min: return p.hip_height_min;
    case DesignVariable::hip_height_max: return p.hip_height_max;
    case DesignVariable::torso_pitch: return p.torso_pitch;
  }
  return 0;
}

void set(GaitParams& p, DesignVariable v, double value) noexcept {
  switch (v) {
    case DesignVariable::x_ed: p.x_ed = value; break;
    case DesignVariable::x_sd: p.x_sd = value; break;
    case DesignVariable::hip_height_min: p.hip_height_min = value; break;
    case DesignVariable::hip_height_max: p.hip_height_max = value; break;
    case DesignVariable::torso_pitch: p.torso_pitch = value; break;
  }
}

const char* to_string(OptimizeAlgorithm algorithm) noexcept { return algorithm_names[static_cast<int>(algorithm)]; }

OptimizeAlgorithm parse_algorithm(const std::string& name) {
  for (int i = 0; i < 7; ++i)
    if (name == algorithm_names[i]) return static_cast<OptimizeAlgorithm>(i);
  throw Error("algorithm", name,
              "algorithm = " + name +
                  " is not one of direct-cobyla (default), multistart, cobyla, isres, direct-slsqp, slsqp, mma");
}

GaitObjective parse_objective(const std::string& name) {
  for (int i = 0; i < 4; ++i)
    if (name == objective_names[i]) return static_cast<GaitObjective>(i);
  throw Error("objective", name, "objective = " + name + " is not one of knee-peak (default), knee-rms, energy, margin");
}

void validate(const OptimizeSettings& s) {
  if (!std::isfinite(s.min_margin))
    throw Error("min_margin", format_value(s.min_margin), "min_margin = " + format_value(s.min_margin) + " m must be a finite number");
  for (std::size_t i = 0; i < design_variable_count; ++i) {
    const VariableBounds& b = s.bounds[i];
    const std::string text = format_value(b.lower) + ".." + format_value(b.upper);
    if (!(std::isfinite(b.lower) && std::isfinite(b.upper) && b.lower < b.upper))
      throw Error(variable_keys[i], text,
                  std::string("bounds of ") + variable_keys[i] + " = " + text +
                      " must be finite with lower < upper");
    const bool pitch = i == static_cast<std::size_t>(DesignVariable::torso_pitch);
    if (pitch ? !(b.lower > -1.5707963267948966 && b.upper < 1.5707963267948966) : !(b.lower >= 0))
      throw Error(variable_keys[i], text,
                  std::string("bounds of ") + variable_keys[i] + " = " + text +
                      (pitch ? " rad must lie strictly between -1.5708 and 1.5708 rad"
                             : (i < 2 ? " m must not be negative" : " m must be positive")));
    if (!pitch && i >= 2 && !(b.lower > 0))
      throw Error(variable_keys[i], text, std::string("bounds of ") + variable_keys[i] + " = " + text + " m must be positive");
  }
  if (!(s.search_sample_period >= 0 && std::isfinite(s.search_sample_period)))
    throw Error("search_sample_period", format_value(s.search_sample_period),
                "search_sample_period = " + format_value(s.search_sample_period) + " s must be zero or positive");
  const std::pair<const char*, int> budgets[] = {{"global_evaluations", s.global_evaluations},
                                                 {"local_evaluations", s.local_evaluations},
                                                 {"polish_evaluations", s.polish_evaluations},
                                                 {"starts", s.starts},
                                                 {"global_starts", s.global_starts}};
  for (const auto& [name, value] : budgets)
    if (value < 1)
      throw Error(name, std::to_string(value), std::string(name) + " = " + std::to_string(value) + " must be at least 1");
  if (!(s.x_tolerance > 0))
    throw Error("x_tolerance", format_value(s.x_tolerance), "x_tolerance = " + format_value(s.x_tolerance) + " must be positive");
}

DesignEvaluation evaluate_design(const Model& model, const GaitParams& params) {
  DesignEvaluation d;
  try {
    validate(params);
  } catch (const Error& e) {
    d.failure = e.what();
    return d;
  }
  // The plan (splines through the breakpoints) can refuse parameters it cannot fit.
  std::optional<WalkEvaluator<double>> built;
  try {
    built.emplace(make_walk(model, params));
  } catch (const Error& e) {
    d.failure = e.what();
    return d;
  }
  const WalkEvaluator<double>& walk = *built;
  WalkSummary& summary = d.objectives.summary;
  WalkSample<double> s;
  ActuatorEnergy energy;
  d.reach_deficit = -1e300;
  d.joint_excess = d.velocity_excess = d.effort_excess = -1e300;
  for (const double t : walk.plan().sample_times()) {
    const WalkFailure failure = walk.evaluate(t, s);
    // Both legs' reach is known at every sample, evaluated or not (solve_ik fills both legs).
    for (const LegIk<double>& leg : s.joints.legs) {
      const double deficit = leg.status == IkStatus::too_close ? leg.reach - leg.distance : leg.distance - leg.reach;
      if (deficit > d.reach_deficit) {
        d.reach_deficit = deficit;
        d.reach_time = t;
        d.reach_leg = static_cast<std::size_t>(leg.side);
      }
    }
    if (failure.failed()) {
      ++d.failed_samples;
      if (d.failure.empty()) d.failure = "a sample at t = " + format_value(t) + " s could not be evaluated";
      continue;
    }
    accumulate(summary, s);
    energy.add(s);
    for (std::size_t side = 0; side < 2; ++side)
      for (std::size_t j = 0; j < 3; ++j) {
        const JointLimits& lim = model.legs[side].limits[j];
        const auto k = static_cast<Eigen::Index>(3 * side + j);
        const double q = s.joints.q(k);
        const double excess = std::max(q - lim.upper, lim.lower - q);
        if (excess > d.joint_excess) {
          d.joint_excess = excess;
          d.joint_excess_joint = 3 * side + j;
          d.joint_time = t;
        }
        const double velocity = std::abs(s.joints.qd(k)) / lim.velocity - 1;
        if (velocity > d.velocity_excess) {
          d.velocity_excess = velocity;
          d.velocity_time = t;
          d.velocity_joint = 3 * side + j;
        }
        const double effort = std::abs(s.tau(k)) / lim.effort - 1;
        if (effort > d.effort_excess) {
          d.effort_excess = effort;
          d.effort_time = t;
          d.effort_joint = 3 * side + j;
        }
      }
  }
  if (summary.samples > 0) {
    for (double& r : summary.rms_tau) r = std::sqrt(r / static_cast<double>(summary.samples));
  } else {
    summary.min_margin = -1;  // nothing evaluated: no margin to speak of
  }
  summary.steps = walk.plan().step_count();
  summary.duration = walk.plan().duration();
  d.objectives.energy = energy.joules();
  d.objectives.knee_peak = summary.peak_knee_torque();
  d.objectives.knee_rms = summary.knee_rms();
  d.objectives.min_margin = summary.min_margin;
  d.valid = d.failed_samples == 0 && summary.samples > 0;
  if (d.valid) d.failure.clear();
  return d;
}

namespace {

using Ad = Eigen::AutoDiffScalar<Eigen::Matrix<double, static_cast<int>(design_variable_count), 1>>;

DesignGradient::Vector derivatives(const Ad& x) {
  DesignGradient::Vector v{};
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = x.derivatives()(static_cast<Eigen::Index>(i));
  return v;
}

double sign(double x) noexcept { return x > 0 ? 1.0 : (x < 0 ? -1.0 : 0.0); }

}  // namespace

DesignGradient design_gradient(const Model& model, const GaitParams& params, const DesignEvaluation& at, bool sums) {
  DesignGradient g;
  g.valid = at.valid;
  if (!at.valid) return g;
  // Seed the five design variables: the walk then carries d/d(x_ed, x_sd, H_min, H_max, pitch).
  HipDesign<Ad> design;
  Ad* seeded[design_variable_count] = {&design.x_ed, &design.x_sd, &design.hip_height_min, &design.hip_height_max,
                                       &design.torso_pitch};
  for (std::size_t i = 0; i < design_variable_count; ++i)
    *seeded[i] = Ad(get(params, static_cast<DesignVariable>(i)), static_cast<int>(design_variable_count),
                    static_cast<int>(i));
  const WalkEvaluator<Ad> walk = make_walk(model, params, design);
  WalkSample<Ad> s;
  const auto at_time = [&](double t) { return !walk.evaluate(Ad(t), s).failed(); };
  const WalkSummary& summary = at.objectives.summary;
  // Peak knee: the knee (1 left, 4 right) and the sample where the summary found it.
  const Eigen::Index knee = summary.peak_tau[1] >= summary.peak_tau[4] ? 1 : 4;
  if (at_time(summary.peak_tau_time[static_cast<std::size_t>(knee)])) {
    g.knee_peak = derivatives(s.tau(knee));
    for (double& v : g.knee_peak) v *= sign(s.tau(knee).value());
  }
  if (at_time(summary.min_margin_time)) g.min_margin = derivatives(s.margin);
  if (at_time(at.reach_time)) {
    const LegIk<Ad>& leg = s.joints.legs[at.reach_leg];
    g.reach_deficit = derivatives(leg.status == IkStatus::too_close ? Ad(-leg.distance) : leg.distance);
  }
  const auto limit_gradient = [&](double t, std::size_t j, int kind) {
    DesignGradient::Vector v{};
    if (!at_time(t)) return v;
    const auto k = static_cast<Eigen::Index>(j);
    const JointLimits& lim = model.legs[j / 3].limits[j % 3];
    if (kind == 0) {
      const double q = s.joints.q(k).value();
      v = derivatives(s.joints.q(k));
      if (lim.lower - q > q - lim.upper)
        for (double& x : v) x = -x;
    } else {
      const Ad& x = kind == 1 ? s.joints.qd(k) : s.tau(k);
      v = derivatives(x);
      const double scale = sign(x.value()) / (kind == 1 ? lim.velocity : lim.effort);
      for (double& e : v) e *= scale;
    }
    return v;
  };
  g.joint_excess = limit_gradient(at.joint_time, at.joint_excess_joint, 0);
  g.velocity_excess = limit_gradient(at.velocity_time, at.velocity_joint, 1);
  g.effort_excess = limit_gradient(at.effort_time, at.effort_joint, 2);
  if (!sums) return g;
  // knee_rms = sqrt((Σ τ_lk² + Σ τ_rk²) / 2N) and energy = trapezoidal ∫ Σ |τ q̇| dt, term by term.
  const SampleTimes times = walk.plan().sample_times();
  Eigen::Matrix<double, static_cast<int>(design_variable_count), 1> squares = decltype(squares)::Zero();
  Eigen::Matrix<double, static_cast<int>(design_variable_count), 1> energy = decltype(energy)::Zero(), last = energy;
  double last_time = 0;
  for (std::size_t i = 0; i < times.size(); ++i) {
    const double t = times[i];
    if (!at_time(t)) continue;
    squares += s.tau(1).value() * s.tau(1).derivatives() + s.tau(4).value() * s.tau(4).derivatives();
    Eigen::Matrix<double, static_cast<int>(design_variable_count), 1> power = decltype(power)::Zero();
    for (Eigen::Index j = 0; j < 6; ++j) {
      const Ad p = s.tau(j) * s.joints.qd(j);
      power += sign(p.value()) * p.derivatives();
    }
    if (i > 0) energy += 0.5 * (power + last) * (t - last_time);
    last = power;
    last_time = t;
  }
  const double n = static_cast<double>(summary.samples);
  if (at.objectives.knee_rms > 0) {
    const Eigen::Matrix<double, static_cast<int>(design_variable_count), 1> rms = squares / (2 * n * at.objectives.knee_rms);
    for (std::size_t i = 0; i < design_variable_count; ++i) g.knee_rms[i] = rms(static_cast<Eigen::Index>(i));
  }
  for (std::size_t i = 0; i < design_variable_count; ++i) g.energy[i] = energy(static_cast<Eigen::Index>(i));
  return g;
}

namespace {

// The problem in NLopt's terms: the active variables scaled to [0, 1] by their bounds.
class Problem {
 public:
  Problem(const Model& model, const GaitParams& start, const OptimizeSettings& settings)
      : model_(model), start_(start), settings_(settings) {
    for (std::size_t i = 0; i < design_variable_count; ++i) {
      const auto v = static_cast<DesignVariable>(i);
      if (v == DesignVariable::torso_pitch && !settings.optimize_torso_pitch) continue;
      variables_.push_back(v);
    }
    budget_ = settings.polish_evaluations;
    switch (settings.algorithm) {
      case OptimizeAlgorithm::direct_cobyla:
      case OptimizeAlgorithm::direct_slsqp:
      case OptimizeAlgorithm::isres:
        budget_ += settings.global_evaluations + (settings.global_starts + 1) * settings.local_evaluations;
        break;
      case OptimizeAlgorithm::multistart: budget_ += (settings.starts + 1) * settings.local_evaluations; break;
      case OptimizeAlgorithm::cobyla:
      case OptimizeAlgorithm::slsqp:
      case OptimizeAlgorithm::mma: budget_ += settings.local_evaluations; break;
    }
  }

  std::size_t size() const noexcept { return variables_.size(); }
  const std::vector<DesignVariable>& variables() const noexcept { return variables_; }
  int evaluations() const noexcept { return evaluations_; }
  int budget() const noexcept { return budget_; }

  const VariableBounds& bounds(std::size_t i) const {
    return settings_.bounds[static_cast<std::size_t>(variables_[i])];
  }

  GaitParams params(const std::vector<double>& u, double period) const {
    GaitParams p = start_;
    for (std::size_t i = 0; i < size(); ++i) {
      const VariableBounds& b = bounds(i);
      set(p, variables_[i], b.lower + std::clamp(u[i], 0.0, 1.0) * (b.upper - b.lower));
    }
    p.sample_period = period;
    return p;
  }

  std::vector<double> scaled(const GaitParams& p) const {
    std::vector<double> u(size());
    for (std::size_t i = 0; i < size(); ++i) {
      const VariableBounds& b = bounds(i);
      u[i] = std::clamp((get(p, variables_[i]) - b.lower) / (b.upper - b.lower), 0.0, 1.0);
    }
    return u;
  }

  // What one point costs: the objective (scaled) and the constraints (scaled, ≤ 0 when met).
  struct Point {
    std::vector<double> u;
    double objective = 0;     // value(objective) / scale
    std::array<double, 7> c{};
    bool feasible = false;
    double margin = -1e300;   // [m]
    double violation = 0;     // Σ max(0, c) over every constraint but the margin's
    double reach_deficit = 0;       // [m]
    double joint_excess = 0;        // [rad]
    std::size_t joint_excess_joint = 0;
    std::string failure;
    // For the gradient-based algorithms (computed on demand): the point and its evaluation,
    // and the derivatives of `objective` and `c` with respect to u.
    GaitParams params;
    DesignEvaluation design;
    double scale = 1;
    bool has_gradient = false;
    std::vector<double> objective_gradient;
    std::array<std::vector<double>, 7> c_gradient;
  };

  // The penalty of the global stage: objective plus ten scale units per unit of violation.
  static double merit(const Point& p) {
    double violation = 0;
    for (double c : p.c) violation += std::max(0.0, c);
    return p.objective + 10 * violation;
  }

  // `objective` may differ from the settings' (the margin fallback); `min_margin` too (none).
  Point& evaluate(const std::vector<double>& u, double period, GaitObjective objective, bool margin_constraint,
                  const char* stage) {
    if (cached_ && cache_.u == u && cache_period_ == period && cache_objective_ == objective &&
        cache_margin_constraint_ == margin_constraint)
      return cache_;
    const GaitParams p = params(u, period);
    const DesignEvaluation d = evaluate_design(model_, p);
    ++evaluations_;
    Point& r = cache_;
    r.u = u;
    r.margin = d.objectives.min_margin;
    const double scale = objective == GaitObjective::margin ? 0.01 : scale_;
    // A point that the plan refused (validate(), or a curve it could not fit) gets a large
    // objective; its relation constraints below still say which way to go back.
    r.objective = d.failed_samples == 0 && d.objectives.summary.samples == 0 ? 1e3
                                                                               : d.objectives.value(objective) / scale;
    // Constraints in units of 1 cm (lengths) or 0.01 rad (angles) or 1 % (limit ratios).
    // On the coarse search sampling the margin constraint asks for search_margin_allowance more,
    // since samples 10 ms apart can miss the worst instant by a few mm; the polish at the
    // configured sampling then asks for exactly min_margin.
    const double allowance = period == fine_period_ ? 0.0 : settings_.search_margin_allowance;
    r.c[0] = margin_constraint ? (settings_.min_margin + allowance - d.objectives.min_margin) / 0.01 : -1;
    r.c[1] = d.objectives.summary.samples == 0 && d.failed_samples == 0 ? 1 : (d.reach_deficit + 1e-6) / 0.01;
    r.c[2] = d.objectives.summary.samples == 0 ? 1 : settings_.joint_limits ? d.joint_excess / 0.01 : -1;
    r.c[3] = d.objectives.summary.samples == 0 ? 1 : d.velocity_excess / 0.01;
    r.c[4] = d.objectives.summary.samples == 0 ? 1 : d.effort_excess / 0.01;
    // validate()'s relations, linear in the variables: H_min ≤ H_max, x_ed + x_sd < D_s.
    r.c[5] = (p.hip_height_min - p.hip_height_max) / 0.01;
    r.c[6] = (p.x_ed + p.x_sd - p.step_length + 1e-3) / 0.01;
    // Samples that fail for other reasons than reach (no ground reaction, ...): infeasible.
    if (d.failed_samples > 0 && d.reach_deficit < 0) r.c[1] = std::max(r.c[1], 1.0);
    r.feasible = d.valid;
    for (double c : r.c) r.feasible = r.feasible && c <= 0;
    r.violation = 0;
    for (std::size_t i = 1; i < r.c.size(); ++i) r.violation += std::max(0.0, r.c[i]);
    r.reach_deficit = d.reach_deficit;
    r.joint_excess = d.joint_excess;
    r.joint_excess_joint = d.joint_excess_joint;
    r.failure = d.failure;
    r.params = p;
    r.design = d;
    r.scale = scale;
    r.has_gradient = false;
    // A point the plan refused measures nothing about reach or joints: never the least violation.
    if (d.objectives.summary.samples == 0) r.violation = 1e300;
    if (!have_least_violation_ || r.violation < least_violation_.violation) {
      have_least_violation_ = true;
      least_violation_ = r;
    }
    if (recording_) recorded_.push_back({u, merit(r)});
    cached_ = true;
    cache_period_ = period;
    cache_objective_ = objective;
    cache_margin_constraint_ = margin_constraint;
    // The best feasible point so far, per sampling (the polish's counts, the search's guides).
    Best& best = period == fine_period_ ? best_fine_ : best_coarse_;
    if (r.feasible && (!best.found || r.objective < best.point.objective)) {
      best.found = true;
      best.point = r;
    }
    if (r.margin > best_margin_.margin && r.c[1] <= 0 && r.c[2] <= 0 && r.c[3] <= 0 && r.c[4] <= 0 && d.valid &&
        r.c[5] <= 0 && r.c[6] <= 0 && period == fine_period_)
      best_margin_ = r;
    if (settings_.progress) {
      OptimizeProgress progress;
      progress.stage = stage;
      progress.evaluations = evaluations_;
      progress.budget = budget_;
      const Best& any = best_fine_.found ? best_fine_ : best_coarse_;
      progress.feasible = any.found;
      progress.best = any.found ? any.point.objective * scale : 0;
      settings_.progress(progress);
    }
    return r;
  }

  // The derivatives of the point's scaled objective and constraints with respect to u
  // (design_gradient, by automatic differentiation), once per point.
  void gradient(Point& r, GaitObjective objective, bool margin_constraint) const {
    if (r.has_gradient) return;
    const std::size_t n = size();
    r.objective_gradient.assign(n, 0.0);
    for (auto& g : r.c_gradient) g.assign(n, 0.0);
    r.has_gradient = true;
    if (!r.design.valid) return;  // a refused point: no slope to follow
    const bool sums = objective == GaitObjective::knee_rms || objective == GaitObjective::energy;
    const DesignGradient g = design_gradient(model_, r.params, r.design, sums);
    const DesignGradient::Vector f = g.objective(objective);
    for (std::size_t i = 0; i < n; ++i) {
      const auto v = static_cast<std::size_t>(variables_[i]);
      const double range = bounds(i).upper - bounds(i).lower;  // d p / d u
      r.objective_gradient[i] = f[v] * range / r.scale;
      r.c_gradient[0][i] = margin_constraint ? -g.min_margin[v] * range / 0.01 : 0;
      r.c_gradient[1][i] = g.reach_deficit[v] * range / 0.01;
      r.c_gradient[2][i] = settings_.joint_limits ? g.joint_excess[v] * range / 0.01 : 0;
      r.c_gradient[3][i] = g.velocity_excess[v] * range / 0.01;
      r.c_gradient[4][i] = g.effort_excess[v] * range / 0.01;
      const auto var = variables_[i];
      r.c_gradient[5][i] = var == DesignVariable::hip_height_min   ? range / 0.01
                           : var == DesignVariable::hip_height_max ? -range / 0.01
                                                                   : 0;
      r.c_gradient[6][i] = var == DesignVariable::x_ed || var == DesignVariable::x_sd ? range / 0.01 : 0;
    }
  }

  struct Best {
    bool found = false;
    Point point;
  };

  void set_scale(double scale) noexcept { scale_ = scale; }
  void set_fine_period(double period) noexcept { fine_period_ = period; }
  const Best& best(bool fine) const noexcept { return fine ? best_fine_ : best_coarse_; }
  void forget_best() noexcept {
    best_fine_ = Best{};
    best_coarse_ = Best{};
  }
  const Point& best_margin() const noexcept { return best_margin_; }
  const Point& least_violation() const noexcept { return least_violation_; }
  // The global stage records every point and its merit, to start local searches from the best.
  void record(bool on) {
    recording_ = on;
    if (on) recorded_.clear();
  }
  // Up to `count` points of least merit, each at least `spacing` (scaled units, max norm) from
  // the others chosen.
  std::vector<std::vector<double>> best_recorded(int count, double spacing) const {
    std::vector<std::pair<std::vector<double>, double>> sorted = recorded_;
    std::stable_sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
    std::vector<std::vector<double>> chosen;
    for (const auto& [u, m] : sorted) {
      if (static_cast<int>(chosen.size()) >= count) break;
      bool apart = true;
      for (const std::vector<double>& c : chosen) {
        double d = 0;
        for (std::size_t i = 0; i < u.size(); ++i) d = std::max(d, std::abs(u[i] - c[i]));
        apart = apart && d >= spacing;
      }
      if (apart) chosen.push_back(u);
    }
    return chosen;
  }

 private:
  const Model& model_;
  const GaitParams& start_;
  const OptimizeSettings& settings_;
  std::vector<DesignVariable> variables_;
  int evaluations_ = 0;
  int budget_ = 0;
  double scale_ = 1;
  double fine_period_ = 0;
  bool cached_ = false;
  Point cache_;
  double cache_period_ = 0;
  GaitObjective cache_objective_ = GaitObjective::knee_peak;
  bool cache_margin_constraint_ = true;
  Best best_fine_, best_coarse_;
  Point best_margin_;
  bool have_least_violation_ = false;
  Point least_violation_;
  bool recording_ = false;
  std::vector<std::pair<std::vector<double>, double>> recorded_;
};

struct Run {
  Problem& problem;
  double period;
  GaitObjective objective;
  bool margin_constraint;
  const char* stage;
};

double objective_callback(unsigned n, const double* x, double* gradient, void* data) {
  Run& run = *static_cast<Run*>(data);
  Problem::Point& p =
      run.problem.evaluate(std::vector<double>(x, x + n), run.period, run.objective, run.margin_constraint, run.stage);
  if (gradient != nullptr) {  // a gradient-based algorithm
    run.problem.gradient(p, run.objective, run.margin_constraint);
    std::copy(p.objective_gradient.begin(), p.objective_gradient.end(), gradient);
  }
  return p.objective;
}

double merit_callback(unsigned n, const double* x, double* gradient, void* data) {
  static_cast<void>(gradient);
  Run& run = *static_cast<Run*>(data);
  return Problem::merit(
      run.problem.evaluate(std::vector<double>(x, x + n), run.period, run.objective, run.margin_constraint, run.stage));
}

void constraints_callback(unsigned m, double* result, unsigned n, const double* x, double* gradient, void* data) {
  Run& run = *static_cast<Run*>(data);
  Problem::Point& p =
      run.problem.evaluate(std::vector<double>(x, x + n), run.period, run.objective, run.margin_constraint, run.stage);
  for (unsigned i = 0; i < m; ++i) result[i] = p.c[i];
  if (gradient != nullptr) {  // row i: d c_i / d u, row-major as NLopt wants
    run.problem.gradient(p, run.objective, run.margin_constraint);
    for (unsigned i = 0; i < m; ++i)
      for (unsigned j = 0; j < n; ++j) gradient[i * n + j] = p.c_gradient[i][j];
  }
}

// Runs one NLopt search; returns its end point (NLopt's own best).
std::vector<double> search(nlopt::algorithm algorithm, Run& run, std::vector<double> u, int evaluations,
                           double x_tolerance, double initial_step, bool penalized) {
  const auto n = static_cast<unsigned>(run.problem.size());
  nlopt::opt opt(algorithm, n);
  opt.set_lower_bounds(std::vector<double>(n, 0.0));
  opt.set_upper_bounds(std::vector<double>(n, 1.0));
  opt.set_maxeval(evaluations);
  if (penalized) {
    opt.set_min_objective(merit_callback, &run);
  } else {
    opt.set_min_objective(objective_callback, &run);
    opt.add_inequality_mconstraint(constraints_callback, &run, std::vector<double>(7, 1e-9));
  }
  std::vector<double> tolerance(n);
  for (unsigned i = 0; i < n; ++i) {
    const VariableBounds& b = run.problem.bounds(i);
    tolerance[i] = x_tolerance / (b.upper - b.lower);
  }
  opt.set_xtol_abs(tolerance);
  if (initial_step > 0) opt.set_initial_step(initial_step);
  double value = 0;
  try {
    opt.optimize(u, value);
  } catch (const nlopt::roundoff_limited&) {
    // the point reached is still the best NLopt has
  } catch (const std::runtime_error&) {
    // NLopt's generic failure (e.g. a degenerate simplex): keep the point reached
  }
  return u;
}

// The i-th point of the Halton sequence in [0, 1]^n (bases 2, 3, 5, 7, 11): well spread,
// deterministic starting points.
std::vector<double> halton(int index, std::size_t n) {
  static constexpr int bases[] = {2, 3, 5, 7, 11};
  std::vector<double> u(n);
  for (std::size_t d = 0; d < n; ++d) {
    double f = 1, r = 0;
    for (int i = index; i > 0; i /= bases[d]) {
      f /= bases[d];
      r += f * (i % bases[d]);
    }
    u[d] = r;
  }
  return u;
}

}  // namespace

OptimizeResult optimize_gait(const Model& model, const GaitParams& start, const OptimizeSettings& settings) {
  validate(settings);
  validate(start);
  OptimizeResult result;
  result.start = start;
  // The start may itself be infeasible (out of reach, say): the search still runs from it.
  const DesignEvaluation start_design = evaluate_design(model, start);
  result.before_valid = start_design.valid;
  if (result.before_valid) result.before = evaluate_objectives(make_walk(model, start));
  // NLopt's random numbers (ISRES; COBYLA and DIRECT may draw too) come from one process-wide
  // generator, seeded from the clock unless set: seed it here, so that every run is
  // reproducible whatever ran before it. (Two optimizations in parallel threads share it.)
  nlopt::srand(20070101);
  Problem problem(model, start, settings);
  const double fine = start.sample_period;
  const double coarse = std::max(fine, settings.search_sample_period);
  problem.set_fine_period(fine);
  // Objectives are scaled by the start's value (by its partial walk's if it is infeasible).
  const double scale = std::max(std::abs(start_design.objectives.value(settings.objective)), 1e-6);
  problem.set_scale(scale);

  // Global and local stages on the coarse sampling, then the polish on the configured one.
  // The local algorithm: COBYLA, or with gradients SLSQP or MMA.
  const nlopt::algorithm local = settings.algorithm == OptimizeAlgorithm::direct_slsqp ||
                                         settings.algorithm == OptimizeAlgorithm::slsqp
                                     ? nlopt::LD_SLSQP
                                 : settings.algorithm == OptimizeAlgorithm::mma ? nlopt::LD_MMA
                                                                                : nlopt::LN_COBYLA;
  // `from`: local searches from this point only, without a global stage.
  const auto run_pipeline = [&](GaitObjective objective, bool margin_constraint, const std::vector<double>& from_point) {
    problem.forget_best();
    Run run{problem, coarse, objective, margin_constraint, "global"};
    std::vector<double> u = problem.scaled(start);
    std::vector<std::vector<double>> locals;
    if (!from_point.empty()) locals.push_back(from_point);
    else switch (settings.algorithm) {
      case OptimizeAlgorithm::direct_cobyla:
      case OptimizeAlgorithm::direct_slsqp:
      case OptimizeAlgorithm::isres: {
        problem.record(true);
        search(settings.algorithm == OptimizeAlgorithm::isres ? nlopt::GN_ISRES : nlopt::GN_DIRECT_L, run, u,
               settings.global_evaluations, settings.x_tolerance, 0, true);
        problem.record(false);
        // Local searches from the global stage's best basins (its best points, 0.15 of the range
        // apart), and from the start configuration.
        locals = problem.best_recorded(settings.global_starts, 0.15);
        locals.push_back(u);
        break;
      }
      case OptimizeAlgorithm::multistart:
        locals.push_back(u);
        for (int i = 1; i <= settings.starts; ++i) {
          // A Halton point made valid: H_min ≤ H_max, and x_ed + x_sd within the step.
          GaitParams q = problem.params(halton(i, problem.size()), coarse);
          if (q.hip_height_min > q.hip_height_max) std::swap(q.hip_height_min, q.hip_height_max);
          const double room = q.step_length - 2e-3;
          if (q.x_ed + q.x_sd > room) {
            const double f = room / (q.x_ed + q.x_sd);
            q.x_ed *= f;
            q.x_sd *= f;
          }
          locals.push_back(problem.scaled(q));
        }
        break;
      case OptimizeAlgorithm::cobyla:
      case OptimizeAlgorithm::slsqp:
      case OptimizeAlgorithm::mma: locals.push_back(u); break;
    }
    run.stage = "local";
    // COBYLA's first step, 5 % of each range: the global stage's points already lie in their
    // basins, and a larger first step jumps out of the narrow valleys of a peak-torque objective
    // (measured on the level scenario: 0.05 beat 0.1 and 0.2 at every margin bound tried).
    const double local_step = 0.05;
    Problem::Point best_local;
    bool have_local = false;
    for (const std::vector<double>& from : locals) {
      const std::vector<double> end =
          search(local, run, from, settings.local_evaluations, settings.x_tolerance, local_step, false);
      const Problem::Point p = problem.evaluate(end, coarse, objective, margin_constraint, "local");
      if (settings.algorithm == OptimizeAlgorithm::multistart && objective == settings.objective &&
          margin_constraint) {
        std::array<double, design_variable_count> x{};
        const GaitParams q = problem.params(end, fine);
        for (std::size_t i = 0; i < design_variable_count; ++i) x[i] = get(q, static_cast<DesignVariable>(i));
        result.local_optima.push_back(x);
        result.local_values.push_back(
            p.objective * (objective == GaitObjective::margin ? 0.01 : scale));
        result.local_feasible.push_back(p.feasible);
      }
      const bool better = !have_local || (p.feasible && !best_local.feasible) ||
                          (p.feasible == best_local.feasible &&
                           (p.feasible ? p.objective < best_local.objective : Problem::merit(p) < Problem::merit(best_local)));
      if (better) {
        best_local = p;
        have_local = true;
      }
    }
    // The best feasible coarse point may be one the searches passed through.
    if (problem.best(false).found && (!best_local.feasible || problem.best(false).point.objective < best_local.objective))
      best_local = problem.best(false).point;
    // Polish at the configured sampling, from there, with a small step.
    run.period = fine;
    run.stage = "polish";
    problem.evaluate(best_local.u, fine, objective, margin_constraint, "polish");
    search(local, run, best_local.u, settings.polish_evaluations, settings.x_tolerance, 0.02, false);
  };

  run_pipeline(settings.objective, true, {});
  if (!problem.best(true).found && settings.objective != GaitObjective::margin) {
    // Nothing feasible: how large can the margin be at all (subject to the other constraints)?
    // If that meets the constraint, the objective's search starts again from there, inside the
    // (then small) feasible region.
    run_pipeline(GaitObjective::margin, false, {});
    const Problem::Point m = problem.best_margin();
    problem.forget_best();  // the margin search's "feasible" points lacked the margin constraint
    if (!m.u.empty() && m.margin >= settings.min_margin) run_pipeline(settings.objective, true, m.u);
  }
  if (problem.best(true).found) {
    result.feasible = true;
    result.params = problem.params(problem.best(true).point.u, fine);
  } else {
    result.feasible = false;
    const Problem::Point& m = problem.best_margin();
    result.best_margin = m.margin;
    result.params = m.u.empty() ? start : problem.params(m.u, fine);
  }
  result.params.sample_period = fine;
  result.after_design = evaluate_design(model, result.params);
  if (result.after_design.valid) result.after = evaluate_objectives(make_walk(model, result.params));
  result.evaluations = problem.evaluations();

  char line[1024];
  if (result.feasible) {
    std::snprintf(line, sizeof line, "%s %.6g -> %.6g with min margin %.4f m >= %.4f m (%d walks)",
                  to_string(settings.objective),
                  result.before_valid ? result.before.value(settings.objective) : std::nan(""),
                  result.after.value(settings.objective), result.after.min_margin, settings.min_margin,
                  result.evaluations);
  } else if (problem.best_margin().u.empty()) {
    // Nothing meets even the reach and joint constraints: say what the least violation is.
    const Problem::Point& v = problem.least_violation();
    const GaitParams at = v.u.empty() ? start : problem.params(v.u, fine);
    std::string why;
    if (v.reach_deficit >= 0) why = "a leg is " + format_value(std::round(v.reach_deficit * 1e4) / 1e4) + " m out of reach";
    if (settings.joint_limits && v.joint_excess > 0)
      why += (why.empty() ? "" : " and ") + std::string(joint_names[v.joint_excess_joint]) + " is " +
             format_value(std::round(v.joint_excess * 1e4) / 1e4) + " rad beyond its URDF limit";
    if (why.empty()) why = v.failure;
    std::snprintf(line, sizeof line,
                  "no feasible point within the bounds: at the least violation found (x_ed = %.4g m, x_sd = %.4g m, "
                  "hip_height_min = %.4g m, hip_height_max = %.4g m, torso_pitch = %.4g rad) %s (%d walks)",
                  at.x_ed, at.x_sd, at.hip_height_min, at.hip_height_max, at.torso_pitch, why.c_str(),
                  result.evaluations);
  } else {
    const GaitParams& at = result.params;
    std::snprintf(line, sizeof line,
                  "min_margin = %.4g m is infeasible: the largest minimum stability margin found within the bounds "
                  "is %.4f m (x_ed = %.4g m, x_sd = %.4g m, hip_height_min = %.4g m, hip_height_max = %.4g m, "
                  "torso_pitch = %.4g rad; %d walks)",
                  settings.min_margin, result.best_margin, at.x_ed, at.x_sd, at.hip_height_min, at.hip_height_max,
                  at.torso_pitch, result.evaluations);
  }
  result.message = line;
  return result;
}

}  // namespace biped7
