// libFuzzer target: the command line of biped7-cli (cli_app.hpp: CLI11 with every subcommand's
// options, choices, ranges and conversions, and the mapping of failures to exit statuses). The
// input is the arguments, separated by NUL bytes. The subcommands' work (walks, files) is left
// out: the root's parse-complete callback, which CLI11 runs after every option has been parsed,
// converted and checked and before any subcommand's callback, throws ParsedOnly. What is fuzzed
// is the parsing; an internal error (status 1) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli_app.hpp"
#include "fuzz_check.hpp"

namespace {
struct ParsedOnly {};  // not a std::exception: parse_and_report lets it through
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> words{"biped7-cli"};
  std::string word;
  for (std::size_t i = 0; i < size; ++i) {
    if (data[i] == 0) {
      words.push_back(word);
      word.clear();
    } else {
      word += static_cast<char>(data[i]);
    }
  }
  if (!word.empty()) words.push_back(word);
  if (words.size() > 64) return 0;  // far more than any command line of biped7-cli
  std::vector<const char*> argv;
  for (const std::string& w : words) argv.push_back(w.c_str());

  CLI::App app{"biped7-cli (fuzz)"};
  biped7::cli::register_commands(app);
  app.parse_complete_callback([] { throw ParsedOnly{}; });
  int status = 0;
  try {
    status = biped7::cli::parse_and_report(app, static_cast<int>(argv.size()), argv.data());
  } catch (const ParsedOnly&) {
    status = 0;
  }
  if (status != 0 && status != 2 && status != 3)
    biped7::fuzz::fail("options parse to an exit status other than 0, 2 or 3", std::to_string(status).c_str());
  return 0;
}
