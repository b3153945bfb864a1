#pragma once
// What every subcommand shares: the common options (--urdf, --config, --output), the exit
// statuses of docs/conventions.md, and the one-line error format.
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "biped7/control/control_config.hpp"
#include "biped7/model/gait_params.hpp"
#include "biped7/model/model.hpp"

namespace biped7::cli {

/// Exit statuses (docs/conventions.md, CLI).
enum ExitStatus : int { exit_success = 0, exit_usage = 2, exit_invalid_input = 3, exit_infeasible = 4 };

/// Options most subcommands take.
struct CommonOptions {
  std::string urdf;             ///< --urdf, empty for the bundled robot
  std::string config;           ///< --config, empty for Table 1
  std::string output = "-";     ///< --output, "-" for standard output
};

/// Adds --urdf (the robot description) to `command`; an empty path is invalid input (3), not the
/// bundled robot.
void add_urdf_option(CLI::App& command, std::string& urdf);

/// Adds --urdf and --config (and --output when `with_output`) to `command`.
void add_common_options(CLI::App& command, CommonOptions& options, bool with_output);

/// A check for a numeric option: the value a finite number with lower < value <= upper (or
/// lower <= value when `lower_included`), its message the shortest numbers and the unit, e.g.
/// "--rate: 0 Hz must lie between 1 and 1000 Hz" (CLI11's own ranges print every digit of
/// the largest double).
/// `text` as a whole number text (strtod's syntax, nothing left over); false if it is not one.
bool parse_number(const std::string& text, double& value);

CLI::Validator number_between(double lower, double upper, const std::string& unit, bool lower_included = true);

/// A check for a positive finite number, e.g. "--stick-period: -1 s must be a positive number".
CLI::Validator positive_number(const std::string& unit);

/// Refuses (status 3) an --output that is the --urdf or --config file, or one of `more` (an
/// option name and a path each): writing it would destroy the input.
void refuse_output_onto_inputs(const CommonOptions& options,
                               const std::vector<std::pair<std::string, std::string>>& more = {});

/// The robot named by --urdf, or the bundled one.
Model load_robot(const CommonOptions& options);

/// The gait named by --config, or Table 1.
GaitParams load_gait(const CommonOptions& options);

/// The control: section of --config (control_config.hpp), or its defaults.
SimulationOptions load_control(const CommonOptions& options);

/// Registers a subcommand: each cmd_*.cpp defines one of these.
void register_model_command(CLI::App& app);
void register_config_command(CLI::App& app);
void register_walk_command(CLI::App& app);
void register_simulate_command(CLI::App& app);
void register_trajectory_command(CLI::App& app);
void register_dynamics_command(CLI::App& app);
void register_plot_command(CLI::App& app);
void register_animate_command(CLI::App& app);
void register_optimize_command(CLI::App& app);

}  // namespace biped7::cli
