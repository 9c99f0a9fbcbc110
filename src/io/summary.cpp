// The mechanism summary for people (summary.hpp).
#include "swashplate/io/summary.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include "swashplate/core/constants.hpp"
#include "swashplate/core/mechanism_points.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/plate_kinematics.hpp"
#include "swashplate/io/templates.hpp"
#include "swashplate/stacks/rotorflight.hpp"

namespace swashplate {

namespace {


double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

// A level plate at height h: every servo reaches and stays within its travel.
// 0 if so, else the first servo (1-based) that does not.
int level_fails(const Model<double>& m, double h) {
  ServoAngles<double> phi;
  const Status<double> s = servo_angles(m, PlatePose<double>{h, 0, 0}, phi);
  if (!s) return s.index > 0 ? s.index : 1;
  for (int i = 0; i < m.servo_count; ++i)
    if (phi[i] < m.servo[i].travel_min || phi[i] > m.servo[i].travel_max) return i + 1;
  return 0;
}

// From h = 0 toward `dir` (+1 up, -1 down): the last height that works, to
// 1e-9 m, and the servo that ends the range. Steps of 0.5 mm, then bisection.
double height_limit(const Model<double>& m, double dir, int& servo) {
  double ok = 0, bad = 0;
  const double step = 5e-4, span = 1.0;
  servo = 0;
  for (double h = step; h <= span; h += step)
    if (int f = level_fails(m, dir * h)) {
      bad = h, servo = f;
      break;
    } else {
      ok = h;
    }
  if (servo == 0) return dir * ok;
  for (int it = 0; it < 60 && bad - ok > 1e-10; ++it) {
    const double mid = 0.5 * (ok + bad);
    if (int f = level_fails(m, dir * mid)) bad = mid, servo = f;
    else ok = mid;
  }
  return dir * ok;
}

// Rotorflight's nearest 3-servo swash type: each of CP120, CP135, CP140 with
// and without each direction flip, its servos matched to ours by
// stacks::nearest_wiring (the largest azimuth difference); the least wins.
void nearest_rotorflight(MechanismSummary& s) {
  namespace rf = stacks::rotorflight;
  if (s.servo_count != 3) return;
  stacks::Mechanism mech;
  mech.servo_count = 3;
  for (int i = 0; i < 3; ++i) mech.azimuth[std::size_t(i)] = s.servo[i].azimuth;
  double best = std::numeric_limits<double>::infinity();
  const std::pair<rf::SwashType, const char*> types[] = {
      {rf::SwashType::cp120, "CP120"}, {rf::SwashType::cp135, "CP135"}, {rf::SwashType::cp140, "CP140"}};
  for (const auto& [type, name] : types)
    for (int flips = 0; flips < 4; ++flips) {
      rf::Params q;
      q.swash_type = type;
      q.pitch.rate = (flips & 1) ? -std::fabs(q.pitch.rate) : std::fabs(q.pitch.rate);
      q.roll.rate = (flips & 2) ? -std::fabs(q.roll.rate) : std::fabs(q.roll.rate);
      const stacks::ServoLayout l = rf::layout(q);
      stacks::Wiring w;
      const double miss = stacks::nearest_wiring(l, mech, w);
      if (!(miss < best - 1e-12)) continue;
      best = miss;
      s.rotorflight_type = name;
      s.rotorflight_pitch_flip = (flips & 1) != 0;
      s.rotorflight_roll_flip = (flips & 2) != 0;
      s.rotorflight_mismatch = miss;
      for (int j = 0; j < 3; ++j) {
        s.servo[w[std::size_t(j)]].rotorflight_servo = j + 1;
        s.servo[w[std::size_t(j)]].rotorflight_azimuth = l.azimuth[std::size_t(j)];
      }
    }
}

}  // namespace

bool summarise(const Params& p, MechanismSummary& out, std::string& why) {
  const Model<double> m(p);
  if (!m.valid) {
    why = "the description is not valid (swash params --check FILE says why)";
    return false;
  }
  MechanismSummary s;
  s.servo_count = m.servo_count;
  s.blades = m.rotor.blades;
  s.clockwise = p.rotor.rotation == Rotation::cw;
  MechanismPoints<double> pts;
  const Status<double> st = mechanism_points(m, PlatePose<double>{}, m.phi_ref, 0.0, Closure::exact, pts);
  if (!st) {
    why = "the design pose cannot be placed";
    return false;
  }
  for (int i = 0; i < m.servo_count; ++i) {
    ServoSummary& v = s.servo[i];
    const Vec3<double>& b = p.servo[i].ball;
    v.azimuth = std::atan2(0.0 - b[2], b[0]);  // +0 - (+0) = +0: 180 deg, not -180
    // Clockwise from the nose seen from above: the negative of ours.
    v.ardupilot_pos = wrap(-v.azimuth);
    if (v.ardupilot_pos <= -kPi) v.ardupilot_pos += 2 * kPi;
    v.px4_angle = std::fmod(-v.azimuth + 4 * kPi, 2 * kPi);
    if (v.px4_angle >= 2 * kPi - 1e-15) v.px4_angle = 0;
    v.phi_ref = m.phi_ref[i];
    const ServoPoints<double>& q = pts.servo[i];
    const Vec3<double> rod = q.plate_ball - q.arm_ball, arm = q.arm_ball - q.centre;
    v.rod_tilt = std::atan2(std::hypot(rod[0], rod[2]), rod[1]);
    v.arm_rod_angle = std::atan2(arm.cross(rod).norm(), arm.dot(rod));
    v.travel_below = m.phi_ref[i] - p.servo[i].travel_min;
    v.travel_above = p.servo[i].travel_max - m.phi_ref[i];
  }
  double theta = 0;
  if (!level_pitch(m, 0.0, theta)) {
    why = "the pitch links do not reach at the design pose";
    return false;
  }
  s.design_collective = theta;
  {
    const double sg = s.clockwise ? -1.0 : 1.0;
    const Vec3<double>& u = p.rotor.blade.feathering_axis;
    s.blade_azimuth = std::atan2(-sg * u[2], sg * u[0]);
  }
  s.height_max = height_limit(m, 1.0, s.height_max_servo);
  s.height_min = height_limit(m, -1.0, s.height_min_servo);
  // The nearest template: same servo count, the permutation of our servos
  // that best matches its azimuths.
  double best = 1e9;
  for (const MechanismTemplate& t : mechanism_templates()) {
    const Params q = t.build();
    if (q.servo_count != p.servo_count) continue;
    std::array<int, kMaxServos> perm{0, 1, 2, 3};
    const int n = p.servo_count;
    do {
      double sum = 0;
      for (int i = 0; i < n; ++i) {
        const Vec3<double>& a = q.servo[i].ball;
        const double d = wrap(std::atan2(-a[2], a[0]) - s.servo[perm[i]].azimuth);
        sum += d * d;
      }
      const double rms = std::sqrt(sum / n);
      if (rms < best - 1e-12) best = rms, s.nearest_template = std::string(t.name);
    } while (std::next_permutation(perm.begin(), perm.begin() + n));
  }
  s.nearest_rms = best;
  nearest_rotorflight(s);
  out = s;
  return true;
}

std::string summary_text(const MechanismSummary& s, const std::string& name) {
  const double deg = 1 / kDeg;
  std::string t;
  char buf[256];
  std::snprintf(buf, sizeof buf, "Mechanism: %s; %d servos, %d blades, rotor turning %s seen from above.\n",
                name.c_str(), s.servo_count, s.blades, s.clockwise ? "clockwise" : "counter-clockwise");
  t += buf;
  t += "Azimuths: ours counter-clockwise from the nose seen from above (90 deg = left); ArduPilot H_SW_H3_SVn_POS and\n"
       "PX4 CA_SP0_ANGn clockwise from the nose. At the design pose (plate level at its height, phi = phi_ref):\n";
  std::snprintf(buf, sizeof buf, "%-6s %10s %11s %9s %12s %11s %14s %15s %20s\n", "servo", "azimuth", "ArduPilot",
                "PX4", "Rotorflight", "phi_ref", "rod from", "arm to rod", "travel left");
  t += buf;
  std::snprintf(buf, sizeof buf, "%-6s %10s %11s %9s %12s %11s %14s %15s %20s\n", "", "(deg)", "POS (deg)",
                "ANG (deg)", "servo", "(deg)", "vertical (deg)", "(deg; 90 square)", "below / above (deg)");
  t += buf;
  for (int i = 0; i < s.servo_count; ++i) {
    const ServoSummary& v = s.servo[i];
    char travel[64];
    std::snprintf(travel, sizeof travel, "%.2f / %.2f", v.travel_below * deg, v.travel_above * deg);
    char rf[16] = "-";
    if (v.rotorflight_servo > 0) std::snprintf(rf, sizeof rf, "%d", v.rotorflight_servo);
    std::snprintf(buf, sizeof buf, "%-6d %10.2f %11.2f %9.2f %12s %11.4f %14.2f %15.2f %20s\n", i + 1,
                  v.azimuth * deg + 0.0, v.ardupilot_pos * deg + 0.0, v.px4_angle * deg + 0.0, rf,
                  v.phi_ref * deg + 0.0, v.rod_tilt * deg, v.arm_rod_angle * deg, travel);
    t += buf;
  }
  if (!s.rotorflight_type.empty()) {
    std::snprintf(buf, sizeof buf,
                  "Rotorflight: no servo angles; swash_type %s puts its servos within %.2f deg of ours (servo numbers "
                  "above)%s%s\n",
                  s.rotorflight_type.c_str(), s.rotorflight_mismatch * deg,
                  s.rotorflight_pitch_flip ? ", pitch rate negative" : "",
                  s.rotorflight_roll_flip ? ", roll rate negative" : "");
    t += buf;
  } else {
    t += "Rotorflight: no swash type for this servo count\n";
  }
  const double collective = std::abs(s.design_collective * deg) < 5e-4 ? 0.0 : s.design_collective * deg;
  std::snprintf(buf, sizeof buf, "Design collective (blade pitch at the design pose): %.3f deg\n", collective);
  t += buf;
  std::snprintf(buf, sizeof buf, "Blade 1 at theta_t = 0: azimuth %.2f deg (ours)\n", s.blade_azimuth * deg + 0.0);
  t += buf;
  std::snprintf(buf, sizeof buf,
                "Level plate height range: %+.2f mm to %+.2f mm from the design pose (ended by servo %d below, servo %d "
                "above: travel or pushrod)\n",
                s.height_min * 1e3 + 0.0, s.height_max * 1e3 + 0.0, s.height_min_servo, s.height_max_servo);
  t += buf;
  if (!s.nearest_template.empty()) {
    std::snprintf(buf, sizeof buf, "Resembles the template %s (servo azimuths within %.2f deg RMS)\n",
                  s.nearest_template.c_str(), s.nearest_rms * deg);
    t += buf;
  }
  return t;
}

}  // namespace swashplate
