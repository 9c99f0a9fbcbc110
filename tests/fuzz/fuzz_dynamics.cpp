// libFuzzer target: inverse_dynamics and dependent_motion, on any mechanism
// (fuzz_util.hpp), with and without a TrackingSeed, both closures, double and
// float, never return non-finite torques or motion behind an ok status.
//
// Properties: a failure (its amount never NaN), or finite torques (the total
// and every body's inertia and gravity share) and finite motion, zero past
// the model's n servos and n_b blades; an invalid model refuses both calls;
// a valid model without mass data makes inverse_dynamics fail with
// no_mass_data (and only that); the paper closure on another rotor is never
// ok; inverse_dynamics' motion is dependent_motion's, bit for bit; and the
// torques balance: the parts sum to the total.
//
// Input (after the model's bytes): reals pose[3] (a pose the servo angles
// may be taken from), phi[4], phi_dot[4], phi_ddot[4], azimuth,
// azimuth_rate, azimuth_accel, loads[8], seed pose[3], seed phi[4],
// guess[3]; then a flags byte: bit 0: phi = servo_angles(pose) (an assembled
// state); bits 1-2: the tracking seed (0 none, 1 the previous sample
// (direct_kinematics of the seed's phi), 2 the seed as read, 3 the previous
// sample with the guess); bit 3: the float model from build_model<float>
// (the C API's), instead of the cast double model.
#include <cstddef>
#include <cstdint>

#include "fuzz_util.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/dynamics.hpp"
#include "swashplate/core/plate_kinematics.hpp"

namespace swashplate::fuzz {
namespace {

struct Inputs {
  double pose[3], phi[4], phi_dot[4], phi_ddot[4], azimuth, azimuth_rate, azimuth_accel, loads[8];
  double seed_pose[3], seed_phi[4], guess[3];
  std::uint8_t flags;
  bool consistent_phi() const { return flags & 1; }
  int seed_kind() const { return (flags >> 1) & 3; }
  bool float_built() const { return flags & 8; }
};

Inputs read_inputs(Bytes& b) {
  Inputs in;
  in.pose[0] = b.real(0.01), in.pose[1] = b.real(0.3), in.pose[2] = b.real(0.3);
  for (double& v : in.phi) v = b.real(0.5);
  for (double& v : in.phi_dot) v = b.real(5);
  for (double& v : in.phi_ddot) v = b.real(100);
  in.azimuth = b.real(3.2);
  in.azimuth_rate = b.real(160);
  in.azimuth_accel = b.real(10);
  for (double& v : in.loads) v = b.real(0.6);
  in.seed_pose[0] = b.real(0.01), in.seed_pose[1] = b.real(0.3), in.seed_pose[2] = b.real(0.3);
  for (double& v : in.seed_phi) v = b.real(0.5);
  in.guess[0] = b.real(0.01), in.guess[1] = b.real(0.3), in.guess[2] = b.real(0.3);
  in.flags = b.byte();
  return in;
}

const Inputs* current = nullptr;
const Params* current_params = nullptr;
int current_mode = 0;

void describe() {
  const Inputs& in = *current;
  print_params(*current_params, current_mode);
  char n[24];
  print_real("pose.h", in.pose[0]), print_real("pose.alpha", in.pose[1]), print_real("pose.beta", in.pose[2]);
  for (int i = 0; i < 4; ++i) std::snprintf(n, sizeof n, "phi%d", i + 1), print_real(n, in.phi[i]);
  for (int i = 0; i < 4; ++i) std::snprintf(n, sizeof n, "phi_dot%d", i + 1), print_real(n, in.phi_dot[i]);
  for (int i = 0; i < 4; ++i) std::snprintf(n, sizeof n, "phi_ddot%d", i + 1), print_real(n, in.phi_ddot[i]);
  print_real("azimuth", in.azimuth), print_real("azimuth_rate", in.azimuth_rate);
  print_real("azimuth_accel", in.azimuth_accel);
  for (int k = 0; k < 8; ++k) std::snprintf(n, sizeof n, "load%d", k + 1), print_real(n, in.loads[k]);
  print_real("seed.h", in.seed_pose[0]), print_real("seed.alpha", in.seed_pose[1]);
  print_real("seed.beta", in.seed_pose[2]);
  for (int i = 0; i < 4; ++i) std::snprintf(n, sizeof n, "seed.phi%d", i + 1), print_real(n, in.seed_phi[i]);
  print_real("guess.h", in.guess[0]), print_real("guess.alpha", in.guess[1]), print_real("guess.beta", in.guess[2]);
  std::fprintf(stderr, "  flags = 0x%02x\n", unsigned(in.flags));
}

template <class V>
bool tail_zero(const V& v, int used) {
  for (int r = used; r < int(v.size()); ++r)
    if (v[r] != 0) return false;
  return true;
}

template <class T>
bool motion_finite(const DependentMotion<T>& d) {
  return d.pose.vec().allFinite() && d.x_dot.allFinite() && d.x_ddot.allFinite() && d.pitch.theta.allFinite() &&
         d.pitch_dot.allFinite() && d.pitch_ddot.allFinite() && std::isfinite(d.binding) && d.binding >= T(0);
}

template <class T>
bool motion_tails_zero(const DependentMotion<T>& d, int nb) {
  return tail_zero(d.pitch.theta, nb) && tail_zero(d.pitch_dot, nb) && tail_zero(d.pitch_ddot, nb);
}

template <class T>
bool same_motion(const DependentMotion<T>& a, const DependentMotion<T>& b) {
  auto same = [](const auto& x, const auto& y) { return std::memcmp(x.data(), y.data(), sizeof(T) * x.size()) == 0; };
  return same(a.pose.vec(), b.pose.vec()) && same(a.x_dot, b.x_dot) && same(a.x_ddot, b.x_ddot) &&
         same(a.pitch.theta, b.pitch.theta) && same(a.pitch_dot, b.pitch_dot) && same(a.pitch_ddot, b.pitch_ddot) &&
         std::memcmp(&a.binding, &b.binding, sizeof(T)) == 0;
}

template <class T>
bool torques_finite(const Torques<T>& t, int n) {
  return t.tau.allFinite() && std::isfinite(t.tau_t) && t.pose_force.allFinite() && tail_zero(t.tau, n);
}

template <class T>
void run(const Model<T>& m, const Inputs& in) {
  const int n = m.servo_count, nb = m.rotor.blades;
  const char* s = scalar_name<T>();
  MechanismState<T> state;
  for (int i = 0; i < 4; ++i) {
    if (i >= n) break;
    state.phi[i] = T(in.phi[i]);
    state.phi_dot[i] = T(in.phi_dot[i]);
    state.phi_ddot[i] = T(in.phi_ddot[i]);
  }
  state.azimuth = T(in.azimuth);
  state.azimuth_rate = T(in.azimuth_rate);
  state.azimuth_accel = T(in.azimuth_accel);
  if (in.consistent_phi()) {
    ServoAngles<T> phi;
    if (servo_angles(m, PlatePose<T>{T(in.pose[0]), T(in.pose[1]), T(in.pose[2])}, phi)) state.phi = phi.phi;
  }
  BladeMoments<T> loads;
  for (int k = 0; k < nb; ++k) loads[k] = T(in.loads[k]);

  TrackingSeed<T> seed_value;
  const TrackingSeed<T>* seed = nullptr;
  for (int i = 0; i < n; ++i) seed_value.phi[i] = T(in.seed_phi[i]);
  seed_value.pose = {T(in.seed_pose[0]), T(in.seed_pose[1]), T(in.seed_pose[2])};
  seed_value.guess = {T(in.guess[0]), T(in.guess[1]), T(in.guess[2])};
  switch (in.seed_kind()) {
    case 0: break;
    case 2: seed = &seed_value; break;
    default:
      // The previous sample on the working mode: its pose from its servo angles.
      if (direct_kinematics(m, seed_value.phi, seed_value.pose)) {
        if (in.seed_kind() == 1) seed_value.guess = seed_value.pose;
        seed = &seed_value;
      }
      break;
  }

  const bool paper_rotor = m.rotor.paper_topology;
  for (Closure c : {Closure::exact, Closure::paper}) {
    DependentMotion<T> d;
    Status<T> sd = dependent_motion(m, state, c, d, seed);
    check(sd, "dependent_motion", Known::none);
    if (sd.ok()) {
      if (!motion_finite(d)) fail("ok status with non-finite motion", "dependent_motion", s);
      ServoAngles<T> phi;
      phi.phi = state.phi;
      check_closes(m, d.pose, phi, seed ? huge_start({seed->pose, seed->guess}) : Known::none, "dependent_motion");
      if (!motion_tails_zero(d, nb)) fail("entries past the model's blades not zero", "dependent_motion", s);
      if (!m.valid) fail("ok status from an invalid model", "dependent_motion", s);
      if (c == Closure::paper && !paper_rotor) fail("paper closure ok on another rotor", "dependent_motion", s);
    }

    InverseDynamics<T> out;
    const Status<T> st = inverse_dynamics(m, state, loads, c, out, seed);
    if (reporting() && std::is_same_v<T, double>)
      std::printf(" %s %s%s", c == Closure::exact ? "exact" : "paper", error_id(st.error),
                  c == Closure::paper ? "\n" : "");
    check(st, "inverse_dynamics", Known::none);
    if (m.valid && !m.has_mass_data && st.error != Error::no_mass_data)
      fail("a description without mass data not refused as no_mass_data", "inverse_dynamics", s);
    if (st.error == Error::no_mass_data && m.has_mass_data) fail("no_mass_data with mass data", "inverse_dynamics", s);
    if (!st.ok()) continue;
    if (!m.valid) fail("ok status from an invalid model", "inverse_dynamics", s);
    if (c == Closure::paper && !paper_rotor) fail("paper closure ok on another rotor", "inverse_dynamics", s);
    bool finite = torques_finite(out.total, n) && motion_finite(out.motion);
    for (int p = 0; p < kPartCount; ++p)
      finite = finite && torques_finite(out.inertia[p], n) && torques_finite(out.gravity[p], n);
    if (!finite) {
      auto show = [&](const char* what, const Torques<T>& t) {
        if (!torques_finite(t, n))
          std::fprintf(stderr, "%-22s tau (%g, %g, %g, %g) tau_t %g pose_force (%g, %g, %g)\n", what, double(t.tau[0]),
                       double(t.tau[1]), double(t.tau[2]), double(t.tau[3]), double(t.tau_t), double(t.pose_force[0]),
                       double(t.pose_force[1]), double(t.pose_force[2]));
      };
      show("total", out.total);
      for (int p = 0; p < kPartCount; ++p) {
        char name[40];
        std::snprintf(name, sizeof name, "inertia[%s]", to_string(Part(p))), show(name, out.inertia[p]);
        std::snprintf(name, sizeof name, "gravity[%s]", to_string(Part(p))), show(name, out.gravity[p]);
      }
      if (!motion_finite(out.motion)) std::fprintf(stderr, "motion non-finite\n");
      fail("ok status with non-finite torques or motion", "inverse_dynamics", s);
    }
    if (!sd.ok() || !same_motion(out.motion, d))
      fail("the motion differs from dependent_motion's", "inverse_dynamics", s);
    // The parts sum to the total (each is the same linear map of its forces).
    Torques<T> sum;
    double scale = 0;
    for (int p = 0; p < kPartCount; ++p) {
      sum += out.inertia[p];
      sum += out.gravity[p];
      scale = std::max({scale, double(out.inertia[p].tau.cwiseAbs().maxCoeff()),
                        double(out.gravity[p].tau.cwiseAbs().maxCoeff()), double(std::abs(out.inertia[p].tau_t)),
                        double(std::abs(out.gravity[p].tau_t))});
    }
    const double tol = 64 * kPartCount * double(std::numeric_limits<T>::epsilon()) * scale;
    if (double((sum.tau - out.total.tau).cwiseAbs().maxCoeff()) > tol || double(std::abs(sum.tau_t - out.total.tau_t)) > tol)
      fail("the parts' torques do not sum to the total", "inverse_dynamics", s);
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
  current = &in, current_params = &p, current_mode = mode, describe_inputs = describe;
  const Model<double> md(p);
  if (reporting())
    std::printf("fuzz_dynamics: mode %d servos %d blades %d valid %d mass %d float %d seed %d", mode, md.servo_count,
                md.rotor.blades, int(md.valid), int(md.has_mass_data), int(float_safe(p)), in.seed_kind());
  run(md, in);
  run_float_model(p, in.float_built(), [&](const Model<float>& mf) { run(mf, in); });
  return 0;
}
