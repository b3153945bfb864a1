// libFuzzer target: the gait YAML (yaml-cpp behind biped7's keys, types, ranges and the gait's
// validation, and the control: section) on arbitrary text. A valid file must survive the round
// trip gait_config.hpp promises: to_yaml of what it reads reads back to the same text.
#include <cstddef>
#include <cstdint>
#include <string>

#include "biped7/io/gait_config.hpp"
#include "fuzz_check.hpp"

namespace {

// `parse` of the text, then to_yaml of its result read back must give the same text again.
template <class Parse>
void check_round_trip(const std::string& text, Parse parse, const char* what) {
  try {
    const std::string once = biped7::to_yaml(parse(text, "fuzz.yaml"));
    std::string twice;
    try {
      twice = biped7::to_yaml(parse(once, "round trip"));
    } catch (const biped7::Error& e) {
      biped7::fuzz::fail(what, ("to_yaml does not read back: " + std::string(e.what())).c_str());
    }
    if (once != twice) biped7::fuzz::fail(what, ("the round trip changed the text: " + once).c_str());
  } catch (const biped7::Error& e) {
    biped7::fuzz::check_one_line(e);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  check_round_trip(text, biped7::parse_gait_config, "the gait");
  check_round_trip(text, biped7::parse_control_config, "the control: section");
  return 0;
}
