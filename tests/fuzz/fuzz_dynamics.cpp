// libFuzzer target: inverse_dynamics (and dependent_motion) never return
// non-finite torques or motion behind an ok status, in double and float.
#include <cstddef>
#include <cstdint>

#include "fuzz_util.hpp"
#include "swashplate/core/dynamics.hpp"

namespace swashplate::fuzz {
namespace {

struct Inputs {
  double q[4], qd[4], qdd[4], loads[2], seed[3];
};

Inputs read_inputs(Bytes& b) {
  Inputs in;
  for (int k = 0; k < 3; ++k) in.q[k] = b.real(0.5);
  in.q[3] = b.real(3.2);
  for (int k = 0; k < 3; ++k) in.qd[k] = b.real(5);
  in.qd[3] = b.real(16);
  for (int k = 0; k < 3; ++k) in.qdd[k] = b.real(100);
  in.qdd[3] = b.real(10);
  for (double& v : in.loads) v = b.real(0.6);
  in.seed[0] = b.real(0.01), in.seed[1] = b.real(0.3), in.seed[2] = b.real(0.3);
  return in;
}

const Inputs* current = nullptr;
int current_mode = 0;

void describe() {
  const Inputs& in = *current;
  std::fprintf(stderr, "model mode %d (0: Table 1)\n", current_mode);
  const char* q[4] = {"q.phi1", "q.phi2", "q.phi3", "q.theta_t"};
  const char* qd[4] = {"qd.phi1", "qd.phi2", "qd.phi3", "qd.theta_t"};
  const char* qdd[4] = {"qdd.phi1", "qdd.phi2", "qdd.phi3", "qdd.theta_t"};
  for (int k = 0; k < 4; ++k) print_real(q[k], in.q[k]);
  for (int k = 0; k < 4; ++k) print_real(qd[k], in.qd[k]);
  for (int k = 0; k < 4; ++k) print_real(qdd[k], in.qdd[k]);
  print_real("M_b1", in.loads[0]), print_real("M_b2", in.loads[1]);
  print_real("seed.h", in.seed[0]), print_real("seed.alpha", in.seed[1]), print_real("seed.beta", in.seed[2]);
}

template <class T>
bool motion_finite(const DependentMotion<T>& d) {
  return d.pose.vec().allFinite() && d.x_dot.allFinite() && d.x_ddot.allFinite() && std::isfinite(d.pitch.b1) &&
         std::isfinite(d.pitch.b2) && d.pitch_dot.allFinite() && d.pitch_ddot.allFinite();
}

template <class T>
bool torques_finite(const Torques<T>& t) {
  return t.tau.allFinite() && std::isfinite(t.tau_t);
}

template <class T>
void run(const Model<T>& m, const Inputs& in) {
  MechanismState<T> s;
  for (int k = 0; k < 4; ++k) s.q[k] = T(in.q[k]), s.qd[k] = T(in.qd[k]), s.qdd[k] = T(in.qdd[k]);
  const BladeMoments<T> loads{T(in.loads[0]), T(in.loads[1])};
  const PlatePose<T> seed{T(in.seed[0]), T(in.seed[1]), T(in.seed[2])};
  double mag = std::max(magnitude<T>({loads.b1, loads.b2}), magnitude<T>({seed.h, seed.alpha, seed.beta}));
  for (int k = 0; k < 4; ++k) mag = std::max({mag, magnitude<T>({s.q[k], s.qd[k], s.qdd[k]})});
  const Known known = overflow_if_huge<T>(mag);
  auto verdict = [&](bool finite, const char* what, const char* call) {
    if (!finite) violation(known, what, call, scalar_name<T>());
  };
  for (Variant v : {Variant::exact, Variant::paper}) {
    InverseDynamics<T> out;
    Status<T> st = inverse_dynamics(m, s, loads, v, out, seed);
    if (st.ok()) {
      bool ok = torques_finite(out.total) && motion_finite(out.motion);
      for (int p = 0; p < kPartCount; ++p) ok = ok && torques_finite(out.inertia[p]) && torques_finite(out.gravity[p]);
      verdict(ok, "ok status with non-finite torques or motion", "inverse_dynamics");
      if (!m.valid) fail("ok status from an invalid model", "inverse_dynamics", scalar_name<T>());
    } else {
      check(st, "inverse_dynamics", known);
    }

    DependentMotion<T> d;
    st = dependent_motion(m, s, v, d, seed);
    if (st.ok()) verdict(motion_finite(d), "ok status with non-finite motion", "dependent_motion");
    if (st.ok() && !m.valid) fail("ok status from an invalid model", "dependent_motion", scalar_name<T>());
    check(st, "dependent_motion", known);
  }
}

}  // namespace
}  // namespace swashplate::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace swashplate;
  using namespace swashplate::fuzz;
  Bytes b(data, size);
  const std::uint8_t sel = b.byte() % 8;
  const int mode = sel < 5 ? 0 : sel < 7 ? 1 : 2;
  const Params p = params_from(b, mode);
  const Inputs in = read_inputs(b);
  current = &in, current_mode = mode, describe_inputs = describe;
  run(Model<double>(p), in);
  if (float_safe(p)) run(Model<float>(p), in);
  return 0;
}
