#pragma once
/// \file nlopt_problem.hpp
/// Private to src/optimize/: the hip optimization (optimize.hpp) in NLopt's terms. Problem maps
/// the active design variables to [0, 1] by their bounds, scores each point (scaled objective,
/// scaled constraints, cached) and remembers the best points seen; search() runs one NLopt
/// search on it. nlopt.hpp stays here, out of the public headers.

#include <algorithm>
#include <array>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include <nlopt.hpp>

#include "biped7/optimize/optimize.hpp"

namespace biped7::detail {

// The problem in NLopt's terms: the active variables scaled to [0, 1] by their bounds.
class Problem {
 public:
  Problem(const Model& model, const GaitParams& start, const OptimizeSettings& settings);

  std::size_t size() const noexcept { return variables_.size(); }
  const std::vector<DesignVariable>& variables() const noexcept { return variables_; }
  int evaluations() const noexcept { return evaluations_; }
  int budget() const noexcept { return budget_; }

  const VariableBounds& bounds(std::size_t i) const {
    return settings_.bounds[static_cast<std::size_t>(variables_[i])];
  }

  // The start with the active variables at u (clamped to [0, 1]), sampled every `period` [s].
  GaitParams params(const std::vector<double>& u, double period) const;
  // The active variables of p in [0, 1].
  std::vector<double> scaled(const GaitParams& p) const;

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

  struct Best {
    bool found = false;
    Point point;
  };

  // The penalty of the global stage: objective plus ten scale units per unit of violation.
  static double merit(const Point& p) {
    double violation = 0;
    for (double c : p.c) violation += std::max(0.0, c);
    return p.objective + 10 * violation;
  }

  // Walks u (once: the last point is cached) and scores it. `objective` may differ from the
  // settings' (the margin fallback), and `margin_constraint` may drop the margin constraint.
  Point& evaluate(const std::vector<double>& u, double period, GaitObjective objective, bool margin_constraint,
                  const char* stage);

  // The derivatives of the point's scaled objective and constraints with respect to u
  // (design_gradient, by automatic differentiation), once per point.
  void gradient(Point& r, GaitObjective objective, bool margin_constraint) const;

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
  std::vector<std::vector<double>> best_recorded(int count, double spacing) const;

 private:
  // r's constraints c, feasibility and violation, from its walk d at the parameters p.
  void constrain(Point& r, const GaitParams& p, const DesignEvaluation& d, double period,
                 bool margin_constraint) const;
  // Keeps r if it is the least violation, the best feasible point of its sampling or the
  // largest margin so far, and records it during the global stage.
  void remember(const Point& r, double period);
  void report_progress(const char* stage, double scale) const;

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

// What one search evaluates: the sampling, the objective, the constraints, the stage reported.
struct Run {
  Problem& problem;
  double period;
  GaitObjective objective;
  bool margin_constraint;
  const char* stage;
};

// Runs one NLopt search from u; returns its end point (NLopt's own best). `penalized`: minimize
// Problem::merit without constraints (the global stage), else the objective under the
// constraints. `initial_step` in scaled units, 0 for NLopt's default.
std::vector<double> search(nlopt::algorithm algorithm, Run& run, std::vector<double> u, int evaluations,
                           double x_tolerance, double initial_step, bool penalized);

}  // namespace biped7::detail
