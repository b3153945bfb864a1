#include "cli_common.hpp"

#include "biped7/io/gait_config.hpp"
#include "biped7/io/urdf_loader.hpp"

namespace biped7::cli {

void add_common_options(CLI::App& command, CommonOptions& options, bool with_output) {
  command.add_option("--urdf", options.urdf, "Robot description (default: the bundled urdf/biped7.urdf)");
  command.add_option("--config", options.config, "Gait configuration YAML (default: Table 1)");
  if (with_output)
    command.add_option("--output,-o", options.output, "Output file, '-' for standard output")
        ->capture_default_str();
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
