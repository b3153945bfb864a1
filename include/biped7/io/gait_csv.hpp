#pragma once
/// \file gait_csv.hpp
/// The gait CSV of docs/conventions.md, streamed row by row (memory stays flat however long the
/// walk): one header row, the required columns in their fixed order, then any extra columns;
/// numbers in shortest round-trip form (std::to_chars), `.` decimal point.

#include <array>
#include <cstdio>
#include <string>
#include <vector>

#include "biped7/motion/gait_sample.hpp"
#include "biped7/model/model.hpp"

namespace biped7 {

/// One row of the gait CSV: the planned motion with its torques, ZMP and ground reactions.
struct GaitCsvRow {
  double t = 0;                     ///< time [s]
  int step = 0;                     ///< step index
  Phase phase = Phase::double_support;
  Side support = Side::right;       ///< stance foot (single support) or front foot (double)
  std::array<double, 3> base{};     ///< torso frame x [m], z [m], pitch [rad]
  std::array<double, 3> base_d{};   ///< their first derivatives
  std::array<double, 3> base_dd{};  ///< their second derivatives
  std::array<double, joint_count> q{}, qd{}, qdd{}, tau{};  ///< URDF joints, joint_names order
  double zmp_x = 0, zmp_z = 0;      ///< ZMP, world [m]
  double zmp_margin = 0;            ///< signed distance to the support polygon's nearest edge [m]
  std::array<double, 2> grf_x{}, grf_z{};   ///< ground reaction on each foot (Side order) [N]
  std::array<double, 2> cop_x{}, cop_z{};   ///< centre of pressure of each foot, world [m]
  std::array<bool, 2> in_contact{};         ///< false: grf is zero and cop is written empty
};

/// The required column names, in order (docs/conventions.md, "Gait CSV").
std::vector<std::string> gait_csv_required_columns();

/// The columns every gait CSV of biped7 starts with: the required ones, then each foot's centre
/// of pressure height `cop_left_z`, `cop_right_z` (the feet may stand at different heights).
std::vector<std::string> gait_csv_columns();

/// The number of numeric columns of gait_csv_columns(): all but phase and support.
std::size_t gait_csv_number_count();

/// The numbers of `row` in the order of gait_csv_columns(), phase and support left out, as the
/// CSV reads back: 0 for -0 (written "0"), NaN for the empty cells (the centre of pressure of a
/// foot in the air). For callers that want the CSV's values without its text (the Python
/// module); `out` holds gait_csv_number_count() values.
void gait_csv_numbers(const GaitCsvRow& row, double* out) noexcept;

/// Streams a gait CSV to `stream`: the header on construction, then one row per call.
class GaitCsvWriter {
 public:
  /// \param extra_columns names of the columns after gait_csv_columns() (e.g. `--detail`)
  explicit GaitCsvWriter(std::FILE* stream, std::vector<std::string> extra_columns = {});

  /// Writes one row; `extra` holds extra_columns().size() values (or is null when there are none).
  void write(const GaitCsvRow& row, const double* extra = nullptr);

  /// Formats one row, newline included, into `buffer` (at least max_row_length() bytes) and
  /// returns its length; writes nothing to the stream. Safe to call from several threads.
  std::size_t format(char* buffer, const GaitCsvRow& row, const double* extra = nullptr) const noexcept;

  /// The most bytes a row can take.
  std::size_t max_row_length() const noexcept { return 32 * (64 + extra_columns_.size()); }

  const std::vector<std::string>& extra_columns() const noexcept { return extra_columns_; }

 private:
  std::FILE* stream_;
  std::vector<std::string> extra_columns_;
  std::vector<char> buffer_;  // one row, sized once
};

/// Appends the full-precision text of `value` to the buffer at `at` and returns the new end:
/// exactly printf's "%.17g" for 1e-4 ≤ |value| < 1e15, the shortest round-trip text otherwise,
/// "0" for ±0 (docs/conventions.md allows either form; both read back to the same double). The
/// buffer must have 32 bytes free from `at`.
char* append_number(char* at, double value) noexcept;

}  // namespace biped7
