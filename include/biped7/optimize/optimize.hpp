#pragma once
/// \file optimize.hpp
/// The hip optimization of the chapter: which hip motion walks with the least knee
/// torque (or energy, or the largest stability margin) while keeping a safe margin. The
/// decision variables are the hip breakpoints of eqs. (9)-(13) — x_ed, x_sd, H_min and H_max —
/// and optionally the constant torso pitch (a lean shifts the centre of mass, hence the ZMP).
/// The objectives are those of gait_objective.hpp; the constraints, all over the whole walk
/// (no step left out), are
///   - minimum stability margin ≥ `min_margin` (default 0.02 m),
///   - every pose reachable: max over samples and legs of (hip–ankle distance − reach) < 0, so
///     that a point out of reach is an infeasible point with a measured deficit rather than a
///     failed evaluation,
///   - the URDF's joint limits: angle within [lower, upper], |q̇| ≤ velocity, |τ| ≤ effort,
///   - the parameter relations of validate(): H_min ≤ H_max, x_ed + x_sd < D_s.
///
/// The solver is NLopt (its C++ API, kept in src/optimize/ so that nlopt.hpp stays out of
/// the public headers). The default algorithm is a global stage (DIRECT-L over the bounds on a
/// penalized objective, deterministic) followed by local ones (COBYLA with the constraints as
/// such, from the global stage's best few basins and from the start), both on a walk sampled every `search_sample_period` (coarser than the configured
/// sampling, for speed), and a last local polish at the configured sample_period; the values
/// reported (before and after) are always evaluated at the configured sample_period.
///
/// Configuration-time code: it allocates and may throw biped7::Error on invalid settings.

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "biped7/core/error.hpp"
#include "biped7/optimize/gait_objective.hpp"
#include "biped7/model/gait_params.hpp"
#include "biped7/model/model.hpp"

namespace biped7 {

/// The decision variables, in this order in every array below.
enum class DesignVariable : int { x_ed = 0, x_sd, hip_height_min, hip_height_max, torso_pitch };

/// Number of DesignVariable values.
inline constexpr std::size_t design_variable_count = 5;

/// The YAML key of a decision variable ("x_ed", "hip_height_min", "torso_pitch", ...).
const char* to_string(DesignVariable variable) noexcept;

/// The variable of a YAML key; throws biped7::Error naming the valid keys.
DesignVariable parse_design_variable(const std::string& key);

/// The value of one decision variable in a configuration [m or rad].
double get(const GaitParams& params, DesignVariable variable) noexcept;
/// Sets one decision variable of a configuration [m or rad].
void set(GaitParams& params, DesignVariable variable, double value) noexcept;

/// The interval a decision variable may take, in [m] (x_ed, x_sd, H_min, H_max) or [rad].
struct VariableBounds {
  double lower = 0;
  double upper = 0;
};

/// The NLopt algorithms offered.
enum class OptimizeAlgorithm {
  direct_cobyla,  ///< global DIRECT-L (penalized), then local COBYLA; derivative-free
  multistart,     ///< local COBYLA from `starts` low-discrepancy points and the start; derivative-free
  cobyla,         ///< local COBYLA from the start configuration only; derivative-free
  isres,          ///< global ISRES (stochastic, fixed seed), then local COBYLA; derivative-free
  direct_slsqp,   ///< global DIRECT-L, then local SLSQP with automatic-differentiation gradients
  slsqp,          ///< local SLSQP from the start configuration, gradients as above
  mma,            ///< local MMA (Svanberg) from the start configuration, gradients as above
  /// default: cobyla for a balanced hip (each walk fits its hip, about a hundred times the cost of
  /// a walk on Huang's hip: a global stage's thousand walks would take minutes), else direct_cobyla
  automatic,
};

/// The algorithm `automatic` stands for with the start configuration `start`; any other as given.
OptimizeAlgorithm resolve(OptimizeAlgorithm algorithm, const GaitParams& start) noexcept;

/// "direct-cobyla", "multistart", "cobyla", "isres", "direct-slsqp", "slsqp", "mma", "auto", as on
/// the command line.
const char* to_string(OptimizeAlgorithm algorithm) noexcept;
/// The algorithm of a command-line name; throws biped7::Error naming the valid names.
OptimizeAlgorithm parse_algorithm(const std::string& name);
/// The objective of a command-line name ("knee-peak", ...); throws biped7::Error.
GaitObjective parse_objective(const std::string& name);

/// What the optimizer reports while it runs (for a progress line).
struct OptimizeProgress {
  const char* stage = "";       ///< "global", "local", "polish", "margin"
  int evaluations = 0;          ///< walks evaluated so far, all stages
  int budget = 0;               ///< the most walks all stages may evaluate
  bool feasible = false;        ///< a feasible point has been found
  double best = 0;              ///< the best feasible objective so far (objective units)
};

/// How to optimize.
struct OptimizeSettings {
  GaitObjective objective = GaitObjective::knee_peak;
  double min_margin = 0.02;              ///< the margin constraint [m]
  bool optimize_torso_pitch = false;     ///< make the torso pitch a decision variable too
  /// Keep every joint angle within its URDF [lower, upper]. (The bundled URDF's ankle range
  /// ±0.8 rad is an assumption that the Table 1 walk itself exceeds, by 0.18 rad at toe-off:
  /// turning this off lets the optimizer work on that robot; velocity and effort limits stay.)
  bool joint_limits = true;
  /// Bounds of each DesignVariable [m, rad]. The defaults span the Table 1 robot's useful range:
  /// x_ed, x_sd in [0, 0.3] m, H_min, H_max in [0.45, 0.64] m, torso pitch in [-0.3, 0.3] rad.
  std::array<VariableBounds, design_variable_count> bounds{
      {{0.0, 0.3}, {0.0, 0.3}, {0.45, 0.64}, {0.45, 0.64}, {-0.3, 0.3}}};
  OptimizeAlgorithm algorithm = OptimizeAlgorithm::automatic;
  /// Sampling of the walk during the search [s] (the configured sample_period if larger or 0).
  double search_sample_period = 0.01;
  /// During the search the margin constraint asks for this much more [m], since the coarse
  /// sampling can miss the worst instant; the polish then asks for exactly min_margin.
  double search_margin_allowance = 0.005;
  int global_evaluations = 1000;  ///< budget of the global stage (walks)
  int local_evaluations = 200;    ///< budget of each local search (walks)
  int polish_evaluations = 60;    ///< budget of the final search at the configured sampling
  int starts = 8;                 ///< low-discrepancy starting points of `multistart`
  int global_starts = 6;          ///< local searches from the global stage's best basins
  double x_tolerance = 1e-4;      ///< local stop: step in the variables below this [m, rad]
  /// Called after every walk evaluated (may be empty).
  std::function<void(const OptimizeProgress&)> progress;
};

/// Sets the search's sampling from the command line's --search-period [s]; throws biped7::Error
/// naming --search-period unless it is zero or positive.
void set_search_period(OptimizeSettings& settings, double period);

/// Checks the settings (bounds ordered and finite, min_margin finite, budgets positive, ...).
/// Throws biped7::Error naming the setting, its value and what is valid.
void validate(const OptimizeSettings& settings);

/// One configuration evaluated as the optimizer sees it: every objective over the samples that
/// could be evaluated, and every constraint (≤ 0 when met).
struct DesignEvaluation {
  bool valid = false;          ///< the parameters pass validate() and every sample evaluated
  std::string failure;         ///< why not, when !valid
  GaitObjectives objectives;   ///< over the samples evaluated (summary without heel strikes)
  std::size_t failed_samples = 0;  ///< samples that could not be evaluated
  double reach_deficit = 0;    ///< max (hip–ankle distance − reach) over samples and legs [m]
  double joint_excess = 0;     ///< max angle beyond the URDF limits [rad] (≤ 0 inside) ...
  std::size_t joint_excess_joint = 0;  ///< ... of this joint (joint_names order)
  double velocity_excess = 0;  ///< max |q̇| / velocity limit − 1 (≤ 0 inside)
  double effort_excess = 0;    ///< max |τ| / effort limit − 1 (≤ 0 inside)
  /// Where each maximum is attained (for design_gradient): time [s] and joint or leg index.
  double reach_time = 0, joint_time = 0, velocity_time = 0, effort_time = 0;
  std::size_t reach_leg = 0, velocity_joint = 0, effort_joint = 0;

  /// Every constraint met, with a minimum margin of at least `min_margin` [m] (and the joint
  /// angle limits unless `joint_limits` is false).
  bool feasible(double min_margin, bool joint_limits = true) const noexcept {
    return valid && objectives.min_margin >= min_margin && reach_deficit < 0 &&
           (!joint_limits || joint_excess <= 0) && velocity_excess <= 0 && effort_excess <= 0;
  }
};

/// Evaluates one configuration at its own sample_period (no exception for an infeasible or
/// invalid configuration: `valid` and the constraint values say why). For a valid configuration
/// the objectives equal evaluate_objectives' (tested).
DesignEvaluation evaluate_design(const Model& model, const GaitParams& params);

/// Derivatives of evaluate_design's objectives and constraints with respect to the five design
/// variables (DesignVariable order: x_ed, x_sd, H_min, H_max [per m], torso pitch [per rad]),
/// by automatic differentiation: the whole walk (plan, IK, kinematics, dynamics, ZMP) on
/// Eigen's AutoDiffScalar seeded in HipDesign. A peak or minimum is differentiated at the sample
/// where `at` found it (a subgradient where samples tie); knee_rms and energy sum every sample.
struct DesignGradient {
  using Vector = std::array<double, design_variable_count>;
  bool valid = false;  ///< `at` was valid (every sample evaluated)
  Vector knee_peak{}, knee_rms{}, energy{}, min_margin{};
  Vector reach_deficit{}, joint_excess{}, velocity_excess{}, effort_excess{};

  /// The derivative of GaitObjectives::value(objective) (margin: of −min_margin).
  Vector objective(GaitObjective objective) const noexcept {
    switch (objective) {
      case GaitObjective::knee_rms: return knee_rms;
      case GaitObjective::energy: return energy;
      case GaitObjective::margin: {
        Vector v{};
        for (std::size_t i = 0; i < v.size(); ++i) v[i] = -min_margin[i];
        return v;
      }
      case GaitObjective::knee_peak: break;
    }
    return knee_peak;
  }
};

/// The gradient of evaluate_design(model, params) = `at`; `sums`: also knee_rms and energy (an
/// automatic-differentiation pass over every sample, the costly part).
DesignGradient design_gradient(const Model& model, const GaitParams& params, const DesignEvaluation& at,
                               bool sums = true);

/// The result of an optimization.
struct OptimizeResult {
  bool feasible = false;      ///< a point meeting every constraint was found
  GaitParams start;           ///< the start configuration
  GaitParams params;          ///< the optimum (or, if !feasible, the point of largest margin found)
  bool before_valid = false;  ///< the start configuration could be walked (else `before` is empty)
  GaitObjectives before;      ///< the start configuration, at the configured sampling
  GaitObjectives after;       ///< `params`, at the configured sampling (evaluate_objectives)
  DesignEvaluation after_design;  ///< `params`' constraints at the configured sampling
  double best_margin = 0;     ///< if !feasible: the largest minimum margin found [m]
  int evaluations = 0;        ///< walks evaluated, all stages
  /// multistart: each local search's end point and objective (configured... search sampling).
  std::vector<std::array<double, design_variable_count>> local_optima;
  std::vector<double> local_values;
  std::vector<bool> local_feasible;
  std::string message;        ///< one line: what was found (or why nothing feasible)
};

/// Optimizes the hip (and optionally the torso pitch) of `start` for `model`: every other
/// parameter, the terrain and the sample_period stay as `start` has them. Throws biped7::Error
/// for invalid settings or an invalid start; an infeasible problem is not an exception but
/// `feasible == false` with the best margin found, so that scripts can inspect it (the CLI
/// turns it into exit status 4).
OptimizeResult optimize_gait(const Model& model, const GaitParams& start, const OptimizeSettings& settings = {});

/// What an infeasible result (`!result.feasible`) says as an error, status 4: "optimize: " and
/// the result's message, naming min_margin when the margin could not be met, else the bounds.
InfeasibleError infeasible_error(const OptimizeResult& result, const OptimizeSettings& settings);

}  // namespace biped7
