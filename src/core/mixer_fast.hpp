// Private to the mixer: the fast solutions of the general mixer's pose
// equations (docs/model.md, sections 4.5 and 4.6). Every function here is a
// fast path: it returns false whenever it leaves its domain, and the caller
// then runs the mixer's general Newton, which keeps every status and amount.
#pragma once

#include <algorithm>
#include <cmath>

#include "fast_math.hpp"
#include "linalg.hpp"
#include "swashplate/core/constants.hpp"
#include "swashplate/core/geometry.hpp"
#include "swashplate/core/model.hpp"

#ifdef FASTMIX_COUNT
inline int fastmix_iters[16];
inline bool fastmix_print = false;
#include <cstdio>
#endif
namespace swashplate::detail::fastmix {

// The ring ball d = D - O' of blade 1 at a pose, and for a point p (relative
// to O') the projection f = p . d with its partials f_a = p . dd/dalpha and
// f_b = p . dd/dbeta (eq. 4.7-4.9 of docs/model.md).
template <class T>
struct RingDot {
  Vec3<T> d;
  T f, fa, fb;
};

// Relative ring: d = Rz(alpha) Rx(beta) v with v = Ry(psi) D^R, so
// dd/dalpha = e_z x d and dd/dbeta = Rz(alpha) e_x x d: p . (w x d) = w . (d x p).
template <class T, bool kPartials>
inline void relative_dot(const PoseTrig<T>& x, const Vec3<T>& v, const Vec3<T>& p, RingDot<T>& o) noexcept {
  const T u = x.cb * v[1] - x.sb * v[2];
  o.d = Vec3<T>(x.ca * v[0] - x.sa * u, x.sa * v[0] + x.ca * u, x.sb * v[1] + x.cb * v[2]);
  if constexpr (kPartials) {
    const Vec3<T>& d = o.d;
    o.f = p.dot(d);
    o.fa = d[0] * p[1] - d[1] * p[0];
    o.fb = x.ca * (d[1] * p[2] - d[2] * p[1]) + x.sa * (d[2] * p[0] - d[0] * p[2]);
  }
}

// Driver ring at driver azimuth Theta (cT, sT) in {G}: with n the plate
// normal, t = Ry(Theta) e_z, tau = t . n and c = sqrt(1 - tau^2), the ring's
// axes are (n x t)/c, n and (t - tau n)/c, so for the ball v (driver axes)
//   d = v_x (n x t)/c + v_y n + v_z (t - tau n)/c                   (eq. 4.9)
// and p . d = v_y P + N/c, P = p . n, N = v_x n . (t x p) + v_z (p . t - tau P).
// The partials follow through dn/dalpha = (-ca cb, -sa cb, 0) and
// dn/dbeta = (sa sb, -ca sb, cb), with d(1/c)/dtau = tau/c^3.
// False where the ring frame is undefined (c below the rotor's tangent tolerance).
template <class T, bool kPartials>
inline bool driver_dot(const PoseTrig<T>& x, T cT, T sT, const Vec3<T>& v, const Vec3<T>& p, RingDot<T>& o) noexcept {
  const Vec3<T> n(-x.sa * x.cb, x.ca * x.cb, x.sb);
  const T tau = sT * n[0] + cT * n[2];
  const T c2 = T(1) - tau * tau;
  if (!(c2 > T(Tolerance<T>::tangent) * T(Tolerance<T>::tangent))) return false;
  const T ic = T(1) / std::sqrt(c2);
  const Vec3<T> nxt(n[1] * cT, n[2] * sT - n[0] * cT, -n[1] * sT);  // n x t
  const T ax = v[0] * ic, az = v[2] * ic;
  o.d = ax * nxt + v[1] * n + az * (Vec3<T>(sT, T(0), cT) - tau * n);
  if constexpr (kPartials) {
    const Vec3<T> txp(-cT * p[1], cT * p[0] - sT * p[2], sT * p[1]);  // t x p
    const T P = p.dot(n), G = txp.dot(n), q = sT * p[0] + cT * p[2];
    const T N = v[0] * G + v[2] * (q - tau * P);
    o.f = v[1] * P + N * ic;
    const T k3 = N * tau * ic * ic * ic;
    const Vec3<T> na(-x.ca * x.cb, -x.sa * x.cb, T(0)), nb(x.sa * x.sb, -x.ca * x.sb, x.cb);
    auto partial = [&](const Vec3<T>& dn) {
      const T dtau = sT * dn[0] + cT * dn[2], dP = p.dot(dn);
      const T dN = v[0] * txp.dot(dn) - v[2] * (dtau * P + tau * dP);
      return v[1] * dP + dN * ic + k3 * dtau;
    };
    o.fa = partial(na);
    o.fb = partial(nb);
  }
  return true;
}

// The driver azimuth Theta of blade 1's ring at rotor azimuth theta_t (ct, st).
template <class T>
inline void driver_azimuth(const RotorModel<T>& r, T ct, T st, T& cT, T& sT) noexcept {
  cT = ct * r.driver_c - st * r.driver_s;
  sT = st * r.driver_c + ct * r.driver_s;
}

// The fast paths' domain: |theta_0| <= 30 deg and a cyclic
// |(theta_az0 - theta_0, theta_az90 - theta_0)| <= 30 deg. Beyond it (past
// any flight envelope) a command can have several valid poses, and the
// general Newton decides which one (or none) is the mixer's.
template <class T>
inline bool in_domain(const PitchCommand<T>& c) noexcept {
  constexpr T kLimit = T(0.52359877559829887);  // 30 deg
  const T x = c.az0 - c.collective, y = c.az90 - c.collective;
  return std::abs(c.collective) <= kLimit && x * x + y * y <= kLimit * kLimit;
}

// sin and cos of a command angle (fast::sincos: its kernel alone for |x| < pi/4).
template <class T>
inline void command_sincos(T x, T& s, T& c) noexcept {
  fast::sincos(x, s, c);
}

// A unit (cos, sin) pair within 1e-5 of angle a for |a| <= 0.6 (the
// series to fifth order, normalised).
template <class T>
inline void seed_trig(T a, T& c, T& s) noexcept {
  const T a2 = a * a;
  c = T(1) - a2 * (T(0.5) - a2 * T(1.0 / 24.0));
  s = a * (T(1) - a2 * (T(1.0 / 6.0) - a2 * T(1.0 / 120.0)));
  const T k = T(1) / std::sqrt(c * c + s * s);
  c *= k;
  s *= k;
}

// (c, s) <- the angle turned by exactly d: for |d| <= 0.05 sin and cos by
// their series to d^9 and d^8 (errors below 2e-17), else fast::sincos.
template <class T>
inline void rotate_by(T& c, T& s, T d) noexcept {
  T sd, cd;
  if (std::abs(d) <= T(0.05)) {
    const T d2 = d * d;
    sd = d * (T(1) - d2 * (T(1.0 / 6) - d2 * (T(1.0 / 120) - d2 * (T(1.0 / 5040) - d2 * T(1.0 / 362880)))));
    cd = T(1) - d2 * (T(0.5) - d2 * (T(1.0 / 24) - d2 * (T(1.0 / 720) - d2 * T(1.0 / 40320))));
  } else {
    fast::sincos(d, sd, cd);
  }
  const T c2 = c * cd - s * sd;
  s = s * cd + c * sd;
  c = c2;
}

// (c, s) <- the angle turned by atan(d): ((c - s d), (s + c d)) / sqrt(1 + d^2),
// renormalised. A Newton step turned by atan(d) instead of d differs by
// d^3/3, which keeps the iteration quadratic and its root the same.
template <class T>
inline void turn(T& c, T& s, T d) noexcept {
  const T c2 = c - s * d, s2 = s + c * d;
  const T k = T(1) / std::sqrt(c2 * c2 + s2 * s2);
  c = c2 * k;
  s = s2 * k;
}

// One command azimuth of the three-point solve, fixed for the whole
// iteration: the horn ball p = E - O', k, and for the driver ring the
// driver direction t = Ry(Theta) e_z (as (sT, cT)), g = t x p and q = t . p.
template <class T>
struct Azimuth {
  Vec3<T> p, g;
  T k, q, sT, cT;
};

// f - k and its partials at the pose x for one command azimuth. Relative
// ring (eq. 4.8): f = p~ . Rx(beta) v with p~ = Rz(-alpha) p; with
// u = cb v_y - sb v_z, w = sb v_y + cb v_z: f = p~_x v_x + p~_y u + p_z w,
// f_a = p~_y v_x - p~_x u, f_b = p_z u - p~_y w. Driver ring (eq. 4.9):
// with n = (-sa cb, ca cb, sb), dn/dalpha = (-n_y, n_x, 0), dn/dbeta =
// (sa sb, -ca sb, cb), P = p . n, G = g . n, tau = t . n, c = sqrt(1 - tau^2):
// f = v_y P + N / c, N = v_x G + v_z (q - tau P), and each partial
// v_y P' + N'/c + N tau tau'/c^3 with N' = v_x G' - v_z (tau' P + tau P').
template <class T, bool kDriver>
inline bool closure_row(const PoseTrig<T>& x, const Vec3<T>& v, const Azimuth<T>& a, T& f, T& fa, T& fb,
                        bool partials = true) noexcept {
  const Vec3<T>& p = a.p;
  if constexpr (!kDriver) {
    const T px = x.ca * p[0] + x.sa * p[1], py = x.ca * p[1] - x.sa * p[0];
    const T u = x.cb * v[1] - x.sb * v[2], w = x.sb * v[1] + x.cb * v[2];
    f = px * v[0] + py * u + p[2] * w - a.k;
    if (!partials) return true;
    fa = py * v[0] - px * u;
    fb = p[2] * u - py * w;
    return true;
  } else {
    const T ny = x.ca * x.cb, nx = -x.sa * x.cb, nz = x.sb;
    const T tau = a.sT * nx + a.cT * nz;
    const T c2 = T(1) - tau * tau;
    if (!(c2 > T(Tolerance<T>::tangent) * T(Tolerance<T>::tangent))) return false;
    const T ic = T(1) / std::sqrt(c2);
    const T P = p[0] * nx + p[1] * ny + p[2] * nz;
    const T G = a.g[0] * nx + a.g[1] * ny + a.g[2] * nz;
    const T N = v[0] * G + v[2] * (a.q - tau * P);
    f = v[1] * P + N * ic - a.k;
    if (!partials) return true;
    const T k3 = N * tau * ic * ic * ic;
    // alpha: dn = (-ny, nx, 0).
    const T Pa = p[1] * nx - p[0] * ny, Ga = a.g[1] * nx - a.g[0] * ny, ta = -a.sT * ny;
    fa = v[1] * Pa + (v[0] * Ga - v[2] * (ta * P + tau * Pa)) * ic + k3 * ta;
    // beta: dn = (sa sb, -ca sb, cb).
    const T bx = x.sa * x.sb, by = -x.ca * x.sb, bz = x.cb;
    const T Pb = p[0] * bx + p[1] * by + p[2] * bz, Gb = a.g[0] * bx + a.g[1] * by + a.g[2] * bz;
    const T tb = a.sT * bx + a.cT * bz;
    fb = v[1] * Pb + (v[0] * Gb - v[2] * (tb * P + tau * Pb)) * ic + k3 * tb;
    return true;
  }
}

// closure_row at the level pose (alpha = beta = 0: n = e_y, tau = 0, c = 1).
template <class T, bool kDriver>
inline void closure_row_level(const Vec3<T>& v, const Azimuth<T>& a, T& f, T& fa, T& fb) noexcept {
  const Vec3<T>& p = a.p;
  if constexpr (!kDriver) {
    f = p[0] * v[0] + p[1] * v[1] + p[2] * v[2] - a.k;
    fa = p[1] * v[0] - p[0] * v[1];
    fb = p[2] * v[1] - p[1] * v[2];
  } else {
    const T N = v[0] * a.g[1] + v[2] * a.q;
    f = v[1] * p[1] + N - a.k;
    fa = -v[1] * p[0] - v[0] * a.g[0] + v[2] * a.sT * p[1];
    fb = v[1] * p[2] + v[0] * a.g[2] - v[2] * a.cT * p[1];
  }
}

// The quadratic part f_2 of f - k about the level pose at (alpha, beta) = (a, b) (eq. 4.10).
// Relative ring: Rz(a) Rx(b) = I + a K_z + b K_x + a^2/2 K_z^2 + a b K_z K_x
// + b^2/2 K_x^2 + ..., so f_2 = -a^2/2 (p_x v_x + p_y v_y) + a b p_x v_z
// - b^2/2 (p_y v_y + p_z v_z). Driver ring: n = (-a, 1 - (a^2 + b^2)/2, b),
// tau = -sT a + cT b and 1/c = 1 + tau^2/2 to second order, so
// f_2 = v_x g_y (tau^2 - a^2 - b^2)/2 - v_y p_y (a^2 + b^2)/2
//     - v_z tau (p_z b - p_x a) + v_z q tau^2/2.
template <class T, bool kDriver>
inline T seed_quadratic(const Vec3<T>& v, const Azimuth<T>& az, T a, T b) noexcept {
  const Vec3<T>& p = az.p;
  if constexpr (!kDriver) {
    return -T(0.5) * a * a * (p[0] * v[0] + p[1] * v[1]) + a * b * p[0] * v[2] -
           T(0.5) * b * b * (p[1] * v[1] + p[2] * v[2]);
  } else {
    const T tau = -az.sT * a + az.cT * b, r2 = a * a + b * b, t2 = tau * tau;
    return T(0.5) * v[0] * az.g[1] * (t2 - r2) - T(0.5) * v[1] * p[1] * r2 - v[2] * tau * (p[2] * b - p[0] * a) +
           T(0.5) * v[2] * az.q * t2;
  }
}

// The driver ring's ball (eq. 4.9) at driver azimuth (cT, sT) for the
// plate normal n: d = a_x (n x t) + a_y n + a_z t with a_x = v_x / c,
// a_z = v_z / c, a_y = v_y - a_z tau. False where c is below the tangent
// tolerance; ic receives 1/c.
template <class T>
inline bool driver_ball(const Vec3<T>& n, T cT, T sT, const Vec3<T>& v, Vec3<T>& d, T& tau, T& ic) noexcept {
  tau = sT * n[0] + cT * n[2];
  const T c2 = T(1) - tau * tau;
  if (!(c2 > T(Tolerance<T>::tangent) * T(Tolerance<T>::tangent))) return false;
  ic = T(1) / std::sqrt(c2);
  const T ax = v[0] * ic, az = v[2] * ic, ay = v[1] - az * tau;
  d = Vec3<T>(ax * n[1] * cT + ay * n[0] + az * sT, ax * (n[2] * sT - n[0] * cT) + ay * n[1],
              -ax * n[1] * sT + ay * n[2] + az * cT);
  return true;
}

// The working-branch test of blade 1 at command azimuth j (eq. 3.5) for
// the horn ball p = E - O' of pitch (c, s) and the ring ball d = D - O':
// with w = Q - D + Ry(psi_j) horn_par, a s - b c = w . (s horn_u_j - c horn_w_j)
// = (p - d) . (s horn_u_j - c horn_w_j), the horn's own part
// c horn_u_j + s horn_w_j being normal to that vector.
template <class T>
inline bool horn_on_branch(const RotorModel<T>& r, int j, const Vec3<T>& p, const Vec3<T>& d, T c, T s) noexcept {
  const Vec3<T> mj = s * r.cmd_horn_u[j] - c * r.cmd_horn_w[j];
  return r.branch * (p - d).dot(mj) >= T(0);
}

// Three-point command, general mechanism (eq. 4.7): with h known, the
// commanded pitch theta_j fixes blade 1's horn ball, p_j = E_j - O', at both
// command azimuths, and the link closes iff
//   f_j = p_j . d_j(alpha, beta) - k_j = 0,  k_j = (|p_j|^2 + |D^R|^2 - l_R^2) / 2.
// Newton on (alpha, beta) from the seed of eq. 4.10 (Cramer's rule; cos and
// sin carried and turned by each step), with chord steps (the Jacobian
// kept) once a step is below 1e-4 rad. False (the caller falls back) when
// no ring pose reaches a horn ball (k_j^2 > |p_j|^2 |D^R|^2), the Jacobian
// is singular, the ring frame undefined, a step leaves the trust region
// (the level step 0.6 rad, the seed 0.6 rad, the next step 0.1 rad, each
// later one half the previous: the iteration must contract as it does in
// the envelope), |alpha| or |beta| exceeds 1 rad, it takes more than 8
// steps, or a horn ball found lies on the other branch of its blade's
// closure. It stops after a chord step s_k <= 1e-5 rad whose estimate of
// the error left, s_k^2 / s_(k-1), is <= 1e-15 rad, or any step <= 1e-15
// (float: s_k <= 2e-4 and 1e-7). With `coarse` (the first-harmonic
// command's start, which needs no more) it stops after the first step of
// at most 1e-4 rad.
template <class T, bool kDriver>
bool three_point_solve(const Model<T>& m, T h, const T (&cth)[2], const T (&sth)[2], PoseTrig<T>& out,
                       bool coarse) noexcept {
  constexpr int kMaxSteps = 8;
  const T tol = coarse ? T(1e-4) : sizeof(T) >= 8 ? T(1e-5) : T(2e-4);
  const T left = coarse ? T(1) : sizeof(T) >= 8 ? T(1e-15) : T(1e-7);
  const RotorModel<T>& r = m.rotor;
  const T v2 = r.ring_ball.squaredNorm();
  Azimuth<T> az[2];
  for (int j = 0; j < 2; ++j) {
    Azimuth<T>& a = az[j];
    a.p = r.cmd_horn_par[j] + cth[j] * r.cmd_horn_u[j] + sth[j] * r.cmd_horn_w[j];
    a.p[1] += r.hub_height - h;
    const T p2 = a.p.squaredNorm();
    a.k = (p2 + v2 - r.link2) * T(0.5);
    if (!(a.k * a.k < p2 * v2)) return false;
    if constexpr (kDriver) {
      // Driver azimuth Theta at theta_t = 0 and 90 deg; t = (sin, 0, cos).
      a.cT = j == 0 ? r.driver_c : -r.driver_s;
      a.sT = j == 0 ? r.driver_s : r.driver_c;
      a.g = Vec3<T>(-a.cT * a.p[1], a.cT * a.p[0] - a.sT * a.p[2], a.sT * a.p[1]);
      a.q = a.sT * a.p[0] + a.cT * a.p[2];
    }
  }
  const Vec3<T>* v = kDriver ? r.driver_ball.data() : r.cmd_ring_ball.data();
  const int vj = kDriver ? 0 : 1;
  // The seed: the Newton step from the level pose, x_1 = -J_0^-1 f_0, then
  // its second-order correction x_2 = x_1 - J_0^-1 f_2(x_1) with f_2 the
  // quadratic part of f about the level pose (seed_quadratic): an error of
  // third order, about 1e-3 rad at 12 deg of cyclic, for a few flops.
  T alpha, beta, bound, prev;
  PoseTrig<T> x{h, T(1), T(0), T(1), T(0)};
  {
    T f0, a0, b0, f1, a1, b1;
    closure_row_level<T, kDriver>(v[0], az[0], f0, a0, b0);
    closure_row_level<T, kDriver>(v[vj], az[1], f1, a1, b1);
    const T id = T(1) / (a0 * b1 - b0 * a1);
    const T x1a = (b0 * f1 - b1 * f0) * id, x1b = (a1 * f0 - a0 * f1) * id;
    const T step = std::max(std::abs(x1a), std::abs(x1b));
    if (!(step <= T(0.6))) return false;  // also a singular Jacobian (inf or NaN)
    const T q0 = seed_quadratic<T, kDriver>(v[0], az[0], x1a, x1b);
    const T q1 = seed_quadratic<T, kDriver>(v[vj], az[1], x1a, x1b);
    alpha = x1a - (b1 * q0 - b0 * q1) * id;
    beta = x1b - (a0 * q1 - a1 * q0) * id;
    if (!(std::abs(alpha) <= T(0.6) && std::abs(beta) <= T(0.6))) return false;
    // A seed needs only a unit (cos, sin) pair near it: the series to fifth
    // order (|angle| <= 0.6: 1e-5 from the seed's angle, below its error).
    seed_trig(alpha, x.ca, x.sa);
    seed_trig(beta, x.cb, x.sb);
    bound = T(0.1);
    prev = std::max(std::abs(alpha - x1a), std::abs(beta - x1b));
  }
  // Once a step is below 1e-4 rad (float 1e-3) the Jacobian is kept (a chord
  // step): it changed by that step's order, so the step still contracts the
  // error by about C s, as a Newton step would.
  const T keep = sizeof(T) >= 8 ? T(1e-4) : T(1e-3);
  T a0, b0, a1, b1, id = T(0);
  for (int it = 0; it < kMaxSteps; ++it) {
    T f0, f1;
    const bool partials = it == 0 || prev > keep;
    if (!closure_row<T, kDriver>(x, v[0], az[0], f0, a0, b0, partials)) return false;
    if (!closure_row<T, kDriver>(x, v[vj], az[1], f1, a1, b1, partials)) return false;
    if (partials) id = T(1) / (a0 * b1 - b0 * a1);
    const T da = (b0 * f1 - b1 * f0) * id;
    const T db = (a1 * f0 - a0 * f1) * id;
    const T step = std::max(std::abs(da), std::abs(db));
    if (!(step <= bound)) return false;  // also a singular Jacobian (inf or NaN)
    bound = T(0.5) * step;
#ifdef FASTMIX_COUNT
    if (fastmix_print) std::printf(" %.1e", double(step)); (void)0;
#endif
    alpha += da;
    beta += db;
    if (!(std::abs(alpha) <= T(1) && std::abs(beta) <= T(1))) return false;
    turn(x.ca, x.sa, da);
    turn(x.cb, x.sb, db);
    // The error left after a chord step: rho s = s^2 / s_prev (linear
    // convergence, rho estimated as s / s_prev). After a Newton step C s^2
    // with C = s / s_prev^2 would be the estimate, but neither the step from
    // the seed nor the level pose's quadratic part (4.10) measures C well
    // enough (up to 4x low on random mechanisms): a chord step ends.
    const bool done = step <= tol && (step <= left || (!partials && step * step <= left * prev));
    if (done) {
      // The working-branch test at both azimuths, at the final pose.
      for (int j = 0; j < 2; ++j) {
        Vec3<T> d;
        if constexpr (kDriver) {
          T tau, ic;
          const Vec3<T> n(-x.sa * x.cb, x.ca * x.cb, x.sb);
          if (!driver_ball(n, az[j].cT, az[j].sT, r.driver_ball[0], d, tau, ic)) return false;
        } else {
          const Vec3<T>& vv = r.cmd_ring_ball[j];
          const T u = x.cb * vv[1] - x.sb * vv[2];
          d = Vec3<T>(x.ca * vv[0] - x.sa * u, x.sa * vv[0] + x.ca * u, x.sb * vv[1] + x.cb * vv[2]);
        }
        if (!horn_on_branch(r, j, az[j].p, d, cth[j], sth[j])) return false;
      }
      out = x;
#ifdef FASTMIX_COUNT
      fastmix_iters[it]++;
#endif
      return true;
    }
    prev = step;
  }
  return false;
}

template <class T>
inline bool three_point(const Model<T>& m, T h, const T (&cth)[2], const T (&sth)[2], PoseTrig<T>& out,
                        bool coarse = false) noexcept {
  return m.rotor.ring_yaw == RingYaw::driver ? three_point_solve<T, true>(m, h, cth, sth, out, coarse)
                                             : three_point_solve<T, false>(m, h, cth, sth, out, coarse);
}

// The rotor azimuths of the first-harmonic command's samples, theta_t =
// 2 pi j / 24 (cos 15 j deg, sin 15 j deg to double precision).
template <class T>
struct HarmonicTable {
  T c[24], s[24];
};
template <class T>
inline const HarmonicTable<T>& harmonic_table() noexcept {
  static constexpr double k[7] = {1.0, 0.96592582628906829, 0.86602540378443865, 0.70710678118654752,
                                  0.5, 0.25881904510252076, 0.0};
  static constexpr HarmonicTable<T> t = [] {
    HarmonicTable<T> o{};
    for (int j = 0; j < 24; ++j) {
      // cos(15 j deg) by quadrant: j = 6 q + i.
      const int q = j / 6, i = j % 6;
      const double ci = k[i], si = k[6 - i];
      const double c = q == 0 ? ci : q == 1 ? -si : q == 2 ? -ci : si;
      const double s = q == 0 ? si : q == 1 ? ci : q == 2 ? -si : -ci;
      o.c[j] = T(c);
      o.s[j] = T(s);
    }
    return o;
  }();
  return t;
}

// What the first-harmonic samples need that depends on the sample alone,
// computed once per command: blade 1's azimuth (cp, sp) in {G}, the driver
// azimuth (cT, sT), the harmonic basis (cw, sw) = (cos, sin)(theta_t + b);
// and, per sample, the last pitch found there (c, s, theta), for the next
// evaluation's atan2 (see pitch_angle).
template <class T>
struct HarmonicSamples {
  T cp[24], sp[24], cT[24], sT[24], cw[24], sw[24];
  T c[24], s[24], theta[24];
  bool known[24];

  HarmonicSamples(const Model<T>& m, T cb, T sb) noexcept {
    const HarmonicTable<T>& tb = harmonic_table<T>();
    for (int j = 0; j < 24; ++j) {
      const T ct = tb.c[j], st = tb.s[j];
      geom::blade_azimuth(m, 0, ct, st, cp[j], sp[j]);
      driver_azimuth(m.rotor, ct, st, cT[j], sT[j]);
      cw[j] = ct * cb - st * sb;
      sw[j] = st * cb + ct * sb;
      known[j] = false;
    }
  }

  // theta = atan2(s, c). Where this sample's last pitch (c0, s0, theta0) is
  // known and within 0.01 rad: theta0 + atan(t), t = (s c0 - c s0)/(c c0 + s s0),
  // by its series to t^7 (error below 2e-19 rad); else fast::atan2.
  T pitch_angle(int j, T c1, T s1) noexcept {
    T th;
    if (known[j]) {
      const T t = (s1 * c[j] - c1 * s[j]) / (c1 * c[j] + s1 * s[j]);
      if (std::abs(t) <= T(0.01)) {
        const T t2 = t * t;
        th = theta[j] + t * (T(1) - t2 * (T(1.0 / 3.0) - t2 * (T(1.0 / 5.0) - t2 * T(1.0 / 7.0))));
      } else {
        th = fast::atan2(s1, c1);
      }
    } else {
      th = fast::atan2(s1, c1);
    }
    c[j] = c1;
    s[j] = s1;
    theta[j] = th;
    known[j] = true;
    return th;
  }
};

// Blade 1's pitch over the samples of one pose (eq. 3.4 with the ring
// ball of eq. 4.8-4.9), with what depends on the pose alone computed once:
// relative ring, d(psi) = R_NR Ry(psi) D^R = cos psi P1 + sin psi P2 + P3
// with P1 = R_NR (v_x, 0, v_z), P2 = R_NR (v_z, 0, -v_x), P3 = R_NR (0, v_y, 0);
// driver ring, the plate normal n. In blade 1's frame, y_b = Ry(-psi)(Q - D)
// gives a = y_b . horn_u, b = y_b . horn_w (horn_par is normal to both) and
// |w|^2 = |y_b + horn_par|^2 for a cos theta + b sin theta = k.
template <class T, bool kDriver>
struct PitchSampler {
  const Model<T>& m;
  PoseTrig<T> x;
  Vec3<T> P1, P2, P3, n;
  T hq;  // H_R - h: Q - O' = (0, hq, 0)

  PitchSampler(const Model<T>& model, const PoseTrig<T>& pose) noexcept : m(model), x(pose) {
    const RotorModel<T>& r = m.rotor;
    hq = r.hub_height - x.h;
    if constexpr (kDriver) {
      n = Vec3<T>(-x.sa * x.cb, x.ca * x.cb, x.sb);
    } else {
      const Vec3<T>& v = r.ring_ball;
      // R_NR (a, b, c) with R_NR = Rz(alpha) Rx(beta).
      auto plate = [&](T px, T py, T pz) {
        const T u = x.cb * py - x.sb * pz;
        return Vec3<T>(x.ca * px - x.sa * u, x.sa * px + x.ca * u, x.sb * py + x.cb * pz);
      };
      P1 = plate(v[0], T(0), v[2]);
      P2 = plate(v[2], T(0), -v[0]);
      P3 = plate(T(0), v[1], T(0));
    }
  }

  // The pitch of sample j and, with kGradient, its gradient in (h, alpha,
  // beta): dtheta/dx = (e . dD/dx) / delta with e = E - D, delta = e .
  // dE/dtheta (eq. 3.6). The ring ball turns with the ring: dd/dx = W_x x d,
  // so e . dd/dx = W_x . (d x e), with W_alpha = e_z, W_beta = Rz(alpha) e_x
  // for the relative ring, and for the driver ring (whose frame also spins
  // about n to keep its driver in place) W_alpha = e_z - ((n_z - tau cT)/c^2) n,
  // W_beta = Rz(alpha) e_x + (tau ca sT / c^2) n (eq. 4.11).
  template <bool kGradient>
  bool sample(HarmonicSamples<T>& hs, int j, T& theta, Vec3<T>* grad) const noexcept {
    const RotorModel<T>& r = m.rotor;
    const T cp = hs.cp[j], sp = hs.sp[j];
    Vec3<T> d;
    T tau = T(0), ic = T(1);
    if constexpr (kDriver) {
      if (!driver_ball(n, hs.cT[j], hs.sT[j], r.driver_ball[0], d, tau, ic)) return false;
    } else {
      d = cp * P1 + sp * P2 + P3;
    }
    // y_b = Ry(-psi) (Q - O' - d).
    const T y0 = -d[0], y1 = hq - d[1], y2 = -d[2];
    const Vec3<T> yb(cp * y0 - sp * y2, y1, sp * y0 + cp * y2);
    const T a = yb.dot(r.horn_u), b = yb.dot(r.horn_w);
    const T w2 = (yb + r.horn_par).squaredNorm();
    const T kk = (r.link2 - w2 - r.horn_radius2) * T(0.5);
    T c, s;
    if (!(detail::solve_harmonic(a, b, kk, r.branch, c, s) >= T(0))) return false;
    theta = hs.pitch_angle(j, c, s);
    if constexpr (kGradient) {
      const Vec3<T> eb = yb + r.horn_par + c * r.horn_u + s * r.horn_w;  // E - D, blade frame
      const T delta = eb.dot(Vec3<T>(c * r.horn_w - s * r.horn_u));
      if (!(std::abs(delta) > T(Tolerance<T>::tangent) * r.link * std::sqrt(r.horn_radius2))) return false;
      const T id = T(1) / delta;
      const Vec3<T> e = geom::rotate_y(eb, cp, sp);  // in {G}
      const Vec3<T> dxe = d.cross(e);
      T fa = dxe[2], fb = x.ca * dxe[0] + x.sa * dxe[1];
      if constexpr (kDriver) {
        const T nde = n.dot(dxe) * ic * ic;
        fa -= (n[2] - tau * hs.cT[j]) * nde;
        fb += tau * x.ca * hs.sT[j] * nde;
      }
      *grad = Vec3<T>(eb[1] * id, fa * id, fb * id);
    }
    return true;
  }
};

// The first-harmonic residual on n of the 24 samples (every 24/n-th) and,
// with nj > 0, its Jacobian from nj of them (every 24/nj-th): the mean and
// first harmonic of the pitch over that subset, whose aliasing decays with
// the subset's size, in the basis (1, cos(theta_t + b), sin(theta_t + b)).
template <class T, bool kDriver>
inline bool harmonic_residual(const Model<T>& m, const PoseTrig<T>& x, HarmonicSamples<T>& hs, int n, int nj,
                              Vec3<T>& f, Mat3<T>* J) noexcept {
  const PitchSampler<T, kDriver> ps(m, x);
  const int stride = 24 / n, jstride = nj > 0 ? 24 / nj : 48;
  T f0 = T(0), f1 = T(0), f2 = T(0);
  Vec3<T> g0 = Vec3<T>::Zero(), g1 = Vec3<T>::Zero(), g2 = Vec3<T>::Zero();
  for (int j = 0; j < 24; j += stride) {
    T theta;
    if (J && j % jstride == 0) {
      Vec3<T> g;
      if (!ps.template sample<true>(hs, j, theta, &g)) return false;
      g0 += g;
      g1 += hs.cw[j] * g;
      g2 += hs.sw[j] * g;
    } else if (!ps.template sample<false>(hs, j, theta, nullptr)) {
      return false;
    }
    f0 += theta;
    f1 += hs.cw[j] * theta;
    f2 += hs.sw[j] * theta;
  }
  const T wn = T(1) / T(n);
  f = Vec3<T>(f0 * wn, T(2) * f1 * wn, T(2) * f2 * wn);
  if (J) {
    const T wj = T(1) / T(nj);
    J->row(0) = (g0 * wj).transpose();
    J->row(1) = (g1 * (T(2) * wj)).transpose();
    J->row(2) = (g2 * (T(2) * wj)).transpose();
  }
  return true;
}

// First-harmonic command (eq. 4.11): from the pose x (the three-point
// command's, in x/t), Newton steps on (h, alpha, beta) with approximate
// Jacobians: the first on 12 samples with the Jacobian from 6, the second
// on the 24 of the definition with the Jacobian from 8, the others on the
// 24 with that Jacobian. A step contracts the error by a factor rho (the
// Jacobian's aliasing and its change since it was taken: about 1e-4 within
// 12 deg of cyclic, 1e-3 at 40 deg). The error left after a step of size
// s_k is about rho s_k, with rho estimated by s_k / s_(k-1) when both steps
// were on the 24 samples: it stops after such a step with s_k <= 1e-7 rad
// and s_k^2 / s_(k-1) <= 1e-13 rad (float: 2e-4 and 1e-6; h scaled by the
// shortest pushrod). False after 6 steps, or if a sample or the Jacobian fails.
template <class T, bool kDriver>
bool harmonic_solve(const Model<T>& m, const Vec3<T>& target, T cb, T sb, PlatePose<T>& x, PoseTrig<T>& t) noexcept {
  const T tol = sizeof(T) >= 8 ? T(1e-7) : T(2e-4);
  const T left = sizeof(T) >= 8 ? T(1e-14) : T(1e-6);
  HarmonicSamples<T> hs(m, cb, sb);
  T prev = T(1);
  Mat3<T> Jinv;
  for (int it = 0; it < 6; ++it) {
    Vec3<T> f;
    if (it < 2) {
      Mat3<T> J;
      if (!harmonic_residual<T, kDriver>(m, t, hs, it == 0 ? 12 : 24, it == 0 ? 6 : 8, f, &J)) return false;
      T cond2;
      if (!linalg::inverse3_sq(J, Jinv, cond2)) return false;
    } else if (!harmonic_residual<T, kDriver>(m, t, hs, 24, 0, f, nullptr)) {
      return false;
    }
    const Vec3<T> dx = Jinv * (f - target);
    if (!dx.allFinite()) return false;
    x.h -= dx[0];
    x.alpha -= dx[1];
    x.beta -= dx[2];
    t.h = x.h;
    rotate_by(t.ca, t.sa, -dx[1]);
    rotate_by(t.cb, t.sb, -dx[2]);
    const T step = std::max({std::abs(dx[0]) / m.scale_rod, std::abs(dx[1]), std::abs(dx[2])});
#ifdef FASTMIX_COUNT
    if (fastmix_print) std::printf(" %.1e", double(step)); (void)0;
#endif
    // Only a step on the 24 samples after another one estimates rho.
    if (it >= 2 && step <= tol && step * step <= left * prev) return true;
    prev = step;
  }
  return false;
}

template <class T>
inline bool harmonic(const Model<T>& m, const Vec3<T>& target, T cb, T sb, PlatePose<T>& x, PoseTrig<T>& t) noexcept {
  return m.rotor.ring_yaw == RingYaw::driver ? harmonic_solve<T, true>(m, target, cb, sb, x, t)
                                             : harmonic_solve<T, false>(m, target, cb, sb, x, t);
}

}  // namespace swashplate::detail::fastmix
