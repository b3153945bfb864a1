// biped7-cli: parse, call the library, write output (docs/conventions.md, CLI). Each subcommand lives
// in its own cmd_*.cpp; this file maps failures to the documented exit statuses:
// 0 success, 2 usage error, 3 invalid input, 4 infeasible request.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "biped7/io/atomic_file.hpp"
#include "biped7/core/error.hpp"
#include "biped7/version.hpp"
#include "cli_common.hpp"

int main(int argc, char** argv) {
  using namespace biped7::cli;
  CLI::App app{"biped7-cli: gait planning, dynamics and control of a planar seven-link biped"};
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

  biped7::AtomicFile::remove_temporaries_on_signal();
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
    std::fprintf(stderr, "biped7-cli: error: %s\n", e.what());
    return exit_invalid_input;
  } catch (const CLI::ConversionError& e) {
    // A value that is not a number where the option takes one.
    std::fprintf(stderr, "biped7-cli: error: %s\n", e.what());
    return exit_invalid_input;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "biped7-cli: error: %s (see biped7-cli --help)\n", e.what());
    return exit_usage;
  } catch (const biped7::Error& e) {
    std::fprintf(stderr, "biped7-cli: error: %s\n", e.what());
    return e.kind() == biped7::ErrorKind::infeasible ? exit_infeasible : exit_invalid_input;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "biped7-cli: error: internal: %s\n", e.what());
    return 1;
  }
}
