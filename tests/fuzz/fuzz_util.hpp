// Helpers of the libFuzzer targets: turning bytes into doubles that reach
// every corner (raw bit patterns, special values, scaled plausible values),
// building models from bytes, and failing loudly with the offending inputs.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <type_traits>

#include "swashplate/core/model.hpp"
#include "swashplate/core/status.hpp"

namespace swashplate::fuzz {

// Reads the fuzzer's bytes front to back; past the end everything is 0.
//
// Byte format of one real (what the binary seeds in corpus/ are written in):
//   selector s, then
//   s % 8 == 0: 8 bytes, the raw IEEE-754 bit pattern (NaN, inf, subnormals);
//   s % 8 == 1: 1 byte, an index into a table of special values;
//   otherwise : 4 bytes, a signed 32-bit integer k, value = k / 2^31 *
//               typical * kMultiplier[(s / 8) % 8] (plausible magnitudes first).
class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : p_(data), n_(size) {}

  std::uint8_t byte() { return n_ ? (--n_, *p_++) : 0; }
  bool empty() const { return n_ == 0; }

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
        static const double special[] = {0.0,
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
        return special[byte() % (sizeof special / sizeof special[0])];
      }
      default: {
        static const double mult[8] = {1, 1, 0.1, 2, 3, 10, 1e3, 1e-3};
        std::uint32_t u = 0;
        for (int i = 0; i < 4; ++i) u |= std::uint32_t(byte()) << (8 * i);
        const double k = double(std::int32_t(u)) / 2147483648.0;
        return k * typical * mult[(s / 8) % 8];
      }
    }
  }

 private:
  const std::uint8_t* p_;
  std::size_t n_;
};

// Set by a target to print its decoded inputs when a property fails (a
// function, so that nothing is formatted on the fast path).
inline void (*describe_inputs)() = nullptr;

// %.17g and the exact bits (%a), for a reproducer test.
inline void print_real(const char* name, double v) { std::fprintf(stderr, "  %-14s = %.17g (%a)\n", name, v, v); }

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

// Core defects the fuzzers found (each with a regression test in
// tests/test_core_regressions.cpp), now fixed: a violation they would explain
// is fatal like any other. SWASHPLATE_FUZZ_STRICT=0 counts them instead of
// stopping (to survey a regression without losing the run).
enum class Known : int {
  none = -1,
  // Finite but astronomically large inputs (rates of 1e300 rad/s) overflow in
  // products and come back as infinite outputs behind an ok status. Applies
  // to a call whose largest input exceeds kHugeInput<T>.
  overflow = 0,
  // plate_pose (paper variant): when cos(alpha) is exactly 0 and the az90
  // slope is 90 deg, eq. 20 is 0 * inf and beta comes out NaN with an ok
  // status (reached in float at collective = pi/2). mix inherits it (and
  // reports it as lower_rod_unreachable).
  paper_vertical_plate,
  count
};
inline const char* const kKnownNames[] = {"overflow_from_huge_inputs", "paper_vertical_plate_nan"};

// About the cube root of the largest value: products of three such inputs overflow.
template <class T>
inline constexpr double kHugeInput = sizeof(T) == sizeof(float) ? 1e12 : 1e100;

inline bool strict() {
  static const bool s = [] {
    const char* e = std::getenv("SWASHPLATE_FUZZ_STRICT");
    return !(e && *e == '0');
  }();
  return s;
}

inline long* known_counts() {
  static long n[int(Known::count)] = {};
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

// Largest magnitude among a call's inputs, as the scalar T sees them.
template <class T>
double magnitude(std::initializer_list<T> v) {
  double m = 0;
  for (T x : v) m = std::max(m, double(std::abs(x)));
  return m;
}

template <class T>
Known overflow_if_huge(double input_magnitude) {
  return input_magnitude > kHugeInput<T> ? Known::overflow : Known::none;
}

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

// Parameters from bytes. mode 0: Table 1. mode 1: every length and mass
// perturbed by up to e^{+-3}, keeping the reference closures (so it passes
// validate()). mode 2: every field arbitrary (mostly invalid: the model must
// then refuse every call).
inline Params params_from(Bytes& b, int mode) {
  Params p;
  if (mode == 0) return p;
  if (mode == 1) {
    auto f = [&] { return std::exp(std::fmod(b.real(3.0), 3.0)); };
    Geometry& g = p.geometry;
    g.L *= f(), g.r *= f(), g.H *= f(), g.H_R *= f(), g.L_R *= f(), g.r_R *= f();
    g.l_BC = g.H;
    g.l_ED = std::hypot(g.L_R - g.r_R, g.H_R);
    for (auto& r : p.mass.rocker) r.mass *= f(), r.com *= f(), r.inertia_z *= f();
    p.mass.plate_mass *= f(), p.mass.ring_mass *= f(), p.mass.grip_mass *= f();
    p.mass.grip_com_x *= f(), p.mass.grip_com_z *= f();
    p.mass.blade_mass = 0.1 * (f() - std::exp(-3.0));
    p.mass.blade_com_z = 0.1 * f();
    p.mass.lower_rod_mass = 0.005 * (f() - std::exp(-3.0));
    p.mass.upper_rod_mass = 0.005 * (f() - std::exp(-3.0));
    for (auto& s : p.servo) s.min = -0.5 * f(), s.max = 0.5 * f();
    return p;
  }
  static_assert(sizeof(Params) % sizeof(double) == 0, "Params is plain doubles");
  double all[sizeof(Params) / sizeof(double)];
  for (double& v : all) v = b.real(0.05);
  std::memcpy(static_cast<void*>(&p), all, sizeof p);
  return p;
}

// Model<float> casts the (double-validated) parameters without checking
// that float can hold them; keep float runs to magnitudes it represents with
// room for squares (|v| in [1e-12, 1e12] or 0).
inline bool float_safe(const Params& p) {
  double all[sizeof(Params) / sizeof(double)];
  std::memcpy(all, static_cast<const void*>(&p), sizeof p);
  for (double v : all)
    if (v != 0 && !(std::abs(v) >= 1e-12 && std::abs(v) <= 1e12)) return false;
  return true;
}

}  // namespace swashplate::fuzz
