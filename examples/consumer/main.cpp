// The servo mixer from an installed swashplate: pitch command -> servo angles.
// Usage: consumer [collective az0 az90]   (rad; default 0.1 0.05 -0.03)
// Prints {"phi":[p1,p2,p3]} in the same format as `swash ik`, so the install
// test can compare the two byte for byte.
#include <cstdio>
#include <cstdlib>

#include <swashplate/core/mixer.hpp>

int main(int argc, char** argv) {
  swashplate::PitchCommand<double> cmd{0.1, 0.05, -0.03};
  if (argc == 4) {
    cmd.collective = std::strtod(argv[1], nullptr);
    cmd.az0 = std::strtod(argv[2], nullptr);
    cmd.az90 = std::strtod(argv[3], nullptr);
  } else if (argc != 1) {
    std::fprintf(stderr, "usage: consumer [collective az0 az90]\n");
    return 2;
  }

  const swashplate::Model<double> model;  // Table 1 of the paper
  swashplate::ServoAngles<double> phi;
  const auto status = swashplate::mix(model, cmd, swashplate::Closure::exact, phi);
  if (!status) {
    std::fprintf(stderr, "consumer: error: %s\n", swashplate::to_string(status.error));
    return 3;
  }
  std::printf("{\"phi\":[%.17g,%.17g,%.17g]}\n", phi[0], phi[1], phi[2]);
  return 0;
}
