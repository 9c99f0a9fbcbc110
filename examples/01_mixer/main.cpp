// Example 01: the servo mixer. Pitch commands (collective, theta_az0,
// theta_az90) -> plate pose -> servo angles, with both rotating closures.
// Prints one JSON line per command and variant; main.py does the same in
// Python and ctest checks that they agree.
#include <swashplate/core/mixer.hpp>

#include "../json_lines.hpp"

int main() {
  using namespace swashplate;
  const Model<double> model;  // Table 1 of the paper

  // Collective and cyclic commands (rad), and one that no pose can give.
  const PitchCommand<double> commands[] = {
      {0.0, 0.0, 0.0},    {0.1, 0.1, 0.1},   {0.1, 0.15, 0.05}, {0.05, -0.1, 0.12},
      {-0.05, 0.0, -0.15}, {0.15, 0.25, -0.1}, {0.5, -1.5, 0.0},
  };
  for (const Closure v : {Closure::exact, Closure::paper}) {
    for (const PitchCommand<double>& c : commands) {
      ServoAngles<double> phi;
      PlatePose<double> pose;
      const Status<double> s = mix(model, c, v, phi, &pose);
      const std::string name = example::str(v == Closure::exact ? "exact" : "paper");
      const std::string cmd = example::array({c.collective, c.az0, c.az90});
      if (!s) {
        example::line({{"closure", name}, {"command", cmd}, {"ok", "false"}});
        continue;
      }
      example::line({{"closure", name},
                     {"command", cmd},
                     {"ok", "true"},
                     {"pose", example::array({pose.h, pose.alpha, pose.beta})},
                     {"phi", example::array({phi[0], phi[1], phi[2]})}});
    }
  }
  return 0;
}
