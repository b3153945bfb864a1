#pragma once
/// \file simulate_csv.hpp
/// The CSV of a closed-loop simulation (`biped7-cli simulate`), streamed row by row: `t, step,
/// phase, support` (as in the gait CSV), the base `base_x, base_z, base_pitch` and their rates
/// `base_xd, base_zd, base_pitchd` (actual), for each URDF joint J (joint_names order) `q_J, qd_J`
/// (actual), `q_J_ref` (planned) and `tau_J` (applied), then `theta_K, theta_K_true` for each
/// base parameter K of the floating base (base_parameter_names: the estimate used at that
/// instant and the truth), then the extra columns `lyapunov` (J; empty for computed torque),
/// `work` (J, ∫ τᵀ q̇ dt), `impact_loss` and `friction_loss` (J, so far), and for each foot, left
/// then right, `contact_<side>` (none, flat, heel or toe: the plant's contact over the coming
/// period), `fn_<side>` and `ft_<side>` (N: the ground's force on the foot along its normal and
/// forward along it). Numbers in shortest round-trip form.

#include <array>
#include <cstdio>
#include <string>
#include <vector>

#include "biped7/control/controller.hpp"
#include "biped7/control/simulate.hpp"

namespace biped7 {

/// Names of the 22 base parameters, in the order of generated::floating_base::base_param.
inline constexpr std::array<const char*, controller_parameter_count> base_parameter_names = {
    "total_mass",
    "torso_first_moment_x", "torso_first_moment_z", "torso_inertia",
    "left_thigh_first_moment_x", "left_thigh_first_moment_z", "left_thigh_inertia",
    "left_shank_first_moment_x", "left_shank_first_moment_z", "left_shank_inertia",
    "left_foot_first_moment_x", "left_foot_first_moment_z", "left_foot_inertia",
    "right_thigh_first_moment_x", "right_thigh_first_moment_z", "right_thigh_inertia",
    "right_shank_first_moment_x", "right_shank_first_moment_z", "right_shank_inertia",
    "right_foot_first_moment_x", "right_foot_first_moment_z", "right_foot_inertia"};
static_assert(generated::floating_base::base_param::right_foot_inertia + 1 == controller_parameter_count);

/// The column names, in order.
std::vector<std::string> simulation_csv_columns();

/// The number of numeric columns of simulation_csv_columns(): all but phase, support and the two
/// contact_<side>.
std::size_t simulation_csv_number_count();

/// The numbers of `row` in the order of simulation_csv_columns(), the words left out, as
/// the CSV reads back: 0 for -0, NaN for the empty `lyapunov` cell of computed torque. For
/// callers that want the CSV's values without its text (the Python module); `out` holds
/// simulation_csv_number_count() values.
void simulation_csv_numbers(const SimulationRow& row, const BaseParameterVector<double>& theta_true,
                            double* out) noexcept;

/// Streams the simulation CSV: the header on construction, then one row per call.
class SimulationCsvWriter {
 public:
  /// \param theta_true the true base parameters (the `theta_K_true` columns)
  SimulationCsvWriter(std::FILE* stream, const BaseParameterVector<double>& theta_true);
  /// Writes one row.
  void write(const SimulationRow& row);

 private:
  std::FILE* stream_;
  BaseParameterVector<double> theta_true_;
  std::vector<char> buffer_;
};

}  // namespace biped7
