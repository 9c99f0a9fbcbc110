// The paper's numerical example (docs/model.md section 6): servo angles
// phi1 = 0.4 sin(13t) cos(12t), phi2 = 0.5 sin(15t) cos(11t), phi3 = 0.3 sin(7t),
// rotor azimuth theta_t = 5 pi t (150 rpm), t in [0, 2] s at 1 ms.
#pragma once

#include <cmath>

#include "swashplate/core/types.hpp"

namespace swashplate::test {

inline constexpr int kPaperSamples = 2001;  // t = 0, 1 ms, ..., 2 s
inline constexpr double kPaperStep = 1e-3;  // s

inline ServoAngles<double> paper_servo(double t) {
  ServoAngles<double> p;
  p[0] = 0.4 * std::sin(13 * t) * std::cos(12 * t);
  p[1] = 0.5 * std::sin(15 * t) * std::cos(11 * t);
  p[2] = 0.3 * std::sin(7 * t);
  return p;
}

inline double paper_azimuth(double t) { return 5 * 3.14159265358979323846 * t; }

}  // namespace swashplate::test
