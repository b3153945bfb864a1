#include "cli_app.hpp"

#include <cstdio>
#include <exception>
#include <string>

#include "biped7/core/error.hpp"
#include "biped7/version.hpp"
#include "cli_common.hpp"

namespace biped7::cli {

void register_commands(CLI::App& app) {
  app.name("biped7-cli");
  app.set_version_flag("--version", std::string("biped7-cli ") + biped7::version_string);
  app.require_subcommand(1);
  register_model_command(app);
  register_config_command(app);
  register_walk_command(app);
  register_simulate_command(app);
  register_trajectory_command(app);
  register_dynamics_command(app);
  register_plot_command(app);
  register_animate_command(app);
  register_optimize_command(app);
}

int parse_and_report(CLI::App& app, int argc, const char* const* argv) {
  // CLI11 says only "A subcommand is required" of a word that names none: name the valid ones.
  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    std::string names;
    for (const CLI::App* command : app.get_subcommands([](CLI::App*) { return true; })) {
      known = known || command->get_name() == argv[1];
      names += (names.empty() ? "" : ", ") + command->get_name();
    }
    if (!known) {
      std::fprintf(stderr, "biped7-cli: error: unknown subcommand '%s': valid are %s (see biped7-cli --help)\n",
                   biped7::one_line(argv[1]).c_str(), names.c_str());
      return exit_usage;
    }
  }
  try {
    app.parse(argc, argv);
    return exit_success;
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ValidationError& e) {
    // A value outside its choices or range: invalid input, like every other bad value.
    std::fprintf(stderr, "biped7-cli: error: %s\n", biped7::one_line(e.what()).c_str());
    return exit_invalid_input;
  } catch (const CLI::ConversionError& e) {
    // A value that is not a number where the option takes one.
    std::fprintf(stderr, "biped7-cli: error: %s\n", biped7::one_line(e.what()).c_str());
    return exit_invalid_input;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "biped7-cli: error: %s (see biped7-cli --help)\n", biped7::one_line(e.what()).c_str());
    return exit_usage;
  } catch (const biped7::Error& e) {
    std::fprintf(stderr, "biped7-cli: error: %s\n", biped7::one_line(e.what()).c_str());
    return e.kind() == biped7::ErrorKind::infeasible ? exit_infeasible : exit_invalid_input;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "biped7-cli: error: internal: %s\n", biped7::one_line(e.what()).c_str());
    return 1;
  }
}

}  // namespace biped7::cli
