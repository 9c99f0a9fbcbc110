// Feasibility of a pitch command and the real-time limiter (limiter.hpp).
#include "swashplate/core/limiter.hpp"

#include <cmath>

#include "swashplate/core/mixer.hpp"
#include "swashplate/core/plate_kinematics.hpp"

namespace swashplate {

const char* to_string(Constraint c) noexcept {
  switch (c) {
    case Constraint::none: return "none";
    case Constraint::servo_min: return "servo_min";
    case Constraint::servo_max: return "servo_max";
    case Constraint::lower_rod: return "lower_rod";
    case Constraint::upper_rod: return "upper_rod";
    case Constraint::other: return "other";
  }
  return "unknown";
}

template <class T>
bool command_feasible(const Model<T>& m, const PitchCommand<T>& cmd, Closure v,
                      ServoAngles<std::type_identity_t<T>>* phi_out,
                      ActiveConstraint* why) noexcept {
  ActiveConstraint w;
  ServoAngles<T> phi;
  // The geometric mixer (pose, then servo angles) without mix()'s own travel
  // check: the limiter wants the servo furthest outside, with a servo exactly
  // at its stop counted as outside (it returns strictly feasible commands).
  PlatePose<T> x;
  PoseTrig<T> t;
  Status<T> s = plate_pose(m, cmd, v, x, &t);
  if (s) s = servo_angles(m, t, phi);
  if (!s) {
    w.index = s.index;
    w.kind = s.error == Error::command_unreachable   ? Constraint::upper_rod
             : s.error == Error::lower_rod_unreachable ? Constraint::lower_rod
                                                       : Constraint::other;
  } else {
    if (phi_out) *phi_out = phi;
    // The servo furthest outside its travel (>= counts as outside: a servo at
    // its stop is on the boundary, and the limiter only returns points that
    // are strictly feasible).
    T worst = T(0);
    for (int i = 0; i < m.servo_count; ++i) {
      const T below = m.servo[i].travel_min - phi[i], above = phi[i] - m.servo[i].travel_max;
      const bool low = below >= above;
      const T excess = low ? below : above;
      if (excess >= T(0) && (w.kind == Constraint::none || excess > worst)) {
        worst = excess;
        w = {low ? Constraint::servo_min : Constraint::servo_max, std::int8_t(i + 1)};
      }
    }
  }
  if (why) *why = w;
  return w.kind == Constraint::none;
}

template <class T>
Status<T> limit_command(const Model<T>& m, const PitchCommand<T>& in, Closure v, LimitedCommand<T>& out,
                        int iterations) noexcept {
  if (!m.valid) return Status<T>::fail(Error::invalid_model);
  if (!std::isfinite(in.collective)) return Status<T>::fail(Error::non_finite_input, 1);
  if (!std::isfinite(in.az0)) return Status<T>::fail(Error::non_finite_input, 2);
  if (!std::isfinite(in.az90)) return Status<T>::fail(Error::non_finite_input, 3);
  const int n = iterations < 1 ? 1 : (iterations > kLimiterMaxIterations ? kLimiterMaxIterations : iterations);

  LimitedCommand<T> r;
  ActiveConstraint why;
  if (command_feasible(m, in, v, &r.servo, &why)) {
    r.command = in;
    out = r;
    return Status<T>::success();
  }
  r.limited = true;

  // Collective alone; if infeasible, bisect theta_0 * t, t in [0, 1].
  T t = T(1);
  PitchCommand<T> level{in.collective, in.collective, in.collective};
  ServoAngles<T> phi_lo;
  if (!command_feasible(m, level, v, &phi_lo, &r.collective_active)) {
    const PitchCommand<T> ref{};
    ActiveConstraint w0;
    if (!command_feasible(m, ref, v, &phi_lo, &w0)) {
      const Status<T> s = mix(m, ref, v, phi_lo);
      return s ? Status<T>::fail(Error::invalid_model) : s;
    }
    T lo = T(0), hi = T(1);
    for (int k = 0; k < n; ++k) {
      const T mid = T(0.5) * (lo + hi);
      const PitchCommand<T> c{in.collective * mid, in.collective * mid, in.collective * mid};
      ServoAngles<T> phi;
      ActiveConstraint w;
      if (command_feasible(m, c, v, &phi, &w)) {
        lo = mid;
        phi_lo = phi;
      } else {
        hi = mid;
        r.collective_active = w;
      }
    }
    t = lo;
    r.collective_clamped = true;
    r.collective_scale = lo;
    r.active = r.collective_active;
  }
  const T c0 = in.collective * t;
  const PitchCommand<T> ray{c0, c0 + (in.az0 - in.collective), c0 + (in.az90 - in.collective)};

  // The cyclic at the (clamped) collective: bisect its scale s in [0, 1].
  ServoAngles<T> phi_ray;
  ActiveConstraint w_ray;
  if (r.collective_clamped && command_feasible(m, ray, v, &phi_ray, &w_ray)) {
    r.command = ray;
    r.servo = phi_ray;
    out = r;
    return Status<T>::success();
  }
  if (!r.collective_clamped) w_ray = why;
  T lo = T(0), hi = T(1);
  ActiveConstraint w_hi = w_ray;
  for (int k = 0; k < n; ++k) {
    const T mid = T(0.5) * (lo + hi);
    ServoAngles<T> phi;
    ActiveConstraint w;
    if (command_feasible(m, scale_cyclic(ray, mid), v, &phi, &w)) {
      lo = mid;
      phi_lo = phi;
    } else {
      hi = mid;
      w_hi = w;
    }
  }
  r.command = scale_cyclic(ray, lo);
  r.servo = phi_lo;
  r.cyclic_scale = lo;
  r.active = w_hi;
  out = r;
  return Status<T>::success();
}

#define SWASHPLATE_INSTANTIATE(T)                                                                 \
  template bool command_feasible(const Model<T>&, const PitchCommand<T>&, Closure, ServoAngles<T>*, \
                                 ActiveConstraint*) noexcept;                                     \
  template Status<T> limit_command(const Model<T>&, const PitchCommand<T>&, Closure, LimitedCommand<T>&, \
                                   int) noexcept;

SWASHPLATE_INSTANTIATE(double)
SWASHPLATE_INSTANTIATE(float)

}  // namespace swashplate
