// Helpers of the libFuzzer targets: turning bytes into doubles that reach
// every corner (raw bit patterns, special values, scaled plausible values),
// building mechanism descriptions from bytes (templates, perturbed templates,
// arbitrary descriptions, all through the key table of io/params_schema.hpp so
// that no field is forgotten), and failing loudly with the offending inputs.
//
// The byte layout below is what tests/fuzz/make_corpus.py writes the binary
// seeds in: change both together.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <span>
#include <type_traits>

#include "swashplate/core/constants.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/model.hpp"
#include "swashplate/core/status.hpp"
#include "swashplate/io/params_file.hpp"
#include "swashplate/io/params_schema.hpp"
#include "swashplate/io/templates.hpp"

namespace swashplate::fuzz {

// Reads the fuzzer's bytes front to back; past the end everything is 0.
//
// Byte format of one real:
//   selector s, then
//   s % 8 == 0: 8 bytes, the raw IEEE-754 bit pattern, little endian (NaN, inf, subnormals);
//   s % 8 == 1: 1 byte, an index into kSpecial (modulo its size; the last two are +-typical);
//   otherwise : 4 bytes, a signed 32-bit integer k (little endian), value = k / 2^31 *
//               typical * kMultiplier[(s / 8) % 8] (plausible magnitudes first).
// unit(): 2 bytes, a signed 16-bit integer / 32767, clamped to [-1, 1].
class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : p_(data), n_(size) {}

  std::uint8_t byte() { return n_ ? (--n_, *p_++) : 0; }
  bool empty() const { return n_ == 0; }

  static constexpr double kMultiplier[8] = {1, 1, 0.1, 2, 3, 10, 1e3, 1e-3};
  static constexpr int kSpecialCount = 21;

  double real(double typical) {
    const std::uint8_t s = byte();
    switch (s % 8) {
      case 0: {
        std::uint64_t u = 0;
        for (int i = 0; i < 8; ++i) u |= std::uint64_t(byte()) << (8 * i);
        double v;
        std::memcpy(&v, &u, sizeof v);
        return v;
      }
      case 1: {
        constexpr double inf = std::numeric_limits<double>::infinity();
        const double special[kSpecialCount] = {0.0,
                                               -0.0,
                                               1.0,
                                               -1.0,
                                               3.14159265358979323846,
                                               1.57079632679489661923,
                                               -1.57079632679489661923,
                                               std::numeric_limits<double>::quiet_NaN(),
                                               inf,
                                               -inf,
                                               std::numeric_limits<double>::max(),
                                               std::numeric_limits<double>::lowest(),
                                               std::numeric_limits<double>::denorm_min(),
                                               std::numeric_limits<double>::min(),
                                               std::numeric_limits<double>::epsilon(),
                                               1e-300,
                                               1e300,
                                               double(std::numeric_limits<float>::max()) * 2,
                                               1e-40 /* a float subnormal */,
                                               typical,
                                               -typical};
        return special[byte() % kSpecialCount];
      }
      default: {
        std::uint32_t u = 0;
        for (int i = 0; i < 4; ++i) u |= std::uint32_t(byte()) << (8 * i);
        const double k = double(std::int32_t(u)) / 2147483648.0;
        return k * typical * kMultiplier[(s / 8) % 8];
      }
    }
  }

  // A number in [-1, 1] from two bytes (for perturbations that must stay bounded).
  double unit() {
    const std::uint16_t u = std::uint16_t(byte() | (unsigned(byte()) << 8));
    return std::clamp(double(std::int16_t(u)) / 32767.0, -1.0, 1.0);
  }

 private:
  const std::uint8_t* p_;
  std::size_t n_;
};

// SWASHPLATE_FUZZ_REPORT=1: a target prints one line per input on stdout
// (what it decoded and the main statuses), so that make_corpus.py can check
// that its seeds are what they claim to be. Off in a fuzzing run.
inline bool reporting() {
  static const bool r = [] {
    const char* e = std::getenv("SWASHPLATE_FUZZ_REPORT");
    return e && *e == '1';
  }();
  return r;
}

// Set by a target to print its decoded inputs when a property fails (a
// function, so that nothing is formatted on the fast path).
inline void (*describe_inputs)() = nullptr;

// %.17g and the exact bits (%a), for a reproducer test.
inline void print_real(const char* name, double v) { std::fprintf(stderr, "  %-16s = %.17g (%a)\n", name, v, v); }

// A failed property: print what and where, then abort so libFuzzer saves the input.
[[noreturn]] inline void fail(const char* what, const char* call, const char* scalar) {
  std::fprintf(stderr, "\n*** property violated in %s<%s>: %s\n", call, scalar, what);
  if (describe_inputs) describe_inputs();
  std::abort();
}

template <class T>
const char* scalar_name() {
  return sizeof(T) == sizeof(float) ? "float" : "double";
}

template <class T>
bool all_finite_value(const T& v) {
  if constexpr (std::is_arithmetic_v<T>) {
    return std::isfinite(v);
  } else {
    return v.allFinite();
  }
}

// Core defects a target found, each with its reproducer in
// corpus/<target>/known_* and a regression test in
// tests/core/test_extreme_inputs.cpp (see README.md). All three are fixed,
// so a violation one of them would explain is fatal like any other;
// SWASHPLATE_FUZZ_STRICT=0 counts them instead and prints the counts at exit
// (`known_issue <name>: <count>`), to look past a regression for new defects.
enum class Known : int {
  none = -1,
  // src/core/direct_kinematics.cpp, newton(): the pose's angles and their
  // sines and cosines are updated separately (x.alpha -= d; (ca, sa) rotated
  // by d exactly, rotate_small), which agree only while |alpha| is small
  // enough for alpha - d to be exact. From a start pose with a huge angle
  // (track_pose's seed, follow_pose's previous pose or guess, a TrackingSeed;
  // |angle| >~ 1e3 rad), or when the iteration wanders to one, alpha - d
  // rounds back to alpha: Newton converges in (ca, sa, cb, sb) and returns
  // angles that are not those, so the rods do not close at the ok pose
  // (corpus/fuzz_kinematics/known_huge_start_angle: 44 mm off).
  huge_start_angle = 0,
  // src/core/mixer.cpp, newton_tilt() (the exact closure's general path,
  // mechanisms whose blade-1 ring ball is not on the guide's radial): the
  // residual sin(theta - theta_cmd) is also zero at theta = theta_cmd + pi, and
  // nothing checks cos(theta - theta_cmd) > 0 at convergence, so plate_pose
  // can return ok with a pose (a plate turned over) at which blade 1's pitch
  // is the command plus pi (corpus/fuzz_kinematics/known_mixer_pitch_plus_pi:
  // h3-135, az0 = 85 deg).
  mixer_pitch_plus_pi,
  // src/core/mixer.cpp, command_pose(), paper closure: planar_slope() may
  // return a slope beyond +-90 deg (cos < 0: the ring ball below the plate's
  // far side), and `if (n0[1] < 0) n0 = -n0` turns the normal over instead of
  // refusing: the plane is the same, but the paper closure's ball at that pose
  // is the opposite point, so plate_pose is ok with a pose at which blade 1
  // has another pitch or none (corpus/fuzz_kinematics/known_paper_slope_past_90:
  // Table 1, collective 41 deg, az0 -33 deg: the az0 slope is -93.9 deg, and
  // blade_pitch at the returned pose finds the link 20 mm short).
  paper_slope_past_90,
  count
};
inline const char* const kKnownNames[] = {"huge_start_angle", "mixer_pitch_plus_pi", "paper_slope_past_90"};

// Angles of a start (or returned) pose beyond which Known::huge_start_angle
// explains a pose that does not close.
inline constexpr double kHugeStartAngle = 1e3;

template <class T>
Known huge_start(std::initializer_list<PlatePose<T>> starts) {
  for (const PlatePose<T>& x : starts)
    if (std::abs(double(x.alpha)) > kHugeStartAngle || std::abs(double(x.beta)) > kHugeStartAngle)
      return Known::huge_start_angle;
  return Known::none;
}

inline bool strict() {
  static const bool s = [] {
    const char* e = std::getenv("SWASHPLATE_FUZZ_STRICT");
    return !(e && *e == '0');
  }();
  return s;
}

inline long* known_counts() {
  static long n[int(Known::count) + 1] = {};
  static const bool registered = [] {
    std::atexit([] {
      for (int k = 0; k < int(Known::count); ++k)
        if (known_counts()[k]) std::fprintf(stderr, "known_issue %s: %ld\n", kKnownNames[k], known_counts()[k]);
    });
    return true;
  }();
  (void)registered;
  return n;
}

// Whether a violation that `known` may explain stops the run (so that the
// details are printed only then).
inline bool fatal(Known known) { return known == Known::none || strict(); }

// A violation: fatal, unless a known defect explains it.
inline void violation(Known known, const char* what, const char* call, const char* scalar) {
  if (known != Known::none && !strict()) {
    ++known_counts()[int(known)];
    return;
  }
  fail(what, call, scalar);
}

// The property every real-time call must keep: a failure, or finite outputs;
// and a failure's amount is a number (possibly infinite, never NaN).
template <class T, class... Out>
void check(const Status<T>& st, const char* call, Known known, const Out&... out) {
  if (st.ok()) {
    if (!(... && all_finite_value(out))) violation(known, "ok status with non-finite outputs", call, scalar_name<T>());
  } else if (std::isnan(double(st.amount))) {
    violation(known, "failure status with a NaN amount", call, scalar_name<T>());
  }
}

// The tolerance (m) of a closure that should hold at a solved pose: a few
// thousand roundings of the mechanism's size (the rods, the plate's balls and
// arm centres, the plate height and |h|), in T.
template <class T>
double closure_tolerance(const Model<T>& m, double h) {
  double size = double(m.H) + std::abs(h);
  for (int i = 0; i < m.servo_count; ++i) {
    const ServoModel<T>& sv = m.servo[i];
    size = std::max(size, double(sv.rod + sv.ball.norm() + sv.centre.norm() + std::sqrt(sv.radius2)));
  }
  return 4096 * double(std::numeric_limits<T>::epsilon()) * size;
}

// The rods close at a pose a solver returned as ok: `exact` (3 servos, or
// servo angles solved from the pose), or with 4 servos a least-squares pose
// that binds, where only a number is required.
template <class T>
void check_closes(const Model<T>& m, const PlatePose<T>& x, const ServoAngles<T>& phi, Known known, const char* call,
                  bool exact = false) {
  const double b = double(binding(m, x, phi)), tol = closure_tolerance(m, double(x.h));
  if ((exact || m.servo_count == 3) ? !(b <= tol) : !(b >= 0)) {
    if (fatal(known))
      std::fprintf(stderr, "binding %.17g m (tolerance %.3g m) at h %.17g alpha %.17g beta %.17g\n", b, tol, double(x.h),
                 double(x.alpha), double(x.beta));
    violation(known, "the rods do not close at the solved pose", call, scalar_name<T>());
  }
}

// Largest magnitude among a call's inputs, as the scalar T sees them.
template <class T>
double magnitude(std::initializer_list<T> v) {
  double m = 0;
  for (T x : v) m = std::max(m, double(std::abs(x)));
  return m;
}

// ---------------------------------------------------------------- descriptions

// The servo slots a description's numbers are read from: the used ones
// (all four when the count is out of range, so that nothing is left out).
inline int servo_slots(const Params& p) { return (p.servo_count == 3) ? 3 : kMaxServos; }

// Calls f(key info, servo slot, component) for every number of the
// description, in file order (servo keys once per slot < `slots`).
template <class F>
void for_each_number(int slots, F&& f) {
  for (const ParamKeyInfo& k : param_keys()) {
    if (k.kind != ParamKind::number && k.kind != ParamKind::vector && k.kind != ParamKind::range) continue;
    const int servos = k.table == "servo" ? slots : 1;
    for (int i = 0; i < servos; ++i)
      for (int j = 0; j < k.size(); ++j) f(k, i, j);
  }
}

// What the file reader leaves in a description without mass data (so that
// such a description round-trips through a file).
inline void clear_mass_data(Params& p) {
  for_each_number(kMaxServos, [&](const ParamKeyInfo& k, int i, int j) {
    if (k.mass_data) set_param_value(p, k.key, i, j, 0.0);
  });
  p.gravity = 9.81;
  p.has_mass_data = false;
}

// Which template a byte picks: Table 1 for bytes below 96 (3 in 8), else the others in turn.
inline int template_index(std::uint8_t b) {
  const int n = int(mechanism_templates().size());
  return b < 96 ? 0 : 1 + (b - 96) % (n - 1);
}

// A magnitude typical of a key's unit, for Bytes::real.
inline double typical_of(const ParamKeyInfo& k) {
  if (k.unit == "m") return 0.05;
  if (k.unit == "rad") return 1.0;
  if (k.unit == "kg") return 0.05;
  if (k.unit == "kg m^2") return 1e-5;
  if (k.unit == "m/s^2") return 9.81;
  return 1.0;  // directions
}

// Mechanism descriptions from bytes.
//
// mode 0: a template (byte: template_index), the first most often.
// mode 1: a template, then (bytes in this order)
//   flags byte: bit 0 drop servo 4 of a 4-servo template; bits 1-3 all set:
//               no mass data; bit 4: turn the servo axes and the feathering
//               axis by up to ~2 deg (kept unit);
//   guide azimuth, driver azimuth: unit() * pi each;
//   ring_yaw byte (bit 0: driver);
//   blades byte: < 128 keeps the template's count, else 1 + b % 8;
//   then one unit() u per number of the description in file order (the used
//   servos only): lengths (m) times 1 + 0.03 u, masses, inertias and gravity
//   times e^{3u} (one factor per inertia vector, which keeps the moments'
//   triangle inequality), travels times e^{0.5 u}, azimuths and directions
//   left as set above (their u is still read).
//   Most of these still build (valid model).
// mode 2: every number arbitrary (Bytes::real with the unit's typical
//   magnitude, every servo slot), then servo_count = int8(byte), blades =
//   int8(byte), ring_yaw = any byte, has_mass_data = byte & 1. Mostly invalid:
//   the model must then refuse every call.
inline Params params_from(Bytes& b, int mode) {
  const auto templates = mechanism_templates();
  Params p = templates[template_index(b.byte())].build();
  if (mode == 0) return p;
  if (mode == 1) {
    const std::uint8_t flags = b.byte();
    if ((flags & 1) && p.servo_count == 4) {
      p.servo_count = 3;
      p.servo[3] = ServoDescription<double>{};
    }
    const bool no_mass = (flags & 0x0E) == 0x0E;
    const bool turn_axes = flags & 0x10;
    p.plate.guide_azimuth = b.unit() * kPi;
    p.rotor.driver_azimuth = b.unit() * kPi;
    p.rotor.ring_yaw = (b.byte() & 1) ? RingYaw::driver : RingYaw::relative;
    if (const std::uint8_t nb = b.byte(); nb >= 128) p.rotor.blades = 1 + nb % 8;
    double inertia_factor = 1;
    for_each_number(p.servo_count, [&](const ParamKeyInfo& k, int i, int j) {
      const double u = b.unit();
      const double v = param_value(p, k.key, i, j);
      double f = 1;
      if (k.unit == "m") {
        f = 1 + 0.03 * u;
      } else if (k.unit == "kg" || k.unit == "m/s^2") {
        f = std::exp(3 * u);
      } else if (k.unit == "kg m^2") {
        if (j == 0 || k.kind != ParamKind::vector) inertia_factor = std::exp(3 * u);
        f = inertia_factor;
      } else if (k.key == ParamKey::servo_travel) {
        f = std::exp(0.5 * u);
      } else if (k.unit.empty() && turn_axes) {
        // A direction: add a small component, renormalised below.
        set_param_value(p, k.key, i, j, v + 0.04 * u);
        return;
      }
      set_param_value(p, k.key, i, j, v * f);
    });
    if (turn_axes) {
      for (int i = 0; i < p.servo_count; ++i) p.servo[i].axis.normalize();
      p.rotor.blade.feathering_axis.normalize();
    }
    if (no_mass) clear_mass_data(p);
    return p;
  }
  for_each_number(kMaxServos, [&](const ParamKeyInfo& k, int i, int j) {
    set_param_value(p, k.key, i, j, b.real(typical_of(k)));
  });
  p.servo_count = int(std::int8_t(b.byte()));
  p.rotor.blades = int(std::int8_t(b.byte()));
  p.rotor.ring_yaw = RingYaw(b.byte());
  p.has_mass_data = b.byte() & 1;
  return p;
}

// Model<float> casts the (double-validated) parameters without checking
// that float can hold them; keep float runs to magnitudes it represents as
// normal numbers with room for squares (|v| in [1e-30, 1e12], or 0), over
// every number of the description's used servos. (The templates hold
// rounding residues of 1e-18 in directions: those are fine in float.)
inline bool float_safe(const Params& p) {
  bool ok = true;
  for_each_number(servo_slots(p), [&](const ParamKeyInfo& k, int i, int j) {
    const double v = param_value(p, k.key, i, j);
    if (v != 0 && !(std::abs(v) >= 1e-30 && std::abs(v) <= 1e12)) ok = false;
  });
  return ok;
}

// The float half of a target's run: when float can hold the description, the
// double model cast to float, or (float_built) build_model<float> of the cast
// description as the C API builds it, goes through run_float.
template <class F>
void run_float_model(const Params& p, bool float_built, F run_float) {
  if (!float_safe(p)) return;
  if (float_built) {
    Model<float> mf{ModelNoInit{}};
    build_model(p.cast<float>(), mf);
    run_float(mf);
  } else {
    run_float(Model<float>(p));
  }
}

// Two descriptions with the same counts, choices and bit-identical numbers
// (-0.0 and 0.0 differ, NaN equals the same NaN). The servo slots compared:
// every one (`all_slots`), or the used ones; the mass data only where both
// carry it.
inline bool same_params(const Params& a, const Params& b, bool all_slots) {
  if (a.servo_count != b.servo_count || a.rotor.blades != b.rotor.blades || a.rotor.ring_yaw != b.rotor.ring_yaw ||
      a.has_mass_data != b.has_mass_data)
    return false;
  const bool mass = a.has_mass_data;
  bool same = true;
  for_each_number(all_slots ? kMaxServos : servo_slots(a), [&](const ParamKeyInfo& k, int i, int j) {
    if (k.mass_data && !mass) return;
    const double x = param_value(a, k.key, i, j), y = param_value(b, k.key, i, j);
    if (std::memcmp(&x, &y, sizeof x) != 0) same = false;
  });
  return same;
}

// A description on stderr: counts and choices, then every number as a
// parameter file (params_to_toml writes NaN and infinities as such).
inline void print_params(const Params& p, int mode) {
  std::fprintf(stderr, "model mode %d (0 template, 1 perturbed, 2 arbitrary): servo_count %d, blades %d, ring_yaw %d, "
               "has_mass_data %d\n", mode, p.servo_count, p.rotor.blades, int(p.rotor.ring_yaw), int(p.has_mass_data));
  Params q = p;
  q.has_mass_data = true;  // every number, mass data included
  std::fprintf(stderr, "----- description\n%s-----\n", params_to_toml(q, false).c_str());
}

}  // namespace swashplate::fuzz
