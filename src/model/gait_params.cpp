// Range checks of the gait parameters: each names the key, the value and the valid range.
#include "biped7/model/gait_params.hpp"

#include <cmath>
#include <string>

#include "biped7/core/error.hpp"

namespace biped7 {
namespace {

constexpr double half_pi = 1.57079632679489661923;

class Checker {
 public:
  explicit Checker(const std::string& source) : prefix_(source.empty() ? "" : source + ": ") {}

  [[noreturn]] void fail(const std::string& key, double value, const std::string& unit,
                         const std::string& rule) const {
    const std::string text = format_value(value);
    throw Error(key, text, prefix_ + key + " = " + text + (unit.empty() ? "" : " " + unit) + " " + rule);
  }

  void finite(const std::string& key, double value, const std::string& unit) const {
    if (!std::isfinite(value)) fail(key, value, unit, "must be a finite number");
  }

  void positive(const std::string& key, double value, const std::string& unit) const {
    finite(key, value, unit);
    if (!(value > 0)) fail(key, value, unit, "must be positive");
  }

  void non_negative(const std::string& key, double value, const std::string& unit) const {
    finite(key, value, unit);
    if (!(value >= 0)) fail(key, value, unit, "must be zero or positive");
  }

  // lo < value < hi, both open.
  void open_interval(const std::string& key, double value, const std::string& unit, double lo,
                     double hi, const std::string& why = "") const {
    finite(key, value, unit);
    if (!(value > lo && value < hi))
      fail(key, value, unit,
           "must lie strictly between " + format_value(lo) + " and " + format_value(hi) +
               (unit.empty() ? "" : " " + unit) + (why.empty() ? "" : " (" + why + ")"));
  }

 private:
  std::string prefix_;
};

}  // namespace

void validate(const GaitParams& p, const std::string& source) {
  const Checker c(source);
  c.positive("step_length", p.step_length, "m");
  c.positive("cycle_time", p.cycle_time, "s");
  c.positive("double_support_time", p.double_support_time, "s");
  if (!(p.double_support_time < p.cycle_time))
    c.fail("double_support_time", p.double_support_time, "s",
           "must be less than cycle_time = " + format_value(p.cycle_time) + " s");
  // The ankle peaks during the swing, which runs from T_d to T_c within the step (eqs. 3–5).
  c.open_interval("ankle_peak_time", p.ankle_peak_time, "s", p.double_support_time, p.cycle_time,
                  "the swing runs from double_support_time to cycle_time");
  c.positive("ankle_peak_height", p.ankle_peak_height, "m");
  // The swing ankle travels 2 D_s, from k D_s to (k+2) D_s (eq. 3).
  c.open_interval("ankle_peak_distance", p.ankle_peak_distance, "m", 0, 2 * p.step_length,
                  "the swing ankle travels twice step_length");
  c.non_negative("x_ed", p.x_ed, "m");
  c.non_negative("x_sd", p.x_sd, "m");
  // The hip must move forward during double support: k D_s + x_ed < (k+1) D_s − x_sd (eq. 9).
  if (!(p.x_ed + p.x_sd < p.step_length))
    c.fail("x_sd", p.x_sd, "m",
           "with x_ed = " + format_value(p.x_ed) + " m must keep x_ed + x_sd below step_length = " +
               format_value(p.step_length) + " m, or the hip moves backwards in double support");
  c.positive("hip_height_min", p.hip_height_min, "m");
  c.positive("hip_height_max", p.hip_height_max, "m");
  if (!(p.hip_height_min <= p.hip_height_max))
    c.fail("hip_height_min", p.hip_height_min, "m",
           "must not exceed hip_height_max = " + format_value(p.hip_height_max) + " m");
  c.finite("lift_off_angle", p.lift_off_angle, "rad");
  if (!(p.lift_off_angle >= 0 && p.lift_off_angle < half_pi))
    c.fail("lift_off_angle", p.lift_off_angle, "rad", "must lie in [0, pi/2)");
  c.finite("strike_angle", p.strike_angle, "rad");
  if (!(p.strike_angle >= 0 && p.strike_angle < half_pi))
    c.fail("strike_angle", p.strike_angle, "rad", "must lie in [0, pi/2)");
  c.open_interval("torso_pitch", p.torso_pitch, "rad", -half_pi, half_pi);
  c.positive("sample_period", p.sample_period, "s");
  if (!(p.sample_period <= p.double_support_time))
    c.fail("sample_period", p.sample_period, "s",
           "must not exceed double_support_time = " + format_value(p.double_support_time) +
               " s, or double support is never sampled");
  // Bounded so that every force stays far from overflow (the Sun's surface has 274 m/s²).
  c.open_interval("gravity", p.gravity, "m/s^2", 0, 1000);
  // Checked whatever the modes: a region given is meant, and a bad one is no less wrong where
  // neither the fixed ZMP nor the balanced hip reads it.
  if (!p.zmp_region.automatic) {
    c.finite("zmp_region.min", p.zmp_region.min, "m");
    c.finite("zmp_region.max", p.zmp_region.max, "m");
    if (!(p.zmp_region.min < p.zmp_region.max))
      c.fail("zmp_region.min", p.zmp_region.min, "m",
             "must be less than zmp_region.max = " + format_value(p.zmp_region.max) + " m");
  }
  c.finite("handover_time", p.handover_time, "s");
  const double single_support = p.cycle_time - p.double_support_time;
  if (!(p.handover_time >= 0 && p.handover_time < 0.5 * single_support))
    c.fail("handover_time", p.handover_time, "s",
           "must lie in [0, " + format_value(0.5 * single_support) +
               ") s, less than half the single support (cycle_time - double_support_time)");
  c.non_negative("zmp_tolerance", p.zmp_tolerance, "m");
  if (p.terrain.empty())
    throw Error("terrain", "[]",
                (source.empty() ? "" : source + ": ") +
                    "terrain = [] must list at least one segment, e.g. [{type: level, steps: 4}]");
  for (std::size_t i = 0; i < p.terrain.size(); ++i) {
    const TerrainSegment& s = p.terrain[i];
    const std::string key = "terrain[" + std::to_string(i) + "]";
    if (s.steps < 1)
      c.fail(key + ".steps", s.steps, "", "must be a whole number of at least 1");
    if (s.type == TerrainType::slope)
      c.open_interval(key + ".angle_deg", s.angle_deg, "deg", -45, 45);
    if (s.type == TerrainType::stairs) {
      c.finite(key + ".riser", s.riser, "m");
      c.positive(key + ".clearance", s.clearance, "m");
    }
  }
  // The walk's size, before anything is planned: N steps last (N + 1) T_c (the designed first
  // double support and the last step's closing one included), sampled every sample_period.
  if (!(p.max_samples >= 1) || !std::isfinite(p.max_samples))
    c.fail("max_samples", p.max_samples, "", "must be a finite number of at least 1");
  double steps = 0;
  for (const TerrainSegment& s : p.terrain) steps += s.steps;
  const double duration = (steps + 1) * p.cycle_time;
  const double samples = std::floor(duration / p.sample_period) + 1;
  if (samples > p.max_samples)
    throw Error("max_samples", format_value(p.max_samples),
                (source.empty() ? "" : source + ": ") + "the walk would have " + format_value(samples) +
                    " samples (" + format_value(steps) + " steps, " + format_value(std::round(duration * 1e9) / 1e9) +
                    " s every sample_period = " + format_value(p.sample_period) + " s; about " +
                    format_value(std::round(samples * 800e-9 * 10) / 10) +
                    " GB of gait CSV), more than max_samples = " + format_value(p.max_samples) +
                    ": walk fewer steps, sample less often or raise max_samples");
}

const char* to_string(Interpolation value) noexcept {
  return value == Interpolation::spline ? "spline" : "vandermonde";
}

const char* to_string(ZmpMode value) noexcept {
  return value == ZmpMode::moving ? "moving" : "fixed";
}

const char* to_string(HipMotion value) noexcept {
  return value == HipMotion::balanced ? "balanced" : "huang";
}

const char* to_string(TerrainType value) noexcept {
  switch (value) {
    case TerrainType::level: return "level";
    case TerrainType::slope: return "slope";
    case TerrainType::stairs: return "stairs";
  }
  return "level";
}

}  // namespace biped7
