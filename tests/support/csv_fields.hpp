#pragma once
// The fields of one CSV line as the tests read the CSVs the library and the CLI write (no
// quoting: every field is a number or a name). A trailing comma is a trailing empty field.
#include <sstream>
#include <string>
#include <vector>

namespace biped7::testing {

inline std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  for (std::string field; std::getline(in, field, ',');) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

}  // namespace biped7::testing
