// Example 02: forward kinematics. Servo angles -> plate pose (the working
// assembly mode), its tilt angles, then the blade pitches over one rotor
// revolution in both rotating closures. JSON lines, as main.py.
#include <swashplate/core/direct_kinematics.hpp>
#include <swashplate/core/rotor_kinematics.hpp>
#include <swashplate/core/constants.hpp>
#include <swashplate/core/tilt.hpp>

#include <cmath>
#include <cstdio>

#include "../json_lines.hpp"

int main() {
  using namespace swashplate;
  const Model<double> model;
  const double pi = Constants<double>::pi;

  const double servo_sets[][3] = {{0.0, 0.0, 0.0}, {0.2, 0.2, 0.2}, {0.3, -0.1, 0.05}, {-0.2, 0.25, -0.3}};
  for (const auto& set : servo_sets) {
    ServoAngles<double> phi;
    phi.phi << set[0], set[1], set[2], 0.0;
    PlatePose<double> pose;
    const Status<double> s = direct_kinematics(model, phi, pose);
    if (!s) {
      std::fprintf(stderr, "direct kinematics failed: %s\n", to_string(s.error));
      return 1;
    }
    const TiltAngles<double> tilt = tilt_angles(model, pose);
    example::line({{"phi", example::array({set[0], set[1], set[2]})},
                   {"pose", example::array({pose.h, pose.alpha, pose.beta})},
                   {"tilt", example::array({tilt.sigma_z, tilt.sigma_x})}});
    for (int k = 0; k < 12; ++k) {
      const double azimuth = k * pi / 6;  // every 30 degrees
      BladePitch<double> exact, paper;
      if (!blade_pitch(model, pose, azimuth, Closure::exact, exact) ||
          !blade_pitch(model, pose, azimuth, Closure::paper, paper)) {
        std::fprintf(stderr, "blade pitch failed\n");
        return 1;
      }
      example::line({{"azimuth", example::num(azimuth)},
                     {"exact", example::array({exact[0], exact[1]})},
                     {"paper", example::array({paper[0], paper[1]})}});
    }
  }
  return 0;
}
