// Blade pitch over one rotor revolution and its Fourier content (docs/flight.md).
//
// For a plate pose (or a command, through the exact mixer), blade 1's pitch
// theta_b1(psi) at the N rotor azimuths psi_k = 2 pi k / N, k = 0..N-1 (every
// blade's pitch there too, on request), and its discrete
// Fourier series
//   theta_b1(psi) = a_0 + sum_{n>=1} (a_n cos(n psi) + b_n sin(n psi)),
//   a_0 = mean, a_n = (2/N) sum theta_k cos(n psi_k), b_n = (2/N) sum theta_k sin(n psi_k)
// (exact for harmonics n < N/2 of a band-limited curve; higher ones alias).
// What the mechanism delivers in the command's terms (limiter.hpp):
//   effective collective  a_0,
//   cyclic vector         (a_1, b_1) ~ (theta_az0 - theta_0, theta_az90 - theta_0),
//   amplitude             hypot(a_1, b_1), phase atan2(b_1, a_1) (azimuth of the peak),
// so theta_b1 ~ a_0 + A cos(psi - phase) plus the higher harmonics n >= 2.
// For a command of size e the first harmonics match it to O(e^2)
// (tests/test_flight.cpp).
//
// Real-time: templated, double and float, no heap (the caller owns the
// sample buffer), closed form per sample (N blade_pitch calls).
#pragma once

#include <type_traits>

#include "swashplate/core/model.hpp"
#include "swashplate/core/status.hpp"

namespace swashplate {

inline constexpr int kMaxHarmonics = 16;

template <class T>
struct PitchHarmonics {
  int samples = 0;      // N
  int harmonics = 0;    // highest n reported: min(kMaxHarmonics, (N - 1) / 2)
  T collective = T(0);  // a_0
  T cyclic_cos = T(0);  // a_1
  T cyclic_sin = T(0);  // b_1
  T cyclic_amplitude = T(0);
  T cyclic_phase = T(0);  // rad, in (-pi, pi]
  T amplitude[kMaxHarmonics + 1] = {};  // hypot(a_n, b_n); [0] = |a_0|, [1] = cyclic_amplitude
  T higher_rms = T(0);     // RMS of harmonics 2..harmonics: sqrt(sum A_n^2 / 2)
  T min = T(0), max = T(0);  // extremes of the samples
};

// Every blade's pitch at the N = `samples` azimuths (N >= 4) written to
// `pitches` (N x n_b, sample-major: pitches[k * n_b + j] is blade j + 1 at
// psi_k), or null (harmonics only). The harmonics are blade 1's.
// `closure` is the rotating closure used for the pitch (the mechanism: exact
// by default). invalid_argument for N < 4; the closure's error otherwise
// (out untouched; the buffers may be partly written).
template <class T>
Status<T> pitch_curve(const Model<T>& m, const PlatePose<T>& x, int samples, std::type_identity_t<T>* pitches,
                      PitchHarmonics<T>& out, Closure closure = Closure::exact) noexcept;

// The same for a command: pose by the exact mixer in variant `mixer`.
template <class T>
Status<T> pitch_curve(const Model<T>& m, const PitchCommand<T>& cmd, int samples, std::type_identity_t<T>* pitches,
                      PitchHarmonics<T>& out, Closure mixer = Closure::exact,
                      Closure closure = Closure::exact) noexcept;

}  // namespace swashplate
