// libFuzzer target: the kinematics of the real-time core, on any mechanism
// (templates, perturbed templates, arbitrary descriptions; fuzz_util.hpp),
// never produce a non-finite output behind an ok status, in double and float.
//
// Calls, for the model's n servos and n_b blades and both closures:
// servo_angles, servo_jacobian, servo_bias, blade_pitch, rotor_jacobian,
// rotor_bias, level_pitch, plate_pose and mix for the three-point and the
// first-harmonic command, track_pose, direct_kinematics, follow_pose,
// binding, and (when the flags byte says so, double only: it is the
// expensive one) assembly_modes.
//
// Properties: a failure (its amount never NaN), or finite outputs whose
// entries past n (servos) or n_b (blades) are zero; an invalid model refuses
// every call; the paper closure on another rotor is closure_unsupported,
// never ok, and on the paper's rotor never closure_unsupported; and what an
// ok result claims holds where it can be checked with other calls (the
// closures close at servo_angles' and the solvers' poses, with 4 servos at
// the angles of a pose too; the mixer's pose gives the commanded pitches;
// mix stays within the servos' travel; the working assembly mode, which
// direct_kinematics finds, is assembly_modes' first).
//
// Input (after the model's bytes, fuzz_util.hpp): reals (Bytes::real) x[3],
// phi[4], seed[3], azimuth, x_dot[3], azimuth_rate, command[3],
// harmonic[3], level_h, dphi[4], guess[3]; then bytes max_iterations (% 41)
// and flags (bit 0: phi = servo_angles(x); bit 1: follow_pose with the
// guess; bit 2: the float model from build_model<float> of the cast
// description, as the C API builds it, instead of the cast double model;
// bits 5-7 all set: assembly_modes, within a budget of one execution in 64).
#include <cstddef>
#include <cstdint>

#include "fuzz_util.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/plate_kinematics.hpp"
#include "swashplate/core/rotor_kinematics.hpp"

namespace swashplate::fuzz {
namespace {

struct Inputs {
  double x[3], phi[4], seed[3], azimuth, xd[3], azimuth_rate, cmd[3], harmonic[3], level_h, dphi[4], guess[3];
  int max_iterations;
  std::uint8_t flags;
  bool consistent_phi() const { return flags & 1; }
  bool use_guess() const { return flags & 2; }
  bool float_built() const { return flags & 4; }
  bool all_modes() const { return (flags & 0xE0) == 0xE0; }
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
  for (double& v : in.harmonic) v = b.real(0.2);
  in.level_h = b.real(0.01);
  for (double& v : in.dphi) v = b.real(0.05);
  in.guess[0] = b.real(0.01), in.guess[1] = b.real(0.3), in.guess[2] = b.real(0.3);
  in.max_iterations = b.byte() % 41;
  in.flags = b.byte();
  return in;
}

const Inputs* current = nullptr;
const Params* current_params = nullptr;
int current_mode = 0;

void describe() {
  const Inputs& in = *current;
  print_params(*current_params, current_mode);
  print_real("x.h", in.x[0]), print_real("x.alpha", in.x[1]), print_real("x.beta", in.x[2]);
  for (int i = 0; i < 4; ++i) {
    char n[16];
    std::snprintf(n, sizeof n, "phi%d", i + 1), print_real(n, in.phi[i]);
  }
  print_real("seed.h", in.seed[0]), print_real("seed.alpha", in.seed[1]), print_real("seed.beta", in.seed[2]);
  print_real("azimuth", in.azimuth);
  print_real("x_dot.h", in.xd[0]), print_real("x_dot.alpha", in.xd[1]), print_real("x_dot.beta", in.xd[2]);
  print_real("azimuth_rate", in.azimuth_rate);
  print_real("cmd.collective", in.cmd[0]), print_real("cmd.az0", in.cmd[1]), print_real("cmd.az90", in.cmd[2]);
  print_real("harm.collective", in.harmonic[0]), print_real("harm.lateral", in.harmonic[1]);
  print_real("harm.longitud.", in.harmonic[2]);
  print_real("level_h", in.level_h);
  for (int i = 0; i < 4; ++i) {
    char n[16];
    std::snprintf(n, sizeof n, "dphi%d", i + 1), print_real(n, in.dphi[i]);
  }
  print_real("guess.h", in.guess[0]), print_real("guess.alpha", in.guess[1]), print_real("guess.beta", in.guess[2]);
  std::fprintf(stderr, "  max_iterations = %d, flags = 0x%02x\n", in.max_iterations, unsigned(in.flags));
}

// Entries past the used ones (rows of a matrix) are exactly zero.
template <class M>
bool tail_zero(const M& v, int used) {
  for (int r = used; r < int(v.rows()); ++r)
    if (!(v.row(r).array() == 0).all()) return false;
  return true;
}

// An angle difference modulo 2 pi, in [0, pi].
double angle_gap(double a, double b) {
  const double d = std::remainder(a - b, 2 * kPi);
  return std::abs(d);
}

template <class T>
struct Checker {
  const Model<T>& m;
  bool paper_rotor;  // the paper closure applies

  const char* s() const { return scalar_name<T>(); }

  // The common properties of a call under closure c.
  template <class... Out>
  void call(const Status<T>& st, const char* name, Closure c, const Out&... out) const {
    check(st, name, Known::none, out...);
    if (!m.valid && st.ok()) fail("ok status from an invalid model", name, s());
    if (m.valid && c == Closure::paper && !paper_rotor) {
      if (st.ok()) fail("paper closure ok on a rotor without the paper's topology", name, s());
      if (st.error != Error::closure_unsupported && st.error != Error::non_finite_input)
        fail("paper closure on another rotor not refused as closure_unsupported", name, s());
    }
    if (m.valid && st.error == Error::closure_unsupported && (c == Closure::exact || paper_rotor))
      fail("closure_unsupported for a closure that applies", name, s());
  }
  template <class... Out>
  void call(const Status<T>& st, const char* name, const Out&... out) const {
    call(st, name, Closure::exact, out...);
  }
  void zero_tail(bool ok, bool zero, const char* name) const {
    if (ok && !zero) fail("entries past the model's servos or blades not zero", name, s());
  }
};

// assembly_modes costs as much as twenty other inputs (the eigenvalues of a
// companion matrix): it runs for at most one execution in 64 of a fuzzing
// run (SWASHPLATE_FUZZ_ALL_MODES_EVERY=N: one in N, for a run that aims at
// it). The first request always runs, so replaying one input does.
long executions = 0;  // inputs run so far

bool all_modes_budget() {
  static const long every = [] {
    const char* e = std::getenv("SWASHPLATE_FUZZ_ALL_MODES_EVERY");
    const long n = e ? std::atol(e) : 0;
    return n >= 1 ? n : 64L;
  }();
  static long runs = 0;
  if (runs * every > executions) return false;
  ++runs;
  return true;
}

template <class T>
void run(const Model<T>& m, const Inputs& in) {
  const int n = m.servo_count, nb = m.rotor.blades;
  const Checker<T> ck{m, m.rotor.paper_topology};
  const PlatePose<T> x{T(in.x[0]), T(in.x[1]), T(in.x[2])};
  const PlatePose<T> seed{T(in.seed[0]), T(in.seed[1]), T(in.seed[2])};
  const PlatePose<T> guess{T(in.guess[0]), T(in.guess[1]), T(in.guess[2])};
  const T az = T(in.azimuth), azd = T(in.azimuth_rate);
  const Vec3<T> xd(T(in.xd[0]), T(in.xd[1]), T(in.xd[2]));
  ServoAngles<T> phi;
  for (int i = 0; i < 4; ++i) phi[i] = i < n ? T(in.phi[i]) : T(0);
  const bool valid = m.valid;

  // ---- the non-rotating side
  ServoAngles<T> ik;
  Status<T> st = servo_angles(m, x, ik);
  ck.call(st, "servo_angles", ik.phi);
  ck.zero_tail(st.ok(), tail_zero(ik.phi, n), "servo_angles");
  if (st.ok()) check_closes(m, x, ik, Known::none, "servo_angles", true);
  // Servo angles of a pose: with 4 servos too, the rods can all close.
  const bool consistent = in.consistent_phi() && st.ok();
  if (consistent) phi = ik;

  ServoJacobian<T> J;
  T cond = T(-1);
  st = servo_jacobian(m, x, phi, J, &cond);
  ck.call(st, "servo_jacobian", J, cond);
  ck.zero_tail(st.ok(), tail_zero(J, n), "servo_jacobian");

  ServoVector<T> xi;
  st = servo_bias(m, x, phi, xd, xi);
  ck.call(st, "servo_bias", xi);
  ck.zero_tail(st.ok(), tail_zero(xi, n), "servo_bias");

  // binding: a number (never NaN) for finite inputs on a valid model.
  if (valid && all_finite_value(x.vec()) && all_finite_value(phi.phi)) {
    const T bd = binding(m, x, phi);
    if (!(bd >= T(0))) fail("binding NaN or negative", "binding", ck.s());
  }

  PlatePose<T> tracked;
  int iterations = -1;
  st = track_pose(m, phi, seed, tracked, in.max_iterations, &iterations);
  ck.call(st, "track_pose", tracked.vec());
  if (st.ok() && (iterations < 0 || iterations > in.max_iterations))
    fail("iteration count outside [0, max_iterations]", "track_pose", ck.s());
  if (st.ok()) check_closes(m, tracked, phi, huge_start({seed, tracked}), "track_pose");

  PlatePose<T> dk;
  st = direct_kinematics(m, phi, dk);
  ck.call(st, "direct_kinematics", dk.vec());
  if (st.ok()) check_closes(m, dk, phi, Known::none, "direct_kinematics");
  // 4 servos at the angles of a moderate pose: the least-squares pose binds nowhere.
  if (st.ok() && n == 4 && consistent && std::abs(double(x.h)) < 0.01 && std::abs(double(x.alpha)) < 0.3 &&
      std::abs(double(x.beta)) < 0.3)
    check_closes(m, dk, phi, Known::none, "direct_kinematics", true);

  // follow_pose from (phi, x) to phi + dphi.
  ServoAngles<T> next;
  for (int i = 0; i < n; ++i) next[i] = phi[i] + T(in.dphi[i]);
  PlatePose<T> followed;
  st = follow_pose(m, phi, x, next, followed, in.use_guess() ? &guess : nullptr);
  ck.call(st, "follow_pose", followed.vec());
  if (st.ok()) check_closes(m, followed, next, huge_start({x, in.use_guess() ? guess : x}), "follow_pose");

  // ---- the rotating side and the mixer, both closures
  T theta_level = T(0), dtheta_dh = T(0);
  st = level_pitch(m, T(in.level_h), theta_level, &dtheta_dh);
  ck.call(st, "level_pitch", theta_level, dtheta_dh);

  for (Closure c : {Closure::exact, Closure::paper}) {
    BladePitch<T> bp;
    st = blade_pitch(m, x, az, c, bp);
    ck.call(st, "blade_pitch", c, bp.theta);
    ck.zero_tail(st.ok(), tail_zero(bp.theta, nb), "blade_pitch");

    RotorJacobian<T> JR;
    st = rotor_jacobian(m, x, az, c, JR);
    ck.call(st, "rotor_jacobian", c, JR);
    ck.zero_tail(st.ok(), tail_zero(JR, nb), "rotor_jacobian");

    BladeVector<T> xiR;
    st = rotor_bias(m, x, az, c, xd, azd, xiR);
    ck.call(st, "rotor_bias", c, xiR);
    ck.zero_tail(st.ok(), tail_zero(xiR, nb), "rotor_bias");

    const PitchCommand<T> cmd{T(in.cmd[0]), T(in.cmd[1]), T(in.cmd[2])};
    PlatePose<T> pose;
    PoseTrig<T> trig{T(0), T(1), T(0), T(1), T(0)};
    st = plate_pose(m, cmd, c, pose, &trig);
    ck.call(st, "plate_pose", c, pose.vec(), trig.h, trig.ca, trig.sa, trig.cb, trig.sb);
    if (st.ok() && std::is_same_v<T, double> && std::abs(double(cmd.collective)) < 1.5 &&
        std::abs(double(cmd.az0)) < 1.5 && std::abs(double(cmd.az90)) < 1.5) {
      // The pose gives blade 1 the commanded pitch at azimuths 0 and 90 deg.
      BladePitch<T> p0, p90;
      const Status<T> a = blade_pitch(m, pose, T(0), c, p0), b = blade_pitch(m, pose, T(kPi / 2), c, p90);
      // (Another blade's link may not reach there: the command is blade 1's.)
      if ((!a.ok() && a.index <= 1) || (!b.ok() && b.index <= 1)) {
        const Known k = c == Closure::paper ? Known::paper_slope_past_90 : Known::none;
        if (fatal(k))
          std::fprintf(stderr, "closure %d: pose (%.17g, %.17g, %.17g): blade_pitch at 0 deg %s (index %d, amount %g), "
                     "at 90 deg %s (index %d, amount %g)\n", int(c), double(pose.h), double(pose.alpha),
                     double(pose.beta), error_id(a.error), a.index, double(a.amount), error_id(b.error), b.index,
                     double(b.amount));
        violation(k, "blade 1 has no pitch at the mixer's pose", "plate_pose", ck.s());
      }
      const double gap = std::max(a.ok() ? angle_gap(p0[0], cmd.az0) : 0.0, b.ok() ? angle_gap(p90[0], cmd.az90) : 0.0);
      if (gap > 1e-8) {
        const Known k = c == Closure::paper                                   ? Known::paper_slope_past_90
                        : c == Closure::exact && std::abs(gap - kPi) < 1e-6 ? Known::mixer_pitch_plus_pi
                                                                              : Known::none;
        if (fatal(k))
          std::fprintf(stderr, "closure %d: pose (%.17g, %.17g, %.17g): blade 1 at 0 deg %.17g (%s), at 90 deg %.17g (%s)\n",
                       int(c), double(pose.h), double(pose.alpha), double(pose.beta), double(p0[0]), error_id(a.error),
                       double(p90[0]), error_id(b.error));
        violation(k, "the mixer's pose does not give the commanded pitches", "plate_pose", ck.s());
      }
    }

    ServoAngles<T> mixed;
    PlatePose<T> mixed_pose;
    st = mix(m, cmd, c, mixed, &mixed_pose);
    ck.call(st, "mix", c, mixed.phi, mixed_pose.vec());
    ck.zero_tail(st.ok(), tail_zero(mixed.phi, n), "mix");
    for (int i = 0; st.ok() && i < n; ++i)
      if (!(mixed[i] >= m.servo[i].travel_min && mixed[i] <= m.servo[i].travel_max))
        fail("ok servo angle outside its travel", "mix", ck.s());

    const HarmonicCommand<T> hc{T(in.harmonic[0]), T(in.harmonic[1]), T(in.harmonic[2])};
    st = plate_pose(m, hc, c, pose, &trig);
    ck.call(st, "plate_pose(harmonic)", c, pose.vec(), trig.h, trig.ca, trig.sa, trig.cb, trig.sb);
    if (st.ok() && std::is_same_v<T, double> &&
        std::abs(double(hc.collective)) + std::abs(double(hc.lateral)) + std::abs(double(hc.longitudinal)) < 1.2) {
      // Blade 1's pitch over a revolution has the commanded mean and first
      // harmonic (its discrete Fourier coefficients at kHarmonicSamples azimuths).
      double f[3] = {0, 0, 0};
      bool all = true;
      // docs/model.md eq. 4.6 in rotor azimuth: theta_0 + lat cos(theta_t + b) - lon sin(theta_t + b),
      // (cos b, sin b) = (harmonic_c, harmonic_s), so the DFT over theta_t has these cos and sin parts.
      const double cb = double(m.rotor.harmonic_c), sb = double(m.rotor.harmonic_s);
      const double want_cos = double(hc.lateral) * cb - double(hc.longitudinal) * sb;
      const double want_sin = -double(hc.lateral) * sb - double(hc.longitudinal) * cb;
      for (int j = 0; j < kHarmonicSamples && all; ++j) {
        const double psi = 2 * kPi * j / kHarmonicSamples;
        BladePitch<T> p;
        const Status<T> a = blade_pitch(m, pose, T(psi), c, p);
        all = a.ok() || a.index > 1;  // another blade's link may not reach
        f[0] += p[0] / kHarmonicSamples, f[1] += 2 * p[0] * std::cos(psi) / kHarmonicSamples;
        f[2] += 2 * p[0] * std::sin(psi) / kHarmonicSamples;
        if (!a.ok()) break;
        if (j + 1 == kHarmonicSamples &&
            (std::abs(f[0] - hc.collective) > 1e-9 || std::abs(f[1] - want_cos) > 1e-9 ||
             std::abs(f[2] - want_sin) > 1e-9)) {
          std::fprintf(stderr, "closure %d: harmonics %.17g %.17g %.17g\n", int(c), f[0], f[1], f[2]);
          fail("the mixer's pose does not give the commanded harmonics", "plate_pose(harmonic)", ck.s());
        }
      }
      if (!all) fail("blade 1 has no pitch at the harmonic mixer's pose", "plate_pose(harmonic)", ck.s());
    }
    st = mix(m, hc, c, mixed, &mixed_pose);
    ck.call(st, "mix(harmonic)", c, mixed.phi, mixed_pose.vec());
    ck.zero_tail(st.ok(), tail_zero(mixed.phi, n), "mix(harmonic)");
    for (int i = 0; st.ok() && i < n; ++i)
      if (!(mixed[i] >= m.servo[i].travel_min && mixed[i] <= m.servo[i].travel_max))
        fail("ok servo angle outside its travel", "mix(harmonic)", ck.s());
  }

  // ---- every assembly mode (expensive: on request, double only, within the budget)
  if constexpr (std::is_same_v<T, double>) {
    if (in.all_modes() && all_modes_budget()) {
      AssemblyModes<T> modes;
      st = assembly_modes(m, phi, modes);
      ck.call(st, "assembly_modes");
      if (st.ok()) {
        if (modes.count < 0 || modes.count > AssemblyModes<T>::capacity)
          fail("mode count outside [0, capacity]", "assembly_modes", ck.s());
        for (int k = 0; k < modes.count; ++k) {
          if (!all_finite_value(modes.mode[k].vec())) fail("non-finite mode", "assembly_modes", ck.s());
          check_closes(m, modes.mode[k], phi, Known::none, "assembly_modes");
        }
        PlatePose<T> w0;
        if (n == 3 && !modes.working_first && direct_kinematics(m, phi, w0))
          fail("direct_kinematics' pose is not among the modes", "assembly_modes", ck.s());
        if (modes.working_first) {
          PlatePose<T> w;
          if (!direct_kinematics(m, phi, w)) fail("working mode first but no direct kinematics", "assembly_modes", ck.s());
          if (std::abs(w.h - modes.mode[0].h) > 1e-6 * m.scale_rod || angle_gap(w.alpha, modes.mode[0].alpha) > 1e-6 ||
              angle_gap(w.beta, modes.mode[0].beta) > 1e-6)
            fail("the first mode is not the working mode", "assembly_modes", ck.s());
        }
      }
    }
  }
}

}  // namespace
}  // namespace swashplate::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace swashplate;
  using namespace swashplate::fuzz;
  Bytes b(data, size);
  const std::uint8_t sel = b.byte() % 8;
  const int mode = sel < 5 ? 0 : sel < 7 ? 1 : 2;  // mostly templates
  const Params p = params_from(b, mode);
  const Inputs in = read_inputs(b);
  current = &in, current_params = &p, current_mode = mode, describe_inputs = describe;
  ++executions;
  const Model<double> md(p);
  if (reporting()) {
    ServoAngles<double> phi;
    PlatePose<double> x;
    const Status<double> a = mix(md, PitchCommand<double>{in.cmd[0], in.cmd[1], in.cmd[2]}, Closure::exact, phi, &x);
    const Status<double> d = direct_kinematics(md, a.ok() ? phi : ServoAngles<double>{}, x);
    std::printf("fuzz_kinematics: mode %d servos %d blades %d valid %d float %d paper %d mix %s dk %s modes %d\n", mode,
                md.servo_count, md.rotor.blades, int(md.valid), int(float_safe(p)), int(md.rotor.paper_topology),
                error_id(a.error), error_id(d.error), int(in.all_modes()));
  }
  run(md, in);
  run_float_model(p, in.float_built(), [&](const Model<float>& mf) { run(mf, in); });
  return 0;
}
