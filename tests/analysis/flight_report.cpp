// The flight-tool numbers on the Table 1 mechanism with the default grids
// (docs/flight.md "Measured"): one JSON object on stdout, SI units plus the
// same angles in degrees where a person reads them. Each block is one
// library call, as the CLI commands will make it.
//   flight_report [--dynamic]   (--dynamic: also servo rates and accelerations)
#include <cmath>
#include <cstdio>
#include <cstring>

#include "swashplate/analysis/mixer_comparison.hpp"
#include "swashplate/core/pitch_curve.hpp"
#include "swashplate/analysis/servo_sizing.hpp"
#include "swashplate/analysis/cyclic_workspace.hpp"

using namespace swashplate;

namespace {
double deg(double r) { return r / kDeg; }

void law(const char* name, const LawSummary& s, const MixerComparison& c, bool last) {
  const MixerComparisonRow& w = c.rows[std::size_t(s.row)];
  std::printf(
      "    \"%s\": {\"error_max_deg\": %.4f, \"rows\": %ld, \"outside_travel\": %ld, "
      "\"worst_command_deg\": [%.2f, %.2f, %.2f], \"collective_from_cyclic_deg\": %.4f, "
      "\"cyclic_from_collective_deg\": %.4f}%s\n",
      name, deg(s.error_max), s.rows, s.outside_travel, deg(w.command.collective), deg(w.command.az0),
      deg(w.command.az90), deg(s.collective_from_cyclic), deg(s.cyclic_from_collective), last ? "" : ",");
}

void sizing(const char* name, const ServoSizing& r, bool last) {
  std::printf("  \"%s\": {\"states\": %ld, \"unreachable_commands\": %ld, \"failed\": %ld, "
              "\"rate_max\": %g, \"accel_max\": %g, \"servos\": [\n",
              name, r.states, r.unreachable_commands, r.failed, r.grid.servo_rate_max, r.grid.servo_accel_max);
  for (int i = 0; i < r.servo_count; ++i) {
    const ServoWorst& w = r.servo[i];
    const SizingState& s = w.state;
    std::printf("    {\"servo\": %d, \"torque_Nm\": %.4f, \"torque_kgcm\": %.3f, \"collective_deg\": %.1f, "
                "\"cyclic_deg\": %.1f, \"direction_deg\": %.0f, \"rpm\": %.0f, \"azimuth_deg\": %.0f, "
                "\"loads_Nm\": [%.2f, %.2f], \"servo_rate\": [%g, %g, %g], \"servo_accel\": [%g, %g, %g]}%s\n",
                i + 1, w.torque, w.torque_kgcm, deg(s.command.collective), deg(s.cyclic), deg(s.direction), s.rpm,
                deg(s.azimuth), s.loads[0], s.loads[1], s.servo_rate[0], s.servo_rate[1], s.servo_rate[2],
                s.servo_accel[0], s.servo_accel[1], s.servo_accel[2], i == r.servo_count - 1 ? "" : ",");
  }
  std::printf("  ]}%s\n", last ? "" : ",");
}
}  // namespace

int main(int argc, char** argv) {
  const bool dynamic = argc > 1 && std::strcmp(argv[1], "--dynamic") == 0;
  const Model<double> m;
  std::printf("{\n");

  // swash compare-mixers
  MixerComparison c;
  if (!compare_mixers(m, CompareOptions{}, c)) return 1;
  const Eigen::Matrix<double, 4, 3> f = c.law.flight_coefficients();
  std::printf("  \"compare_mixers\": {\n    \"grid_deg\": {\"collective\": %.0f, \"cyclic\": %.0f, \"rows\": %zu},\n",
              deg(c.options.collective_max), deg(c.options.cyclic_max), c.rows.size());
  std::printf("    \"flight_coefficients\": [[%.5f, %.5f, %.5f], [%.5f, %.5f, %.5f], [%.5f, %.5f, %.5f]],\n", f(0, 0),
              f(0, 1), f(0, 2), f(1, 0), f(1, 1), f(1, 2), f(2, 0), f(2, 1), f(2, 2));
  const PlateDrop& d = c.plate_drop.back();
  std::printf("    \"plate_drop_at_full_cyclic_mm\": {\"cyclic_deg\": %.1f, \"exact\": %.4f, \"linear\": [%.4f, %.4f], "
              "\"linear_arm\": [%.4f, %.4f], \"linear_arm_horn\": [%.4f, %.4f]},\n",
              deg(d.cyclic), d.h_exact * 1e3, d.h_linear_min * 1e3, d.h_linear_max * 1e3, d.h_arm_min * 1e3,
              d.h_arm_max * 1e3, d.h_arm_horn_min * 1e3, d.h_arm_horn_max * 1e3);
  law("exact", c.exact, c, false);
  law("linear", c.linear, c, false);
  law("linear_arm", c.linear_arm, c, false);
  law("linear_arm_horn", c.linear_arm_horn, c, true);
  std::printf("  },\n");

  // swash workspace
  CyclicWorkspace w;
  if (!cyclic_workspace(m, WorkspaceOptions{}, w)) return 1;
  std::printf("  \"workspace\": {\"collective_deg\": [%.3f, %.3f], \"collective_limits\": [\"%s %d\", \"%s %d\"],\n",
              deg(w.collective.min), deg(w.collective.max), to_string(w.collective.at_min.kind),
              w.collective.at_min.index, to_string(w.collective.at_max.kind), w.collective.at_max.index);
  std::printf("    \"zero_collective_cyclic_deg\": {\"min\": %.3f, \"min_direction_deg\": %.0f, \"min_limit\": \"%s %d\", "
              "\"max\": %.3f, \"max_direction_deg\": %.0f, \"max_limit\": \"%s %d\"},\n",
              deg(w.zero_min.max_cyclic), deg(w.zero_min.direction), to_string(w.zero_min.active.kind),
              w.zero_min.active.index, deg(w.zero_max.max_cyclic), deg(w.zero_max.direction),
              to_string(w.zero_max.active.kind), w.zero_max.active.index);
  std::printf("    \"zero_collective_by_direction_deg\": [");
  for (std::size_t k = 0; k < w.zero.size(); k += 6)
    std::printf("%s[%.0f, %.3f]", k ? ", " : "", deg(w.zero[k].direction), deg(w.zero[k].max_cyclic));
  double lo = 1e9, hi = 0;
  for (const CyclicLimit& r : w.rows) lo = std::fmin(lo, r.max_cyclic), hi = std::fmax(hi, r.max_cyclic);
  std::printf("],\n    \"table_cyclic_deg\": [%.3f, %.3f]},\n", deg(lo), deg(hi));

  // swash pitch-curve (10 deg collective, 8 deg cyclic at 30 deg)
  const PitchCommand<double> pc{10 * kDeg, 10 * kDeg + 8 * kDeg * std::cos(M_PI / 6), 10 * kDeg + 8 * kDeg * std::sin(M_PI / 6)};
  PitchHarmonics<double> h;
  if (!pitch_curve(m, pc, 72, nullptr, h)) return 1;
  std::printf("  \"pitch_curve\": {\"command_deg\": {\"collective\": 10, \"cyclic\": 8, \"phase\": 30}, "
              "\"delivered_deg\": {\"collective\": %.4f, \"cyclic\": %.4f, \"phase\": %.4f, \"h2\": %.5f, \"h3\": %.5f, "
              "\"higher_rms\": %.5f}},\n",
              deg(h.collective), deg(h.cyclic_amplitude), deg(h.cyclic_phase), deg(h.amplitude[2]),
              deg(h.amplitude[3]), deg(h.higher_rms));

  // swash servo-loads
  ServoSizing s;
  if (!size_servos(m, SizingGrid{}, s)) return 1;
  sizing("servo_loads", s, !dynamic);
  if (dynamic) {
    SizingGrid g;
    g.servo_rate_max = 10.0;    // rad/s: 60 deg in 0.1 s
    g.servo_accel_max = 1000.0; // rad/s^2: that speed in 10 ms
    ServoSizing sd;
    if (!size_servos(m, g, sd)) return 1;
    sizing("servo_loads_dynamic", sd, true);
  }
  std::printf("}\n");
  return 0;
}
