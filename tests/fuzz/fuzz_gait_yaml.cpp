// libFuzzer target: the gait YAML (yaml-cpp behind biped7's keys, types, ranges and the gait's
// validation, and the control: section) on arbitrary text. A valid file must survive the round
// trip gait_config.hpp promises: to_yaml of what it reads reads back to the same text.
#include <cstddef>
#include <cstdint>
#include <string>

#include "biped7/io/gait_config.hpp"
#include "fuzz_check.hpp"

namespace {

void check_gait(const std::string& text) {
  try {
    const std::string once = biped7::to_yaml(biped7::parse_gait_config(text, "fuzz.yaml"));
    std::string twice;
    try {
      twice = biped7::to_yaml(biped7::parse_gait_config(once, "round trip"));
    } catch (const biped7::Error& e) {
      biped7::fuzz::fail("the gait's to_yaml does not read back", e.what());
    }
    if (once != twice) biped7::fuzz::fail("the gait's to_yaml round trip changed the text", once.c_str());
  } catch (const biped7::Error& e) {
    biped7::fuzz::check_one_line(e);
  }
}

void check_control(const std::string& text) {
  try {
    const std::string once = biped7::to_yaml(biped7::parse_control_config(text, "fuzz.yaml"));
    std::string twice;
    try {
      twice = biped7::to_yaml(biped7::parse_control_config(once, "round trip"));
    } catch (const biped7::Error& e) {
      biped7::fuzz::fail("the control section's to_yaml does not read back", e.what());
    }
    if (once != twice) biped7::fuzz::fail("the control section's round trip changed the text", once.c_str());
  } catch (const biped7::Error& e) {
    biped7::fuzz::check_one_line(e);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  check_gait(text);
  check_control(text);
  return 0;
}
