/// \file nlopt_problem.cpp
/// The NLopt problem of the hip optimization (nlopt_problem.hpp): scaling, scoring and caching of
/// points, their gradients, and the callbacks through which NLopt calls them.
#include "nlopt_problem.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <nlopt.hpp>

namespace biped7::detail {

namespace {

// The most walks all stages may evaluate (OptimizeProgress::budget).
int evaluation_budget(const OptimizeSettings& settings) {
  int budget = settings.polish_evaluations;
  switch (settings.algorithm) {
    case OptimizeAlgorithm::direct_cobyla:
    case OptimizeAlgorithm::direct_slsqp:
    case OptimizeAlgorithm::isres:
      budget += settings.global_evaluations + (settings.global_starts + 1) * settings.local_evaluations;
      break;
    case OptimizeAlgorithm::multistart: budget += (settings.starts + 1) * settings.local_evaluations; break;
    case OptimizeAlgorithm::cobyla:
    case OptimizeAlgorithm::slsqp:
    case OptimizeAlgorithm::mma:
    case OptimizeAlgorithm::automatic: budget += settings.local_evaluations; break;
  }
  return budget;
}

}  // namespace

Problem::Problem(const Model& model, const GaitParams& start, const OptimizeSettings& settings)
    : model_(model), start_(start), settings_(settings) {
  for (std::size_t i = 0; i < design_variable_count; ++i) {
    const auto v = static_cast<DesignVariable>(i);
    if (v == DesignVariable::torso_pitch && !settings.optimize_torso_pitch) continue;
    variables_.push_back(v);
  }
  budget_ = evaluation_budget(settings);
}

GaitParams Problem::params(const std::vector<double>& u, double period) const {
  GaitParams p = start_;
  for (std::size_t i = 0; i < size(); ++i) {
    const VariableBounds& b = bounds(i);
    set(p, variables_[i], b.lower + std::clamp(u[i], 0.0, 1.0) * (b.upper - b.lower));
  }
  p.sample_period = period;
  return p;
}

std::vector<double> Problem::scaled(const GaitParams& p) const {
  std::vector<double> u(size());
  for (std::size_t i = 0; i < size(); ++i) {
    const VariableBounds& b = bounds(i);
    u[i] = std::clamp((get(p, variables_[i]) - b.lower) / (b.upper - b.lower), 0.0, 1.0);
  }
  return u;
}

Problem::Point& Problem::evaluate(const std::vector<double>& u, double period, GaitObjective objective,
                                  bool margin_constraint, const char* stage) {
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
  // objective; its relation constraints still say which way to go back.
  r.objective = d.failed_samples == 0 && d.objectives.summary.samples == 0 ? 1e3
                                                                             : d.objectives.value(objective) / scale;
  constrain(r, p, d, period, margin_constraint);
  r.reach_deficit = d.reach_deficit;
  r.joint_excess = d.joint_excess;
  r.joint_excess_joint = d.joint_excess_joint;
  r.failure = d.failure;
  r.params = p;
  r.design = d;
  r.scale = scale;
  r.has_gradient = false;
  remember(r, period);
  cached_ = true;
  cache_period_ = period;
  cache_objective_ = objective;
  cache_margin_constraint_ = margin_constraint;
  if (settings_.progress) report_progress(stage, scale);
  return r;
}

void Problem::constrain(Point& r, const GaitParams& p, const DesignEvaluation& d, double period,
                        bool margin_constraint) const {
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
  // A point the plan refused measures nothing about reach or joints: never the least violation.
  if (d.objectives.summary.samples == 0) r.violation = 1e300;
}

void Problem::remember(const Point& r, double period) {
  if (!have_least_violation_ || r.violation < least_violation_.violation) {
    have_least_violation_ = true;
    least_violation_ = r;
  }
  if (recording_) recorded_.push_back({r.u, merit(r)});
  // The best feasible point so far, per sampling (the polish's counts, the search's guides).
  Best& best = period == fine_period_ ? best_fine_ : best_coarse_;
  if (r.feasible && (!best.found || r.objective < best.point.objective)) {
    best.found = true;
    best.point = r;
  }
  if (r.margin > best_margin_.margin && r.c[1] <= 0 && r.c[2] <= 0 && r.c[3] <= 0 && r.c[4] <= 0 && r.design.valid &&
      r.c[5] <= 0 && r.c[6] <= 0 && period == fine_period_)
    best_margin_ = r;
}

void Problem::report_progress(const char* stage, double scale) const {
  OptimizeProgress progress;
  progress.stage = stage;
  progress.evaluations = evaluations_;
  progress.budget = budget_;
  const Best& any = best_fine_.found ? best_fine_ : best_coarse_;
  progress.feasible = any.found;
  progress.best = any.found ? any.point.objective * scale : 0;
  settings_.progress(progress);
}

void Problem::gradient(Point& r, GaitObjective objective, bool margin_constraint) const {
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

std::vector<std::vector<double>> Problem::best_recorded(int count, double spacing) const {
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

namespace {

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

}  // namespace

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

}  // namespace biped7::detail
