// biped7-cli config: the effective gait configuration and its control: section as YAML that
// reads back to the same ones.
#include <memory>

#include "biped7/io/atomic_file.hpp"
#include "biped7/control/control_config.hpp"
#include "biped7/io/gait_config.hpp"
#include "cli_common.hpp"

namespace biped7::cli {

void register_config_command(CLI::App& app) {
  auto options = std::make_shared<CommonOptions>();
  CLI::App* command = app.add_subcommand(
      "config", "Print the effective gait and control configuration (defaults filled in) as YAML");
  command->add_option("--config", options->config, "Gait configuration YAML (default: Table 1)");
  command->add_option("--output,-o", options->output, "Output file, '-' for standard output")
      ->capture_default_str();
  // The control: section too (control_config.hpp), with its defaults where the file has none.
  command->callback([options] {
    refuse_output_onto_inputs(*options);
    const std::string gait = to_yaml(load_gait(*options));
    write_file_atomically(options->output, gait + to_yaml(load_control(*options)));
  });
}

}  // namespace biped7::cli
