#pragma once
/// \file gait_config.hpp
/// The gait YAML (docs/conventions.md, "Gait configuration"), read with yaml-cpp in
/// src/io/gait_config.cpp. Every key has its Table 1 default, so an empty file is valid; an unknown
/// key, a duplicate key, a wrong type or an out-of-range value is an Error naming the key, the
/// value and what is valid.

#include <string>

#include "biped7/model/gait_params.hpp"

namespace biped7 {

/// Reads and validates a gait configuration file.
GaitParams load_gait_config(const std::string& path);

/// As load_gait_config, from YAML text; `source` names it in messages.
GaitParams parse_gait_config(const std::string& yaml_text, const std::string& source);

/// The configuration as YAML, every key spelled out, numbers in shortest round-trip form, so
/// that parse_gait_config(to_yaml(p)) == p and to_yaml of that is the same text.
std::string to_yaml(const GaitParams& params);

}  // namespace biped7
