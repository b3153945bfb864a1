#include "cli_common.hpp"

#include <cmath>
#include <cstdlib>

#include "biped7/core/error.hpp"
#include "biped7/io/atomic_file.hpp"
#include "biped7/io/gait_config.hpp"
#include "biped7/io/urdf_loader.hpp"

namespace biped7::cli {

namespace {

// An option naming an input file: given, it must name one (left out, the default applies).
void require_a_file_name(CLI::Option* option, const std::string& name, const std::string& default_text) {
  option->each([name, default_text](const std::string& value) {
    if (value.empty())
      throw Error(name, "''", name + " = '' must name a file (leave " + name + " out for " + default_text + ")");
  });
}

std::string with_unit(const std::string& number, const std::string& unit) {
  return unit.empty() ? number : number + " " + unit;
}

}  // namespace

bool parse_number(const std::string& text, double& value) {
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return !text.empty() && end == text.c_str() + text.size();
}

CLI::Validator number_between(double lower, double upper, const std::string& unit, bool lower_included) {
  const std::string range = (lower_included ? "between " : "above ") + format_value(lower) + " and " +
                            with_unit(format_value(upper), unit);
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        double v = 0;
        if (!parse_number(text, v)) return "'" + text + "' is not a number";
        const bool above = lower_included ? v >= lower : v > lower;
        if (std::isfinite(v) && above && v <= upper) return "";
        return with_unit(text, unit) + " must lie " + range;
      },
      "in " + range);
}

CLI::Validator positive_number(const std::string& unit) {
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        double v = 0;
        if (!parse_number(text, v)) return "'" + text + "' is not a number";
        if (std::isfinite(v) && v > 0) return "";
        return with_unit(text, unit) + " must be a positive number";
      },
      "positive");
}

void add_urdf_option(CLI::App& command, std::string& urdf) {
  require_a_file_name(command.add_option("--urdf", urdf, "Robot description (default: the bundled urdf/biped7.urdf)"),
                      "--urdf", "the bundled robot");
}

void add_common_options(CLI::App& command, CommonOptions& options, bool with_output) {
  add_urdf_option(command, options.urdf);
  require_a_file_name(command.add_option("--config", options.config, "Gait configuration YAML (default: Table 1)"),
                      "--config", "Table 1's gait");
  if (with_output)
    command.add_option("--output,-o", options.output, "Output file, '-' for standard output")
        ->capture_default_str();
}

void refuse_output_onto_inputs(const CommonOptions& options,
                               const std::vector<std::pair<std::string, std::string>>& more) {
  std::vector<std::pair<std::string, std::string>> inputs = {{"--urdf", options.urdf}, {"--config", options.config}};
  inputs.insert(inputs.end(), more.begin(), more.end());
  biped7::refuse_output_onto_inputs(options.output, inputs);
}

Model load_robot(const CommonOptions& options) {
  return load_model(options.urdf.empty() ? default_urdf_path() : options.urdf);
}

GaitParams load_gait(const CommonOptions& options) {
  if (options.config.empty()) return GaitParams{};
  return load_gait_config(options.config);
}

SimulationOptions load_control(const CommonOptions& options) {
  if (options.config.empty()) return SimulationOptions{};
  return load_control_config(options.config);
}

}  // namespace biped7::cli
