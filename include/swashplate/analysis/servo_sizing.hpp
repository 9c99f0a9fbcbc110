// Servo sizing: the worst actuator torque over a grid of steady flight
// states, per servo, with the state where it occurs (issue 8). Offline.
//
// A state of the grid: a pitch command (collective x cyclic magnitude x
// direction, the cyclic vector of limiter.hpp), held by the exact mixer
// (servo angles phi = mix(cmd), the plate still), the rotor turning at a
// constant speed (rpm) and seen at an azimuth theta_t, and blade pitching
// moments (M_b1, M_b2) each on a grid in [-M, M]. inverse_dynamics (the
// complete model: every body, gravity, the loads) gives tau_1..3 there with
// q = (phi, theta_t), q_dot = (servo rates, Omega), q_ddot = (servo
// accelerations, 0). Optionally:
//  - servo_rate_max v > 0: each state is also evaluated with the servo rates
//    at every pattern in {-v, 0, v}^3 (27 patterns);
//  - servo_accel_max a > 0: the servo accelerations anywhere in the box
//    |phi_ddot_j| <= a; because tau is affine in q_ddot (tau = tau(0) + M q_ddot),
//    the worst case is found exactly: |tau_i| <= |tau_i(0)| + a sum_j |M_ij|,
//    reached at phi_ddot_j = a sign(tau_i(0)) sign(M_ij) (reported in the state).
// Commands outside the reachable set (limiter.hpp) are skipped and counted.
//
// Threads: the flattened grid is split into `threads` contiguous blocks, one
// plain std::thread each (2 by default); each keeps its own worst case and the
// blocks are merged in order, so the result is the serial scan's (first
// occurrence of the maximum). A general batch API is a separate issue.
#pragma once

#include "swashplate/core/constants.hpp"
#include "swashplate/core/dynamics.hpp"
#include "swashplate/core/limiter.hpp"

namespace swashplate {

inline constexpr double kNewtonMetrePerKgCm = 0.0980665;  // 1 kg cm = 0.0980665 N m

// Default grid, for the Table 1 mechanism: the plate, grips (85.6 g) and blade
// inertia (~7.9e-4 kg m^2) of a 600-700 class helicopter, whose head speeds
// are 1000-2000 rpm; collective +-12 deg and cyclic up to 10 deg, the usual
// 3-D flight setup; blade pitching moments up to the paper's A_m = 0.6 N m.
struct SizingGrid {
  double collective_max = 12.0 * kDeg;
  int collective_steps = 5;   // -12, -6, 0, 6, 12 deg
  double cyclic_max = 10.0 * kDeg;
  int cyclic_steps = 3;       // 0, 5, 10 deg
  int directions = 8;         // every 45 deg
  double rpm_min = 1000, rpm_max = 2000;
  int rpm_steps = 3;          // 1000, 1500, 2000 rpm
  int azimuths = 24;          // rotor azimuth every 15 deg
  double blade_moment_max = 0.6;  // N m
  int moment_steps = 3;       // M_b1, M_b2 each in {-0.6, 0, 0.6}
  double servo_rate_max = 0;  // rad/s (0: servos still)
  double servo_accel_max = 0; // rad/s^2 (0: no acceleration)
  Variant variant = Variant::exact;
  int threads = 2;
};

struct SizingState {
  PitchCommand<double> command;
  double cyclic = 0, direction = 0;  // of the command (rad)
  double rpm = 0, azimuth = 0;       // rotor speed (rpm), theta_t (rad)
  BladeMoments<double> loads;
  ServoAngles<double> phi;           // mix(command)
  Vec3<double> servo_rate = Vec3<double>::Zero(), servo_accel = Vec3<double>::Zero();
};

struct ServoWorst {
  bool found = false;
  double torque = 0;       // signed, N m (> 0 along increasing phi_i)
  double torque_kgcm = 0;  // signed, kg cm
  SizingState state;
};

struct ServoSizing {
  SizingGrid grid;
  ServoWorst servo[3];
  long commands = 0, unreachable_commands = 0;
  long states = 0;   // inverse-dynamics states evaluated (acceleration columns not counted)
  long failed = 0;   // states whose dynamics failed (kinematics singular, ...)
  Status<double> first_failure;
};

// The torques at one state (its `phi` is recomputed from the command).
Status<double> sizing_torques(const Model<double>& m, const SizingState& s, Variant v, Vec3<double>& tau);

// invalid_argument for a grid with a step count < 1, threads < 1, or
// negative / non-finite ranges; invalid_model for a model without valid data.
Status<double> size_servos(const Model<double>& m, const SizingGrid& g, ServoSizing& out);

}  // namespace swashplate
