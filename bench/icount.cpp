// Runs one operation of ops.hpp N times, for instruction counting under
// valgrind --tool=callgrind (bench/icount.py): the count of N2 runs minus the
// count of N1 runs, divided by N2 - N1, is the cost of one call, free of the
// set-up (input preparation, process start) that both runs share.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "ops.hpp"

using namespace swashplate;
using namespace swashplate::bench;

namespace {

template <class T>
int run(const std::string& op, long n) {
  static const Inputs<T> in;
  const Ops<T> o{in};
  volatile T sink = 0;
  for (long i = 0; i < n; ++i) {
    const int k = int(i & (kRing - 1));
    if (op == "servo_angles") sink = sink + o.servo_angles_op(k);
    else if (op == "mix_exact") sink = sink + o.mix_op(k, Variant::exact);
    else if (op == "mix_paper") sink = sink + o.mix_op(k, Variant::paper);
    else if (op == "blade_pitch_exact") sink = sink + o.blade_pitch_op(k, Variant::exact);
    else if (op == "blade_pitch_paper") sink = sink + o.blade_pitch_op(k, Variant::paper);
    else if (op == "track_pose") sink = sink + o.track_op(k);
    else if (op == "assembly_modes") sink = sink + o.assembly_modes_op(k);
    else if (op == "nr_jacobian") sink = sink + o.nr_jacobian_op(k);
    else if (op == "nr_bias") sink = sink + o.nr_bias_op(k);
    else if (op == "inverse_dynamics_exact") sink = sink + o.inverse_dynamics_op(k, Variant::exact);
    else if (op == "inverse_dynamics_paper") sink = sink + o.inverse_dynamics_op(k, Variant::paper);
    else if (op == "paper_example") sink = sink + o.paper_example_op(Variant::exact);
    else if (op == "none") sink = sink + T(k);
    else {
      std::fprintf(stderr, "icount: unknown operation '%s'\n", op.c_str());
      return 2;
    }
  }
  return 0;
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
