#pragma once
// The whole command line of biped7-cli as a function: every subcommand registered on one
// CLI::App, and one parse of the arguments with its failure mapped to the documented exit
// status (docs/conventions.md, CLI). main.cpp runs it; the option-parsing fuzz target runs it
// with the subcommands' work left out.
#include <CLI/CLI.hpp>

namespace biped7::cli {

/// Registers every subcommand (model, config, walk, ...) and --version on `app`.
void register_commands(CLI::App& app);

/// Parses `argv` (running the chosen subcommand's work, where it has any) and returns the exit
/// status: 0 success, 2 usage error, 3 invalid input, 4 infeasible request, 1 internal error,
/// each failure reported as one line "biped7-cli: error: ..." on standard error.
int parse_and_report(CLI::App& app, int argc, const char* const* argv);

}  // namespace biped7::cli
