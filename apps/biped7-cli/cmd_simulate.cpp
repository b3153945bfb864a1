// biped7-cli simulate: the closed-loop walk under the adaptive, computed-torque or feed-forward +
// PD controller, as a CSV, with a summary per step on standard error and progress when that is a
// terminal.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "biped7/io/atomic_file.hpp"
#include "biped7/control/control_config.hpp"
#include "biped7/dynamics/dynamics_parameters.hpp"
#include "biped7/core/error.hpp"
#include "biped7/control/simulate.hpp"
#include "biped7/io/simulate_csv.hpp"
#include "cli_common.hpp"

namespace biped7::cli {
namespace {

struct SimulateOptions : CommonOptions {
  std::string controller;  // empty: the YAML's (default adaptive)
  std::optional<double> mass_error;  // not given: the YAML's
  bool quiet = false;
};

std::string summary_text(const SimulationResult& r) {
  char line[512];
  std::snprintf(line, sizeof line, "simulate: %s controller, %s plant, %zu steps, %.3f s, %zu control instants\n",
                to_string(r.controller), to_string(r.plant), r.steps.size() - 1, r.duration, r.samples);
  std::string out = line;
  for (const StepSummary& s : r.steps) {
    std::snprintf(line, sizeof line,
                  "step %2d: rms error %.3g rad, peak %.3g rad, at its end %.3g rad; parameter error %.3g; "
                  "peak |tau| %.1f N m (%s)",
                  s.step, s.rms_error, s.peak_error, s.end_error, s.parameter_error, s.peak_tau,
                  joint_names[static_cast<std::size_t>(s.peak_tau_joint)]);
    out += line;
    if (s.struck) {
      std::snprintf(line, sizeof line, "; %s heel strike %.3g m/s, %.3g m above the ground, %.3g J lost%s",
                    side_name(s.striking), s.heel_speed, s.heel_gap, s.strike_energy_lost + s.flat_energy_lost,
                    s.strike_pulls ? " (the impulse would pull)" : "");
      out += line;
    }
    if (s.pull_samples > 0) out += "; a foot pulls on the ground at " + std::to_string(s.pull_samples) + " instants";
    if (s.cop_outside_samples > 0)
      out += "; a flat foot's centre of pressure is off its sole at " + std::to_string(s.cop_outside_samples) +
             " instants";
    if (r.plant == PlantKind::contact) {
      // The contacts against the plan's (contact_plant.hpp): offsets in ms.
      std::string offsets;
      for (std::size_t k = 0; k < planned_contact_count; ++k)
        if (!std::isnan(s.contact_offset[k])) {
          std::snprintf(line, sizeof line, "%s%s %+.1f ms", offsets.empty() ? "" : ", ",
                        to_string(static_cast<PlannedContact>(k)), 1e3 * s.contact_offset[k]);
          offsets += line;
        }
      if (!offsets.empty()) out += "; contacts against the plan: " + offsets;
      if (s.missed_contacts > 0) out += "; " + std::to_string(s.missed_contacts) + " planned contact changes missed";
      if (s.unplanned_contacts > 0) out += "; " + std::to_string(s.unplanned_contacts) + " unplanned";
      if (std::isfinite(s.least_normal_force)) {
        std::snprintf(line, sizeof line, "; least normal force %.1f N", s.least_normal_force);
        out += line;
      }
      if (s.slip_distance > 0) {
        std::snprintf(line, sizeof line, "; slid %.3g m", s.slip_distance);
        out += line;
      }
      if (s.fell) out += "; FELL";
    }
    out += "\n";
  }
  std::snprintf(line, sizeof line, "work of the joint torques %.6g J, impact losses %.6g J, friction losses %.6g J\n",
                r.work, r.impact_energy_lost, r.friction_energy_lost);
  out += line;
  if (r.fall != FallCause::none) {
    std::snprintf(line, sizeof line, "fell at t = %.4f s in step %d: %s; the CSV ends there\n", r.fall_time, r.fall_step,
                  to_string(r.fall));
    out += line;
  }
  return out;
}

}  // namespace

void register_simulate_command(CLI::App& app) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* command = app.add_subcommand(
      "simulate",
      "Simulate the planned walk in closed loop under a joint controller (adaptive Slotine-Li or computed "
      "torque) whose model may be wrong on purpose: a CSV of the actual and planned joint motion, the "
      "torques and the parameter estimates, and a summary per step on standard error. Gains, rates and "
      "model errors are set in the YAML's control: section (README)");
  add_common_options(*command, *options, true);
  command->add_option("--controller", options->controller,
                      "adaptive, computed-torque or feedforward-pd (default: the YAML's, else adaptive)")
      ->check(CLI::IsMember({"adaptive", "computed-torque", "feedforward-pd"}));
  command->add_option("--mass-error", options->mass_error,
                      "Relative error of every link's mass and inertia in the controller's model, e.g. 0.3 "
                      "(overrides control.mass_error)");
  command->add_flag("--quiet,-q", options->quiet, "No summary on standard error");
  command->callback([options] {
    refuse_output_onto_inputs(*options);
    const Model model = load_robot(*options);
    const GaitParams gait = load_gait(*options);
    SimulationOptions sim = load_control(*options);
    if (!options->controller.empty()) sim.controller = parse_controller(options->controller);
    if (options->mass_error) set_mass_error(sim, *options->mass_error);
    validate(sim);
    const bool progress = !options->quiet && isatty(STDERR_FILENO) != 0;
    AtomicFile file(options->output);
    SimulationCsvWriter csv(file.stream(), floating_base_base_parameters(model));
    double next_report = 0;
    const SimulationResult result = run_simulation(model, gait, sim, [&](const SimulationRow& row) {
      csv.write(row);
      if (progress && row.time >= next_report) {
        std::fprintf(stderr, "\rsimulate: t = %.1f s (step %d)", row.time, row.step);
        next_report = row.time + 0.5;
      }
    });
    if (progress) std::fputs("\r\033[K", stderr);
    file.commit();
    if (!options->quiet) std::fputs(summary_text(result).c_str(), stderr);
  });
}

}  // namespace biped7::cli
