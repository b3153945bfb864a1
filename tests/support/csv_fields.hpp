#pragma once
// The fields of one CSV line as the tests read the CSVs the library and the CLI write (no
// quoting: every field is a number or a name). A trailing comma is a trailing empty field.
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace biped7::testing {

inline std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  for (std::string field; std::getline(in, field, ',');) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

/// Whether a CSV column holds words (the phase, the support foot, a simulation's foot contacts).
inline bool is_word_column(const std::string& name) {
  return name == "phase" || name == "support" || name == "contact_left" || name == "contact_right";
}

/// Expects the numeric fields of one row (all but its word columns) to read back to `numbers`,
/// bit for bit, an empty field as NaN; `columns` names the fields.
inline void expect_fields_read_back_to(const std::vector<std::string>& fields, const std::vector<double>& numbers,
                                       const std::vector<std::string>& columns) {
  ASSERT_EQ(columns.size(), fields.size());
  std::size_t k = 0;
  for (std::size_t c = 0; c < fields.size(); ++c) {
    if (is_word_column(columns[c])) continue;
    ASSERT_LT(k, numbers.size());
    const double read =
        fields[c].empty() ? std::numeric_limits<double>::quiet_NaN() : std::strtod(fields[c].c_str(), nullptr);
    std::uint64_t a, b;
    std::memcpy(&a, &read, 8);
    std::memcpy(&b, &numbers[k], 8);
    EXPECT_EQ(a, b) << columns[c] << " = '" << fields[c] << "', numbers: " << numbers[k];
    ++k;
  }
  EXPECT_EQ(k, numbers.size());
}

}  // namespace biped7::testing
