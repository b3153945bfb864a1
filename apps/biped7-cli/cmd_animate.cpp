// biped7-cli animate: one self-contained HTML page that plays a gait CSV: a 2D stick view over
// the terrain with the ZMP and support polygon, and a 3D view with three.js, with play, pause, a
// time slider and speed. The page works offline: the vendored three.js build
// (tools/animate/vendor), the page script (tools/animate/page.js) and the gait, decimated, are
// inlined into tools/animate/page.html. This file only reads the columns the page needs.
#include <fstream>
#include <memory>
#include <string>

#include "biped7/io/atomic_file.hpp"
#include "biped7/core/error.hpp"
#include "animation_frames.hpp"
#include "bundled_tools.hpp"
#include "cli_common.hpp"

namespace biped7::cli {
namespace {

struct AnimateOptions {
  CommonOptions common;
  std::string gait;
  double rate = 100;  ///< frames per second of gait time kept in the page [Hz]
};

std::string gait_frames_json(const std::string& path, double rate) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("GAIT.csv", path, "GAIT.csv = " + path + ": cannot open the file for reading");
  return animation_frames_json(in, path, rate);
}

std::string point(const Vector2d& p) { return "[" + json_number(p.x()) + "," + json_number(p.y()) + "]"; }

std::string model_json(const Model& m) {
  std::string legs;
  for (Side side : {Side::left, Side::right}) {
    const Leg& l = m.leg(side);
    legs += std::string(legs.empty() ? "" : ",") + "\"" + side_name(side) + "\":{\"hip\":" +
            point(l.hip_origin) + ",\"knee\":" + point(l.knee_origin) + ",\"ankle\":" +
            point(l.ankle_origin) + ",\"heel\":" + point(l.heel) + ",\"toe\":" + point(l.toe) +
            ",\"sole\":" + point(l.sole) + "}";
  }
  return "{\"torso_length\":" + json_number(m.torso_length) + ",\"legs\":{" + legs + "}}";
}

// Inlined code must not end its <script> element early: "</script" and "<!--" inside it are
// written "<\/script" and "<\!--", which JavaScript reads back as the same text.
std::string script_safe(std::string code) {
  for (const std::string& bad : {std::string("</script"), std::string("<!--")}) {
    for (std::size_t at = code.find(bad); at != std::string::npos; at = code.find(bad, at + 2))
      code.insert(at + 1, "\\");
  }
  return code;
}

void replace_once(std::string& page, const std::string& marker, const std::string& text) {
  const std::size_t at = page.find(marker);
  if (at == std::string::npos || page.find(marker, at + 1) != std::string::npos)
    throw Error("tools", "animate/page.html",
                "bundled tool animate/page.html: marker " + marker + " must occur once (reinstall biped7)");
  page.replace(at, marker.size(), text);
}

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

void animate(const AnimateOptions& o) {
  refuse_output_onto_inputs(o.common, {{"GAIT.csv", o.gait}});
  const Model model = load_robot(o.common);
  const std::string data = "{\"source\":\"" + html_escape(o.gait) + "\",\"rate\":" + json_number(o.rate) +
                           ",\n\"model\":" + model_json(model) + ",\n" + gait_frames_json(o.gait, o.rate) + "}";
  std::string page = read_bundled_tool("animate/page.html");
  const std::size_t slash = o.gait.find_last_of('/');
  const std::string title = html_escape(slash == std::string::npos ? o.gait : o.gait.substr(slash + 1));
  for (std::size_t at = page.find("@TITLE@"); at != std::string::npos; at = page.find("@TITLE@", at))
    page.replace(at, 7, title);
  // Data first: the code inlined after it may contain anything, the markers included.
  replace_once(page, "/*@DATA@*/", data);
  replace_once(page, "/*@SCRIPT@*/", script_safe(read_bundled_tool("animate/page.js")));
  replace_once(page, "/*@THREE@*/", script_safe(read_bundled_tool("animate/vendor/three.iife.min.js")));
  write_file_atomically(o.common.output, page);
}

}  // namespace

void register_animate_command(CLI::App& app) {
  auto o = std::make_shared<AnimateOptions>();
  CLI::App* command = app.add_subcommand(
      "animate",
      "Write one self-contained HTML page (no network) that plays a gait CSV: a 2D stick view "
      "over the terrain with the ZMP and support polygon and a 3D view (three.js, inlined), with "
      "play, pause, a time slider and speed; open it in any browser");
  command->add_option("gait", o->gait, "GAIT.csv: the CSV of `biped7-cli walk`")->required();
  add_urdf_option(*command, o->common.urdf);
  command->add_option("--output,-o", o->common.output, "The HTML file, '-' for standard output")
      ->required();
  command->add_option("--rate", o->rate, "Frames kept per second of gait time [Hz]")
      ->check(number_between(1, 1000, "Hz"))
      ->capture_default_str();
  command->callback([o] { animate(*o); });
}

}  // namespace biped7::cli
