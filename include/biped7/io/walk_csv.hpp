#pragma once
/// \file walk_csv.hpp
/// A walk sample as a row of the gait CSV (gait_csv.hpp), and the `--detail` columns: each
/// link's centre-of-mass velocity and acceleration, angular velocity and acceleration, and
/// inertial force −m a (the quantities of the chapter's figures c–g).

#include <cstdio>
#include <string>
#include <vector>

#include "biped7/io/gait_csv.hpp"
#include "biped7/walk/walk.hpp"

namespace biped7 {

/// The required columns of one sample.
inline GaitCsvRow to_csv_row(const WalkSample<double>& s) {
  GaitCsvRow row;
  row.t = s.plan.time;
  row.step = s.plan.step;
  row.phase = s.plan.phase;
  row.support = s.plan.support;
  for (Eigen::Index i = 0; i < 3; ++i) {
    row.base[static_cast<std::size_t>(i)] = s.q(i);
    row.base_d[static_cast<std::size_t>(i)] = s.qd(i);
    row.base_dd[static_cast<std::size_t>(i)] = s.qdd(i);
  }
  for (std::size_t j = 0; j < joint_count; ++j) {
    const auto e = static_cast<Eigen::Index>(j);
    row.q[j] = s.joints.q(e);
    row.qd[j] = s.joints.qd(e);
    row.qdd[j] = s.joints.qdd(e);
    row.tau[j] = s.tau(e);
  }
  row.zmp_x = s.zmp.point.x();
  row.zmp_z = s.zmp.point.y();
  row.zmp_margin = s.margin;
  for (std::size_t f = 0; f < 2; ++f) {
    row.in_contact[f] = s.feet[f].in_contact;
    row.grf_x[f] = s.feet[f].force.x();
    row.grf_z[f] = s.feet[f].force.y();
    row.cop_x[f] = s.feet[f].cop.x();
    row.cop_z[f] = s.feet[f].cop.y();
  }
  return row;
}

/// Number of `--detail` columns per link.
inline constexpr std::size_t detail_columns_per_link = 8;

/// The `--detail` column names: for each link L (link_names order) L_com_vx, L_com_vz [m/s],
/// L_com_ax, L_com_az [m/s²], L_omega [rad/s], L_alpha [rad/s²], L_inertial_fx, L_inertial_fz [N].
inline std::vector<std::string> detail_columns() {
  std::vector<std::string> names;
  for (const char* link : link_names)
    for (const char* q : {"com_vx", "com_vz", "com_ax", "com_az", "omega", "alpha", "inertial_fx", "inertial_fz"})
      names.push_back(std::string(link) + "_" + q);
  return names;
}

/// The `--detail` values of one sample, into `out` (link_count · detail_columns_per_link).
inline void detail_values(const Model& model, const WalkSample<double>& s, double* out) noexcept {
  for (std::size_t i = 0; i < link_count; ++i) {
    const LinkState<double>& l = s.kinematics.links[i];
    const double m = link_inertia(model, static_cast<LinkId>(i)).mass;
    double* o = out + i * detail_columns_per_link;
    o[0] = l.com_velocity.x();
    o[1] = l.com_velocity.y();
    o[2] = l.com_acceleration.x();
    o[3] = l.com_acceleration.y();
    o[4] = l.omega;
    o[5] = l.alpha;
    o[6] = -m * l.com_acceleration.x();
    o[7] = -m * l.com_acceleration.y();
  }
}

/// Evaluates the whole walk and streams its gait CSV (with the `--detail` columns when `detail`)
/// to `stream`; returns the summary, exactly as run_walk would. Samples are evaluated and
/// formatted in blocks on `threads` threads and written in time order, so memory stays flat
/// (a few blocks) however long the walk. Throws InfeasibleError like run_walk; the stream may
/// then hold a partial CSV, which AtomicFile discards.
WalkSummary write_walk_csv(const WalkEvaluator<double>& walk, std::FILE* stream, bool detail, unsigned threads = 2);

}  // namespace biped7
