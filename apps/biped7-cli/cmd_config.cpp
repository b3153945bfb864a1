// biped7-cli config: the effective gait configuration as YAML that reads back to the same one.
#include <memory>

#include "biped7/atomic_file.hpp"
#include "biped7/gait_config.hpp"
#include "cli_common.hpp"

namespace biped7::cli {

void register_config_command(CLI::App& app) {
  auto options = std::make_shared<CommonOptions>();
  CLI::App* command = app.add_subcommand(
      "config", "Print the effective gait configuration (Table 1 defaults filled in) as YAML");
  command->add_option("--config", options->config, "Gait configuration YAML (default: Table 1)");
  command->add_option("--output,-o", options->output, "Output file, '-' for standard output")
      ->capture_default_str();
  command->callback([options] { write_file_atomically(options->output, to_yaml(load_gait(*options))); });
}

}  // namespace biped7::cli
