#pragma once
/// \file gait_config.hpp
/// The gait YAML (docs/conventions.md, "Gait configuration"), read with yaml-cpp in
/// src/io/gait_config.cpp. Every key has its Table 1 default, so an empty file is valid; an unknown
/// key, a duplicate key, a wrong type or an out-of-range value is an Error naming the key, the
/// value and what is valid. The same file's `control:` section holds the closed-loop
/// simulation's options (control/control_config.hpp).

#include <string>

#include "biped7/control/control_config.hpp"
#include "biped7/model/gait_params.hpp"

namespace biped7 {

/// Reads and validates a gait configuration file.
GaitParams load_gait_config(const std::string& path);

/// As load_gait_config, from YAML text; `source` names it in messages.
GaitParams parse_gait_config(const std::string& yaml_text, const std::string& source);

/// The configuration as YAML, every key spelled out, numbers in shortest round-trip form, so
/// that parse_gait_config(to_yaml(p)) == p and to_yaml of that is the same text.
std::string to_yaml(const GaitParams& params);

/// The `control:` section of a gait YAML (the rest of the file is the gait, gait_config.hpp),
/// validated; the defaults above where the section or a key is absent. Throws biped7::Error.
/// \param source names the text in messages (the file)
SimulationOptions parse_control_config(const std::string& yaml_text, const std::string& source);

/// As parse_control_config, from a file.
SimulationOptions load_control_config(const std::string& path);

/// The options as a `control:` section, every key in the order above, so that appended to a
/// gait YAML it reads back (parse_control_config) to the same options. Of the state errors only
/// one at t = 0 has a key (initial_error); later ones, which only the library can set, are
/// left out.
std::string to_yaml(const SimulationOptions& options);

}  // namespace biped7
