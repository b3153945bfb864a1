// biped7-cli optimize: the hip optimization (optimize.hpp); writes the optimized gait YAML and
// prints a before/after table.
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "biped7/io/atomic_file.hpp"
#include "biped7/control/control_config.hpp"
#include "biped7/core/error.hpp"
#include "biped7/io/gait_config.hpp"
#include "biped7/optimize/optimize.hpp"
#include "cli_common.hpp"

namespace biped7::cli {
namespace {

struct OptimizeOptions : CommonOptions {
  std::string objective = "knee-peak";
  double min_margin = 0.02;
  std::string algorithm = "auto";
  std::vector<std::string> bounds;
  bool torso_pitch = false;
  bool no_joint_limits = false;
  double search_period = 0.01;
  bool quiet = false;
};

// One end of a --bounds interval.
double bound(const std::string& text, const std::string& spec) {
  double value = 0;
  if (!parse_number(text, value))
    throw Error("--bounds", spec,
                "--bounds = '" + spec + "': '" + text + "' is not a number; write VARIABLE=LOWER:UPPER, e.g. x_ed=0.1:0.3");
  return value;
}

// "x_ed=0.1:0.3,hip_height_min=0.5:0.6" (and repeated flags) into the settings' bounds.
void parse_bounds(const std::vector<std::string>& specs, OptimizeSettings& settings) {
  for (const std::string& all : specs) {
    std::size_t begin = 0;
    while (begin <= all.size()) {
      const std::size_t comma = all.find(',', begin);
      const std::string spec = all.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin);
      begin = comma == std::string::npos ? all.size() + 1 : comma + 1;
      const std::size_t eq = spec.find('='), colon = spec.find(':', eq == std::string::npos ? 0 : eq);
      if (eq == std::string::npos || colon == std::string::npos)
        throw Error("--bounds", spec,
                    "--bounds = '" + spec + "' must be VARIABLE=LOWER:UPPER, e.g. x_ed=0.1:0.3 (variables: x_ed, x_sd, "
                    "hip_height_min, hip_height_max, torso_pitch)");
      const DesignVariable v = parse_design_variable(spec.substr(0, eq));
      VariableBounds& b = settings.bounds[static_cast<std::size_t>(v)];
      b.lower = bound(spec.substr(eq + 1, colon - eq - 1), spec);
      b.upper = bound(spec.substr(colon + 1), spec);
    }
  }
}

std::string table(const OptimizeResult& r, const OptimizeSettings& settings) {
  std::string out;
  char line[256];
  const auto row = [&](const char* name, double before, double after, const char* format) {
    char b[64], a[64];
    std::snprintf(b, sizeof b, format, before);
    if (!r.before_valid && std::strstr(name, "[m]") == nullptr && std::strstr(name, "[rad]") == nullptr)
      std::snprintf(b, sizeof b, "n/a");
    if (!r.before_valid && std::strcmp(name, "min margin [m]") == 0) std::snprintf(b, sizeof b, "n/a");
    std::snprintf(a, sizeof a, format, after);
    std::snprintf(line, sizeof line, "%-26s %14s %14s\n", name, b, a);
    out += line;
  };
  std::snprintf(line, sizeof line, "%-26s %14s %14s\n", "", "before", "after");
  out += line;
  row("knee-peak [N m]", r.before.knee_peak, r.after.knee_peak, "%.3f");
  row("knee-rms [N m]", r.before.knee_rms, r.after.knee_rms, "%.3f");
  row("energy [J]", r.before.energy, r.after.energy, "%.3f");
  row("min margin [m]", r.before.min_margin, r.after.min_margin, "%.4f");
  for (std::size_t i = 0; i < design_variable_count; ++i) {
    const auto v = static_cast<DesignVariable>(i);
    if (v == DesignVariable::torso_pitch && !settings.optimize_torso_pitch) continue;
    const std::string name = std::string(to_string(v)) + (v == DesignVariable::torso_pitch ? " [rad]" : " [m]");
    row(name.c_str(), get(r.start, v), get(r.params, v), "%.4f");
  }
  for (std::size_t j = 0; j < joint_count; ++j) {
    const std::string name = std::string("peak |tau| ") + joint_names[j] + " [N m]";
    row(name.c_str(), r.before.summary.peak_tau[j], r.after.summary.peak_tau[j], "%.2f");
  }
  std::snprintf(line, sizeof line, "optimize: %s; before and after evaluated every %g s\n", r.message.c_str(),
                r.params.sample_period);
  out += line;
  return out;
}

}  // namespace

void register_optimize_command(CLI::App& app) {
  auto o = std::make_shared<OptimizeOptions>();
  CLI::App* command = app.add_subcommand(
      "optimize",
      "Optimize the hip motion (x_ed, x_sd, hip_height_min, hip_height_max, optionally torso_pitch) of "
      "a gait with NLopt for an objective, keeping the stability margin, the legs' reach and the "
      "URDF joint limits; write the optimized gait YAML (readable by `walk`) and print a before/after "
      "table (on standard output, or standard error when the YAML goes to standard output)");
  add_common_options(*command, *o, true);
  command->add_option("--objective", o->objective, "knee-peak (peak |knee torque|), knee-rms, energy (integral of "
                                                   "sum |tau qd| dt) or margin (the largest minimum margin)")
      ->capture_default_str();
  command->add_option("--min-margin", o->min_margin, "Constraint: minimum stability margin over the whole walk [m]")
      ->capture_default_str();
  command->add_option("--algorithm", o->algorithm,
                      "auto: cobyla for hip_motion balanced, direct-cobyla for huang. "
                      "Derivative-free: direct-cobyla (global DIRECT-L then local COBYLA), multistart (COBYLA "
                      "from 9 points), cobyla (local, from the configuration), isres (global ISRES then COBYLA); "
                      "with gradients by automatic differentiation: direct-slsqp (DIRECT-L then SLSQP), slsqp, "
                      "mma (local, from the configuration)")
      ->capture_default_str();
  command->add_option("--bounds", o->bounds,
                      "VARIABLE=LOWER:UPPER[,...] (m or rad); defaults x_ed, x_sd 0:0.3, hip_height_min, "
                      "hip_height_max 0.45:0.64, torso_pitch -0.3:0.3");
  command->add_flag("--torso-pitch", o->torso_pitch, "Make the constant torso pitch a decision variable too");
  command->add_flag("--no-joint-limits", o->no_joint_limits,
                    "Do not constrain the joint angles to the URDF limits (velocity and effort limits stay)");
  command->add_option("--search-period", o->search_period,
                      "Sampling of the walk during the search [s]; the result is confirmed at the "
                      "configuration's sample_period")
      ->capture_default_str();
  command->add_flag("--quiet,-q", o->quiet, "No table");
  command->callback([o] {
    refuse_output_onto_inputs(*o);
    const Model model = load_robot(*o);
    const GaitParams start = load_gait(*o);
    OptimizeSettings settings;
    settings.objective = parse_objective(o->objective);
    settings.min_margin = o->min_margin;
    settings.algorithm = parse_algorithm(o->algorithm);
    parse_bounds(o->bounds, settings);
    settings.optimize_torso_pitch = o->torso_pitch;
    settings.joint_limits = !o->no_joint_limits;
    set_search_period(settings, o->search_period);
    // Progress only for a person watching (docs/conventions.md): a terminal on standard error.
    const bool terminal = ::isatty(2) != 0;
    if (terminal)
      settings.progress = [](const OptimizeProgress& p) {
        if (p.evaluations % 10 != 0) return;
        std::fprintf(stderr, "\roptimize: %-6s %4d/%d walks, best %s   ", p.stage, p.evaluations, p.budget,
                     p.feasible ? format_value(p.best).c_str() : "(none feasible yet)");
      };
    validate(settings);
    const OptimizeResult result = optimize_gait(model, start, settings);
    if (terminal) std::fputs("\r\033[K", stderr);
    if (!result.feasible) throw infeasible_error(result, settings);
    AtomicFile file(o->output);
    // The input's control: section goes along, so that `simulate` on the optimum runs as on
    // the start.
    const std::string yaml =
        to_yaml(result.params) + to_yaml(load_control(*o));
    std::fputs(yaml.c_str(), file.stream());
    file.commit();
    if (!o->quiet) std::fputs(table(result, settings).c_str(), o->output == "-" ? stderr : stdout);
  });
}

}  // namespace biped7::cli
