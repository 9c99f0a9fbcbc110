// Runs one operation of ops.hpp N times, for instruction counting under
// valgrind --tool=callgrind (bench/icount.py): the count of N2 runs minus the
// count of N1 runs, divided by N2 - N1, is the cost of one call, free of the
// set-up (input preparation, process start) that both runs share.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "ops.hpp"
#include "swashplate/io/templates.hpp"

using namespace swashplate;
using namespace swashplate::bench;

namespace {

template <class T, class F>
int repeat(long n, F&& f) {
  volatile T sink = 0;
  for (long i = 0; i < n; ++i) sink = sink + f(int(i & (kRing - 1)));
  return 0;
}

// SWASHPLATE_BENCH_TEMPLATE=NAME measures on a template of io/templates.hpp
// instead of Table 1 (the states then follow the exact mixer).
template <class T>
const Inputs<T>& inputs() {
  static const Inputs<T> in = [] {
    const char* name = std::getenv("SWASHPLATE_BENCH_TEMPLATE");
    Params p;
    if (name && *name && std::string(name) != "table1" && mechanism_template(name, p)) return Inputs<T>(p, false);
    return Inputs<T>();
  }();
  return in;
}

template <class T>
int run(const std::string& op, long n) {
  const Inputs<T>& in = inputs<T>();
  const Ops<T> o{in};
  // Dispatch once, outside the counted loop.
  if (op == "servo_angles") return repeat<T>(n, [&](int k) { return o.servo_angles_op(k); });
  if (op == "mix_exact") return repeat<T>(n, [&](int k) { return o.mix_op(k, Closure::exact); });
  if (op == "mix_harmonic") return repeat<T>(n, [&](int k) { return o.mix_harmonic_op(k); });
  if (op == "mix_paper") return repeat<T>(n, [&](int k) { return o.mix_op(k, Closure::paper); });
  if (op == "linear_mix") return repeat<T>(n, [&](int k) { return o.linear_mix_op(k, ArmCorrection::none); });
  if (op == "linear_mix_asin") return repeat<T>(n, [&](int k) { return o.linear_mix_op(k, ArmCorrection::asin); });
  if (op == "blade_pitch_exact") return repeat<T>(n, [&](int k) { return o.blade_pitch_op(k, Closure::exact); });
  if (op == "blade_pitch_paper") return repeat<T>(n, [&](int k) { return o.blade_pitch_op(k, Closure::paper); });
  if (op == "track_pose") return repeat<T>(n, [&](int k) { return o.track_op(k); });
  if (op == "assembly_modes") return repeat<T>(n, [&](int k) { return o.assembly_modes_op(k); });
  if (op == "servo_jacobian") return repeat<T>(n, [&](int k) { return o.servo_jacobian_op(k); });
  if (op == "servo_bias") return repeat<T>(n, [&](int k) { return o.servo_bias_op(k); });
  if (op == "inverse_dynamics_exact") return repeat<T>(n, [&](int k) { return o.inverse_dynamics_op(k, Closure::exact); });
  if (op == "inverse_dynamics_paper") return repeat<T>(n, [&](int k) { return o.inverse_dynamics_op(k, Closure::paper); });
  if (op == "inverse_torques") return repeat<T>(n, [&](int k) { return o.inverse_torques_op(k); });
  if (op == "paper_example") return repeat<T>(n, [&](int) { return o.paper_example_op(Closure::exact); });
  if (op == "none") return repeat<T>(n, [&](int k) { return T(k); });
  std::fprintf(stderr, "icount: unknown operation '%s'\n", op.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4 || (std::strcmp(argv[2], "double") != 0 && std::strcmp(argv[2], "float") != 0)) {
    std::fprintf(stderr, "usage: icount OPERATION double|float N\n");
    return 2;
  }
  const long n = std::strtol(argv[3], nullptr, 10);
  return std::strcmp(argv[2], "double") == 0 ? run<double>(argv[1], n) : run<float>(argv[1], n);
}
