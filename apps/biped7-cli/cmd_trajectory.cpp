// biped7-cli trajectory: the planned motion as CSV: phase and support, each foot's
// ankle and pitch, the hip (base) and the URDF joint angles, with first and second derivatives.
#include <cstdio>
#include <memory>
#include <string>

#include "biped7/io/atomic_file.hpp"
#include "biped7/core/error.hpp"
#include "biped7/walk/walk.hpp"
#include "cli_common.hpp"

namespace biped7::cli {
namespace {

// Column order: t, step, phase, support; per foot (left, right) ankle x, z and pitch, then their
// first and second derivatives; hip x, z and derivatives; the torso pitch and its derivatives
// (constant with the moving ZMP, the auto detector's profile with zmp_mode fixed); per URDF joint
// q, qd, qdd.
std::string header() {
  std::string h = "t,step,phase,support";
  for (const char* f : {"left", "right"}) {
    const std::string p = f;
    for (const char* d : {"", "d", "dd"})
      h += "," + p + "_ankle_x" + d + "," + p + "_ankle_z" + d + "," + p + "_foot_pitch" + d;
  }
  h += ",hip_x,hip_z,hip_xd,hip_zd,hip_xdd,hip_zdd,torso_pitch,torso_pitchd,torso_pitchdd";
  for (const char* j : joint_names) h += std::string(",q_") + j + ",qd_" + j + ",qdd_" + j;
  return h + "\n";
}

void write_trajectory(const Model& model, const GaitParams& params, const std::string& output) {
  const WalkEvaluator<double> walk = make_walk(model, params);
  require_feasible(walk);  // an unreachable gait is status 4 before any output
  AtomicFile file(output);
  std::FILE* out = file.stream();
  std::fputs(header().c_str(), out);
  WalkSample<double> sample;
  const GaitSample<double>& s = sample.plan;
  const JointMotion<double>& j = sample.joints;
  for (double t : walk.plan().sample_times()) {
    const WalkFailure failure = walk.evaluate(t, sample, WalkStage::kinematics);
    if (failure.failed()) throw_infeasible(walk, failure);
    std::fprintf(out, "%.17g,%d,%s,%s", t, s.step, phase_name(s.phase), side_name(s.support));
    for (const FootState<double>& f : s.feet)
      std::fprintf(out, ",%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g", f.ankle.x(), f.ankle.y(),
                   f.pitch, f.ankle_d.x(), f.ankle_d.y(), f.pitch_d, f.ankle_dd.x(), f.ankle_dd.y(), f.pitch_dd);
    std::fprintf(out, ",%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g", s.base.position.x(),
                 s.base.position.y(), s.base.velocity.x(), s.base.velocity.y(), s.base.acceleration.x(),
                 s.base.acceleration.y(), s.base.pitch, s.base.pitch_d, s.base.pitch_dd);
    for (Eigen::Index i = 0; i < 6; ++i) std::fprintf(out, ",%.17g,%.17g,%.17g", j.q[i], j.qd[i], j.qdd[i]);
    std::fputc('\n', out);
  }
  file.commit();
}

}  // namespace

void register_trajectory_command(CLI::App& app) {
  auto options = std::make_shared<CommonOptions>();
  CLI::App* command = app.add_subcommand(
      "trajectory",
      "Plan the gait (breakpoints of the chapter's eqs. 1-13, spline or Vandermonde interpolation, "
      "Newton IK) and write it as CSV: t, step, phase, support; per foot the ankle x, z and the foot "
      "pitch (world, positive toe down: the chapter's foot angle is its negative) with first and "
      "second derivatives; the hip x, z with derivatives; the torso pitch with derivatives (found "
      "automatically with zmp_mode: fixed); q, qd, qdd of the six URDF joints");
  add_common_options(*command, *options, true);
  command->callback([options] {
    refuse_output_onto_inputs(*options);
    write_trajectory(load_robot(*options), load_gait(*options), options->output);
  });
}

}  // namespace biped7::cli
