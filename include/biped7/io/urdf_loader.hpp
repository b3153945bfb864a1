#pragma once
/// \file urdf_loader.hpp
/// Reading the robot from a URDF through urdfdom (docs/conventions.md, "The robot description").
/// urdfdom's types stay in src/io/urdf_loader.cpp.

#include <cstddef>
#include <string>

#include "biped7/model/model.hpp"

namespace biped7 {

/// How deep a URDF's XML elements may nest: a robot description needs 4 (robot, link, inertial,
/// origin); the parser recurses per level, so a document nested far deeper is refused unparsed.
inline constexpr std::size_t max_urdf_depth = 64;

/// Loads the robot from a URDF file. Every length, mass, centre of mass and pitch inertia comes
/// from the file; the legs may differ.
///
/// Throws biped7::Error, naming the file, the link or joint and the value, for: a file that
/// cannot be read, is larger than max_input_bytes (io/input_file.hpp), nests its elements more
/// than max_urdf_depth deep or is not URDF; a root link other than `torso`; a missing or extra movable
/// joint of the six; a joint that is not revolute, does not turn about (0 1 0), links the wrong
/// parent and child, or has an origin off the sagittal plane or rotated; a missing `<inertial>`;
/// a non-positive or non-finite mass or pitch inertia; a centre of mass off the sagittal plane;
/// a missing contact frame (`<side>_heel`, `<side>_toe`, `<side>_sole` on a fixed joint to
/// `<side>_foot`); a zero-length thigh or shank.
Model load_model(const std::string& path);

/// As load_model, from URDF text; `source` names it in messages.
Model parse_model(const std::string& urdf_xml, const std::string& source);

/// The bundled robot, urdf/biped7.urdf: the path in the source tree when it exists (a build
/// tree), else the installed copy under share/biped7/urdf.
std::string default_urdf_path();

}  // namespace biped7
