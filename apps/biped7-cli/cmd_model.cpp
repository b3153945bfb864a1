// biped7-cli model: the robot as biped7 reads it from the URDF, link by link.
#include <cstdio>
#include <memory>
#include <string>

#include "biped7/io/atomic_file.hpp"
#include "biped7/core/error.hpp"
#include "cli_common.hpp"

namespace biped7::cli {
namespace {

std::string model_report(const Model& model) {
  std::string out = "robot " + model.name + " (" + model.source + ")\n";
  char line[256];
  std::snprintf(line, sizeof line, "%-12s %10s %10s %14s %15s %18s\n", "link", "length_m",
                "mass_kg", "com_along_m", "com_across_m", "inertia_kg_m2");
  out += line;
  for (std::size_t i = 0; i < link_count; ++i) {
    const auto link = static_cast<LinkId>(i);
    const LinkInertia& inertia = link_inertia(model, link);
    const AlongAcross com = com_along_across(model, link);
    std::snprintf(line, sizeof line, "%-12s %10s %10s %14s %15s %18s\n", link_names[i],
                  format_value(link_length(model, link)).c_str(), format_value(inertia.mass).c_str(),
                  format_value(com.along).c_str(), format_value(com.across).c_str(),
                  format_value(inertia.inertia).c_str());
    out += line;
  }
  for (Side side : {Side::left, Side::right}) {
    const Leg& leg = model.leg(side);
    out += std::string(side_name(side)) + " foot profile: l_an " + format_value(leg.ankle_height()) +
           " m, l_ab " + format_value(leg.ankle_to_heel()) + " m, l_af " +
           format_value(leg.ankle_to_toe()) + " m\n";
  }
  out += "total mass " + format_value(model.total_mass()) + " kg\n";
  return out;
}

}  // namespace

void register_model_command(CLI::App& app) {
  auto options = std::make_shared<CommonOptions>();
  CLI::App* command = app.add_subcommand(
      "model", "Print the robot as loaded from the URDF: per link length, mass, centre of mass "
               "(along and across the link), pitch inertia; the foot profiles; the total mass");
  add_urdf_option(*command, options->urdf);
  command->add_option("--output,-o", options->output, "Output file, '-' for standard output")
      ->capture_default_str();
  command->callback([options] {
    refuse_output_onto_inputs(*options);
    write_file_atomically(options->output, model_report(load_robot(*options)));
  });
}

}  // namespace biped7::cli
