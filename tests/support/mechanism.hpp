// An independent statement of the general mechanism (docs/model.md), for tests
// only: every point, rotation and closure written again from the parameter
// description in the base frame {0}, NOT through the core's geometry (which
// works in the guide frame, with precomputed circles and branches). It
// includes nothing of swashplate/core but the plain description
// (core/params.hpp), so the tests compare the core against a second
// derivation.
//
// Conventions, as docs/model.md states them:
//   radial(psi) = Ry(psi) e_x = (cos psi, 0, -sin psi), Rot(u, a) Rodrigues;
//   R_NR = Ry(psi_g) Rz(alpha) Rx(beta) Ry(-psi_g), O' = (0, H + h, 0);
//   B_i = O' + R_NR B_i^p, C_i(phi) = A_i + Rot(a_i, phi) c_i;
//   Q = (0, H + H_R, 0); blade k (0-based here) at psi_k = theta_t + 2 pi k / n_b:
//   E_k = Q + Ry(psi_k) Rot(u, theta_k) E^0, grip frame Ry(psi_k) Rot(u, theta_k);
//   ring relative: R_R = R_NR Ry(theta_t); driver: R_R = Ry(theta_t + psi_d)
//   Rz(a) Rx(b) Ry(-psi_d) with Rz(a) Rx(b) e_y = Ry(-theta_t - psi_d) n;
//   D_k = O' + R_R Ry(2 pi k / n_b) D^R;
//   paper closure: D_k = O' + r_R (cos phi_t e_r + sin phi_t e_y), phi_t the
//   plate's slope along radial(psi_k), phi_t = atan(-(n . radial) / n_y).
// The working branches are identified by the sign of the closure's slope
// (e . dC/dphi, e . dE/dtheta), which differs between the two solutions.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "swashplate/core/params.hpp"
#include "support/rotations.hpp"

namespace swashplate::test {

inline constexpr double kRefPi = 3.14159265358979323846;

// Rodrigues' rotation by a about the unit vector u (Eigen's, not the core's).
inline M3 Rot(const V3& u, double a) { return Eigen::AngleAxisd(a, u.normalized()).toRotationMatrix(); }
inline V3 radial(double psi) { return {std::cos(psi), 0.0, -std::sin(psi)}; }
inline double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

// The axial vector of the skew part of S: omega from R_dot R^T.
inline V3 vee(const M3& S) { return V3(S(2, 1) - S(1, 2), S(0, 2) - S(2, 0), S(1, 0) - S(0, 1)) / 2; }

// Fourth-order central difference of a vector or matrix function of one
// parameter, around 0: f'(0) ~ [-f(2h) + 8 f(h) - 8 f(-h) + f(-2h)] / (12 h).
template <class F>
auto d4(F&& f, double h) {
  return ((-f(2 * h) + 8 * f(h) - 8 * f(-h) + f(-2 * h)) / (12 * h)).eval();
}

// Roots of f over a full turn (-pi, pi] at which f' has the sign `slope`
// (+1 or -1; 0: every root): sign changes on a 1440-point grid, refined by
// bisection to the last bit. Tangent (double) roots are not found.
inline std::vector<double> circle_roots(const std::function<double(double)>& f, int slope = 0, int samples = 1440) {
  std::vector<double> out;
  const double step = 2 * kRefPi / samples;
  double a = -kRefPi, fa = f(a);
  for (int k = 1; k <= samples; ++k) {
    const double b = -kRefPi + k * step, fb = f(b);
    if ((fa < 0) != (fb < 0) && std::isfinite(fa) && std::isfinite(fb)) {
      const int s = fa < 0 ? 1 : -1;  // f rises through the root if it was negative before
      if (slope == 0 || s == slope) {
        double lo = a, hi = b, flo = fa;
        for (int it = 0; it < 200 && hi - lo > 0; ++it) {
          const double mid = 0.5 * (lo + hi);
          if (mid == lo || mid == hi) break;
          const double fm = f(mid);
          if ((fm < 0) == (flo < 0)) lo = mid, flo = fm;
          else hi = mid;
        }
        out.push_back(std::abs(f(lo)) <= std::abs(f(hi)) ? lo : hi);
      }
    }
    a = b, fa = fb;
  }
  return out;
}

// Smallest and largest value of f over a full turn: dense sampling, then a
// golden-section refinement around the best samples (a brute-force reference
// for the mismatch amounts of unreachable rods).
struct Range {
  double lo, hi;
};
inline Range range_over_circle(const std::function<double(double)>& f, int samples = 3600) {
  const double step = 2 * kRefPi / samples;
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

// How much a rod of length l misses the distance range [lo, hi] (m), 0 if it
// fits; signed as Status::amount: > 0 too long, < 0 too short.
inline double mismatch(double l, Range d) { return l > d.hi ? l - d.hi : (l < d.lo ? l - d.lo : 0.0); }

// Which ring ball the rotor closure uses.
enum class RingModel { relative, driver, paper };

struct Mechanism {
  Params P;
  int n = 3, nb = 2;
  // Branch of each servo (sign of e . dC/dphi at the working solution) and of
  // the blades (sign of e . dE/dtheta), found at the design pose by this
  // file's own root search (docs/model.md eq. 2.5: the solution with the smaller |angle|).
  int servo_branch[kMaxServos] = {1, 1, 1, 1};
  double phi_ref[kMaxServos] = {0, 0, 0, 0};
  int blade_branch = 1;
  double theta_ref = 0;  // blade 1's pitch at the design pose, theta_t = 0
  bool ok = true;        // both branches were found

  explicit Mechanism(const Params& p = Params{}) : P(p), n(p.servo_count), nb(p.rotor.blades) {
    for (int i = 0; i < n; ++i) {
      const auto roots = circle_roots([&](double f) { return closure(i, 0, 0, 0, f); });
      if (roots.empty()) {
        ok = false;
        continue;
      }
      double best = roots[0];
      for (double r : roots)
        if (std::abs(r) < std::abs(best)) best = r;
      phi_ref[i] = best;
      servo_branch[i] = arm_cos(i, 0, 0, 0, best) > 0 ? 1 : -1;
    }
    const RingModel ring = P.rotor.ring_yaw == RingYaw::driver ? RingModel::driver : RingModel::relative;
    const V3 D0 = D(0, 0, 0, 0, 0, ring);
    const auto roots = circle_roots([&](double t) { return (E(0, 0, t) - D0).squaredNorm() - link() * link(); });
    if (roots.empty()) {
      ok = false;
    } else {
      double best = roots[0];
      for (double r : roots)
        if (std::abs(r) < std::abs(best)) best = r;
      theta_ref = best;
      blade_branch = (E(0, 0, best) - D0).dot(dE(0, 0, best)) > 0 ? 1 : -1;
    }
  }

  // ------------------------------------------------------------------ plate
  double H() const { return P.plate.height; }
  double psi_g() const { return P.plate.guide_azimuth; }
  M3 R_NR(double a, double b) const { return Ry(psi_g()) * Rz(a) * Rx(b) * Ry(-psi_g()); }
  M3 dR_da(double a, double b) const { return Ry(psi_g()) * dRz(a) * Rx(b) * Ry(-psi_g()); }
  M3 dR_db(double a, double b) const { return Ry(psi_g()) * Rz(a) * dRx(b) * Ry(-psi_g()); }
  V3 O(double h) const { return {0, H() + h, 0}; }
  V3 normal(double a, double b) const { return R_NR(a, b) * V3::UnitY(); }
  V3 B(int i, double h, double a, double b) const { return O(h) + R_NR(a, b) * P.servo[i].ball; }
  V3 axis(int i) const { return P.servo[i].axis.normalized(); }
  V3 A(int i) const { return P.servo[i].pivot; }
  M3 R_arm(int i, double phi) const { return Rot(axis(i), phi); }
  V3 C(int i, double phi) const { return A(i) + R_arm(i, phi) * P.servo[i].arm; }
  V3 dC(int i, double phi) const { return axis(i).cross(R_arm(i, phi) * P.servo[i].arm); }
  // |B_i - C_i|^2 - l_i^2 (m^2).
  double closure(int i, double h, double a, double b, double phi) const {
    return (B(i, h, a, b) - C(i, phi)).squaredNorm() - P.servo[i].rod * P.servo[i].rod;
  }
  // |B_i - C_i| - l_i (m).
  double rod_error(int i, double h, double a, double b, double phi) const {
    return (B(i, h, a, b) - C(i, phi)).norm() - P.servo[i].rod;
  }
  // Cosine between rod i and its arm ball's velocity: its sign tells the
  // branch, 0 is the serial singularity (the arm tangent to its rod).
  double arm_cos(int i, double h, double a, double b, double phi) const {
    const V3 e = B(i, h, a, b) - C(i, phi), d = dC(i, phi);
    return e.dot(d) / (e.norm() * d.norm());
  }
  // The working solution phi_i of servo i at a pose, by this file's root
  // search (false if the rod cannot reach).
  bool servo_angle(int i, double h, double a, double b, double& phi) const {
    // d/dphi |B - C|^2 = -2 e . dC: the closure falls through the root where e . dC > 0.
    const auto r = circle_roots([&](double f) { return closure(i, h, a, b, f); }, -servo_branch[i]);
    if (r.empty()) return false;
    phi = r[0];
    // Several roots of one slope sign only for a rod that wraps around; the nearest to phi_ref.
    for (double x : r)
      if (std::abs(wrap(x - phi_ref[i])) < std::abs(wrap(phi - phi_ref[i]))) phi = x;
    return true;
  }
  // The closures f_i(x) = (|B_i - C_i|^2 - l_i^2) / (2 l_i) (m) and their
  // analytic Jacobian df/dx, rows i < n, for an independent Newton solver.
  void closures(const V3& x, const double* phi, Eigen::Vector4d& f, Eigen::Matrix<double, 4, 3>& J) const {
    f.setZero();
    J.setZero();
    const M3 R = R_NR(x[1], x[2]), Ra = dR_da(x[1], x[2]), Rb = dR_db(x[1], x[2]);
    for (int i = 0; i < n; ++i) {
      const double l = P.servo[i].rod;
      const V3& b = P.servo[i].ball;
      const V3 e = O(x[0]) + R * b - C(i, phi[i]);
      f[i] = (e.squaredNorm() - l * l) / (2 * l);
      J(i, 0) = e[1] / l;
      J(i, 1) = e.dot(Ra * b) / l;
      J(i, 2) = e.dot(Rb * b) / l;
    }
  }

  // Slope of the plate along radial(psi) (docs/model.md eq. 2.6, the paper's eq. 17).
  double slope(double a, double b, double psi) const {
    const V3 nv = normal(a, b);
    return std::atan(-nv.dot(radial(psi)) / nv[1]);
  }

  // ------------------------------------------------------------------ rotor
  V3 Q() const { return {0, H() + P.rotor.hub_height, 0}; }
  double link() const { return P.rotor.blade.link; }
  V3 u() const { return P.rotor.blade.feathering_axis.normalized(); }
  double offset(int k) const { return 2 * kRefPi * k / nb; }
  double psi(int k, double tt) const { return tt + offset(k); }
  // The ring's orientation in {0}.
  M3 R_ring(double a, double b, double tt, RingModel ring) const {
    if (ring != RingModel::driver) return R_NR(a, b) * Ry(tt);
    const double pd = P.rotor.driver_azimuth;
    const V3 m = Ry(-tt - pd) * normal(a, b);
    const double bb = std::asin(m[2]), aa = std::atan2(-m[0], m[1]);
    return Ry(tt + pd) * Rz(aa) * Rx(bb) * Ry(-pd);
  }
  // The ring ball of blade k.
  V3 D(int k, double h, double a, double b, double tt, RingModel ring) const {
    if (ring == RingModel::paper) {
      const double ps = psi(k, tt), pt = slope(a, b, ps), rR = P.rotor.blade.ring_ball[0];
      return O(h) + rR * (std::cos(pt) * radial(ps) + std::sin(pt) * V3::UnitY());
    }
    return O(h) + R_ring(a, b, tt, ring) * Ry(offset(k)) * P.rotor.blade.ring_ball;
  }
  M3 R_grip(int k, double tt, double th) const { return Ry(psi(k, tt)) * Rot(u(), th); }
  V3 E(int k, double tt, double th) const { return Q() + R_grip(k, tt, th) * P.rotor.blade.horn; }
  V3 dE(int k, double tt, double th) const {
    return Ry(psi(k, tt)) * u().cross(Rot(u(), th) * P.rotor.blade.horn);
  }
  double link_error(int k, double h, double a, double b, double tt, double th, RingModel ring) const {
    return (E(k, tt, th) - D(k, h, a, b, tt, ring)).norm() - link();
  }
  double horn_cos(int k, double h, double a, double b, double tt, double th, RingModel ring) const {
    const V3 e = E(k, tt, th) - D(k, h, a, b, tt, ring), d = dE(k, tt, th);
    return e.dot(d) / (e.norm() * d.norm());
  }
  // Blade k's working pitch by this file's root search (false if the link cannot reach).
  bool pitch(int k, double h, double a, double b, double tt, RingModel ring, double& th) const {
    const V3 Dk = D(k, h, a, b, tt, ring);
    const auto r = circle_roots([&](double t) { return (E(k, tt, t) - Dk).squaredNorm() - link() * link(); },
                                blade_branch);
    if (r.empty()) return false;
    th = r[0];
    for (double x : r)
      if (std::abs(wrap(x - theta_ref)) < std::abs(wrap(th - theta_ref))) th = x;
    return true;
  }
  // The ring model of the description for the exact closure.
  RingModel exact_ring() const { return P.rotor.ring_yaw == RingYaw::driver ? RingModel::driver : RingModel::relative; }
};

}  // namespace swashplate::test
