/// \file optimize.cpp
/// The hip optimization (optimize.hpp): the names and validation of its settings, and
/// optimize_gait's stages (the global stage, the local searches, the polish, the margin
/// fallback and the result's report) over the NLopt problem of nlopt_problem.hpp.
#include "biped7/optimize/optimize.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include <nlopt.hpp>

#include "biped7/core/error.hpp"
#include "biped7/walk/walk.hpp"
#include "nlopt_problem.hpp"

namespace biped7 {

namespace {

constexpr const char* variable_keys[design_variable_count] = {"x_ed", "x_sd", "hip_height_min", "hip_height_max",
                                                              "torso_pitch"};
constexpr const char* algorithm_names[] = {"direct-cobyla", "multistart", "cobyla", "isres",
                                           "direct-slsqp", "slsqp", "mma", "auto"};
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
  for (int i = 0; i < 8; ++i)
    if (name == algorithm_names[i]) return static_cast<OptimizeAlgorithm>(i);
  throw Error("algorithm", name,
              "algorithm = " + name +
                  " is not one of auto (default), direct-cobyla, multistart, cobyla, isres, direct-slsqp, slsqp, mma");
}

OptimizeAlgorithm resolve(OptimizeAlgorithm algorithm, const GaitParams& start) noexcept {
  if (algorithm != OptimizeAlgorithm::automatic) return algorithm;
  return start.hip_motion == HipMotion::balanced ? OptimizeAlgorithm::cobyla : OptimizeAlgorithm::direct_cobyla;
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

namespace {

using detail::Problem;
using detail::Run;
using detail::search;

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

// The local algorithm: COBYLA, or with gradients SLSQP or MMA.
nlopt::algorithm local_algorithm(OptimizeAlgorithm algorithm) {
  return algorithm == OptimizeAlgorithm::direct_slsqp || algorithm == OptimizeAlgorithm::slsqp ? nlopt::LD_SLSQP
         : algorithm == OptimizeAlgorithm::mma                                                  ? nlopt::LD_MMA
                                                                                                : nlopt::LN_COBYLA;
}

// multistart's starting points: the start u, then `starts` Halton points, each made valid
// (H_min ≤ H_max, and x_ed + x_sd within the step).
std::vector<std::vector<double>> multistart_points(const Problem& problem, int starts, const std::vector<double>& u,
                                                   double coarse) {
  std::vector<std::vector<double>> points;
  points.push_back(u);
  for (int i = 1; i <= starts; ++i) {
    GaitParams q = problem.params(halton(i, problem.size()), coarse);
    if (q.hip_height_min > q.hip_height_max) std::swap(q.hip_height_min, q.hip_height_max);
    const double room = q.step_length - 2e-3;
    if (q.x_ed + q.x_sd > room) {
      const double f = room / (q.x_ed + q.x_sd);
      q.x_ed *= f;
      q.x_sd *= f;
    }
    points.push_back(problem.scaled(q));
  }
  return points;
}

// Whether the local end point p beats `best`: feasible first, then by objective (feasible
// points) or by merit (infeasible ones).
bool better(const Problem::Point& p, const Problem::Point& best, bool have_best) {
  return !have_best || (p.feasible && !best.feasible) ||
         (p.feasible == best.feasible &&
          (p.feasible ? p.objective < best.objective : Problem::merit(p) < Problem::merit(best)));
}

// The stages of one optimization: global and local stages on the coarse sampling, then the
// polish on the configured (fine) one.
struct Pipeline {
  Problem& problem;
  const GaitParams& start;
  const OptimizeSettings& settings;
  OptimizeResult& result;
  double coarse;  // [s]
  double fine;    // [s]
  double scale;   // of the settings' objective
  nlopt::algorithm local;

  // The search for the settings' objective; if nothing is feasible, the margin fallback.
  void search_with_fallback() {
    search_for(settings.objective, true, {});
    if (problem.best(true).found || settings.objective == GaitObjective::margin) return;
    // Nothing feasible: how large can the margin be at all (subject to the other constraints)?
    // If that meets the constraint, the objective's search starts again from there, inside the
    // (then small) feasible region.
    search_for(GaitObjective::margin, false, {});
    const Problem::Point m = problem.best_margin();
    problem.forget_best();  // the margin search's "feasible" points lacked the margin constraint
    if (!m.u.empty() && m.margin >= settings.min_margin) search_for(settings.objective, true, m.u);
  }

  // Every stage for one objective. `from_point`: local searches from this point only, without a
  // global stage.
  void search_for(GaitObjective objective, bool margin_constraint, const std::vector<double>& from_point) {
    problem.forget_best();
    Run run{problem, coarse, objective, margin_constraint, "global"};
    const std::vector<std::vector<double>> starts =
        from_point.empty() ? local_starts(run) : std::vector<std::vector<double>>{from_point};
    polish(run, local_stage(run, starts));
  }

  // Where the local searches start: after the global stage, or multistart's points, or the
  // start configuration alone.
  std::vector<std::vector<double>> local_starts(Run& run) {
    const std::vector<double> u = problem.scaled(start);
    switch (settings.algorithm) {
      case OptimizeAlgorithm::direct_cobyla:
      case OptimizeAlgorithm::direct_slsqp:
      case OptimizeAlgorithm::isres: return global_stage(run, u);
      case OptimizeAlgorithm::multistart: return multistart_points(problem, settings.starts, u, coarse);
      case OptimizeAlgorithm::cobyla:
      case OptimizeAlgorithm::slsqp:
      case OptimizeAlgorithm::mma:
      case OptimizeAlgorithm::automatic: return {u};
    }
    return {};
  }

  // DIRECT-L (or ISRES) over the bounds on the penalized objective, recording every point. The
  // local searches then start from its best basins (its best points, 0.15 of the range apart)
  // and from the start configuration u.
  std::vector<std::vector<double>> global_stage(Run& run, const std::vector<double>& u) {
    problem.record(true);
    search(settings.algorithm == OptimizeAlgorithm::isres ? nlopt::GN_ISRES : nlopt::GN_DIRECT_L, run, u,
           settings.global_evaluations, settings.x_tolerance, 0, true);
    problem.record(false);
    std::vector<std::vector<double>> starts = problem.best_recorded(settings.global_starts, 0.15);
    starts.push_back(u);
    return starts;
  }

  // A local search from each start; returns the best end point, or the best feasible coarse
  // point if one the searches passed through is better.
  Problem::Point local_stage(Run& run, const std::vector<std::vector<double>>& starts) {
    run.stage = "local";
    // COBYLA's first step, 5 % of each range: the global stage's points already lie in their
    // basins, and a larger first step jumps out of the narrow valleys of a peak-torque objective
    // (measured on the level scenario: 0.05 beat 0.1 and 0.2 at every margin bound tried).
    const double local_step = 0.05;
    Problem::Point best_local;
    bool have_local = false;
    for (const std::vector<double>& from : starts) {
      const std::vector<double> end =
          search(local, run, from, settings.local_evaluations, settings.x_tolerance, local_step, false);
      const Problem::Point p = problem.evaluate(end, coarse, run.objective, run.margin_constraint, "local");
      if (settings.algorithm == OptimizeAlgorithm::multistart && run.objective == settings.objective &&
          run.margin_constraint)
        record_local_optimum(end, p, run.objective);
      if (better(p, best_local, have_local)) {
        best_local = p;
        have_local = true;
      }
    }
    // The best feasible coarse point may be one the searches passed through.
    if (problem.best(false).found &&
        (!best_local.feasible || problem.best(false).point.objective < best_local.objective))
      best_local = problem.best(false).point;
    return best_local;
  }

  // multistart reports each local search's end point, objective (objective units) and
  // feasibility.
  void record_local_optimum(const std::vector<double>& end, const Problem::Point& p, GaitObjective objective) {
    std::array<double, design_variable_count> x{};
    const GaitParams q = problem.params(end, fine);
    for (std::size_t i = 0; i < design_variable_count; ++i) x[i] = get(q, static_cast<DesignVariable>(i));
    result.local_optima.push_back(x);
    result.local_values.push_back(p.objective * (objective == GaitObjective::margin ? 0.01 : scale));
    result.local_feasible.push_back(p.feasible);
  }

  // A last local search at the configured sampling, from the best local point, with a small step.
  void polish(Run& run, const Problem::Point& from) {
    run.period = fine;
    run.stage = "polish";
    problem.evaluate(from.u, fine, run.objective, run.margin_constraint, "polish");
    search(local, run, from.u, settings.polish_evaluations, settings.x_tolerance, 0.02, false);
  }
};

// The optimum, or if nothing is feasible the point of largest margin found (the start if none),
// evaluated at the configured sampling.
void take_result(OptimizeResult& result, const Model& model, const Problem& problem, const GaitParams& start,
                 double fine) {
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
  if (result.after_design.valid) {
    const HipDesign<double> design = HipDesign<double>::of(result.params);
    result.after = evaluate_objectives(make_walk(model, result.params, design, HipHold::measure));
  }
  result.evaluations = problem.evaluations();
}

std::string feasible_report(const OptimizeResult& result, const OptimizeSettings& settings) {
  char line[1024];
  std::snprintf(line, sizeof line, "%s %.6g -> %.6g with min margin %.4f m >= %.4f m (%d walks)",
                to_string(settings.objective),
                result.before_valid ? result.before.value(settings.objective) : std::nan(""),
                result.after.value(settings.objective), result.after.min_margin, settings.min_margin,
                result.evaluations);
  return line;
}

// Nothing meets even the reach and joint constraints: say what the least violation is.
std::string least_violation_report(const OptimizeResult& result, const Problem& problem,
                                   const OptimizeSettings& settings, const GaitParams& start, double fine) {
  const Problem::Point& v = problem.least_violation();
  const GaitParams at = v.u.empty() ? start : problem.params(v.u, fine);
  std::string why;
  if (v.reach_deficit >= 0)
    why = "a leg is " + format_value(std::round(v.reach_deficit * 1e4) / 1e4) + " m out of reach";
  if (settings.joint_limits && v.joint_excess > 0)
    why += (why.empty() ? "" : " and ") + std::string(joint_names[v.joint_excess_joint]) + " is " +
           format_value(std::round(v.joint_excess * 1e4) / 1e4) + " rad beyond its URDF limit";
  if (why.empty()) why = v.failure;
  char line[1024];
  std::snprintf(line, sizeof line,
                "no feasible point within the bounds: at the least violation found (x_ed = %.4g m, x_sd = %.4g m, "
                "hip_height_min = %.4g m, hip_height_max = %.4g m, torso_pitch = %.4g rad) %s (%d walks)",
                at.x_ed, at.x_sd, at.hip_height_min, at.hip_height_max, at.torso_pitch, why.c_str(),
                result.evaluations);
  return line;
}

// The other constraints are met but not the margin's: say how large the margin can be.
std::string largest_margin_report(const OptimizeResult& result, const OptimizeSettings& settings) {
  const GaitParams& at = result.params;
  char line[1024];
  std::snprintf(line, sizeof line,
                "min_margin = %.4g m is infeasible: the largest minimum stability margin found within the bounds "
                "is %.4f m (x_ed = %.4g m, x_sd = %.4g m, hip_height_min = %.4g m, hip_height_max = %.4g m, "
                "torso_pitch = %.4g rad; %d walks)",
                settings.min_margin, result.best_margin, at.x_ed, at.x_sd, at.hip_height_min, at.hip_height_max,
                at.torso_pitch, result.evaluations);
  return line;
}

// The result's one-line report (OptimizeResult::message).
std::string report(const OptimizeResult& result, const Problem& problem, const OptimizeSettings& settings,
                   const GaitParams& start, double fine) {
  if (result.feasible) return feasible_report(result, settings);
  if (problem.best_margin().u.empty()) return least_violation_report(result, problem, settings, start, fine);
  return largest_margin_report(result, settings);
}

}  // namespace

OptimizeResult optimize_gait(const Model& model, const GaitParams& start, const OptimizeSettings& requested) {
  validate(requested);
  OptimizeSettings settings = requested;
  settings.algorithm = resolve(requested.algorithm, start);
  validate(start);
  OptimizeResult result;
  result.start = start;
  // The start may itself be infeasible (out of reach, say): the search still runs from it.
  const DesignEvaluation start_design = evaluate_design(model, start);
  result.before_valid = start_design.valid;
  if (result.before_valid)
    result.before = evaluate_objectives(make_walk(model, start, HipDesign<double>::of(start), HipHold::measure));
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
  Pipeline pipeline{problem, start, settings, result, coarse, fine, scale, local_algorithm(settings.algorithm)};
  pipeline.search_with_fallback();
  take_result(result, model, problem, start, fine);
  result.message = report(result, problem, settings, start, fine);
  return result;
}

void set_search_period(OptimizeSettings& settings, double period) {
  if (!(period >= 0))
    throw Error("--search-period", format_value(period),
                "--search-period = " + format_value(period) + " s must be zero or positive");
  settings.search_sample_period = period;
}

InfeasibleError infeasible_error(const OptimizeResult& result, const OptimizeSettings& settings) {
  const bool margin = result.message.rfind("min_margin", 0) == 0;
  return InfeasibleError(margin ? "min_margin" : "bounds", margin ? format_value(settings.min_margin) : "",
                         "optimize: " + result.message);
}

}  // namespace biped7
