// Example 03: servo loads along a trajectory, the paper's example sampled
// every 50 ms: the complete model, the simplified model (blade loads only),
// inertia and gravity alone, and a summary of each body's RMS share. JSON
// lines, as main.py.
#include <swashplate/analysis/simulation.hpp>

#include <cmath>
#include <cstdio>
#include <string>

#include "../json_lines.hpp"

int main() {
  using namespace swashplate;
  const Model<double> model;
  Scenario sc = Scenario::paper();
  sc.dt = 0.05;  // 41 samples over [0, 2] s

  double sum_sq[kPartCount][3] = {};
  double peak[3] = {0, 0, 0};
  long n = 0;
  long failed = -1;
  const Status<double> s = run_scenario(
      model, sc, Closure::exact,
      [&](const SampleResult<double>& r) {
        const InverseDynamics<double>& d = r.dynamics;
        const Torques<double> simple = d.simplified(), inertial = d.without_loads();
        example::line({{"t", example::num(r.t)},
                       {"tau", example::array({d.total.tau[0], d.total.tau[1], d.total.tau[2]})},
                       {"tau_t", example::num(d.total.tau_t)},
                       {"simplified", example::array({simple.tau[0], simple.tau[1], simple.tau[2]})},
                       {"without_loads", example::array({inertial.tau[0], inertial.tau[1], inertial.tau[2]})}});
        for (int p = 0; p < kPartCount; ++p)
          for (int i = 0; i < 3; ++i) sum_sq[p][i] += d.part(Part(p)).tau[i] * d.part(Part(p)).tau[i];
        for (int i = 0; i < 3; ++i) peak[i] = std::fmax(peak[i], std::fabs(d.total.tau[i]));
        ++n;
        return true;
      },
      &failed);
  if (!s) {
    std::fprintf(stderr, "sample %ld failed: %s\n", failed, to_string(s.error));
    return 1;
  }
  std::string rms = "{";
  for (int p = 0; p < kPartCount; ++p) {
    if (p) rms += ", ";
    rms += '"';
    rms += to_string(Part(p));
    rms += "\": ";
    rms += example::array({std::sqrt(sum_sq[p][0] / n), std::sqrt(sum_sq[p][1] / n), std::sqrt(sum_sq[p][2] / n)});
  }
  example::line({{"samples", std::to_string(n)},
                 {"peak_tau", example::array({peak[0], peak[1], peak[2]})},
                 {"rms_share", rms + "}"}});
  return 0;
}
