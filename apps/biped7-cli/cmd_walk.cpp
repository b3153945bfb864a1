// biped7-cli walk: the whole walking motion as the gait CSV, with a summary on standard error.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "biped7/io/atomic_file.hpp"
#include "biped7/core/error.hpp"
#include "biped7/walk/walk.hpp"
#include "biped7/io/walk_csv.hpp"
#include "cli_common.hpp"

namespace biped7::cli {
namespace {

struct WalkOptions : CommonOptions {
  bool detail = false;
  bool quiet = false;
};

std::string summary_text(const WalkEvaluator<double>& walk, const WalkSummary& s) {
  std::string out = "walk: " + std::to_string(s.steps) + " steps, " + format_value(std::round(s.duration * 1e9) / 1e9) + " s, " +
                    std::to_string(s.samples) + " samples\n";
  char line[256];
  if (const auto& b = walk.torso_balance()) {
    const std::string what = zmp_region_text(walk.params().zmp_region);
    std::snprintf(line, sizeof line,
                  "fixed ZMP: held zmp_region = %s at all %zu samples (closest to its ends %.4f m, at t = %.3f s); "
                  "torso pitch %.4f to %.4f rad (range %.3f to %.3f), peak |pitch acceleration| %.2f rad/s^2\n",
                  what.c_str(), b->samples, b->worst_distance, b->worst_time, b->pitch_min, b->pitch_max, b->range_lo,
                  b->range_hi, b->peak_pitch_acceleration);
    out += line;
  }
  if (const auto& h = walk.hip_balance()) {
    std::snprintf(line, sizeof line,
                  "balanced hip: held zmp_region = %s at all %zu samples (closest to its ends %.4f m, at t = %.3f s); "
                  "hip offset from eqs. (9)-(10) %.4f to %.4f m\n",
                  zmp_region_text(walk.params().zmp_region).c_str(), h->samples, h->worst_distance, h->worst_time,
                  h->offset_min, h->offset_max);
    out += line;
  }
  const double handover = walk.params().handover_time;
  std::snprintf(line, sizeof line,
                "stability margin %.4f m at t = %.3f s (step %d, %s support; single support less %s s at each end)\n",
                s.min_margin, s.min_margin_time, s.min_margin_step, phase_name(s.min_margin_phase),
                format_value(handover).c_str());
  out += line;
  std::snprintf(line, sizeof line, "least zmp_margin %.4f m at t = %.3f s (step %d, %s support): %s\n", s.least_margin,
                s.least_margin_time, s.least_margin_step, phase_name(s.least_margin_phase),
                s.balanced ? "balanced" : "NOT balanced, the ZMP leaves the support polygon (a held foot supplies a moment)");
  out += line;
  out += "peak |tau| [N m]:";
  for (std::size_t j = 0; j < joint_count; ++j) {
    std::snprintf(line, sizeof line, " %s %.2f (t %.3f s)%s", joint_names[j], s.peak_tau[j], s.peak_tau_time[j],
                  j + 1 < joint_count ? "," : "\n");
    out += line;
  }
  out += "rms tau [N m]:";
  for (std::size_t j = 0; j < joint_count; ++j) {
    std::snprintf(line, sizeof line, " %s %.2f%s", joint_names[j], s.rms_tau[j], j + 1 < joint_count ? "," : "\n");
    out += line;
  }
  std::snprintf(line, sizeof line, "peak friction ratio |R_t|/R_n %.3f\n", s.peak_friction_ratio);
  out += line;
  out += "heel strikes:";
  for (const ImpactReport<double>& i : s.impacts) {
    std::snprintf(line, sizeof line, " step %d (t %.3f s, %s) heel speed %.3g m/s, energy lost %.3g J;", i.step,
                  i.time, side_name(i.striking), i.heel_velocity.norm(), i.energy_lost);
    out += line;
  }
  std::snprintf(line, sizeof line, " total %.3g J\n", s.impact_energy_lost);
  out += line;
  return out;
}

}  // namespace

void register_walk_command(CLI::App& app) {
  auto options = std::make_shared<WalkOptions>();
  CLI::App* command = app.add_subcommand(
      "walk", "Plan and evaluate the whole walk: the gait CSV (joint trajectories, torques, ZMP and "
              "margin, ground reactions) and a summary on standard error. With zmp_mode: fixed the torso "
              "pitch is found so that the ZMP stays in zmp_region at every sample (exit status 4, naming "
              "the step, the time and how far out the ZMP stays, where no torso motion can)");
  add_common_options(*command, *options, true);
  command->add_flag("--detail", options->detail,
                    "Add each link's centre-of-mass velocity and acceleration, angular velocity and "
                    "acceleration, and inertial force");
  command->add_flag("--quiet,-q", options->quiet, "No summary on standard error");
  command->callback([options] {
    refuse_output_onto_inputs(*options);
    const Model model = load_robot(*options);
    const WalkEvaluator<double> walk = make_walk(model, load_gait(*options));
    AtomicFile file(options->output);
    const WalkSummary summary = write_walk_csv(walk, file.stream(), options->detail);
    file.commit();
    if (!options->quiet) std::fputs(summary_text(walk, summary).c_str(), stderr);
  });
}

}  // namespace biped7::cli
