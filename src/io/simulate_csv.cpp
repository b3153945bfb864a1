/// \file simulate_csv.cpp
/// The simulation CSV (simulate_csv.hpp).
#include "biped7/io/simulate_csv.hpp"

#include <cmath>

#include "biped7/core/error.hpp"
#include "biped7/io/gait_csv.hpp"

namespace biped7 {

std::vector<std::string> simulation_csv_columns() {
  std::vector<std::string> c = {"t", "step", "phase", "support"};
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
  for (const char* e : {"lyapunov", "work", "impact_loss"}) c.push_back(e);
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
  number(row.time);
  at += std::snprintf(at, 64, "%d,%s,%s,", row.step, phase_name(row.phase), side_name(row.support));
  for (Eigen::Index j = 0; j < 6; ++j) {
    number(row.q(3 + j));
    number(row.qd(3 + j));
    number(row.ref.q(j));
    number(row.tau(j));
  }
  for (Eigen::Index k = 0; k < controller_parameter_count; ++k) {
    number(row.theta(k));
    number(theta_true_(k));
  }
  if (std::isnan(row.lyapunov))
    *at++ = ',';
  else
    number(row.lyapunov);
  number(row.work);
  number(row.impact_loss);
  at[-1] = '\n';
  std::fwrite(buffer_.data(), 1, static_cast<std::size_t>(at - buffer_.data()), stream_);
}

}  // namespace biped7
