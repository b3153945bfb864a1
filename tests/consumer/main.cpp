// Loads the URDF that the package installed and checks one number, so that the consumer test
// proves headers, library, link dependencies and data all came through the install.
#include <biped7/biped7.hpp>

#include <cmath>
#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer URDF\n");
    return 2;
  }
  try {
    const biped7::Model model = biped7::load_model(argv[1]);
    std::printf("biped7 %s: %s, total mass %.3f kg\n", biped7::version_string, model.name.c_str(),
                model.total_mass());
    return std::abs(model.total_mass() - 81.0) < 1e-9 ? 0 : 1;
  } catch (const biped7::Error& e) {
    std::fprintf(stderr, "consumer: error: %s\n", e.what());
    return 3;
  }
}
