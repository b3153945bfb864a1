#pragma once
// Shared fixtures of the tests: the bundled Table 1 robot and the robot whose legs differ, the
// bundled scenarios, and one walk per terrain.
#include <string>
#include <utility>
#include <vector>

#include "biped7/io/gait_config.hpp"
#include "biped7/io/urdf_loader.hpp"
#include "biped7/model/gait_params.hpp"
#include "biped7/model/model.hpp"

namespace biped7::testing {

inline const Model& table1_model() {
  static const Model model = load_model(BIPED7_TEST_URDF);
  return model;
}

/// tests/data/biped7_asymmetric.urdf: the bundled robot with legs that differ.
inline const Model& asymmetric_model() {
  static const Model model = load_model(std::string(BIPED7_TEST_DATA) + "/biped7_asymmetric.urdf");
  return model;
}

/// The bundled scenario scenarios/<name>.yaml.
inline GaitParams scenario(const std::string& name) {
  return load_gait_config(std::string(BIPED7_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
}

inline TerrainSegment level(int steps) {
  TerrainSegment s;
  s.type = TerrainType::level;
  s.steps = steps;
  return s;
}
inline TerrainSegment slope(double deg, int steps) {
  TerrainSegment s;
  s.type = TerrainType::slope;
  s.angle_deg = deg;
  s.steps = steps;
  return s;
}
inline TerrainSegment stairs(double riser, int steps, double clearance = default_stair_clearance) {
  TerrainSegment s;
  s.type = TerrainType::stairs;
  s.riser = riser;
  s.clearance = clearance;
  s.steps = steps;
  return s;
}

/// Table 1's gait on `terrain`, with the chapter's hip motion (eqs. 9-10: the plan these
/// fixtures test; the balanced hip has its own tests).
inline GaitParams walk_on(std::vector<TerrainSegment> terrain,
                          Interpolation interpolation = Interpolation::spline) {
  GaitParams p;
  p.hip_motion = HipMotion::huang;
  p.terrain = std::move(terrain);
  p.interpolation = interpolation;
  return p;
}

/// One walk per terrain of the issue: level, slopes up and down, stairs up and down, and
/// combined paths through every kind of transition (level→slope, slope→stairs, stairs→level,
/// level→stairs, stairs→slope, slope→level, a crest), uphill and downhill. Table 1's legs
/// (0.6 m with the hip at 0.60-0.62 m) reach downhill slopes of about 7° at most, so the descents
/// use 6° (the walk refuses -10° with an InfeasibleError, tested in test_feasibility).
inline std::vector<std::pair<std::string, GaitParams>> terrain_walks(
    Interpolation interpolation = Interpolation::spline) {
  return {
      {"level", walk_on({level(4)}, interpolation)},
      {"slope_up_10deg", walk_on({slope(10, 4)}, interpolation)},
      {"slope_down_6deg", walk_on({slope(-6, 4)}, interpolation)},
      {"stairs_up", walk_on({stairs(0.1, 4)}, interpolation)},
      {"stairs_down", walk_on({stairs(-0.1, 4)}, interpolation)},
      {"combined_up", walk_on({level(2), slope(8, 3), stairs(0.1, 3), level(2)}, interpolation)},
      {"combined_down", walk_on({level(2), stairs(-0.1, 3), slope(-6, 3), level(2)}, interpolation)},
      {"crest", walk_on({slope(6, 2), slope(-6, 2), level(2)}, interpolation)},
  };
}

/// The walks the Vandermonde interpolation plans with Table 1 (its high-order polynomials dip a
/// micrometre into descending ground; the plan refuses those, see the report).
inline std::vector<std::pair<std::string, GaitParams>> vandermonde_walks() {
  return {
      {"level", walk_on({level(4)}, Interpolation::vandermonde)},
      {"slope_up_10deg", walk_on({slope(10, 4)}, Interpolation::vandermonde)},
      {"stairs_up", walk_on({stairs(0.1, 4)}, Interpolation::vandermonde)},
  };
}

/// terrain_walks() and vandermonde_walks() (named "vandermonde_<terrain>").
inline std::vector<std::pair<std::string, GaitParams>> all_walks() {
  auto walks = terrain_walks();
  for (auto& w : vandermonde_walks()) walks.push_back({"vandermonde_" + w.first, w.second});
  return walks;
}

}  // namespace biped7::testing
