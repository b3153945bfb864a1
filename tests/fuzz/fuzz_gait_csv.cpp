// libFuzzer target: animate's reading of a gait CSV (animation_frames.hpp) on arbitrary bytes:
// a gait CSV becomes the page's frames, anything else one biped7::Error line.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "animation_frames.hpp"
#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    const std::string json = biped7::cli::animation_frames_json(in, "fuzz.csv", 100);
    if (json.find("nan") != std::string::npos || json.find("inf") != std::string::npos)
      biped7::fuzz::fail("the frames hold a non-finite number", json.substr(0, 200).c_str());
  } catch (const biped7::Error& e) {
    biped7::fuzz::check_one_line(e);
  }
  return 0;
}
