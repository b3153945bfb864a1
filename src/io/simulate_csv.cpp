/// \file simulate_csv.cpp
/// The simulation CSV (simulate_csv.hpp).
#include "biped7/io/simulate_csv.hpp"

#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>

#include "biped7/core/error.hpp"
#include "biped7/io/gait_csv.hpp"

namespace biped7 {
namespace {

// The cells of one row in column order, each handed to the visitor of its kind: a number, an
// integer (the step), a word (phase, support) or an empty cell (the Lyapunov function of
// computed torque). The writer and simulation_csv_numbers share it, so that the text and the
// numbers cannot come to disagree on the order.
template <class Number, class Integer, class Word, class Empty>
void visit_cells(const SimulationRow& row, const BaseParameterVector<double>& theta_true, Number&& number,
                 Integer&& integer, Word&& word, Empty&& empty) {
  number(row.time);
  integer(row.step);
  word(phase_name(row.phase));
  word(side_name(row.support));
  for (Eigen::Index i = 0; i < 3; ++i) number(row.q(i));
  for (Eigen::Index i = 0; i < 3; ++i) number(row.qd(i));
  for (Eigen::Index j = 0; j < 6; ++j) {
    number(row.q(3 + j));
    number(row.qd(3 + j));
    number(row.ref.q(j));
    number(row.tau(j));
  }
  for (Eigen::Index k = 0; k < controller_parameter_count; ++k) {
    number(row.theta(k));
    number(theta_true(k));
  }
  std::isnan(row.lyapunov) ? empty() : number(row.lyapunov);
  number(row.work);
  number(row.impact_loss);
  number(row.friction_loss);
  for (std::size_t s = 0; s < 2; ++s) {
    word(contact_name(s == 0 ? row.contacts.left : row.contacts.right));
    number(row.normal_force[s]);
    number(row.tangential_force[s]);
  }
}

}  // namespace

std::vector<std::string> simulation_csv_columns() {
  std::vector<std::string> c = {"t",      "step",   "phase",      "support", "base_x",
                                "base_z", "base_pitch", "base_xd", "base_zd",  "base_pitchd"};
  for (const char* j : joint_names) {
    c.push_back(std::string("q_") + j);
    c.push_back(std::string("qd_") + j);
    c.push_back(std::string("q_") + j + "_ref");
    c.push_back(std::string("tau_") + j);
  }
  for (const char* k : base_parameter_names) {
    c.push_back(std::string("theta_") + k);
    c.push_back(std::string("theta_") + k + "_true");
  }
  for (const char* e : {"lyapunov", "work", "impact_loss", "friction_loss"}) c.push_back(e);
  for (const char* side : {"left", "right"})
    for (const char* e : {"contact_", "fn_", "ft_"}) c.push_back(std::string(e) + side);
  return c;
}

SimulationCsvWriter::SimulationCsvWriter(std::FILE* stream, const BaseParameterVector<double>& theta_true)
    : stream_(stream), theta_true_(theta_true), buffer_(32 * 128) {
  std::string header;
  for (const std::string& c : simulation_csv_columns()) header += (header.empty() ? "" : ",") + c;
  header += "\n";
  if (std::fputs(header.c_str(), stream_) < 0) throw Error("--output", "", "cannot write the CSV header");
}

void SimulationCsvWriter::write(const SimulationRow& row) {
  char* at = buffer_.data();
  const auto number = [&](double v) {
    at = append_number(at, v);
    *at++ = ',';
  };
  visit_cells(
      row, theta_true_, number,
      [&at](int i) {
        at = std::to_chars(at, at + 16, i).ptr;
        *at++ = ',';
      },
      [&at](const char* word) {
        const std::size_t n = std::strlen(word);
        std::memcpy(at, word, n);
        at += n;
        *at++ = ',';
      },
      [&at] { *at++ = ','; });
  at[-1] = '\n';  // the last separator ends the row
  std::fwrite(buffer_.data(), 1, static_cast<std::size_t>(at - buffer_.data()), stream_);
}

std::size_t simulation_csv_number_count() { return simulation_csv_columns().size() - 4; }

void simulation_csv_numbers(const SimulationRow& row, const BaseParameterVector<double>& theta_true,
                            double* out) noexcept {
  // + 0.0 turns -0 into 0, as the text does.
  visit_cells(
      row, theta_true, [&out](double v) { *out++ = v + 0.0; }, [&out](int i) { *out++ = i; }, [](const char*) {},
      [&out] { *out++ = std::numeric_limits<double>::quiet_NaN(); });
}

}  // namespace biped7
