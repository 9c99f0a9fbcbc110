// Servo sizing: the worst actuator torque over a grid of steady flight
// states, per servo, with the state where it occurs (docs/flight.md). Offline.
//
// A state of the grid: a pitch command (collective x cyclic magnitude x
// direction, analysis/command_grid.hpp), held by the exact mixer (servo
// angles phi = mix(cmd), the plate still), the rotor turning at a constant
// speed in the description's own direction (rpm; d theta_t / dt = s rpm 2 pi / 60
// with s = -1 for rotation = "cw"; a negative rpm turns it backwards) and seen
// at an azimuth theta_t, and the blade pitching moments: for
// 1 or 2 blades each on a grid in [-M, M] (moment_steps values each); for
// more blades, the patterns M_bk = m for m on that grid (every blade alike)
// and M_bk = M cos(psi_k - 2 pi j / 8), j = 0..7 (a first-harmonic moment
// around the disc). inverse_dynamics (the complete model: every body,
// gravity, the loads) gives tau_1..n there with q_dot = (servo rates, Omega),
// q_ddot = (servo accelerations, 0). Optionally:
//  - servo_rate_max v > 0: each state is also evaluated with the servo rates
//    at every pattern in {-v, 0, v}^n (27 or 81 patterns);
//  - servo_accel_max a > 0: the servo accelerations anywhere in the box
//    |phi_ddot_j| <= a; because tau is affine in q_ddot (tau = tau(0) + M q_ddot),
//    the worst case is found exactly: |tau_i| <= |tau_i(0)| + a sum_j |M_ij|,
//    reached at phi_ddot_j = a sign(tau_i(0)) sign(M_ij) (reported in the state).
// Commands outside the reachable set (core/limiter.hpp) are skipped and counted.
// With 4 servos the torques are the minimum-norm distribution of the
// dynamics (core/dynamics.hpp); Distribution::first_three loads servos 1-3
// alone (tau_4 = 0, J_3^T tau_3 = -Q_x), for comparison.
//
// Threads: the flattened grid over the one thread pool (thread_pool.hpp);
// each worker keeps its own worst case, and ties go to the lowest grid
// index, so the result is the serial scan's (first occurrence of the maximum).
#pragma once

#include "swashplate/analysis/thread_pool.hpp"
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
  Closure closure = Closure::exact;
  enum class Distribution : unsigned char { minimum_norm, first_three } distribution = Distribution::minimum_norm;
  int threads = 2;
  // When set, the progress of the sweep over the states (thread_pool.hpp).
  ProgressHook on_progress = nullptr;
};

// The distribution's names (core/types.hpp: one table by value).
inline constexpr const char* kDistributionNames[] = {"minimum_norm", "first_three"};
constexpr const char* to_string(SizingGrid::Distribution d) noexcept { return kDistributionNames[std::size_t(d)]; }
constexpr bool from_string(std::string_view name, SizingGrid::Distribution& out) noexcept {
  return from_names(kDistributionNames, name, out);
}

struct SizingState {
  PitchCommand<double> command;
  double cyclic = 0, direction = 0;  // of the command (rad)
  double rpm = 0, azimuth = 0;       // rotor speed (rpm), theta_t (rad)
  BladeMoments<double> loads;
  ServoAngles<double> phi;           // mix(command)
  ServoVector<double> servo_rate = ServoVector<double>::Zero(), servo_accel = ServoVector<double>::Zero();
};

struct ServoWorst {
  bool found = false;
  double torque = 0;       // signed, N m (> 0 along increasing phi_i)
  double torque_kgcm = 0;  // signed, kg cm
  SizingState state;
};

struct ServoSizing {
  SizingGrid grid;
  int servo_count = 3;
  ServoWorst servo[kMaxServos];
  long commands = 0, unreachable_commands = 0;
  long states = 0;   // inverse-dynamics states evaluated (acceleration columns not counted)
  long failed = 0;   // states whose dynamics failed (kinematics singular, ...)
  Status<double> first_failure;
};

// The torques at one state (its `phi` is recomputed from the command).
Status<double> sizing_torques(const Model<double>& m, const SizingState& s, const SizingGrid& g,
                              ServoVector<double>& tau);

// invalid_argument for a grid with a step count < 1, threads < 1, or
// negative / non-finite ranges; invalid_model for a model without valid data.
Status<double> size_servos(const Model<double>& m, const SizingGrid& g, ServoSizing& out);

}  // namespace swashplate
