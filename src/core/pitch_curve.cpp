// Blade pitch over a revolution and its harmonics (pitch_curve.hpp).
#include "swashplate/core/pitch_curve.hpp"

#include <cmath>

#include "fast_math.hpp"

#include "linalg.hpp"
#include "swashplate/core/constants.hpp"
#include "swashplate/core/geometry.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/rotor_kinematics.hpp"

namespace swashplate {

template <class T>
Status<T> pitch_curve(const Model<T>& m, const PlatePose<T>& x, int N, std::type_identity_t<T>* pitches,
                      PitchHarmonics<T>& out, Closure closure) noexcept {
  if (!m.valid) return Status<T>::fail(Error::invalid_model);
  if (!all_finite(x)) return Status<T>::fail(Error::non_finite_input, first_non_finite(x));
  if (N < 4) return Status<T>::fail(Error::invalid_argument, 1, T(N));
  PitchHarmonics<T> r;
  r.samples = N;
  r.harmonics = (N - 1) / 2 < kMaxHarmonics ? (N - 1) / 2 : kMaxHarmonics;
  const PoseTrig<T> xt = fast::trig(x);
  T a[kMaxHarmonics + 1] = {}, b[kMaxHarmonics + 1] = {};
  const T two_pi = Constants<T>::two_pi;
  const int nb = m.rotor.blades;
  for (int k = 0; k < N; ++k) {
    const T psi = two_pi * T(k) / T(N);
    BladePitch<T> tb;
    const Status<T> s = blade_pitch(m, xt, std::cos(psi), std::sin(psi), closure, tb);
    if (!s) return s;
    const T th = tb[0];
    if (pitches)
      for (int j = 0; j < nb; ++j) pitches[k * nb + j] = tb[j];
    if (k == 0 || th < r.min) r.min = th;
    if (k == 0 || th > r.max) r.max = th;
    a[0] += th;
    // cos(n psi_k) with the argument reduced exactly: n k mod N.
    for (int n = 1; n <= r.harmonics; ++n) {
      const T arg = two_pi * T((long(n) * k) % N) / T(N);
      a[n] += th * std::cos(arg);
      b[n] += th * std::sin(arg);
    }
  }
  const T inv = T(1) / T(N);
  r.collective = a[0] * inv;
  r.amplitude[0] = std::abs(r.collective);
  for (int n = 1; n <= r.harmonics; ++n) {
    a[n] *= T(2) * inv;
    b[n] *= T(2) * inv;
    r.amplitude[n] = std::hypot(a[n], b[n]);
  }
  r.cyclic_cos = a[1];
  r.cyclic_sin = b[1];
  r.cyclic_amplitude = r.amplitude[1];
  r.cyclic_phase = std::atan2(b[1], a[1]);
  // Sum of squares of harmonics 2..harmonics, each contributing A_n^2 / 2
  // (no subtraction of large numbers, so it stays clean in float).
  T rest = T(0);
  for (int n = 2; n <= r.harmonics; ++n) rest += T(0.5) * r.amplitude[n] * r.amplitude[n];
  r.higher_rms = std::sqrt(rest);
  out = r;
  return Status<T>::success();
}

template <class T>
Status<T> pitch_curve(const Model<T>& m, const PitchCommand<T>& cmd, int N, std::type_identity_t<T>* pitches,
                      PitchHarmonics<T>& out, Closure mixer, Closure closure) noexcept {
  PlatePose<T> x;
  const Status<T> s = plate_pose(m, cmd, mixer, x);
  if (!s) return s;
  return pitch_curve(m, x, N, pitches, out, closure);
}

#define SWASHPLATE_INSTANTIATE(T)                                                                        \
  template Status<T> pitch_curve(const Model<T>&, const PlatePose<T>&, int, T*, PitchHarmonics<T>&, Closure) noexcept; \
  template Status<T> pitch_curve(const Model<T>&, const PitchCommand<T>&, int, T*, PitchHarmonics<T>&, Closure, \
                                 Closure) noexcept;

SWASHPLATE_INSTANTIATE(double)
SWASHPLATE_INSTANTIATE(float)

}  // namespace swashplate
