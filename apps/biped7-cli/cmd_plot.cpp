// biped7-cli plot: the chapter's figure panels (Figs. 1.8-1.15: stick diagram, ZMP and support
// polygon, link velocities and accelerations, inertial forces, joint torques) from one gait CSV,
// or two overlaid, as SVG and PNG. The drawing is matplotlib's, in the bundled
// tools/plot/plot_gait.py; this file only checks the arguments and runs it.
#include <memory>
#include <string>
#include <vector>

#include "biped7/core/error.hpp"
#include "biped7/io/urdf_loader.hpp"
#include "bundled_tools.hpp"
#include "cli_common.hpp"

namespace biped7::cli {
namespace {

struct PlotOptions {
  CommonOptions common;
  std::vector<std::string> gaits;
  std::vector<std::string> labels;
  std::string leg = "left";
  std::string panels;  ///< empty: every panel the CSVs have the columns for
  double stick_period = 0.2;
};

void plot(const PlotOptions& o) {
  // Load the robot here so a bad URDF gets the library's one-line message, not Python's.
  load_robot(o.common);
  const std::string urdf = o.common.urdf.empty() ? default_urdf_path() : o.common.urdf;
  std::vector<std::string> args{"--output", o.common.output, "--urdf", urdf, "--leg", o.leg,
                                "--stick-period", format_value(o.stick_period)};
  if (!o.panels.empty()) args.insert(args.end(), {"--panels", o.panels});
  for (const std::string& l : o.labels) args.insert(args.end(), {"--label", l});
  args.push_back("--");
  args.insert(args.end(), o.gaits.begin(), o.gaits.end());
  run_python_tool(bundled_tool("plot/plot_gait.py"), args, "matplotlib", "python3-matplotlib");
}

}  // namespace

void register_plot_command(CLI::App& app) {
  auto o = std::make_shared<PlotOptions>();
  CLI::App* command = app.add_subcommand(
      "plot",
      "Draw the chapter's figure panels a-h (stick diagram over the terrain, ZMP and support "
      "polygon, thigh and shank COM velocity and acceleration, angular velocity and acceleration, "
      "inertial forces, joint torques) as SVG and PNG, from one gait CSV of `walk --detail`, or "
      "two overlaid (e.g. nominal and lowered hip); from a CSV without --detail the panels a, b "
      "and h, saying so; needs Python 3 with matplotlib");
  command->add_option("gaits", o->gaits, "GAIT.csv [GAIT2.csv]: the CSV of `biped7-cli walk --detail`")
      ->required()
      ->expected(1, 2);
  add_urdf_option(*command, o->common.urdf);
  command->add_option("--output,-o", o->common.output, "Directory for the panel files (created if missing)")
      ->required();
  command->add_option("--label", o->labels, "Legend name of each CSV, in order (default: the file names)");
  command->add_option("--leg", o->leg, "Leg of panels c-h")
      ->check(CLI::IsMember({"left", "right"}))
      ->capture_default_str();
  command->add_option("--panels", o->panels,
                      "Which panels to draw, e.g. abh (a, b and h need no --detail columns; default: "
                      "all that the CSVs have the columns for)");
  command->add_option("--stick-period", o->stick_period, "Time between stick figures of panel a [s]")
      ->check(positive_number("s"))
      ->capture_default_str();
  command->callback([o] { plot(*o); });
}

}  // namespace biped7::cli
