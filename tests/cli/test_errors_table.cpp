// docs/errors.md, row by row: each row's command, run in a fresh directory as its user would
// (sh, with biped7-cli on PATH, $URDF the bundled robot and $SCENARIOS the scenario folder),
// must end with the row's exit status and write exactly the row's error line, and nothing else,
// on standard error. The table is the documentation and the test at once: a message changed in
// the code and not in the table fails here, naming the row.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/cli_run.hpp"

namespace biped7::testing {
namespace {

struct ErrorRow {
  int number = 0;
  std::string what, command, line;
  int status = -1;
};

void PrintTo(const ErrorRow& row, std::ostream* os) { *os << "row " << row.number << ": " << row.what; }

// The text of a cell `code` written as a Markdown code span.
bool code_span(const std::string& cell, std::string& text) {
  if (cell.size() < 2 || cell.front() != '`' || cell.back() != '`') return false;
  text = cell.substr(1, cell.size() - 2);
  return true;
}

// The table rows "| N | what | `command` | status | `error line` |" of docs/errors.md; `bad`
// collects the rows that look like one but cannot be read.
std::vector<ErrorRow> read_rows(std::vector<std::string>* bad = nullptr) {
  std::ifstream in(std::string(BIPED7_SOURCE_DIR) + "/docs/errors.md");
  std::vector<ErrorRow> rows;
  for (std::string line; std::getline(in, line);) {
    if (line.size() < 4 || line.compare(0, 2, "| ") != 0 || !std::isdigit(static_cast<unsigned char>(line[2])))
      continue;
    std::vector<std::string> cells;
    for (std::size_t at = 2;;) {
      const std::size_t bar = line.find(" | ", at);
      if (bar == std::string::npos) {
        if (line.size() >= at + 2 && line.compare(line.size() - 2, 2, " |") == 0)
          cells.push_back(line.substr(at, line.size() - 2 - at));
        break;
      }
      cells.push_back(line.substr(at, bar - at));
      at = bar + 3;
    }
    ErrorRow row;
    if (cells.size() != 5 || !code_span(cells[2], row.command) || !code_span(cells[4], row.line)) {
      if (bad) bad->push_back(line);
      continue;
    }
    row.number = std::atoi(cells[0].c_str());
    row.what = cells[1];
    row.status = std::atoi(cells[3].c_str());
    rows.push_back(row);
  }
  return rows;
}

TEST(ErrorsTable, HoldsAtLeastSixtyRowsAndEveryRowReads) {
  std::vector<std::string> bad;
  const std::vector<ErrorRow> rows = read_rows(&bad);
  EXPECT_GE(rows.size(), 60u);
  EXPECT_TRUE(bad.empty()) << "unreadable rows, e.g.: " << (bad.empty() ? "" : bad.front());
  for (std::size_t i = 0; i < rows.size(); ++i) EXPECT_EQ(rows[i].number, static_cast<int>(i + 1)) << rows[i].what;
}

class ErrorsTableRow : public ::testing::TestWithParam<ErrorRow> {};

TEST_P(ErrorsTableRow, EndsWithItsStatusAndExactlyItsErrorLine) {
  const ErrorRow& row = GetParam();
#ifdef BIPED7_SANITIZER_BUILD
  // An optimize that ends infeasible has run its whole search first: ten minutes under the
  // sanitizers. The release pass checks its line; test_cli runs the optimizer's first walks here.
  if (row.command.find("optimize") != std::string::npos && row.status == 4)
    GTEST_SKIP() << "the optimizer's whole search, checked in the release pass";
#endif
  namespace fs = std::filesystem;
  const fs::path dir = scratch_dir("biped7_errors_table_") / ("row" + std::to_string(row.number));
  fs::create_directories(dir);
  write_file(dir / "row.sh", row.command + "\n");
  const std::string cli_dir = fs::path(BIPED7_CLI).parent_path().string();
  const std::string command = "cd '" + dir.string() + "' && PATH='" + cli_dir + "':\"$PATH\" URDF='" +
                              BIPED7_TEST_URDF + "' SCENARIOS='" + BIPED7_SOURCE_DIR +
                              "/scenarios' LC_ALL=C sh row.sh >row.out 2>row.err </dev/null";
  const int raw = std::system(command.c_str());
  const int status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  EXPECT_EQ(status, row.status) << row.command;
  EXPECT_EQ(read_file(dir / "row.err"), row.line + "\n") << row.command;
}

INSTANTIATE_TEST_SUITE_P(Docs, ErrorsTableRow, ::testing::ValuesIn(read_rows()),
                         [](const ::testing::TestParamInfo<ErrorRow>& row) {
                           return "row" + std::to_string(row.param.number);
                         });

}  // namespace
}  // namespace biped7::testing
