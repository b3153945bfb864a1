// The gait YAML: strict parsing (unknown keys, duplicates and wrong types are errors) into
// GaitParams, then validate(); and the inverse, to_yaml, in a fixed key order.
#include "biped7/io/gait_config.hpp"

#include <algorithm>
#include <array>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include "biped7/control/control_config.hpp"
#include "biped7/core/error.hpp"
#include "biped7/io/input_file.hpp"

namespace biped7 {
namespace {

std::string node_text(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  return "null";
}

class Parser {
 public:
  explicit Parser(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& value,
                         const std::string& rule) const {
    throw Error(key, value, source_ + ": " + key + " = " + value + " " + rule);
  }

  double number(const std::string& key, const YAML::Node& node) const {
    if (!node.IsScalar()) fail(key, node_text(node), "must be a number");
    try {
      return node.as<double>();
    } catch (const YAML::Exception&) {
      fail(key, "'" + node.Scalar() + "'", "must be a number");
    }
  }

  int whole_number(const std::string& key, const YAML::Node& node) const {
    if (!node.IsScalar()) fail(key, node_text(node), "must be a whole number");
    try {
      return node.as<int>();
    } catch (const YAML::Exception&) {
      fail(key, "'" + node.Scalar() + "'", "must be a whole number");
    }
  }

  template <typename Enum>
  Enum choice(const std::string& key, const YAML::Node& node,
              const std::vector<std::pair<const char*, Enum>>& options) const {
    std::string valid;
    for (const auto& [name, value] : options) {
      if (node.IsScalar() && node.Scalar() == name) return value;
      valid += (valid.empty() ? "" : " or ") + std::string(name);
    }
    fail(key, node.IsScalar() ? "'" + node.Scalar() + "'" : node_text(node), "must be " + valid);
  }

  // Calls handlers[key] for each key of `map`; unknown and duplicate keys are errors.
  void each_key(const std::string& where, const YAML::Node& map,
                const std::map<std::string, std::function<void(const YAML::Node&)>>& handlers) const {
    std::set<std::string> seen;
    for (const auto& entry : map) {
      if (!entry.first.IsScalar())
        throw Error(where.empty() ? "key" : where, node_text(entry.first),
                    source_ + ": a key " + (where.empty() ? "" : "of " + where + " ") + "must be a word such as " +
                        handlers.begin()->first + ", not " + node_text(entry.first));
      const std::string key = entry.first.Scalar();
      const std::string full = where.empty() ? key : where + "." + key;
      const auto handler = handlers.find(key);
      if (handler == handlers.end()) {
        std::string valid;
        for (const auto& [name, unused] : handlers) valid += (valid.empty() ? "" : ", ") + name;
        throw Error(full, key,
                    source_ + ": unknown key '" + full + "'; valid keys" +
                        (where.empty() ? "" : " of " + where) + " are: " + valid);
      }
      if (!seen.insert(key).second)
        throw Error(full, key, source_ + ": duplicate key '" + full + "'");
      handler->second(entry.second);
    }
  }

  TerrainSegment segment(const std::string& where, const YAML::Node& node) const {
    if (!node.IsMap())
      fail(where, node_text(node), "must be a map such as {type: level, steps: 4}");
    if (!node["type"])
      fail(where + ".type", "missing", "must be given: level, slope or stairs");
    TerrainSegment s;
    s.type = choice<TerrainType>(where + ".type", node["type"],
                                 {{"level", TerrainType::level},
                                  {"slope", TerrainType::slope},
                                  {"stairs", TerrainType::stairs}});
    std::map<std::string, std::function<void(const YAML::Node&)>> keys = {
        {"type", [](const YAML::Node&) {}},
        {"steps", [&](const YAML::Node& n) { s.steps = whole_number(where + ".steps", n); }}};
    if (s.type == TerrainType::slope) {
      if (!node["angle_deg"])
        fail(where + ".angle_deg", "missing", "must be given for a slope (degrees, negative descends)");
      keys["angle_deg"] = [&](const YAML::Node& n) { s.angle_deg = number(where + ".angle_deg", n); };
    }
    if (s.type == TerrainType::stairs) {
      s.riser = default_stair_riser;
      s.clearance = default_stair_clearance;
      keys["riser"] = [&](const YAML::Node& n) { s.riser = number(where + ".riser", n); };
      keys["clearance"] = [&](const YAML::Node& n) { s.clearance = number(where + ".clearance", n); };
    }
    each_key(where, node, keys);
    return s;
  }

  ZmpRegion zmp_region(const YAML::Node& node) const {
    ZmpRegion r;
    if (node.IsScalar()) {
      if (node.Scalar() == "auto") return r;
      fail("zmp_region", "'" + node.Scalar() + "'", "must be auto or {min: M, max: M}");
    }
    if (!node.IsMap()) fail("zmp_region", node_text(node), "must be auto or {min: M, max: M}");
    r.automatic = false;
    bool has_min = false, has_max = false;
    each_key("zmp_region", node,
             {{"min", [&](const YAML::Node& n) { r.min = number("zmp_region.min", n); has_min = true; }},
              {"max", [&](const YAML::Node& n) { r.max = number("zmp_region.max", n); has_max = true; }}});
    if (!has_min || !has_max)
      fail("zmp_region", "{...}", "must give both min and max (metres along the stance sole from the ankle)");
    return r;
  }

  bool flag(const std::string& key, const YAML::Node& node) const {
    if (node.IsScalar()) {
      const std::string& v = node.Scalar();
      if (v == "true") return true;
      if (v == "false") return false;
    }
    fail(key, node.IsScalar() ? "'" + node.Scalar() + "'" : node_text(node), "must be true or false");
  }

  std::array<double, joint_count> joint_list(const std::string& key, const YAML::Node& node) const {
    if (!node.IsSequence() || node.size() != joint_count)
      fail(key, node_text(node),
           "must be a list of 6 numbers, one per joint in the order left_hip, left_knee, left_ankle, "
           "right_hip, right_knee, right_ankle");
    std::array<double, joint_count> v{};
    for (std::size_t j = 0; j < joint_count; ++j) v[j] = number(key + "[" + std::to_string(j) + "]", node[j]);
    return v;
  }

  // One number for every joint, or a list of six.
  std::array<double, joint_count> joint_gains(const std::string& key, const YAML::Node& node) const {
    if (!node.IsScalar()) return joint_list(key, node);
    std::array<double, joint_count> v{};
    v.fill(number(key, node));
    return v;
  }

  // The control: section (control_config.hpp).
  SimulationOptions control(const YAML::Node& node) const {
    SimulationOptions o;
    if (node.IsNull()) return o;
    if (!node.IsMap()) fail("control", node_text(node), "must be a map of keys such as {controller: adaptive}");
    auto num = [&](const char* key, double& field) {
      return std::make_pair(std::string(key), std::function<void(const YAML::Node&)>([this, key, &field](
                                                  const YAML::Node& n) { field = number(std::string("control.") + key, n); }));
    };
    StateError initial;
    bool has_initial = false;
    std::map<std::string, std::function<void(const YAML::Node&)>> keys = {
        {"controller",
         [&](const YAML::Node& n) {
           o.controller = choice<ControllerKind>(
               "control.controller", n,
               {{"adaptive", ControllerKind::adaptive},
                {"computed-torque", ControllerKind::computed_torque},
                {"feedforward-pd", ControllerKind::feedforward_pd}});
         }},
        {"plant",
         [&](const YAML::Node& n) {
           o.plant = choice<PlantKind>("control.plant", n, {{"contact", PlantKind::contact}, {"held", PlantKind::held}});
         }},
        num("friction", o.friction),
        num("fall_pitch", o.fall_pitch),
        num("control_period", o.control_period),
        {"substeps", [&](const YAML::Node& n) { o.substeps = whole_number("control.substeps", n); }},
        num("kp", o.gains.kp),
        num("kv", o.gains.kv),
        num("lambda", o.gains.lambda),
        num("kd", o.gains.kd),
        num("gamma", o.gains.gamma),
        {"pd_kp", [&](const YAML::Node& n) { o.gains.pd_kp = joint_gains("control.pd_kp", n); }},
        {"pd_kd", [&](const YAML::Node& n) { o.gains.pd_kd = joint_gains("control.pd_kd", n); }},
        {"projection", [&](const YAML::Node& n) { o.gains.projection = flag("control.projection", n); }},
        {"mass_error",
         [&](const YAML::Node& n) {
           if (n.IsScalar()) {
             o.mass_error.fill(number("control.mass_error", n));
             return;
           }
           if (!n.IsMap())
             fail("control.mass_error", node_text(n), "must be a number (every link) or a map of link names to numbers");
           std::map<std::string, std::function<void(const YAML::Node&)>> links;
           for (std::size_t i = 0; i < link_count; ++i)
             links[link_names[i]] = [&, i](const YAML::Node& v) {
               o.mass_error[i] = number(std::string("control.mass_error.") + link_names[i], v);
             };
           each_key("control.mass_error", n, links);
         }},
        {"initial_error",
         [&](const YAML::Node& n) {
           if (!n.IsMap()) fail("control.initial_error", node_text(n), "must be a map {q: [6 numbers], qd: [6 numbers]}");
           has_initial = true;
           each_key("control.initial_error", n,
                    {{"q", [&](const YAML::Node& v) { initial.q = joint_list("control.initial_error.q", v); }},
                     {"qd", [&](const YAML::Node& v) { initial.qd = joint_list("control.initial_error.qd", v); }}});
         }},
    };
    each_key("control", node, keys);
    if (has_initial) o.state_errors.push_back(initial);
    try {
      validate(o);
    } catch (const Error& e) {
      throw Error("control." + e.parameter(), e.value(), source_ + ": control." + e.what());
    }
    return o;
  }

  SimulationOptions parse_control(const std::string& text) const {
    const YAML::Node root = load(text);
    if (root.IsNull()) return SimulationOptions{};
    if (!root.IsMap())
      throw Error(source_, node_text(root),
                  source_ + ": a gait configuration must be a map of keys such as step_length: 0.5");
    const YAML::Node section = root["control"];
    if (!section) return SimulationOptions{};
    return control(section);
  }

  // The one YAML document of the text (a second one, after `---`, would be ignored silently).
  // The documents are counted first with the parser's events: yaml-cpp 0.7's LoadAll never
  // returns on a token that starts no value (a lone ","), making one empty document after
  // another at the same place, so a document that starts where the previous one did ends the
  // count as invalid YAML.
  YAML::Node load(const std::string& text) const {
    struct DocumentStarts : YAML::EventHandler {
      std::vector<YAML::Mark> marks;
      void OnDocumentStart(const YAML::Mark& mark) override { marks.push_back(mark); }
      void OnDocumentEnd() override {}
      void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
      void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
      void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
      void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
      void OnSequenceEnd() override {}
      void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
      void OnMapEnd() override {}
    };
    auto not_yaml = [this](const std::string& what, const YAML::Mark& mark) {
      return Error(source_, "not YAML",
                   source_ + ": not valid YAML: " + what + " at line " + std::to_string(mark.line + 1));
    };
    YAML::Node root;
    try {
      std::istringstream in(text);
      YAML::Parser parser(in);
      DocumentStarts starts;
      while (parser.HandleNextDocument(starts)) {
        const std::vector<YAML::Mark>& m = starts.marks;
        if (m.size() >= 2 && m[m.size() - 1].pos == m[m.size() - 2].pos) {
          const auto at = static_cast<std::size_t>(std::max(0, m.back().pos));
          throw not_yaml(at < text.size() ? "'" + one_line(text.substr(at, 1)) + "' begins no value"
                                          : "a token that begins no value",
                         m.back());
        }
      }
      if (starts.marks.size() > 1)
        throw Error(source_, std::to_string(starts.marks.size()) + " documents",
                    source_ + ": holds " + std::to_string(starts.marks.size()) +
                        " YAML documents (separated by ---); a gait configuration is one");
      if (!starts.marks.empty()) root = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      throw not_yaml(e.msg, e.mark);
    }
    return root;
  }

  GaitParams parse(const std::string& text) const {
    const YAML::Node root = load(text);
    GaitParams p;
    if (root.IsNull()) return p;  // an empty file: every Table 1 default
    if (!root.IsMap())
      throw Error(source_, node_text(root),
                  source_ + ": a gait configuration must be a map of keys such as step_length: 0.5");
    auto num = [&](const char* key, double& field) {
      return std::make_pair(std::string(key),
                            std::function<void(const YAML::Node&)>(
                                [this, key, &field](const YAML::Node& n) { field = number(key, n); }));
    };
    std::map<std::string, std::function<void(const YAML::Node&)>> keys = {
        num("step_length", p.step_length),
        num("cycle_time", p.cycle_time),
        num("double_support_time", p.double_support_time),
        num("ankle_peak_time", p.ankle_peak_time),
        num("ankle_peak_height", p.ankle_peak_height),
        num("ankle_peak_distance", p.ankle_peak_distance),
        num("x_ed", p.x_ed),
        num("x_sd", p.x_sd),
        num("hip_height_min", p.hip_height_min),
        num("hip_height_max", p.hip_height_max),
        num("lift_off_angle", p.lift_off_angle),
        num("strike_angle", p.strike_angle),
        num("torso_pitch", p.torso_pitch),
        num("sample_period", p.sample_period),
        num("gravity", p.gravity),
        num("handover_time", p.handover_time),
        num("max_samples", p.max_samples),
        num("zmp_tolerance", p.zmp_tolerance),
        {"interpolation",
         [&](const YAML::Node& n) {
           p.interpolation = choice<Interpolation>(
               "interpolation", n,
               {{"spline", Interpolation::spline}, {"vandermonde", Interpolation::vandermonde}});
         }},
        {"zmp_mode",
         [&](const YAML::Node& n) {
           p.zmp_mode = choice<ZmpMode>("zmp_mode", n,
                                        {{"moving", ZmpMode::moving}, {"fixed", ZmpMode::fixed}});
         }},
        {"zmp_region", [&](const YAML::Node& n) { p.zmp_region = zmp_region(n); }},
        {"hip_motion",
         [&](const YAML::Node& n) {
           p.hip_motion = choice<HipMotion>("hip_motion", n,
                                            {{"balanced", HipMotion::balanced}, {"huang", HipMotion::huang}});
         }},
        // The closed-loop simulation's section (control_config.hpp): checked here too, so that
        // every subcommand reading the file rejects the same mistakes.
        {"control", [&](const YAML::Node& n) { static_cast<void>(control(n)); }},
        {"terrain",
         [&](const YAML::Node& n) {
           if (!n.IsSequence())
             fail("terrain", node_text(n), "must be a list of segments such as [{type: level, steps: 4}]");
           p.terrain.clear();
           for (std::size_t i = 0; i < n.size(); ++i)
             p.terrain.push_back(segment("terrain[" + std::to_string(i) + "]", n[i]));
         }},
    };
    each_key("", root, keys);
    validate(p, source_);
    return p;
  }

 private:
  std::string source_;
};

}  // namespace

GaitParams parse_gait_config(const std::string& yaml_text, const std::string& source) {
  return Parser(source).parse(yaml_text);
}

SimulationOptions parse_control_config(const std::string& yaml_text, const std::string& source) {
  return Parser(source).parse_control(yaml_text);
}

SimulationOptions load_control_config(const std::string& path) {
  return parse_control_config(read_input_file(path, "--config"), path);
}

GaitParams load_gait_config(const std::string& path) {
  return parse_gait_config(read_input_file(path, "--config"), path);
}

std::string to_yaml(const GaitParams& p) {
  std::ostringstream out;
  auto line = [&](const char* key, double value, const char* comment) {
    out << key << ": " << format_value(value) << "  # " << comment << "\n";
  };
  out << "# biped7 gait configuration: keys and Table 1 defaults in docs/conventions.md\n";
  line("step_length", p.step_length, "D_s [m]");
  line("cycle_time", p.cycle_time, "T_c [s]");
  line("double_support_time", p.double_support_time, "T_d [s]");
  line("ankle_peak_time", p.ankle_peak_time, "T_m [s]");
  line("ankle_peak_height", p.ankle_peak_height, "H_ao [m]");
  line("ankle_peak_distance", p.ankle_peak_distance, "L_ao [m]");
  line("x_ed", p.x_ed, "[m]");
  line("x_sd", p.x_sd, "[m]");
  line("hip_height_min", p.hip_height_min, "H_min [m]");
  line("hip_height_max", p.hip_height_max, "H_max [m]");
  line("lift_off_angle", p.lift_off_angle, "q_b [rad]");
  line("strike_angle", p.strike_angle, "q_f [rad]");
  line("torso_pitch", p.torso_pitch, "q_torso [rad]");
  out << "interpolation: " << to_string(p.interpolation) << "\n";
  out << "zmp_mode: " << to_string(p.zmp_mode) << "\n";
  if (p.zmp_region.automatic)
    out << "zmp_region: auto\n";
  else
    out << "zmp_region: {min: " << format_value(p.zmp_region.min)
        << ", max: " << format_value(p.zmp_region.max) << "}\n";
  out << "hip_motion: " << to_string(p.hip_motion) << "\n";
  line("handover_time", p.handover_time, "[s]");
  line("zmp_tolerance", p.zmp_tolerance, "[m]");
  line("sample_period", p.sample_period, "[s]");
  line("max_samples", p.max_samples, "the most samples a walk may have");
  line("gravity", p.gravity, "g [m/s^2]");
  out << "terrain:\n";
  for (const TerrainSegment& s : p.terrain) {
    out << "  - {type: " << to_string(s.type);
    if (s.type == TerrainType::slope) out << ", angle_deg: " << format_value(s.angle_deg);
    if (s.type == TerrainType::stairs)
      out << ", riser: " << format_value(s.riser) << ", clearance: " << format_value(s.clearance);
    out << ", steps: " << s.steps << "}\n";
  }
  return out.str();
}

std::string to_yaml(const SimulationOptions& o) {
  std::ostringstream out;
  auto line = [&](const char* key, double value, const char* comment) {
    out << "  " << key << ": " << format_value(value) << "  # " << comment << "\n";
  };
  const auto list = [](const std::array<double, joint_count>& v) {
    std::string text = "[";
    for (std::size_t j = 0; j < joint_count; ++j) text += (j ? ", " : "") + format_value(v[j]);
    return text + "]";
  };
  out << "control:\n";
  out << "  controller: " << to_string(o.controller) << "\n";
  out << "  plant: " << to_string(o.plant) << "\n";
  line("friction", o.friction, "Coulomb friction coefficient (contact plant)");
  line("fall_pitch", o.fall_pitch, "[rad] torso pitch taken as a fall (contact plant)");
  line("control_period", o.control_period, "[s]");
  out << "  substeps: " << o.substeps << "  # RK4 steps per control period\n";
  line("kp", o.gains.kp, "computed torque K_p [1/s^2]");
  line("kv", o.gains.kv, "computed torque K_v [1/s]");
  line("lambda", o.gains.lambda, "Slotine-Li Lambda [1/s]");
  line("kd", o.gains.kd, "Slotine-Li K_D = kd H0(q) [1/s]");
  line("gamma", o.gains.gamma, "adaptation gain [1/J]");
  out << "  pd_kp: " << list(o.gains.pd_kp) << "  # feed-forward + PD K_P per joint [N*m/rad]\n";
  out << "  pd_kd: " << list(o.gains.pd_kd) << "  # feed-forward + PD K_D per joint [N*m*s/rad]\n";
  out << "  projection: " << (o.gains.projection ? "true" : "false") << "\n";
  out << "  mass_error: {";
  for (std::size_t i = 0; i < link_count; ++i)
    out << (i ? ", " : "") << link_names[i] << ": " << format_value(o.mass_error[i]);
  out << "}\n";
  for (const StateError& e : o.state_errors)
    if (e.time == 0) {
      out << "  initial_error: {q: " << list(e.q) << ", qd: " << list(e.qd) << "}  # [rad], [rad/s]\n";
      break;
    }
  return out.str();
}

}  // namespace biped7
