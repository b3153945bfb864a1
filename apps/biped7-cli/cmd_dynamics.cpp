// biped7-cli dynamics: H(q), C(q, q̇) q̇ and G(q) of the floating-base model at one state and,
// given q̈, the generalized forces H q̈ + C q̇ + G and (with --stance) the single-support joint
// torques and ground wrench; handy for checking against other tools (Pinocchio, MuJoCo).
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "biped7/io/atomic_file.hpp"
#include "biped7/dynamics/dynamics.hpp"
#include "biped7/core/error.hpp"
#include "cli_common.hpp"

namespace biped7::cli {
namespace {

struct DynamicsOptions {
  CommonOptions common;
  std::vector<double> q, qd, qdd;
  std::string stance;  ///< "", "left" or "right"
};

std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

template <class Derived>
std::string row(const Eigen::MatrixBase<Derived>& v) {
  std::string out;
  for (Eigen::Index i = 0; i < v.size(); ++i) out += (i ? " " : "") + number(v(i));
  return out;
}

// The nine values of --q, --qd or --qdd (`name`), each finite.
Vector9<double> to_vector9(const std::vector<double>& v, const std::string& name) {
  Vector9<double> r;
  for (Eigen::Index i = 0; i < 9; ++i) {
    const double x = v[static_cast<std::size_t>(i)];
    if (!std::isfinite(x))
      throw Error(name, format_value(x),
                  name + " = " + format_value(x) + " (value " + std::to_string(i + 1) +
                      " of 9) must be a finite number");
    r(i) = x;
  }
  return r;
}

std::string dynamics_report(const DynamicsOptions& o) {
  const Model model = load_robot(o.common);
  const GaitParams gait = load_gait(o.common);
  const auto par = FloatingBaseParameters<double>::from_model(model, gait.gravity);
  const Vector9<double> q = to_vector9(o.q, "--q"), qd = to_vector9(o.qd, "--qd");
  DynamicsTerms<double> t;
  dynamics_terms(par, q, qd, t);
  std::string out =
      "# floating-base model, q = [base_x, base_z, base_pitch, left_hip, left_knee, left_ankle, "
      "right_hip, right_knee, right_ankle] (SI units, URDF joint convention)\n";
  out += "H\n";
  for (Eigen::Index i = 0; i < 9; ++i) out += row(t.H.row(i)) + "\n";
  out += "Cqd\n" + row(t.cqd) + "\n";
  out += "G\n" + row(t.G) + "\n";
  if (!o.qdd.empty()) {
    const Vector9<double> qdd = to_vector9(o.qdd, "--qdd");
    const Vector9<double> tau = t.H * qdd + t.cqd + t.G;
    out += "# generalized forces H qdd + C qd + G (no contact)\ntau\n" + row(tau) + "\n";
    if (!o.stance.empty()) {
      const Side side = o.stance == "left" ? Side::left : Side::right;
      Vector6<double> joints;
      Eigen::Matrix<double, 3, 1> wrench;
      inverse_dynamics_single_support(par, side, q, qd, qdd, joints, wrench);
      out += "# single support on the " + o.stance +
             " foot held flat: joint torques (joint_names order) [N m]\ntau_joints\n" +
             row(joints) + "\n";
      out += "# ground wrench on the stance foot: f_x, f_z at its sole point [N], moment n_y [N m]\n"
             "wrench\n" + row(wrench) + "\n";
    }
  }
  return out;
}

}  // namespace

void register_dynamics_command(CLI::App& app) {
  auto o = std::make_shared<DynamicsOptions>();
  CLI::App* command = app.add_subcommand(
      "dynamics",
      "Print H(q), C(q, qd) qd and G(q) of the 9-coordinate floating-base model and, with "
      "--qdd, the generalized forces and (with --stance) the single-support joint torques and "
      "ground wrench");
  add_common_options(*command, o->common, true);
  command->add_option("--q", o->q, "9 positions: base_x base_z [m], base_pitch and the six joints in joint_names order [rad]")
      ->expected(9)->required();
  command->add_option("--qd", o->qd, "9 velocities [m/s, rad/s]")->expected(9)->required();
  command->add_option("--qdd", o->qdd, "9 accelerations [m/s^2, rad/s^2]")->expected(9);
  command->add_option("--stance", o->stance, "Stance foot held flat, for the single-support torques")
      ->check(CLI::IsMember({"left", "right"}))
      ->needs(command->get_option("--qdd"));
  command->callback([o] {
    refuse_output_onto_inputs(o->common);
    write_file_atomically(o->common.output, dynamics_report(*o));
  });
}

}  // namespace biped7::cli
