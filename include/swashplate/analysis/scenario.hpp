// Prescribed motions: the paper's numerical example (docs/model.md, section 6)
// and user-defined trajectories of the same family, with analytic rates and
// accelerations, plus the blade-moment law.
#pragma once

#include "swashplate/core/constants.hpp"
#include "swashplate/core/dynamics.hpp"

namespace swashplate {

// One term A sin(w1 t + p1) cos(w2 t + p2) of a servo trajectory.
struct WaveTerm {
  double amplitude = 0;  // rad
  double w1 = 0, p1 = 0;  // rad/s, rad
  double w2 = 0, p2 = 0;  // rad/s, rad
};

// phi_i(t) = offset + sum of terms.
struct ServoTrajectory {
  static constexpr int kMaxTerms = 4;
  double offset = 0;
  int count = 0;
  WaveTerm term[kMaxTerms];
};

struct Scenario {
  // Trajectories of servos 1..driven; on a 4-servo plate with driven = 3 the
  // fourth servo follows the plate (its angle, rate and acceleration those of
  // the pose servos 1-3 set: no binding), as the paper's example is written
  // for 3 servos.
  ServoTrajectory servo[kMaxServos];
  int driven = 3;
  double rotor_speed = 5 * kPi;  // theta_t_dot, rad/s (150 rpm)
  double rotor_phase = 0;                            // theta_t(0), rad
  // Blade moments M_bk = A_m sin(nu t - 2 pi (k - 1) / n_b) cos(nu t) (the
  // paper's M_b1 = A_m sin(nu t) cos(nu t), M_b2 = A_m sin(nu t - pi) cos(nu t)).
  double moment_amplitude = 0.6;                      // A_m, N m
  double moment_frequency = kPi;   // nu, rad/s
  double t_begin = 0, t_end = 2, dt = 1e-3;           // s

  // The paper's example: phi1 = 0.4 sin(13t) cos(12t), phi2 = 0.5 sin(15t) cos(11t),
  // phi3 = 0.3 sin(7t), 150 rpm, A_m = 0.6 N m, t in [0, 2] s by 1 ms.
  static Scenario paper();

  // Number of samples t_begin, t_begin + dt, ..., t_end (both ends; t_end is
  // included when it lies on the grid to 1e-9 dt).
  long samples() const;
  double time(long k) const { return t_begin + double(k) * dt; }
  // Empty when the scenario makes sense; otherwise why not.
  const char* check() const;
};

// The state of the driven servos and the rotor, and the loads of `blades`
// blades, at time t (servos beyond `driven` are left at zero).
template <class T>
void sample(const Scenario& s, double t, int blades, MechanismState<T>& state, BladeMoments<T>& loads) noexcept;

}  // namespace swashplate
