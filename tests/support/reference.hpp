// An independent re-statement of the geometry of the specification
// (docs/model.md), for tests only.
//
// Mech is the paper's machine (Table 1's topology: 3 servos at 0, 120, 240
// deg, rockers about -Z0, two blades, the relative ring): the rotations Rx,
// Ry, Rz as printed, the points A_i, B_i, C_i, O', Q, D_i, E_i, the slope
// phi_t of eq. 17 and the paper's planar closure of eq. 24. General is any
// mechanism a Params describes (docs/model.md's points, written again from its
// text: servo axes and arms, the guide's R_NR, the relative and driver ring
// yaws, n_b blades).
// Neither includes swashplate/core/geometry.hpp (nor anything under src/), so
// the tests compare the core against a second derivation, not against itself.
// Only Params (plain input data) is shared.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <functional>

#include "swashplate/core/params.hpp"
#include "support/rotations.hpp"

namespace swashplate::ref {

using test::M3;
using test::V3;

inline constexpr double kPi = 3.14159265358979323846;

// docs/model.md "Frames and rotations" (support/rotations.hpp).
using test::dRx;
using test::dRz;
using test::Rx;
using test::Ry;
using test::Rz;

// Rot(u, a): the right-handed rotation by a about the unit vector u (Rodrigues).
inline M3 Rot(const V3& u, double a) {
  const V3 n = u.normalized();
  M3 K;
  K << 0, -n[2], n[1], n[2], 0, -n[0], -n[1], n[0], 0;
  return M3::Identity() + std::sin(a) * K + (1 - std::cos(a)) * K * K;
}

// The mechanism of docs/model.md for one parameter set of Table 1's shape (its
// lengths read off the general description: L = |c_1|, r = |B_1^p|, H, l_BC =
// l_1, H_R, L_R = |E^0|, r_R = |D^R|, l_ED = l_R).
struct Mech {
  double L, r, H, l, HR, LR, rR, lED;

  explicit Mech(const Params& p = Params::table1())
      : L(p.servo[0].arm.norm()), r(p.servo[0].ball.norm()), H(p.plate.height), l(p.servo[0].rod),
        HR(p.rotor.hub_height), LR(p.rotor.blade.horn.norm()), rR(p.rotor.blade.ring_ball.norm()),
        lED(p.rotor.blade.link) {}

  // ---------------------------------------------------------------- NR-SM
  // B_i in the plate frame: B1 = (r,0,0), B2 = (-r sin30, 0, r cos30), B3 = (-r sin30, 0, -r cos30).
  V3 B_plate(int i) const {
    const double s30 = 0.5, c30 = std::sqrt(3.0) / 2;
    if (i == 0) return {r, 0, 0};
    if (i == 1) return {-r * s30, 0, r * c30};
    return {-r * s30, 0, -r * c30};
  }
  // A1 = (L + r, 0, 0), A2 = (L - r sin30, 0, r cos30), A3 = (L - r sin30, 0, -r cos30).
  V3 A(int i) const {
    const double s30 = 0.5, c30 = std::sqrt(3.0) / 2;
    if (i == 0) return {L + r, 0, 0};
    if (i == 1) return {L - r * s30, 0, r * c30};
    return {L - r * s30, 0, -r * c30};
  }
  V3 O(double h) const { return {0, H + h, 0}; }
  static M3 R_NR(double alpha, double beta) { return Rz(alpha) * Rx(beta); }
  V3 B(int i, double h, double alpha, double beta) const { return O(h) + R_NR(alpha, beta) * B_plate(i); }
  // C_i = A_i + L (-cos phi_i, sin phi_i, 0).
  V3 C(int i, double phi) const { return A(i) + L * V3(-std::cos(phi), std::sin(phi), 0); }
  // dC_i/dphi_i, used only to identify the branch (sign of e . dC/dphi).
  V3 dC(double phi) const { return L * V3(std::sin(phi), std::cos(phi), 0); }

  // Cosine between rod i and its rocker tip's velocity: e_i . dC_i / (|e_i| |dC_i|).
  // 1 at the reference configuration, 0 where the rocker is tangent to the rod
  // (the edge of the rod's reach). The derivatives of phi(x) grow like powers
  // of its inverse, so finite-difference steps and tolerances are scaled by it.
  double rocker_cos(int i, double h, double alpha, double beta, double phi) const {
    const V3 e = B(i, h, alpha, beta) - C(i, phi), d = dC(phi);
    return e.dot(d) / (e.norm() * d.norm());
  }

  // |B_i - C_i| - l_BC (m).
  double rod_error(int i, double h, double alpha, double beta, double phi) const {
    return (B(i, h, alpha, beta) - C(i, phi)).norm() - l;
  }

  // The three closures f_i(x) = (|B_i(x) - C_i|^2 - l^2) / (2 l) (m) at x = (h, alpha, beta)
  // and their Jacobian df/dx, for an independent Newton solver.
  void closures(const V3& x, const double phi[3], V3& f, M3& J) const {
    const M3 R = R_NR(x[1], x[2]), Ra = dRz(x[1]) * Rx(x[2]), Rb = Rz(x[1]) * dRx(x[2]);
    for (int i = 0; i < 3; ++i) {
      const V3 e = O(x[0]) + R * B_plate(i) - C(i, phi[i]);
      f[i] = (e.squaredNorm() - l * l) / (2 * l);
      J(i, 0) = e[1] / l;
      J(i, 1) = e.dot(Ra * B_plate(i)) / l;
      J(i, 2) = e.dot(Rb * B_plate(i)) / l;
    }
  }

  // ---------------------------------------------------------------- R-SM
  V3 Q() const { return {0, H + HR, 0}; }
  // Exact: D1 = O' + R_NR Ry(theta_t) (r_R, 0, 0), D2 = O' + R_NR Ry(theta_t) (-r_R, 0, 0).
  V3 D_exact(int blade, double h, double alpha, double beta, double theta_t) const {
    const double sgn = blade == 0 ? 1.0 : -1.0;
    return O(h) + R_NR(alpha, beta) * Ry(theta_t) * V3(sgn * rR, 0, 0);
  }
  // E_i = Q + Ry(theta_t + (i-1) pi) Rz(theta_bi) (L_R, 0, 0).
  V3 E(int blade, double theta_t, double theta_b) const {
    return Q() + Ry(theta_t + blade * kPi) * Rz(theta_b) * V3(LR, 0, 0);
  }
  // Cosine between rod D_iE_i and the horn ball's velocity dE_i/dtheta_b (1 at
  // the reference configuration, 0 where the horn is tangent to its rod).
  double horn_cos(int blade, double h, double alpha, double beta, double theta_t, double theta_b) const {
    const V3 e = E(blade, theta_t, theta_b) - D_exact(blade, h, alpha, beta, theta_t);
    const V3 d = Ry(theta_t + blade * kPi) * dRz(theta_b) * V3(LR, 0, 0);
    return e.dot(d) / (e.norm() * d.norm());
  }
  double upper_rod_error(int blade, double h, double alpha, double beta, double theta_t, double theta_b) const {
    return (E(blade, theta_t, theta_b) - D_exact(blade, h, alpha, beta, theta_t)).norm() - lED;
  }

  // Paper eq. 17: phi_t(psi) = atan((cos psi cos b sin a + sin psi sin b) / (cos b cos a)).
  static double slope(double alpha, double beta, double psi) {
    return std::atan((std::cos(psi) * std::cos(beta) * std::sin(alpha) + std::sin(psi) * std::sin(beta)) /
                     (std::cos(beta) * std::cos(alpha)));
  }
  // Paper eq. 24 in the blade plane of blade i (azimuth psi = theta_t + (i-1) pi):
  // x_D = r_R cos phi_t, y_D = r_R sin phi_t + h, x_E = L_R cos th, y_E = L_R sin th + H_R.
  // Returns the planar rod length minus l_ED (m).
  double paper_rod_error(int blade, double h, double alpha, double beta, double theta_t, double theta_b) const {
    const double pt = slope(alpha, beta, theta_t + blade * kPi);
    const double xD = rR * std::cos(pt), yD = rR * std::sin(pt) + h;
    const double xE = LR * std::cos(theta_b), yE = LR * std::sin(theta_b) + HR;
    return std::hypot(xE - xD, yE - yD) - lED;
  }
  // The same cosine as horn_cos in the planar model: rod (x_E - x_D, y_E - y_D)
  // against dE/dtheta = L_R (-sin th, cos th).
  double paper_horn_cos(int blade, double h, double alpha, double beta, double theta_t, double theta_b) const {
    const double pt = slope(alpha, beta, theta_t + blade * kPi);
    const double ex = LR * std::cos(theta_b) - rR * std::cos(pt), ey = LR * std::sin(theta_b) + HR - rR * std::sin(pt) - h;
    return (-ex * std::sin(theta_b) + ey * std::cos(theta_b)) / std::hypot(ex, ey);
  }
};

// Any mechanism of docs/model.md, from its description alone.
struct General {
  Params p;
  explicit General(const Params& params) : p(params) {}

  int servos() const { return p.servo_count; }
  int blades() const { return p.rotor.blades; }
  // O' = (0, H + h, 0); R_NR = Ry(psi_g) Rz(alpha) Rx(beta) Ry(-psi_g).
  V3 O(double h) const { return {0, p.plate.height + h, 0}; }
  M3 R_NR(double alpha, double beta) const {
    const double g = p.plate.guide_azimuth;
    return Ry(g) * Rz(alpha) * Rx(beta) * Ry(-g);
  }
  // B_i = O' + R_NR B_i^p; C_i(phi) = A_i + Rot(a_i, phi) c_i.
  V3 B(int i, double h, double alpha, double beta) const { return O(h) + R_NR(alpha, beta) * p.servo[i].ball; }
  V3 C(int i, double phi) const { return p.servo[i].pivot + Rot(p.servo[i].axis, phi) * p.servo[i].arm; }
  // dC_i/dphi = a_i x (C_i - A_i).
  V3 dC(int i, double phi) const { return p.servo[i].axis.normalized().cross(C(i, phi) - p.servo[i].pivot); }
  // |B_i - C_i| - l_i (m).
  double rod_error(int i, double h, double alpha, double beta, double phi) const {
    return (B(i, h, alpha, beta) - C(i, phi)).norm() - p.servo[i].rod;
  }
  // Cosine between rod i and its ball's path: the branch's sign, 0 at the dead point.
  double rod_cos(int i, double h, double alpha, double beta, double phi) const {
    const V3 e = B(i, h, alpha, beta) - C(i, phi), d = dC(i, phi);
    return e.dot(d) / (e.norm() * d.norm());
  }

  V3 Q() const { return {0, p.plate.height + p.rotor.hub_height, 0}; }
  double blade_offset(int k) const { return 2 * kPi * k / p.rotor.blades; }
  // The ring's orientation: relative R_NR Ry(theta_t); driver
  // Ry(theta_t + psi_d) Rz(a) Rx(b) Ry(-psi_d) with Rz(a) Rx(b) e_y = m,
  // m = Ry(-theta_t - psi_d) n: b = asin(m_z), a = atan2(-m_x, m_y).
  M3 R_R(double alpha, double beta, double theta_t) const {
    const M3 R = R_NR(alpha, beta);
    if (p.rotor.ring_yaw == RingYaw::relative) return R * Ry(theta_t);
    const double psi = p.rotor.driver_azimuth;
    const V3 m = Ry(-theta_t - psi) * R * V3(0, 1, 0);
    return Ry(theta_t + psi) * Rz(std::atan2(-m[0], m[1])) * Rx(std::asin(m[2])) * Ry(-psi);
  }
  // D_k = O' + R_R Ry(2 pi (k-1)/n_b) D^R; E_k = Q + Ry(psi_k) Rot(u, theta) E^0.
  V3 D(int k, double h, double alpha, double beta, double theta_t) const {
    return O(h) + R_R(alpha, beta, theta_t) * Ry(blade_offset(k)) * p.rotor.blade.ring_ball;
  }
  V3 E(int k, double theta_t, double theta) const {
    return Q() + Ry(theta_t + blade_offset(k)) * Rot(p.rotor.blade.feathering_axis, theta) * p.rotor.blade.horn;
  }
  double link_error(int k, double h, double alpha, double beta, double theta_t, double theta) const {
    return (E(k, theta_t, theta) - D(k, h, alpha, beta, theta_t)).norm() - p.rotor.blade.link;
  }
};

// Smallest and largest value of f over a full turn [0, 2 pi): dense sampling,
// then golden-section refinement around the best samples. For the point-to-
// circle distances of the "unreachable" tests (a brute-force reference for the
// mismatch amounts, independent of the core's closed forms).
struct Range {
  double lo, hi;
};
inline Range range_over_circle(const std::function<double(double)>& f, int samples = 3600) {
  const double step = 2 * kPi / samples;
  int imin = 0, imax = 0;
  double vmin = f(0), vmax = vmin;
  for (int k = 1; k < samples; ++k) {
    const double v = f(k * step);
    if (v < vmin) vmin = v, imin = k;
    if (v > vmax) vmax = v, imax = k;
  }
  auto golden = [&](double a, double b, double sgn) {
    const double g = (std::sqrt(5.0) - 1) / 2;
    double c = b - g * (b - a), d = a + g * (b - a);
    double fc = sgn * f(c), fd = sgn * f(d);
    for (int it = 0; it < 200 && b - a > 1e-15; ++it) {
      if (fc < fd) {
        b = d, d = c, fd = fc, c = b - g * (b - a), fc = sgn * f(c);
      } else {
        a = c, c = d, fc = fd, d = a + g * (b - a), fd = sgn * f(d);
      }
    }
    return f((a + b) / 2);
  };
  const double lo = std::min(vmin, golden((imin - 1) * step, (imin + 1) * step, 1.0));
  const double hi = std::max(vmax, golden((imax - 1) * step, (imax + 1) * step, -1.0));
  return {lo, hi};
}

// How much a rod of length l misses the distance range [lo, hi] (m), 0 if it fits.
// Signed, as Status::amount (status.hpp): > 0 the rod is too long by that
// much, < 0 too short, 0 when it spans the range.
inline double mismatch(double l, Range d) { return l > d.hi ? l - d.hi : (l < d.lo ? l - d.lo : 0.0); }

inline double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

}  // namespace swashplate::ref
