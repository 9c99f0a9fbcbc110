// libFuzzer target: the kinematics of the real-time core never produce a
// non-finite output behind an ok status, for any input, in double and float.
//
// Calls: servo_angles, blade_pitch (exact, paper), plate_pose and mix (both
// variants), track_pose, direct_kinematics, nr_jacobian, nr_bias,
// rotor_jacobian, rotor_bias. Input: a model selector, the model's bytes
// (fuzz_util.hpp) and the inputs as reals (fuzz_util.hpp, Bytes::real).
#include <cstddef>
#include <cstdint>

#include "fuzz_util.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/plate_kinematics.hpp"
#include "swashplate/core/rotor_kinematics.hpp"

namespace swashplate::fuzz {
namespace {

struct Inputs {
  double x[3], phi[3], seed[3], azimuth, xd[3], azimuth_rate, cmd[3];
  int max_iterations;
  bool consistent_phi;  // use servo_angles(x) instead of the arbitrary phi
};

Inputs read_inputs(Bytes& b) {
  Inputs in;
  in.x[0] = b.real(0.01), in.x[1] = b.real(0.3), in.x[2] = b.real(0.3);
  for (double& v : in.phi) v = b.real(0.5);
  in.seed[0] = b.real(0.01), in.seed[1] = b.real(0.3), in.seed[2] = b.real(0.3);
  in.azimuth = b.real(3.2);
  in.xd[0] = b.real(0.1), in.xd[1] = b.real(5), in.xd[2] = b.real(5);
  in.azimuth_rate = b.real(16);
  for (double& v : in.cmd) v = b.real(0.3);
  in.max_iterations = b.byte() % 41;
  in.consistent_phi = b.byte() & 1;
  return in;
}

const Inputs* current = nullptr;
int current_mode = 0;

void describe() {
  const Inputs& in = *current;
  std::fprintf(stderr, "model mode %d (0: Table 1)\n", current_mode);
  print_real("x.h", in.x[0]), print_real("x.alpha", in.x[1]), print_real("x.beta", in.x[2]);
  print_real("phi1", in.phi[0]), print_real("phi2", in.phi[1]), print_real("phi3", in.phi[2]);
  print_real("seed.h", in.seed[0]), print_real("seed.alpha", in.seed[1]), print_real("seed.beta", in.seed[2]);
  print_real("azimuth", in.azimuth);
  print_real("x_dot.h", in.xd[0]), print_real("x_dot.alpha", in.xd[1]), print_real("x_dot.beta", in.xd[2]);
  print_real("azimuth_rate", in.azimuth_rate);
  print_real("cmd.collective", in.cmd[0]), print_real("cmd.az0", in.cmd[1]), print_real("cmd.az90", in.cmd[2]);
  std::fprintf(stderr, "  max_iterations = %d, consistent_phi = %d\n", in.max_iterations, int(in.consistent_phi));
}

template <class T>
void run(const Model<T>& m, const Inputs& in) {
  const PlatePose<T> x{T(in.x[0]), T(in.x[1]), T(in.x[2])};
  const PlatePose<T> seed{T(in.seed[0]), T(in.seed[1]), T(in.seed[2])};
  const T az = T(in.azimuth), azd = T(in.azimuth_rate);
  const Vec3<T> xd(T(in.xd[0]), T(in.xd[1]), T(in.xd[2]));
  ServoAngles<T> phi;
  for (int i = 0; i < 3; ++i) phi[i] = T(in.phi[i]);

  const double mx = magnitude<T>({x.h, x.alpha, x.beta}), maz = magnitude<T>({az});
  const double mxd = magnitude<T>({xd[0], xd[1], xd[2], azd});
  const double mcmd = magnitude<T>({T(in.cmd[0]), T(in.cmd[1]), T(in.cmd[2])});
  const double mseed = magnitude<T>({seed.h, seed.alpha, seed.beta});
  double mphi = magnitude<T>({phi[0], phi[1], phi[2]});

  // Invalid parameters: every call must refuse.
  auto refuse = [&](const Status<T>& st, const char* call) {
    if (!m.valid && st.ok()) fail("ok status from an invalid model", call, scalar_name<T>());
  };

  ServoAngles<T> ik;
  Status<T> st = servo_angles(m, x, ik);
  check(st, "servo_angles", overflow_if_huge<T>(mx), ik.phi);
  refuse(st, "servo_angles");
  if (in.consistent_phi && st.ok()) {
    phi = ik;
    mphi = std::max(mx, magnitude<T>({phi[0], phi[1], phi[2]}));
  }

  for (Variant v : {Variant::exact, Variant::paper}) {
    BladePitch<T> bp;
    st = blade_pitch(m, x, az, v, bp);
    check(st, "blade_pitch", overflow_if_huge<T>(std::max(mx, maz)), bp.b1, bp.b2);
    refuse(st, "blade_pitch");

    PlatePose<T> pose;
    PoseTrig<T> trig{T(0), T(1), T(0), T(1), T(0)};  // written on success only
    const PitchCommand<T> cmd{T(in.cmd[0]), T(in.cmd[1]), T(in.cmd[2])};
    st = plate_pose(m, cmd, v, pose, &trig);
    // Known::paper_vertical_plate: see fuzz_util.hpp.
    const bool vertical = v == Variant::paper && trig.ca == T(0);
    const Known k_cmd = vertical ? Known::paper_vertical_plate : overflow_if_huge<T>(mcmd);
    check(st, "plate_pose", k_cmd, pose.vec(), trig.h, trig.ca, trig.sa, trig.cb, trig.sb);
    refuse(st, "plate_pose");

    ServoAngles<T> mixed;
    PlatePose<T> mixed_pose;
    st = mix(m, cmd, v, mixed, &mixed_pose);
    check(st, "mix", k_cmd, mixed.phi, mixed_pose.vec());
    refuse(st, "mix");

    Mat24<T> JR;
    st = rotor_jacobian(m, x, az, v, JR);
    check(st, "rotor_jacobian", overflow_if_huge<T>(std::max(mx, maz)), JR);
    refuse(st, "rotor_jacobian");

    Vec2<T> xiR;
    st = rotor_bias(m, x, az, v, xd, azd, xiR);
    check(st, "rotor_bias", overflow_if_huge<T>(std::max({mx, maz, mxd})), xiR);
    refuse(st, "rotor_bias");
  }

  PlatePose<T> tracked;
  int iterations = -1;
  st = track_pose(m, phi, seed, tracked, in.max_iterations, &iterations);
  check(st, "track_pose", overflow_if_huge<T>(std::max(mphi, mseed)), tracked.vec());
  refuse(st, "track_pose");
  if (st.ok() && (iterations < 0 || iterations > in.max_iterations))
    fail("iteration count outside [0, max_iterations]", "track_pose", scalar_name<T>());

  PlatePose<T> dk;
  st = direct_kinematics(m, phi, dk);
  check(st, "direct_kinematics", overflow_if_huge<T>(mphi), dk.vec());
  refuse(st, "direct_kinematics");

  Mat3<T> J;
  T cond = T(-1);
  st = nr_jacobian(m, x, phi, J, &cond);
  check(st, "nr_jacobian", overflow_if_huge<T>(std::max(mx, mphi)), J, cond);
  refuse(st, "nr_jacobian");

  Vec3<T> xi;
  st = nr_bias(m, x, phi, xd, xi);
  check(st, "nr_bias", overflow_if_huge<T>(std::max({mx, mphi, mxd})), xi);
  refuse(st, "nr_bias");
}

}  // namespace
}  // namespace swashplate::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace swashplate;
  using namespace swashplate::fuzz;
  Bytes b(data, size);
  const std::uint8_t sel = b.byte() % 8;
  const int mode = sel < 5 ? 0 : sel < 7 ? 1 : 2;  // mostly Table 1
  const Params p = params_from(b, mode);
  const Inputs in = read_inputs(b);
  current = &in, current_mode = mode, describe_inputs = describe;
  const Model<double> md(p);
  run(md, in);
  if (float_safe(p)) run(Model<float>(p), in);
  return 0;
}
