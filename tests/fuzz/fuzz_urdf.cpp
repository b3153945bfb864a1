// libFuzzer target: the URDF loader (urdfdom behind biped7's own checks of size, depth, names,
// masses and the planar layout) on arbitrary text. Valid robots load; everything else is one
// biped7::Error line. Any other exception escapes and libFuzzer reports it.
#include <cstddef>
#include <cstdint>
#include <string>

#include "biped7/io/urdf_loader.hpp"
#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const biped7::Model model = biped7::parse_model(text, "fuzz.urdf");
    if (!(model.total_mass() > 0)) biped7::fuzz::fail("a loaded robot has no mass", "");
  } catch (const biped7::Error& e) {
    biped7::fuzz::check_one_line(e);
  }
  return 0;
}
