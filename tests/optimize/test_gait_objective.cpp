// The gait objectives (gait_objective.hpp) against the same quantities computed here from the
// walk's CSV text: the peak and RMS knee torque, the trapezoidal ∫ Σ |τ q̇| dt, the minimum margin.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "biped7/io/gait_config.hpp"
#include "biped7/optimize/gait_objective.hpp"
#include "biped7/io/urdf_loader.hpp"
#include "biped7/io/walk_csv.hpp"

namespace biped7 {
namespace {

std::vector<std::map<std::string, double>> csv_rows(const WalkEvaluator<double>& walk) {
  char* data = nullptr;
  std::size_t size = 0;
  std::FILE* memory = open_memstream(&data, &size);
  write_walk_csv(walk, memory, false, 2);
  std::fclose(memory);
  std::stringstream in(std::string(data, size));
  std::free(data);
  std::string line, cell;
  std::getline(in, line);
  std::vector<std::string> names;
  for (std::stringstream h(line); std::getline(h, cell, ',');) names.push_back(cell);
  std::vector<std::map<std::string, double>> rows;
  while (std::getline(in, line)) {
    std::map<std::string, double> row;
    std::stringstream r(line);
    for (const std::string& name : names) {
      std::getline(r, cell, ',');
      row[name] = std::strtod(cell.c_str(), nullptr);
    }
    rows.push_back(row);
  }
  return rows;
}

TEST(GaitObjective, EqualsTheQuantitiesOfTheCsv) {
  const Model model = load_model(BIPED7_TEST_URDF);
  for (const char* name : {"level", "slope-up-10", "stairs-up"}) {
    const WalkEvaluator<double> walk = make_walk(model, load_gait_config(std::string(BIPED7_SOURCE_DIR) + "/scenarios/" + name + ".yaml"));
    const GaitObjectives o = evaluate_objectives(walk);
    const auto rows = csv_rows(walk);
    double peak = 0, squares = 0, energy = 0, margin = 1e300, last_power = 0, last_t = 0;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const auto& r = rows[i];
      const double kl = r.at("tau_left_knee"), kr = r.at("tau_right_knee");
      peak = std::max({peak, std::abs(kl), std::abs(kr)});
      squares += kl * kl + kr * kr;
      double power = 0;
      for (const char* j : joint_names) power += std::abs(r.at(std::string("tau_") + j) * r.at(std::string("qd_") + j));
      if (i > 0) energy += 0.5 * (power + last_power) * (r.at("t") - last_t);
      last_power = power;
      last_t = r.at("t");
      // The stability margin's window: single support, handover_time from both its ends (the
      // phase column is not numeric: the step's timing tells single support apart).
      const GaitParams& p = walk.params();
      const double begin = walk.plan().breakpoints().step_begin(static_cast<int>(r.at("step")));
      const double since = r.at("t") - begin - p.double_support_time;
      const double until = begin + p.cycle_time - r.at("t");
      if (r.at("step") < walk.plan().step_count() && since >= p.handover_time && until >= p.handover_time)
        margin = std::min(margin, r.at("zmp_margin"));
    }
    SCOPED_TRACE(name);
    EXPECT_NEAR(o.knee_peak, peak, 1e-9 * peak);
    EXPECT_NEAR(o.knee_rms, std::sqrt(squares / static_cast<double>(2 * rows.size())), 1e-9 * peak);
    EXPECT_NEAR(o.energy, energy, 1e-9 * energy);
    EXPECT_NEAR(o.min_margin, margin, 1e-12);
    EXPECT_GT(o.energy, 0.0);
    EXPECT_EQ(o.value(GaitObjective::knee_peak), o.knee_peak);
    EXPECT_EQ(o.value(GaitObjective::margin), -o.min_margin);  // minimized: the margin is maximized
  }
}

}  // namespace
}  // namespace biped7
