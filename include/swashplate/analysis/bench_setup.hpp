// Bench setup of a swashplate (docs/flight_stacks.md, "Bench setup"): what
// the servos read at neutral, which rods and links to lengthen or shorten so
// that servo neutral (phi = 0) gives a level plate at its design height with
// a chosen collective, and the pulse each servo needs for a chosen command.
// Offline layer: double; no allocation beyond the results.
//
// At servo neutral the arm balls sit at C_i(0) = A_i + c_i (docs/model.md); a
// level plate at its design height (h = alpha = beta = 0) has its balls at
// B_i = (0, H, 0) + B_i^p. The pushrod that joins them is
//   l_i' = |B_i - C_i(0)|,  change dl_i = l_i' - l_i  (> 0: lengthen).
// With that plate the ring is level and unturned at theta_t = 0 (both ring
// yaws), so blade 1's ring ball is D = (0, H, 0) + D^R and its horn ball at
// pitch theta_0 is E = Q + Rot(u, theta_0) E^0, Q = (0, H + H_R, 0); the link
//   l_R' = |E - D|,  change dl_R = l_R' - l_R,
// one length for every blade (a level plate treats them alike).
// After both changes phi_ref = 0 and the collective at servo neutral is
// theta_0 (tests/analysis/test_bench_setup.cpp rebuilds the mechanism and checks).
//
// Pulses: the exact mixer's angles phi_i for the command (on the adjusted
// mechanism, and on the mechanism as described), through each servo's
// calibration, pulse_i = centre + s phi_i us_per_rad (stacks::ServoCalibration).
// Threads: a length change dl on a thread of pitch p (m per turn) is dl / p turns.
#pragma once

#include "swashplate/stacks/stack.hpp"
#include "swashplate/core/model.hpp"

namespace swashplate {

struct BenchOptions {
  double collective = 0;  // theta_0 wanted at servo neutral (rad)
  // The command whose pulses are asked: three-point, or first-harmonic when `harmonic`.
  PitchCommand<double> command{};
  bool harmonic = false;
  HarmonicCommand<double> harmonic_command{};
  stacks::Calibrations calibration{};  // our servo order
  double thread_pitch = 0;             // m per turn of the rod ends' thread; 0: no turns
};

struct BenchSetup {
  int servo_count = 3;
  ServoAngles<double> phi_ref;                           // the described mechanism's angles at the design pose (rad)
  Vec4<double> phi_ref_pulse = Vec4<double>::Zero();     // the pulses that hold them (us): the trim alternative
  double collective_at_neutral = 0;  // blade 1's pitch of the described mechanism at the design pose (rad)
  Vec4<double> pushrod = Vec4<double>::Zero();           // l_i' (m)
  Vec4<double> pushrod_change = Vec4<double>::Zero();    // dl_i (m, > 0 lengthen)
  double link = 0, link_change = 0;                      // l_R', dl_R (m)
  Vec4<double> pushrod_turns = Vec4<double>::Zero();     // dl_i / thread_pitch (0 without one)
  double link_turns = 0;
  PitchCommand<double> command{};                        // the three-point command of the pulses
  ServoAngles<double> phi_adjusted, phi_described;       // its exact angles (rad)
  Vec4<double> pulse_adjusted = Vec4<double>::Zero();    // us
  Vec4<double> pulse_described = Vec4<double>::Zero();
  bool described_ok = false;  // the described mechanism reaches the command (else its angles and pulses are 0)
  Status<double> described_status;
};

// Fails with invalid_model (a description that build_model refuses, before
// or after the changes), non_finite_input, invalid_argument (a negative or
// non-finite thread pitch, a calibration with us_per_rad = 0),
// command_off_branch (index 1) when the collective is past the horn's dead
// point (the adjusted head's working branch is not theta_0), or the mixer's
// failure for the command on the adjusted mechanism.
Status<double> bench_setup(const Params& p, const BenchOptions& o, BenchSetup& out);

// The description with the setup's rod and link lengths.
Params adjusted_params(const Params& p, const BenchSetup& s);

}  // namespace swashplate
