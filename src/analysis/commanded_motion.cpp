// Commanded motion: rows mixed into servo angles, cubic-spline rates and
// accelerations (commanded_motion.hpp).
#include "swashplate/analysis/commanded_motion.hpp"

#include <cmath>

#include "swashplate/core/mixer.hpp"

namespace swashplate {

void spline_derivatives(const std::vector<double>& x, const std::vector<double>& y, std::vector<double>& d1,
                        std::vector<double>& d2) {
  // Second derivatives M_k of the cubic spline: for interior knots
  //   h_{k-1} M_{k-1} + 2 (h_{k-1} + h_k) M_k + h_k M_{k+1} = 6 (s_k - s_{k-1}),
  // s_k = (y_{k+1} - y_k) / h_k; not-a-knot: the third derivative is continuous
  // at x_1 and x_{n-2}, i.e. h_1 (M_1 - M_0) = h_0 (M_2 - M_1) and likewise at the end.
  const std::size_t n = x.size();
  d1.assign(n, 0.0);
  d2.assign(n, 0.0);
  if (n < 4) return;
  std::vector<double> h(n - 1), s(n - 1);
  for (std::size_t k = 0; k + 1 < n; ++k) h[k] = x[k + 1] - x[k], s[k] = (y[k + 1] - y[k]) / h[k];
  // A banded system in M_0..M_{n-1}: rows 0 and n-1 the not-a-knot conditions,
  // eliminated into rows 1 and n-2 to keep it tridiagonal.
  std::vector<double> a(n, 0.0), b(n, 0.0), c(n, 0.0), r(n, 0.0);
  for (std::size_t k = 1; k + 1 < n; ++k) {
    a[k] = h[k - 1];
    b[k] = 2 * (h[k - 1] + h[k]);
    c[k] = h[k];
    r[k] = 6 * (s[k] - s[k - 1]);
  }
  // M_0 = M_1 + (h_0 / h_1)(M_1 - M_2) = (1 + h_0/h_1) M_1 - (h_0/h_1) M_2.
  const double p0 = h[0] / h[1];
  b[1] += a[1] * (1 + p0);
  c[1] -= a[1] * p0;
  a[1] = 0;
  // M_{n-1} = (1 + q) M_{n-2} - q M_{n-3}, q = h_{n-2} / h_{n-3}.
  const std::size_t e = n - 2;
  const double q = h[n - 2] / h[n - 3];
  b[e] += c[e] * (1 + q);
  a[e] -= c[e] * q;
  c[e] = 0;
  // Thomas algorithm on rows 1..n-2.
  for (std::size_t k = 2; k <= e; ++k) {
    const double w = a[k] / b[k - 1];
    b[k] -= w * c[k - 1];
    r[k] -= w * r[k - 1];
  }
  std::vector<double> M(n, 0.0);
  M[e] = r[e] / b[e];
  for (std::size_t k = e - 1; k >= 1; --k) M[k] = (r[k] - c[k] * M[k + 1]) / b[k];
  M[0] = (1 + p0) * M[1] - p0 * M[2];
  M[n - 1] = (1 + q) * M[n - 2] - q * M[n - 3];
  for (std::size_t k = 0; k < n; ++k) {
    d2[k] = M[k];
    // y'(x_k) from the interval to the right (the last from the left).
    if (k + 1 < n)
      d1[k] = s[k] - h[k] * (2 * M[k] + M[k + 1]) / 6;
    else
      d1[k] = s[k - 1] + h[k - 1] * (M[k - 1] + 2 * M[k]) / 6;
  }
}

Status<double> commanded_states(const Model<double>& m, const CommandHistory& h, Closure c, CommandedStates& out,
                                long* failed_row) {
  if (!m.valid) return Status<double>::fail(Error::invalid_model);
  const std::size_t n = h.t.size();
  const bool harmonic = !h.harmonic.empty();
  if (n < 4 || (harmonic ? h.harmonic.size() : h.command.size()) != n || (harmonic && !h.command.empty()))
    return Status<double>::fail(Error::invalid_argument, 0);
  if (!h.rotor_speed.empty() && h.rotor_speed.size() != n) return Status<double>::fail(Error::invalid_argument, 0);
  if (!h.moments.empty() && h.moments.size() != n) return Status<double>::fail(Error::invalid_argument, 0);
  if (!std::isfinite(h.default_speed) || !std::isfinite(h.azimuth0))
    return Status<double>::fail(Error::invalid_argument, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const int row = int(std::min<std::size_t>(k + 1, 127));
    if (!std::isfinite(h.t[k]) || (k > 0 && !(h.t[k] > h.t[k - 1])))
      return Status<double>::fail(Error::invalid_argument, row);
    if (!h.rotor_speed.empty() && !std::isfinite(h.rotor_speed[k]))
      return Status<double>::fail(Error::invalid_argument, row);
  }
  const int ns = m.servo_count;
  std::vector<std::vector<double>> phi(static_cast<std::size_t>(ns), std::vector<double>(n, 0.0));
  for (std::size_t k = 0; k < n; ++k) {
    ServoAngles<double> a;
    const Status<double> s = harmonic ? mix(m, h.harmonic[k], c, a) : mix(m, h.command[k], c, a);
    if (!s) {
      if (failed_row) *failed_row = long(k);
      return s;
    }
    for (int i = 0; i < ns; ++i) phi[std::size_t(i)][k] = a[i];
  }
  CommandedStates r;
  r.state.resize(n);
  r.loads.resize(n);
  std::vector<double> d1, d2;
  for (int i = 0; i < ns; ++i) {
    spline_derivatives(h.t, phi[std::size_t(i)], d1, d2);
    for (std::size_t k = 0; k < n; ++k) {
      r.state[k].phi[i] = phi[std::size_t(i)][k];
      r.state[k].phi_dot[i] = d1[k];
      r.state[k].phi_ddot[i] = d2[k];
    }
  }
  std::vector<double> speed(n, h.default_speed), accel(n, 0.0);
  if (!h.rotor_speed.empty()) {
    speed = h.rotor_speed;
    std::vector<double> dd;
    spline_derivatives(h.t, speed, accel, dd);
  }
  double azimuth = h.azimuth0;
  const int blades = m.rotor.blades;
  for (std::size_t k = 0; k < n; ++k) {
    if (k > 0) azimuth += 0.5 * (speed[k] + speed[k - 1]) * (h.t[k] - h.t[k - 1]);
    r.state[k].azimuth = azimuth;
    r.state[k].azimuth_rate = speed[k];
    r.state[k].azimuth_accel = accel[k];
    if (!h.moments.empty()) {
      r.loads[k] = h.moments[k];
    } else {
      MechanismState<double> unused;
      sample(h.moment_law, h.t[k], blades, unused, r.loads[k]);
    }
  }
  out = std::move(r);
  return Status<double>::success();
}

}  // namespace swashplate
