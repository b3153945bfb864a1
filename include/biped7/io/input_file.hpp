#pragma once
/// \file input_file.hpp
/// Reading an input file (a URDF, a gait YAML, a gait CSV) whole, within a size limit: a device
/// that never ends (/dev/zero), a directory or a file far larger than any robot description
/// ends in one clear error instead of unbounded memory or a run on the defaults.

#include <cstddef>
#include <string>

namespace biped7 {

/// The most bytes an input file may have: 16 MiB, thousands of times a robot's URDF or a gait
/// configuration.
inline constexpr std::size_t max_input_bytes = std::size_t(16) << 20;

/// The whole text of the file at `path`. Throws biped7::Error naming `parameter` (e.g.
/// "--config") when it cannot be opened, is a directory, or holds more than `limit` bytes (read
/// no further than that, so that a device that never ends is refused as soon as it passes it).
std::string read_input_file(const std::string& path, const std::string& parameter,
                            std::size_t limit = max_input_bytes);

}  // namespace biped7
