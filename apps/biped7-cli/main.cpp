// biped7-cli: parse, call the library, write output (docs/conventions.md, CLI). Each subcommand
// lives in its own cmd_*.cpp; cli_app.cpp registers them and maps failures to the documented
// exit statuses.
#include <CLI/CLI.hpp>

#include "biped7/io/atomic_file.hpp"
#include "cli_app.hpp"

int main(int argc, char** argv) {
  CLI::App app{"biped7-cli: gait planning, dynamics and control of a planar seven-link biped"};
  biped7::cli::register_commands(app);
  biped7::AtomicFile::remove_temporaries_on_signal();
  return biped7::cli::parse_and_report(app, argc, argv);
}
