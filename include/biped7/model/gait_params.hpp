#pragma once
/// \file gait_params.hpp
/// The gait and terrain parameters of the chapter (Table 1 defaults), as read from the gait YAML
/// (see gait_config.hpp). Keys spell out the paper's symbols in snake case (docs/conventions.md).

#include <string>
#include <vector>

namespace biped7 {

/// How the breakpoints are interpolated (chapter §2.4).
enum class Interpolation { spline, vandermonde };

/// The chapter's two ZMP modes (§3): the ZMP moves with the gait, or the torso pitch is found
/// automatically so that the ZMP stays in a target region.
enum class ZmpMode { moving, fixed };

/// The hip's horizontal motion: Huang's eqs. (9)-(10) through x_ed and x_sd, or those plus the
/// offset that keeps the whole-body ZMP inside the target region (walk/hip_balance.hpp).
enum class HipMotion { balanced, huang };

/// Kinds of surface a terrain segment can be.
enum class TerrainType { level, slope, stairs };

/// One stretch of ground walked in order (docs/conventions.md, `terrain`).
struct TerrainSegment {
  TerrainType type = TerrainType::level;
  int steps = 4;          ///< number of steps on this segment
  double angle_deg = 0;   ///< slope λ in [deg] as the YAML gives it, positive uphill (slope only)
  double riser = 0;       ///< stair height h_s in [m], negative descends (stairs only)
  double clearance = 0;   ///< swing-foot height H_st above the stair level in [m] (stairs only)

  /// The slope λ in [rad] (0 unless a slope). Kept in degrees above so that a configuration
  /// written back to YAML reads back to the very same numbers.
  double angle() const noexcept {
    return type == TerrainType::slope ? angle_deg * 3.14159265358979323846 / 180.0 : 0.0;
  }
};

/// Table 1 stairs: riser h_s = 0.1 m, clearance H_s = 0.15 m.
inline constexpr double default_stair_riser = 0.1;
inline constexpr double default_stair_clearance = 0.15;

/// The fixed-ZMP target region (zmp_mode: fixed; torso_balance.hpp says how each phase uses it):
/// `automatic` is the central 80 % of the stance sole in single support and the support polygon
/// in double support; otherwise [min, max] is an interval along the stance sole, measured from
/// the stance ankle's sole point forward, in [m].
struct ZmpRegion {
  bool automatic = true;
  double min = 0;
  double max = 0;
};

/// Every gait parameter, with the chapter's Table 1 defaults.
struct GaitParams {
  double step_length = 0.5;           ///< D_s in [m]
  double cycle_time = 0.9;            ///< T_c in [s]: one step, single plus double support
  double double_support_time = 0.18;  ///< T_d in [s]
  double ankle_peak_time = 0.4;       ///< T_m in [s], from the start of the step
  double ankle_peak_height = 0.16;    ///< H_ao in [m]
  double ankle_peak_distance = 0.4;   ///< L_ao in [m], from the swing ankle's start point
  double x_ed = 0.23;                 ///< hip ahead of the stance ankle at the start of double support in [m]
  double x_sd = 0.23;                 ///< hip behind the front ankle at the end of double support in [m]
  double hip_height_min = 0.60;       ///< H_min in [m]
  double hip_height_max = 0.62;       ///< H_max in [m]
  /// q_b in [rad], the rear foot's rotation about its toe at lift-off. Not in Table 1: 0.2 rad
  /// (11.5°), the modest toe-off of a human walk, keeps the toe-off pose inside the leg's reach.
  double lift_off_angle = 0.2;
  /// q_f in [rad], the front foot's rotation about its heel at strike. Not in Table 1: 0.2 rad,
  /// like q_b, for a heel strike of the same size.
  double strike_angle = 0.2;
  /// q_torso in [rad], positive leans forward: the torso's constant pitch with the moving ZMP;
  /// with the fixed ZMP the auto detector's starting point and faint preference.
  double torso_pitch = 0;
  Interpolation interpolation = Interpolation::spline;
  ZmpMode zmp_mode = ZmpMode::moving;
  ZmpRegion zmp_region{};             ///< the target region of the fixed ZMP and the balanced hip
  HipMotion hip_motion = HipMotion::balanced;
  /// The first and last stretch of each single support left out of the stability margin, in
  /// [s]; the target region widens to the stance heel and toe over them (walk/zmp_region.hpp).
  double handover_time = 0.1;
  /// How far outside the support polygon the ZMP may be, in [m], and the walk still count as
  /// balanced (the ZMP's travel between samples).
  double zmp_tolerance = 0.002;
  double sample_period = 0.001;       ///< output sampling period in [s]
  /// The most samples a walk may have (its duration over sample_period, plus one): a walk
  /// larger than this is refused before any work, not found out by a full memory or disk. The
  /// default, 1000 s at 1 ms, is about 0.8 GB of gait CSV.
  double max_samples = 1e6;
  double gravity = 9.81;              ///< g in [m/s²]
  std::vector<TerrainSegment> terrain{TerrainSegment{}};  ///< one level segment of 4 steps
};

/// Checks every parameter against its valid range and the relations between them (T_d < T_c,
/// T_d < T_m < T_c, H_min ≤ H_max, ...). Throws biped7::Error naming the key, the value and
/// the valid range, e.g. "double_support_time = 1 s must be less than cycle_time = 0.9 s".
/// \param source the file the parameters came from, prefixed to messages when not empty
void validate(const GaitParams& params, const std::string& source = "");

const char* to_string(Interpolation value) noexcept;
const char* to_string(ZmpMode value) noexcept;
const char* to_string(HipMotion value) noexcept;
const char* to_string(TerrainType value) noexcept;

}  // namespace biped7
