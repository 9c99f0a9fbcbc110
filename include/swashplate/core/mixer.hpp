// The servo mixer a flight controller calls each cycle: pitch command ->
// plate pose -> servo angles (docs/model.md, section 4).
//
// Three-point command (theta_0, theta_az0, theta_az90):
//  - h from the collective: the pitch a level plate at height h gives blade 1
//    is one quadratic in h (eq. 4.2), its working root fixed at the design pose;
//  - (alpha, beta) at that h so that blade 1 has pitch theta_az0 at rotor
//    azimuth 0 and theta_az90 at 90 deg. Closed form where the mechanism
//    allows it (a relative ring whose blade-1 ball lies on the guide's
//    radial, e.g. Table 1: theta_az0 then fixes alpha alone, eq. 4.3-4.4),
//    otherwise a 2 x 2 Newton solve from the linearised solution (eq. 4.5);
//    the paper closure: the slopes (sigma_z, sigma_x) in closed form (the
//    paper's eq. 28), then the pose with those slopes (eq. 2.6).
// First-harmonic command (theta_0, lateral, longitudinal): the pose whose blade-1
// pitch over one revolution has exactly that mean and first harmonic in blade
// 1's azimuth (eq. 4.6), by Newton on its discrete Fourier coefficients.
#pragma once

#include "swashplate/core/model.hpp"

namespace swashplate {

// Pitch command -> pose. `trig` (optional) receives the pose's sines and
// cosines. command_unreachable names the input that has no solution (1
// collective, 2 az0, 3 az90; amount: the link's length mismatch where known),
// command_off_branch a command past the horn's dead point (index as above:
// the Newton closure's blade pitch would be theta_cmd + pi there, the paper
// closure's slope beyond 90 deg), closure_unsupported the paper closure on
// another rotor.
template <class T>
Status<T> plate_pose(const Model<T>& m, const PitchCommand<T>& cmd, Closure c, PlatePose<T>& out,
                     PoseTrig<T>* trig = nullptr) noexcept;

// The full mixer: pitch command -> servo angles (and the pose, if asked).
// Fails with servo_travel_exceeded when an angle leaves its travel.
template <class T>
Status<T> mix(const Model<T>& m, const PitchCommand<T>& cmd, Closure c, ServoAngles<T>& out,
              PlatePose<T>* pose = nullptr) noexcept;

// The travel check of mix() and of the direct kinematics' callers:
// servo_travel_exceeded for the servo furthest outside its travel
// [travel_min, travel_max] (index 1-based; amount the signed excess
// phi_i - travel_max > 0 or phi_i - travel_min < 0, rad); the first of equal
// excesses. Success when every servo is within.
template <class T>
Status<T> check_travel(const Model<T>& m, const ServoAngles<T>& phi) noexcept;

// The first-harmonic command (core/types.hpp): blade 1's pitch over one
// revolution, sampled at kHarmonicSamples azimuths, has mean `collective` and
// first harmonic s (lateral cos psi - longitudinal sin psi), psi = theta_t +
// psi_1 blade 1's azimuth. In rotor azimuth that is a cos theta_t + b sin theta_t
// with (a, b) = (hc lat - hs lon, -hs lat - hc lon), (hc, hs) = s (cos psi_1,
// sin psi_1) (RotorModel::harmonic_c, harmonic_s). Newton from the three-point
// command (theta_0, theta_0 + a, theta_0 + b); not_converged if it fails.
template <class T>
Status<T> plate_pose(const Model<T>& m, const HarmonicCommand<T>& cmd, Closure c, PlatePose<T>& out,
                     PoseTrig<T>* trig = nullptr) noexcept;
template <class T>
Status<T> mix(const Model<T>& m, const HarmonicCommand<T>& cmd, Closure c, ServoAngles<T>& out,
              PlatePose<T>* pose = nullptr) noexcept;

// Samples per revolution of the harmonic command's Fourier coefficients: the
// pitch curve's harmonics n >= 23 (which alias onto the first) are below
// double rounding for cyclic up to 20 deg.
inline constexpr int kHarmonicSamples = 24;

// The blade-1 pitch at rotor azimuth theta_t for a level plate at height h
// (the definition of the collective), and its derivative in h.
template <class T>
Status<T> level_pitch(const Model<T>& m, T h, T& theta, T* dtheta_dh = nullptr) noexcept;

}  // namespace swashplate
