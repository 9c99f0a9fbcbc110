// Commands as flight controllers think of them, and the grids and the
// feasibility bisection of the offline sweeps, written once.
//
// A three-point command is split into collective theta_0 and the cyclic
// vector c = (theta_az0 - theta_0, theta_az90 - theta_0), so that to first
// order blade 1 sees theta_0 + c_0 cos(theta_t) + c_90 sin(theta_t)
// (core/limiter.hpp); |c| is the cyclic magnitude and atan2(c_90, c_0) its
// direction (the azimuth of the pitch peak).
#pragma once

#include <cmath>

#include "swashplate/core/constants.hpp"
#include "swashplate/core/limiter.hpp"
#include "swashplate/core/types.hpp"

namespace swashplate {

// (theta_0, theta_0 + a cos psi, theta_0 + a sin psi).
inline PitchCommand<double> cyclic_command(double collective, double magnitude, double direction) noexcept {
  return {collective, collective + magnitude * std::cos(direction), collective + magnitude * std::sin(direction)};
}

// Value i of n evenly spaced values from lo to hi, both ends included (lo when n = 1).
inline double grid_value(double lo, double hi, int n, int i) noexcept {
  return n == 1 ? lo : lo + (hi - lo) * double(i) / double(n - 1);
}

// Direction k of n around the circle: 2 pi k / n.
inline double grid_direction(int n, int k) noexcept { return Constants<double>::two_pi * double(k) / double(n); }

// The first boundary crossing of feasible(a) for a in [0, search_max], with
// feasible(0) true: a coarse scan in steps of `step`, then bisection of the
// bracket to `tolerance`. `boundary` is the last feasible point, `unbounded`
// true if search_max is still feasible, `active` the constraint met just
// beyond. The bisection is bounded (200 halvings: below any double spacing).
template <class F>
void first_crossing(F&& feasible, double search_max, double step, double tolerance, double& boundary,
                    bool& unbounded, ActiveConstraint& active) {
  const long n = long(std::ceil(search_max / step));
  double lo = 0, hi = -1;
  for (long s = 1; s <= n; ++s) {
    const double a = std::fmin(search_max, double(s) * step);
    ActiveConstraint w;
    if (feasible(a, w)) {
      lo = a;
    } else {
      hi = a;
      active = w;
      break;
    }
  }
  unbounded = hi < 0;
  if (unbounded) {
    boundary = lo;
    active = ActiveConstraint{};
    return;
  }
  for (int it = 0; it < 200 && hi - lo > tolerance; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    ActiveConstraint w;
    if (feasible(mid, w)) {
      lo = mid;
    } else {
      hi = mid;
      active = w;
    }
  }
  boundary = lo;
}

}  // namespace swashplate
