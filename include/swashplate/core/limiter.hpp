// The reachable set of pitch commands and a real-time limiter that brings any
// command back into it (docs/flight.md).
//
// A command (theta_0, theta_az0, theta_az90) is *feasible* when the exact
// mixer (mixer.hpp, in the chosen variant) finds a pose for it (the upper
// rods reach: no command_unreachable), the lower rods reach (no
// lower_rod_unreachable), and every servo angle lies in its travel
// [travel_min_i, travel_max_i] (the servo descriptions).
//
// Cyclic is measured relative to the collective: a command is split into
//   collective theta_0 and the cyclic vector c = (theta_az0 - theta_0, theta_az90 - theta_0),
// so that to first order blade 1 sees theta_0 + c_0 cos(psi) + c_90 sin(psi)
// (pitch_curve.hpp); |c| is the cyclic magnitude and atan2(c_90, c_0) its
// direction (the azimuth of the pitch peak).
//
// Real-time: templated on the scalar, instantiated for double and float, no
// heap, no exceptions, a fixed number of mixer calls, never NaN.
#pragma once

#include <cstdint>
#include <type_traits>

#include "swashplate/core/model.hpp"
#include "swashplate/core/status.hpp"

namespace swashplate {

// Which limit a command meets (or violates).
enum class Constraint : std::uint8_t {
  none = 0,
  servo_min,  // servo `index` (1..n) at or below its servo_min
  servo_max,  // servo `index` (1..n) at or above its servo_max
  lower_rod,  // pushrod `index` (1..n) cannot reach (Error::lower_rod_unreachable)
  upper_rod,  // an upper rod cannot reach: no pose has this pitch
              // (Error::command_unreachable; index 1 collective, 2 az0, 3 az90)
  other,      // any other mixer failure (not expected for a valid model)
};
const char* to_string(Constraint c) noexcept;

struct ActiveConstraint {
  Constraint kind = Constraint::none;
  std::int8_t index = 0;
};

// Feasibility of one command (`phi` and `why` may be nullptr). `phi` receives the servo angles whenever the
// mixer succeeds (even if they violate the travel), `why` the violated
// constraint (none when feasible). When several servos are out of travel,
// the one furthest out is named. Non-finite inputs and an invalid model are
// infeasible with Constraint::other.
template <class T>
bool command_feasible(const Model<T>& m, const PitchCommand<T>& cmd, Closure v,
                      ServoAngles<std::type_identity_t<T>>* phi = nullptr,
                      ActiveConstraint* why = nullptr) noexcept;

// The command with its cyclic vector scaled by s (collective kept).
template <class T>
inline PitchCommand<T> scale_cyclic(const PitchCommand<T>& c, T s) noexcept {
  return {c.collective, c.collective + s * (c.az0 - c.collective), c.collective + s * (c.az90 - c.collective)};
}

// Bisection steps of the limiter: the boundary is found to 2^-iterations of
// the cyclic vector (double: 1e-15; float: 6e-8, below float resolution).
template <class T>
inline constexpr int kLimiterIterations = 50;
template <>
inline constexpr int kLimiterIterations<float> = 24;
inline constexpr int kLimiterMaxIterations = 64;

template <class T>
struct LimitedCommand {
  PitchCommand<T> command;      // the reachable command the limiter returns
  ServoAngles<T> servo;         // its exact servo angles (mixer, same variant)
  T collective_scale = T(1);    // theta_0 out / theta_0 in (1 unless clamped)
  T cyclic_scale = T(1);        // |c| out / |c| in (1 unless the cyclic was scaled)
  bool limited = false;         // the command was changed
  bool collective_clamped = false;
  // The constraint met at the returned boundary point: the cyclic's when the
  // cyclic was scaled, else the collective's; none when the input was inside.
  ActiveConstraint active;
  ActiveConstraint collective_active;  // the collective's, when it was clamped
};

// Limit a command to the reachable set:
//  1. feasible input: returned unchanged (limited = false);
//  2. collective alone (theta_0 with zero cyclic) infeasible: the collective
//     is scaled toward 0 (the reference configuration, always feasible) to
//     the boundary by bisection;
//  3. the cyclic vector is scaled along its ray toward 0 (at the possibly
//     clamped collective) to the boundary by bisection.
// Each bisection runs exactly `iterations` steps (clamped to 1..64) and keeps
// its feasible end, so the output is always feasible and lies within
// 2^-iterations (of the ray from the centre to the input) of a boundary point:
// the other end of the final bracket is infeasible. Along rays that cross the
// boundary once (every ray of the Table 1 mechanism, tests/core/test_limiter.cpp)
// that is the point where the ray leaves the reachable set.
// Costs at most 4 + 2 * iterations mixer calls (inside: 1). Errors: non_finite_input,
// invalid_model, or the reference command's failure if even (0, 0, 0) is
// infeasible (only possible for an inconsistent model); `out` is then untouched.
template <class T>
Status<T> limit_command(const Model<T>& m, const PitchCommand<T>& in, Closure v, LimitedCommand<T>& out,
                        int iterations = kLimiterIterations<T>) noexcept;

}  // namespace swashplate
