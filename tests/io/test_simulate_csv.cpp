// The closed-loop simulation's CSV (simulate_csv.hpp): the columns typed out here from the file
// comment, the base parameters' names against the generated layout name by name, the header the
// writer puts first, and rows whose field count is the header's and whose numbers read back to
// the same doubles, each in the column its name says (the joints' coordinates, not the base's;
// the true θ beside the estimate); the Lyapunov column is empty when the controller has none.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "biped7/io/simulate_csv.hpp"
#include "support/csv_fields.hpp"

namespace biped7 {
namespace {

namespace bp = generated::floating_base::base_param;
using testing::split_csv_line;

// The base parameters in the order of the generated layout, typed out with their names.
const std::vector<std::pair<int, std::string>>& typed_base_parameters() {
  static const std::vector<std::pair<int, std::string>> names = {
      {bp::total_mass, "total_mass"},
      {bp::torso_first_moment_x, "torso_first_moment_x"},
      {bp::torso_first_moment_z, "torso_first_moment_z"},
      {bp::torso_inertia, "torso_inertia"},
      {bp::left_thigh_first_moment_x, "left_thigh_first_moment_x"},
      {bp::left_thigh_first_moment_z, "left_thigh_first_moment_z"},
      {bp::left_thigh_inertia, "left_thigh_inertia"},
      {bp::left_shank_first_moment_x, "left_shank_first_moment_x"},
      {bp::left_shank_first_moment_z, "left_shank_first_moment_z"},
      {bp::left_shank_inertia, "left_shank_inertia"},
      {bp::left_foot_first_moment_x, "left_foot_first_moment_x"},
      {bp::left_foot_first_moment_z, "left_foot_first_moment_z"},
      {bp::left_foot_inertia, "left_foot_inertia"},
      {bp::right_thigh_first_moment_x, "right_thigh_first_moment_x"},
      {bp::right_thigh_first_moment_z, "right_thigh_first_moment_z"},
      {bp::right_thigh_inertia, "right_thigh_inertia"},
      {bp::right_shank_first_moment_x, "right_shank_first_moment_x"},
      {bp::right_shank_first_moment_z, "right_shank_first_moment_z"},
      {bp::right_shank_inertia, "right_shank_inertia"},
      {bp::right_foot_first_moment_x, "right_foot_first_moment_x"},
      {bp::right_foot_first_moment_z, "right_foot_first_moment_z"},
      {bp::right_foot_inertia, "right_foot_inertia"},
  };
  return names;
}

const char* const typed_joints[] = {"left_hip", "left_knee", "left_ankle", "right_hip", "right_knee", "right_ankle"};

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// What the writer puts on a stream for these rows.
std::string written(const BaseParameterVector<double>& theta_true, const std::vector<SimulationRow>& rows) {
  char* data = nullptr;
  std::size_t size = 0;
  std::FILE* memory = open_memstream(&data, &size);
  {
    SimulationCsvWriter writer(memory, theta_true);
    for (const SimulationRow& row : rows) writer.write(row);
  }
  std::fclose(memory);
  std::string text(data, size);
  std::free(data);
  return text;
}

// A row with every number distinct and written with all its digits (a few at the ends of the
// double range), the base coordinates different from every joint's.
SimulationRow random_row(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  const auto v = [&] { return u(rng) / 7.0; };
  SimulationRow row;
  row.time = v();
  row.step = 7;
  row.phase = Phase::single_support;
  row.support = Side::left;
  for (Eigen::Index i = 0; i < 9; ++i) {
    row.q(i) = v();
    row.qd(i) = v();
  }
  for (Eigen::Index j = 0; j < 6; ++j) {
    row.ref.q(j) = v();
    row.ref.qd(j) = v();
    row.ref.qdd(j) = v();
    row.tau(j) = v();
  }
  for (Eigen::Index k = 0; k < controller_parameter_count; ++k) row.theta(k) = v();
  row.lyapunov = v();
  row.work = v();
  row.impact_loss = v();
  row.friction_loss = v();
  row.contacts = {FootContact::toe, FootContact::flat};
  row.normal_force = {v(), v()};
  row.tangential_force = {v(), v()};
  row.q(4) = std::numeric_limits<double>::denorm_min();
  row.tau(2) = -std::numeric_limits<double>::max();
  row.theta(5) = 1e-300;
  return row;
}

TEST(SimulateCsv, BaseParameterNamesFollowTheGeneratedLayout) {
  const auto& typed = typed_base_parameters();
  ASSERT_EQ(typed.size(), base_parameter_names.size());
  for (std::size_t i = 0; i < typed.size(); ++i) {
    EXPECT_EQ(typed[i].first, static_cast<int>(i)) << typed[i].second;  // the table is in layout order
    EXPECT_EQ(base_parameter_names[static_cast<std::size_t>(typed[i].first)], typed[i].second);
  }
}

// t, step, phase, support; the base and its rates; q_J, qd_J, q_J_ref, tau_J per joint; theta_K, theta_K_true per base
// parameter; lyapunov, work, impact_loss, friction_loss; contact, fn, ft per foot.
TEST(SimulateCsv, ColumnsAreTheDocumentedList) {
  std::vector<std::string> expected = {"t",      "step",       "phase",   "support", "base_x",
                                       "base_z", "base_pitch", "base_xd", "base_zd", "base_pitchd"};
  for (const char* j : typed_joints)
    for (const std::string& c : {"q_" + std::string(j), "qd_" + std::string(j), "q_" + std::string(j) + "_ref",
                                 "tau_" + std::string(j)})
      expected.push_back(c);
  for (const auto& [index, name] : typed_base_parameters()) {
    expected.push_back("theta_" + name);
    expected.push_back("theta_" + name + "_true");
  }
  for (const char* c : {"lyapunov", "work", "impact_loss", "friction_loss", "contact_left", "fn_left", "ft_left",
                        "contact_right", "fn_right", "ft_right"})
    expected.push_back(c);
  EXPECT_EQ(simulation_csv_columns(), expected);
  EXPECT_EQ(expected.size(), 4u + 6 + 6 * 4 + 22 * 2 + 10);
}

TEST(SimulateCsv, HeaderComesFirstAndEveryRowHasItsFieldCount) {
  const std::vector<std::string> columns = simulation_csv_columns();
  std::string header;
  for (const std::string& c : columns) header += (header.empty() ? "" : ",") + c;
  EXPECT_EQ(written(BaseParameterVector<double>::Zero(), {}), header + "\n");
  std::mt19937 rng(51);
  std::vector<SimulationRow> rows;
  for (int k = 0; k < 5; ++k) rows.push_back(random_row(rng));
  rows[3].lyapunov = std::nan("");
  const std::string text = written(BaseParameterVector<double>::Constant(2.5), rows);
  ASSERT_EQ(text.back(), '\n');
  const std::vector<std::string> lines = lines_of(text);
  ASSERT_EQ(lines.size(), 1 + rows.size());
  EXPECT_EQ(lines[0], header);
  for (std::size_t i = 1; i < lines.size(); ++i) EXPECT_EQ(split_csv_line(lines[i]).size(), columns.size()) << "row " << i;
}

// Each field read back by the name of its column: exactly the double that was written.
TEST(SimulateCsv, NumbersReadBackExactlyInTheirNamedColumns) {
  std::mt19937 rng(52);
  BaseParameterVector<double> theta_true;
  for (Eigen::Index k = 0; k < controller_parameter_count; ++k) theta_true(k) = std::ldexp(1.0 + 0.01 * static_cast<double>(k), static_cast<int>(k) - 11) / 3.0;
  const SimulationRow row = random_row(rng);
  const std::vector<std::string> lines = lines_of(written(theta_true, {row}));
  ASSERT_EQ(lines.size(), 2u);
  const std::vector<std::string> head = split_csv_line(lines[0]), f = split_csv_line(lines[1]);
  ASSERT_EQ(f.size(), head.size());
  const auto field = [&](const std::string& name) -> std::string {
    for (std::size_t i = 0; i < head.size(); ++i)
      if (head[i] == name) return f[i];
    ADD_FAILURE() << "no column " << name;
    return "";
  };
  const auto number = [&](const std::string& name) {
    const std::string text = field(name);
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    EXPECT_TRUE(!text.empty() && *end == '\0') << name << " = '" << text << "'";
    return value;
  };
  EXPECT_EQ(number("t"), row.time);
  EXPECT_EQ(field("step"), "7");
  EXPECT_EQ(field("phase"), "single");
  EXPECT_EQ(field("support"), "left");
  const char* base[3] = {"base_x", "base_z", "base_pitch"};
  for (Eigen::Index i = 0; i < 3; ++i) {
    EXPECT_EQ(number(base[i]), row.q(i)) << base[i];
    EXPECT_EQ(number(std::string(base[i]) + "d"), row.qd(i)) << base[i];
  }
  for (Eigen::Index j = 0; j < 6; ++j) {
    const std::string name = typed_joints[j];
    EXPECT_EQ(number("q_" + name), row.q(3 + j)) << name;
    EXPECT_EQ(number("qd_" + name), row.qd(3 + j)) << name;
    EXPECT_EQ(number("q_" + name + "_ref"), row.ref.q(j)) << name;
    EXPECT_EQ(number("tau_" + name), row.tau(j)) << name;
  }
  for (const auto& [k, name] : typed_base_parameters()) {
    EXPECT_EQ(number("theta_" + name), row.theta(k)) << name;
    EXPECT_EQ(number("theta_" + name + "_true"), theta_true(k)) << name;
  }
  EXPECT_EQ(number("lyapunov"), row.lyapunov);
  EXPECT_EQ(number("work"), row.work);
  EXPECT_EQ(number("impact_loss"), row.impact_loss);
  EXPECT_EQ(number("friction_loss"), row.friction_loss);
  EXPECT_EQ(number("fn_left"), row.normal_force[0]);
  EXPECT_EQ(number("ft_right"), row.tangential_force[1]);
}

// Computed torque has no Lyapunov function (NaN in the row): an empty field, the columns after it
// still in place; and a double-support row names its phase and its front foot.
TEST(SimulateCsv, LyapunovIsEmptyWithoutOne) {
  std::mt19937 rng(53);
  SimulationRow row = random_row(rng);
  row.lyapunov = std::nan("");
  row.phase = Phase::double_support;
  row.support = Side::right;
  row.step = 0;
  const std::vector<std::string> lines = lines_of(written(BaseParameterVector<double>::Zero(), {row}));
  ASSERT_EQ(lines.size(), 2u);
  const std::vector<std::string> f = split_csv_line(lines[1]);
  const std::size_t n = simulation_csv_columns().size();
  ASSERT_EQ(f.size(), n);
  EXPECT_EQ(f[1], "0");
  EXPECT_EQ(f[2], "double");
  EXPECT_EQ(f[3], "right");
  EXPECT_EQ(f[n - 10], "");
  EXPECT_EQ(std::strtod(f[n - 9].c_str(), nullptr), row.work);
  EXPECT_EQ(std::strtod(f[n - 8].c_str(), nullptr), row.impact_loss);
  EXPECT_EQ(std::strtod(f[n - 7].c_str(), nullptr), row.friction_loss);
  EXPECT_EQ(f[n - 6], "toe");
  EXPECT_EQ(std::strtod(f[n - 5].c_str(), nullptr), row.normal_force[0]);
  EXPECT_EQ(std::strtod(f[n - 4].c_str(), nullptr), row.tangential_force[0]);
  EXPECT_EQ(f[n - 3], "flat");
  EXPECT_EQ(std::strtod(f[n - 2].c_str(), nullptr), row.normal_force[1]);
  EXPECT_EQ(std::strtod(f[n - 1].c_str(), nullptr), row.tangential_force[1]);
}

// The numbers without the text (what the Python module hands out) are the text read back, bit
// for bit: -0 as 0, the empty Lyapunov cell as NaN, the step as a number.
TEST(SimulateCsv, NumbersWithoutTheTextAreTheTextReadBack) {
  std::mt19937 rng(61);
  for (const bool adaptive : {true, false}) {
    SimulationRow row = random_row(rng);
    if (!adaptive) row.lyapunov = std::nan("");
    row.qd(5) = -0.0;
    BaseParameterVector<double> theta_true;
    for (Eigen::Index k = 0; k < controller_parameter_count; ++k) theta_true(k) = 0.5 + static_cast<double>(k);
    const std::vector<std::string> lines = lines_of(written(theta_true, {row}));
    ASSERT_EQ(lines.size(), 2u);
    const std::vector<std::string> f = split_csv_line(lines[1]);
    std::vector<double> numbers(simulation_csv_number_count());
    simulation_csv_numbers(row, theta_true, numbers.data());
    testing::expect_fields_read_back_to(f, numbers, simulation_csv_columns());
  }
}

}  // namespace
}  // namespace biped7
