#pragma once
// The bundled URDF with one edit, for the tests that read the robot from modified text
// (test_model, test_urdf_loader).
#include <string>

#include <gtest/gtest.h>

#include "support/bad_inputs.hpp"

namespace biped7::testing {

/// The bundled URDF with `from` replaced by `to` (first occurrence); fails the test if `from`
/// is absent, so that a mutation can never silently leave the file valid.
inline std::string mutated(const std::string& from, const std::string& to) {
  std::string text = bundled_urdf_text();
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "mutation target not found: " << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

}  // namespace biped7::testing
