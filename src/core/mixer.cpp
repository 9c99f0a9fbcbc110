// Pitch command -> plate pose -> servo angles (docs/model.md, section 4).
#include "swashplate/core/mixer.hpp"

#include <cmath>

#include "fast_math.hpp"

#include "linalg.hpp"
#include "mixer_detail.hpp"
#include "mixer_fast.hpp"
#include "rotor_detail.hpp"
#include "swashplate/core/constants.hpp"
#include "swashplate/core/geometry.hpp"
#include "swashplate/core/plate_kinematics.hpp"

namespace swashplate {

namespace {

// The closed forms' steps, inlined into the mixer's call: on a Cortex-M4
// each call costs its register saves and a Status through memory.
#if defined(__GNUC__)
#define SWASHPLATE_MIX_INLINE inline __attribute__((always_inline))
#else
#define SWASHPLATE_MIX_INLINE inline
#endif

// The blade loop has two assembly modes for a given ring ball D; the direct
// kinematics take the working branch (rotor_kinematics.cpp). A pose found
// from a commanded pitch (c, s) at command azimuth j reproduces it only if
// (c, s) lies on that branch: with w = Q - D + Ry(psi) horn_par,
// a = w . Ry(psi) horn_u, b = w . Ry(psi) horn_w, the branch is
// sign(a s - b c) (eq. 3.5).
template <class T>
SWASHPLATE_MIX_INLINE bool on_working_branch(const Model<T>& m, const Vec3<T>& D, int j, T c, T s) noexcept {
  const RotorModel<T>& r = m.rotor;
  const Vec3<T> w = geom::hub_centre(m) - D + r.cmd_horn_par[j];
  return detail::on_branch(w.dot(r.cmd_horn_u[j]), w.dot(r.cmd_horn_w[j]), c, s, r.branch);
}

// The horn ball E - O' of blade 1 at command azimuth j with pitch (c, s).
template <class T>
Vec3<T> horn_from_plate(const Model<T>& m, T h, int j, T c, T s) noexcept {
  const RotorModel<T>& r = m.rotor;
  Vec3<T> E = r.cmd_horn_par[j] + c * r.cmd_horn_u[j] + s * r.cmd_horn_w[j];
  E[1] += r.hub_height - h;
  return E;
}

// eq. 4.2: a level plate at height h puts D at O' + Ry(psi) D^R, so with
// P = Rot(u, theta_0) E^0 - D^R, (H_R - h + P_y)^2 + P_x^2 + P_z^2 = l_R^2.
template <class T>
Status<T> collective_height(const Model<T>& m, T c0, T s0, T& h) noexcept {
  const RotorModel<T>& r = m.rotor;
  const Vec3<T> P = r.horn_par + c0 * r.horn_u + s0 * r.horn_w - r.ring_ball;
  const T q = r.link2 - P[0] * P[0] - P[2] * P[2];
  // A level plate needs a horizontal reach within l_R: the link is too short by the excess.
  if (!(q >= T(0))) return Status<T>::fail(Error::command_unreachable, 1, r.link - std::hypot(P[0], P[2]));
  h = r.hub_height + P[1] + r.level_root * std::sqrt(q);
  // The branch test in blade 1's frame (azimuth plays no part for a level plate).
  const Vec3<T> w = Vec3<T>(T(0), r.hub_height - h, T(0)) - r.ring_ball + r.horn_par;
  if (!detail::on_branch(w.dot(r.horn_u), w.dot(r.horn_w), c0, s0, r.branch))
    return Status<T>::fail(Error::command_off_branch, 1);
  return Status<T>::success();
}

// Closed form for a separable mechanism (eq. 4.3-4.4). Returns (ca, sa, cb, sb).
template <class T>
SWASHPLATE_MIX_INLINE Status<T> separable_tilt(const Model<T>& m, T h, T ca0, T sa0, T ca9, T sa9, T az0_sign, T az90_sign, T& ca, T& sa,
                         T& cb, T& sb, bool check_branch) noexcept {
  const RotorModel<T>& r = m.rotor;
  const Vec3<T> O = geom::plate_centre(m, h);
  // az0: D = O' + lambda (cos a, sin a, 0), independent of beta.
  {
    const T lam = r.cmd_ring_ball[0][0];
    const Vec3<T> P = horn_from_plate(m, h, 0, ca0, sa0);
    const T P2 = P.squaredNorm();
    const T A = lam * P[0], B = lam * P[1], K = (P2 + lam * lam - r.link2) * T(0.5);
    if (!(detail::solve_harmonic(A, B, K, az0_sign, ca, sa) >= T(0))) {
      const T q = T(2) * std::abs(lam) * std::hypot(P[0], P[1]);
      return Status<T>::fail(Error::command_unreachable, 2,
                             detail::rod_mismatch(r.link, P2 + lam * lam - q, P2 + lam * lam + q));
    }
    if (check_branch && !on_working_branch(m, Vec3<T>(O + lam * Vec3<T>(ca, sa, T(0))), 0, ca0, sa0))
      return Status<T>::fail(Error::command_off_branch, 2);
  }
  // az90 with alpha known: p~ = Rz(-a) P, p~ . Rx(b) v = K' is harmonic in b.
  const Vec3<T>& v = r.cmd_ring_ball[1];
  const Vec3<T> P = horn_from_plate(m, h, 1, ca9, sa9);
  const Vec3<T> pt(ca * P[0] + sa * P[1], -sa * P[0] + ca * P[1], P[2]);
  const T A = pt[1] * v[1] + pt[2] * v[2], B = pt[2] * v[1] - pt[1] * v[2];
  const T base = P.squaredNorm() + v.squaredNorm() - T(2) * pt[0] * v[0];
  const T K = (base - r.link2) * T(0.5);
  if (!(detail::solve_harmonic(A, B, K, az90_sign, cb, sb) >= T(0))) {
    const T q = T(2) * std::hypot(A, B);
    return Status<T>::fail(Error::command_unreachable, 3, detail::rod_mismatch(r.link, base - q, base + q));
  }
  if (check_branch) {
    const Vec3<T> D = O + geom::rz_rx(ca, sa, cb, sb) * v;
    if (!on_working_branch(m, D, 1, ca9, sa9)) return Status<T>::fail(Error::command_off_branch, 3);
  }
  return Status<T>::success();
}

// The paper's planar closure at one azimuth: the slope (c, s) of the plane
// through O' and the blade's radial in which D = O' + r_R (c e_r + s e_y)
// (the paper's eq. 28).
template <class T>
Status<T> planar_slope(const Model<T>& m, T h, int j, T cth, T sth, int index, T& c, T& s) noexcept {
  const RotorModel<T>& r = m.rotor;
  const T A = r.paper_horn * cth, B = r.hub_height - h + r.paper_horn * sth;
  const T K = (A * A + B * B + r.paper_ring * r.paper_ring - r.link2) / (T(2) * r.paper_ring);
  if (!(detail::solve_harmonic(A, B, K, T(-1), c, s) >= T(0))) {
    const T P2 = A * A + B * B, q = T(2) * r.paper_ring * std::sqrt(P2);
    const T rr = r.paper_ring * r.paper_ring;
    return Status<T>::fail(Error::command_unreachable, index, detail::rod_mismatch(r.link, P2 + rr - q, P2 + rr + q));
  }
  // The blade's radial at command azimuth j: Ry(psi_j) D^R / r_R.
  const Vec3<T> D = geom::plate_centre(m, h) + c * r.cmd_ring_ball[j] + (s * r.paper_ring) * geom::ey<T>();
  if (!on_working_branch(m, D, j, cth, sth)) return Status<T>::fail(Error::command_off_branch, index);
  return Status<T>::success();
}

// General exact closure: Newton on (alpha, beta) at fixed h (eq. 4.5). The
// residual is sin(theta - theta_cmd) (no atan2; the same root), its gradient
// cos(theta - theta_cmd) times blade 1's pitch gradient.
template <class T>
struct AzimuthResidual {
  T g[2];
  T cosd[2];  // cos(theta - theta_cmd): > 0 at the root sought, < 0 at theta_cmd + pi
  Mat2<T> J;
};

template <class T>
Status<T> azimuth_residual(const Model<T>& m, const PoseTrig<T>& x, const T (&cth)[2], const T (&sth)[2],
                           AzimuthResidual<T>& out) noexcept {
  // theta_t = 0 and 90 deg: (cos, sin) = (1, 0) and (0, 1).
  const T ct[2] = {T(1), T(0)}, st[2] = {T(0), T(1)};
  for (int j = 0; j < 2; ++j) {
    RotorLoops<T> L;
    const Status<T> st_ = detail::blade_loop(m, x, ct[j], st[j], Closure::exact, 0, L);
    if (!st_) return Status<T>::fail(Error::command_unreachable, 2 + j, st_.amount);
    const BladeLoop<T>& b = L.blade[0];
    out.g[j] = b.sth * cth[j] - b.cth * sth[j];
    const T cosd = b.cth * cth[j] + b.sth * sth[j];
    out.cosd[j] = cosd;
    const Eigen::Matrix<T, 1, 4> gr = detail::pitch_gradient(b);
    out.J(j, 0) = cosd * gr[1];
    out.J(j, 1) = cosd * gr[2];
  }
  return Status<T>::success();
}

// The general Newton: every command the fast path (mixer_fast.hpp) leaves,
// and the reference of its statuses and amounts.
template <class T>
Status<T> newton_tilt(const Model<T>& m, T h, const T (&cth)[2], const T (&sth)[2], PoseTrig<T>& out) noexcept {
  // Linearised start at the level pose, where blade 1's pitch is theta_0 at
  // every azimuth: x_1 = -J(level)^-1 g(level).
  PoseTrig<T> x{h, T(1), T(0), T(1), T(0)};
  AzimuthResidual<T> r;
  Status<T> st = azimuth_residual(m, x, cth, sth, r);
  if (!st) return st;
  T alpha = T(0), beta = T(0);
  const T tol = sizeof(T) >= 8 ? T(1e-13) : T(2e-6);
  for (int it = 0; it < 16; ++it) {
    const T det = r.J(0, 0) * r.J(1, 1) - r.J(0, 1) * r.J(1, 0);
    if (!(std::abs(det) > T(0))) return Status<T>::fail(Error::plate_singular);
    T da = (r.J(1, 1) * r.g[0] - r.J(0, 1) * r.g[1]) / det;
    T db = (r.J(0, 0) * r.g[1] - r.J(1, 0) * r.g[0]) / det;
    // Damped where a full step leaves the reachable set.
    AzimuthResidual<T> next;
    PoseTrig<T> xn;
    bool ok = false;
    for (int half = 0; half < 8; ++half) {
      xn = fast::trig(PlatePose<T>{h, alpha - da, beta - db});
      if (azimuth_residual(m, xn, cth, sth, next)) {
        ok = true;
        break;
      }
      da *= T(0.5);
      db *= T(0.5);
    }
    if (!ok) return azimuth_residual(m, xn, cth, sth, next);
    alpha -= da;
    beta -= db;
    x = xn;
    r = next;
    if (std::abs(da) < tol && std::abs(db) < tol) {
      // sin(theta - theta_cmd) also vanishes at theta_cmd + pi: there the
      // blade on its working branch takes the opposite pitch, so the
      // command lies past the horn's dead point.
      for (int j = 0; j < 2; ++j)
        if (!(r.cosd[j] > T(0))) return Status<T>::fail(Error::command_off_branch, 2 + j);
      out = x;
      return Status<T>::success();
    }
  }
  return Status<T>::fail(Error::not_converged, 0, std::max(std::abs(r.g[0]), std::abs(r.g[1])));
}

template <class T>
Status<T> command_pose(const Model<T>& m, const PitchCommand<T>& cmd, Closure c, PoseTrig<T>& x,
                       detail::MixerPath* path = nullptr, bool fast_path = true, bool coarse = false) noexcept {
  if (path) *path = detail::MixerPath::closed_form;
  if (!m.valid) return Status<T>::fail(Error::invalid_model);
  if (!std::isfinite(cmd.collective)) return Status<T>::fail(Error::non_finite_input, 1);
  if (!std::isfinite(cmd.az0)) return Status<T>::fail(Error::non_finite_input, 2);
  if (!std::isfinite(cmd.az90)) return Status<T>::fail(Error::non_finite_input, 3);
  if (c != Closure::exact && c != Closure::paper) return Status<T>::fail(Error::invalid_argument);
  if (c == Closure::paper && !m.rotor.paper_topology) return Status<T>::fail(Error::closure_unsupported);
  T c0, s0;
  detail::fastmix::command_sincos(cmd.collective, s0, c0);
  T h;
  Status<T> st = collective_height(m, c0, s0, h);
  if (!st) return st;
  T ca0, sa0, ca9, sa9;
  detail::fastmix::command_sincos(cmd.az0, sa0, ca0);
  detail::fastmix::command_sincos(cmd.az90, sa9, ca9);
  if (c == Closure::paper) {
    T cz, sz, cx, sx;
    st = planar_slope(m, h, 0, ca0, sa0, 2, cz, sz);
    if (!st) return st;
    st = planar_slope(m, h, 1, ca9, sa9, 3, cx, sx);
    if (!st) return st;
    // A slope beyond 90 deg would turn the plate over: the plane through D
    // exists, but the ring ball then sits past the horn's dead point, as in
    // the exact closure's command_off_branch.
    if (!(cz > T(0))) return Status<T>::fail(Error::command_off_branch, 2);
    if (!(cx > T(0))) return Status<T>::fail(Error::command_off_branch, 3);
    // The normal with slopes sigma_z along the nose and sigma_x along the
    // left: (-tan sz, 1, tan sx) in {0}, scaled by cos sz cos sx (eq. 2.6).
    const Vec3<T> n0(-sz * cx, cz * cx, sx * cz);
    const Vec3<T> n = geom::rotate_y(n0, m.guide_c, -m.guide_s);
    const T nn = n.norm(), nh = std::hypot(n[0], n[1]);
    // A plate tilted 90 deg has no pose of this form.
    if (!(nh > T(0)) || !(nn > T(0))) return Status<T>::fail(Error::command_unreachable, 3);
    x = {h, n[1] / nh, -n[0] / nh, nh / nn, n[2] / nn};
    return Status<T>::success();
  }
  const RotorModel<T>& r = m.rotor;
  if (r.separable) {
    T ca, sa, cb, sb;
    st = separable_tilt(m, h, ca0, sa0, ca9, sa9, r.az0_sign, r.az90_sign, ca, sa, cb, sb, true);
    if (!st) return st;
    x = {h, ca, sa, cb, sb};
    return Status<T>::success();
  }
  // The fast path (eq. 4.7-4.9), else the general Newton (eq. 4.5).
  const T cth[2] = {ca0, ca9}, sth[2] = {sa0, sa9};
  if (fast_path && detail::fastmix::in_domain(cmd) && detail::fast_three_point(m, h, cth, sth, x, coarse)) {
    if (path) *path = detail::MixerPath::fast;
    return Status<T>::success();
  }
  if (path) *path = detail::MixerPath::general;
  return newton_tilt(m, h, cth, sth, x);
}

// servo_angles (eq. 2.5) and the servos' travel in one pass, with their
// statuses: the first servo whose rod cannot reach (lower_rod_unreachable),
// else servo_travel_exceeded for the servo furthest outside its travel
// (index 1-based, amount the signed excess phi_i - phi_max > 0 or
// phi_i - phi_min < 0, rad; the first of equal excesses). `out` is written
// on success only.
template <class T>
SWASHPLATE_MIX_INLINE Status<T> servos_within_travel(const Model<T>& m, const PoseTrig<T>& x,
                                                     ServoAngles<T>& out) noexcept {
  const Mat3<T> R = geom::plate_rotation(x);
  const Vec3<T> O = geom::plate_centre(m, x.h);
  ServoAngles<T> res;
  int worst = -1;
  T excess = T(0);
  for (int i = 0; i < m.servo_count; ++i) {
    const ServoModel<T>& s = m.servo[i];
    const Vec3<T> d = O + R * s.ball - s.centre;
    const T d2 = d.squaredNorm();
    const T a = d.dot(s.u), b = d.dot(s.w);
    const T k = (d2 + s.radius2 - s.rod2) * T(0.5);
    T c, sn;
    if (!(detail::solve_harmonic(a, b, k, s.branch, c, sn) >= T(0)))
      return Status<T>::fail(Error::lower_rod_unreachable, i + 1, detail::circle_mismatch(s.rod, d2, s.radius2, a, b));
    // (c, s) solve the closure with finite a, b, k: finite.
    const T phi = fast::atan2_finite(sn, c);
    res.phi[i] = phi;
    const T e = phi > s.travel_max ? phi - s.travel_max : phi < s.travel_min ? phi - s.travel_min : T(0);
    if (e != T(0) && (worst < 0 || std::abs(e) > std::abs(excess))) worst = i, excess = e;
  }
  if (worst >= 0) return Status<T>::fail(Error::servo_travel_exceeded, worst + 1, excess);
  out = res;
  return Status<T>::success();
}

template <class T>
PlatePose<T> angles(const PoseTrig<T>& x) noexcept {
  return {x.h, fast::atan2(x.sa, x.ca), fast::atan2(x.sb, x.cb)};
}

// The phase b of the first-harmonic basis: the command's azimuth is
// theta_t + b, its basis (1, cos(theta_t + b), sin(theta_t + b)). The one
// place that fixes it. eq. 4.6, theta_1(psi) = theta_0 + s (lat cos psi - lon
// sin psi) with psi = theta_t + psi_1 blade 1's azimuth, is that basis with
// b = psi_1 (s = +1) or psi_1 + pi (s = -1) and coefficients (lat, -lon):
// (cos b, sin b) = s (cos psi_1, sin psi_1) = (harmonic_c, harmonic_s).
template <class T>
void harmonic_phase(const Model<T>& m, T& cb, T& sb) noexcept {
  cb = m.rotor.harmonic_c;
  sb = m.rotor.harmonic_s;
}

// The three-point command with the harmonic command's first-order content:
// blade 1's pitch theta_0 + theta_1c cos(theta_t + b) + theta_1s sin(theta_t + b)
// at theta_t = 0 and 90 deg.
template <class T>
PitchCommand<T> harmonic_start(const HarmonicCommand<T>& cmd, T cb, T sb) noexcept {
  return {cmd.collective, cmd.collective + cmd.lateral * cb + cmd.longitudinal * sb,
          cmd.collective - cmd.lateral * sb + cmd.longitudinal * cb};
}

// eq. 4.6: blade 1's pitch at N rotor azimuths theta_t, its mean and first
// harmonic in theta_t + b, and their derivatives with respect to (h, alpha, beta).
template <class T>
Status<T> harmonics(const Model<T>& m, const PoseTrig<T>& x, Closure c, Vec3<T>& f, Mat3<T>& J) noexcept {
  constexpr int N = kHarmonicSamples;
  f.setZero();
  J.setZero();
  T cb, sb;
  harmonic_phase(m, cb, sb);
  for (int j = 0; j < N; ++j) {
    const T psi = Constants<T>::two_pi * T(j) / T(N);
    T cp, sp;
    fast::sincos(psi, sp, cp);
    RotorLoops<T> L;
    const Status<T> s = detail::blade_loop(m, x, cp, sp, c, 0, L);
    if (!s) return s;
    const BladeLoop<T>& b = L.blade[0];
    const T th = fast::atan2(b.sth, b.cth);
    const Eigen::Matrix<T, 1, 4> g = detail::pitch_gradient(b);
    const T cw = cp * cb - sp * sb, sw = sp * cb + cp * sb;  // theta_t + b
    const Vec3<T> w(T(1) / T(N), T(2) * cw / T(N), T(2) * sw / T(N));
    f += w * th;
    J += w * g.template head<3>();
  }
  return Status<T>::success();
}

}  // namespace

template <class T>
void detail::choose_mixer_branches(Model<T>& m) noexcept {
  RotorModel<T>& r = m.rotor;
  // Blade 1's azimuth in {G} at theta_t = 0 and 90 deg.
  const T cj[2] = {r.offset_c[0], -r.offset_s[0]}, sj[2] = {r.offset_s[0], r.offset_c[0]};
  for (int j = 0; j < 2; ++j) {
    r.cmd_horn_par[j] = geom::rotate_y(r.horn_par, cj[j], sj[j]);
    r.cmd_horn_u[j] = geom::rotate_y(r.horn_u, cj[j], sj[j]);
    r.cmd_horn_w[j] = geom::rotate_y(r.horn_w, cj[j], sj[j]);
    r.cmd_ring_ball[j] = geom::rotate_y(r.ring_ball, cj[j], sj[j]);
  }
  if (!r.separable) return;
  // The design command: blade 1's pitch at the design pose (level, h = 0).
  T theta = 0;
  const bool valid = m.valid;
  m.valid = true;
  if (!level_pitch(m, T(0), theta)) {
    m.valid = valid;
    return;
  }
  m.valid = valid;
  const T c = std::cos(theta), s = std::sin(theta);
  // The branch of each closed-form step that gives back alpha = 0 (then beta = 0).
  T best0 = T(10), best9 = T(10);
  for (const T sg0 : {T(1), T(-1)})
    for (const T sg9 : {T(1), T(-1)}) {
      T ca, sa, cb, sb;
      if (!separable_tilt(m, T(0), c, s, c, s, sg0, sg9, ca, sa, cb, sb, false)) continue;
      const T a = std::abs(std::atan2(sa, ca)), b = std::abs(std::atan2(sb, cb));
      if (a < best0 - T(1e-9) || (std::abs(a - best0) <= T(1e-9) && b < best9)) {
        best0 = a, best9 = b;
        r.az0_sign = sg0, r.az90_sign = sg9;
      }
    }
}

template <class T>
Status<T> level_pitch(const Model<T>& m, T h, T& theta, T* dtheta_dh) noexcept {
  if (!m.valid) return Status<T>::fail(Error::invalid_model);
  if (!std::isfinite(h)) return Status<T>::fail(Error::non_finite_input, 1);
  const RotorModel<T>& r = m.rotor;
  const Vec3<T> w = Vec3<T>(T(0), r.hub_height - h, T(0)) - r.ring_ball + r.horn_par;
  const T a = w.dot(r.horn_u), b = w.dot(r.horn_w), w2 = w.squaredNorm();
  const T k = (r.link2 - w2 - r.horn_radius2) * T(0.5);
  T c, s;
  if (!(detail::solve_harmonic(a, b, k, r.branch, c, s) >= T(0)))
    return Status<T>::fail(Error::upper_rod_unreachable, 1, detail::circle_mismatch(r.link, w2, r.horn_radius2, a, b));
  theta = fast::atan2(s, c);
  if (dtheta_dh) {
    // F = |e|^2 - l^2 with e = w + c u + s w_h: d theta / dh = (e . e_y) / (e . dE/dtheta).
    const Vec3<T> e = w + c * r.horn_u + s * r.horn_w;
    *dtheta_dh = e[1] / e.dot(Vec3<T>(c * r.horn_w - s * r.horn_u));
  }
  return Status<T>::success();
}

template <class T>
Status<T> plate_pose(const Model<T>& m, const PitchCommand<T>& cmd, Closure c, PlatePose<T>& out,
                     PoseTrig<T>* trig) noexcept {
  PoseTrig<T> x;
  const Status<T> s = command_pose(m, cmd, c, x);
  if (!s) return s;
  out = angles(x);
  if (trig) *trig = x;
  return Status<T>::success();
}

template <class T>
Status<T> mix(const Model<T>& m, const PitchCommand<T>& cmd, Closure c, ServoAngles<T>& out,
              PlatePose<T>* pose) noexcept {
  PoseTrig<T> x;
  const Status<T> s = command_pose(m, cmd, c, x);
  if (!s) return s;
  // The servo angles; a command is reachable only within the servos' travel.
  const Status<T> s2 = servos_within_travel(m, x, out);
  if (!s2) return s2;
  // The pose's angles only when asked for (two atan2 fewer per mix).
  if (pose) *pose = angles(x);
  return s2;
}

namespace {

template <class T>
Status<T> harmonic_pose(const Model<T>& m, const HarmonicCommand<T>& cmd, Closure c, PlatePose<T>& out,
                        PoseTrig<T>* trig, detail::MixerPath* path, bool fast_path) noexcept {
  if (path) *path = detail::MixerPath::general;
  if (!std::isfinite(cmd.lateral)) return Status<T>::fail(Error::non_finite_input, 2);
  if (!std::isfinite(cmd.longitudinal)) return Status<T>::fail(Error::non_finite_input, 3);
  // eq. 4.6 in the basis of harmonic_phase: coefficients (lat, -lon).
  const HarmonicCommand<T> k{cmd.collective, cmd.lateral, -cmd.longitudinal};
  // Start: the three-point command with the same first-order content.
  T cb, sb;
  harmonic_phase(m, cb, sb);
  const PitchCommand<T> three = harmonic_start(k, cb, sb);
  PoseTrig<T> t;
  // The fast path needs its start only to about 1e-4 rad (coarse).
  Status<T> s = command_pose(m, three, c, t, nullptr, fast_path, fast_path && c == Closure::exact);
  if (!s) return s;
  PlatePose<T> x = angles(t);
  const Vec3<T> target(k.collective, k.lateral, k.longitudinal);
  if (fast_path && c == Closure::exact && detail::fastmix::in_domain(three)) {
    // The fast path (eq. 4.11); where it fails, the general Newton below
    // from the general three-point start, exactly as without the fast paths.
    if (detail::fast_harmonic(m, target, cb, sb, x, t)) {
      x.alpha = detail::wrap_angle(x.alpha);
      x.beta = detail::wrap_angle(x.beta);
      out = x;
      if (trig) *trig = t;
      if (path) *path = detail::MixerPath::fast;
      return Status<T>::success();
    }
    s = command_pose(m, three, c, t, nullptr, false);
    if (!s) return s;
    x = angles(t);
  }
  const T tol = sizeof(T) >= 8 ? T(1e-13) : T(2e-6);
  for (int it = 0; it < 20; ++it) {
    Vec3<T> f;
    Mat3<T> J, Jinv;
    s = harmonics(m, t, c, f, J);
    if (!s) return s;
    T cond;
    if (!linalg::inverse3(J, Jinv, cond)) return Status<T>::fail(Error::plate_singular, 0, cond);
    const Vec3<T> dx = Jinv * (f - target);
    x.h -= dx[0];
    x.alpha -= dx[1];
    x.beta -= dx[2];
    t = fast::trig(x);
    if (std::abs(dx[0]) < tol * m.scale_rod && std::abs(dx[1]) < tol && std::abs(dx[2]) < tol) {
      x.alpha = detail::wrap_angle(x.alpha);
      x.beta = detail::wrap_angle(x.beta);
      out = x;
      if (trig) *trig = t;
      return Status<T>::success();
    }
  }
  return Status<T>::fail(Error::not_converged);
}

}  // namespace

template <class T>
Status<T> check_travel(const Model<T>& m, const ServoAngles<T>& phi) noexcept {
  int worst = -1;
  T excess = T(0);
  for (int i = 0; i < m.servo_count; ++i) {
    const ServoModel<T>& s = m.servo[i];
    const T e = phi[i] > s.travel_max ? phi[i] - s.travel_max : phi[i] < s.travel_min ? phi[i] - s.travel_min : T(0);
    if (e != T(0) && (worst < 0 || std::abs(e) > std::abs(excess))) worst = i, excess = e;
  }
  if (worst >= 0) return Status<T>::fail(Error::servo_travel_exceeded, worst + 1, excess);
  return Status<T>::success();
}

template <class T>
Status<T> plate_pose(const Model<T>& m, const HarmonicCommand<T>& cmd, Closure c, PlatePose<T>& out,
                     PoseTrig<T>* trig) noexcept {
  return harmonic_pose<T>(m, cmd, c, out, trig, nullptr, true);
}

template <class T>
Status<T> detail::mixer_pose(const Model<T>& m, const PitchCommand<T>& cmd, PlatePose<T>& out, bool fast_path,
                             MixerPath* path) noexcept {
  PoseTrig<T> x;
  const Status<T> s = command_pose(m, cmd, Closure::exact, x, path, fast_path);
  if (s) out = angles(x);
  return s;
}

template <class T>
Status<T> detail::mixer_pose(const Model<T>& m, const HarmonicCommand<T>& cmd, PlatePose<T>& out, bool fast_path,
                             MixerPath* path) noexcept {
  return harmonic_pose<T>(m, cmd, Closure::exact, out, nullptr, path, fast_path);
}

template <class T>
Status<T> mix(const Model<T>& m, const HarmonicCommand<T>& cmd, Closure c, ServoAngles<T>& out,
              PlatePose<T>* pose) noexcept {
  PlatePose<T> x;
  PoseTrig<T> t;
  const Status<T> s = plate_pose(m, cmd, c, x, &t);
  if (!s) return s;
  const Status<T> s2 = servos_within_travel(m, t, out);
  if (!s2) return s2;
  if (pose) *pose = x;
  return s2;
}

#define SWASHPLATE_INSTANTIATE(T)                                                                                  \
  template Status<T> check_travel(const Model<T>&, const ServoAngles<T>&) noexcept;                                \
  template void detail::choose_mixer_branches(Model<T>&) noexcept;                                                 \
  template Status<T> detail::mixer_pose(const Model<T>&, const PitchCommand<T>&, PlatePose<T>&, bool,             \
                                        detail::MixerPath*) noexcept;                                              \
  template Status<T> detail::mixer_pose(const Model<T>&, const HarmonicCommand<T>&, PlatePose<T>&, bool,          \
                                        detail::MixerPath*) noexcept;                                              \
  template Status<T> level_pitch(const Model<T>&, T, T&, T*) noexcept;                                             \
  template Status<T> plate_pose(const Model<T>&, const PitchCommand<T>&, Closure, PlatePose<T>&, PoseTrig<T>*) noexcept; \
  template Status<T> mix(const Model<T>&, const PitchCommand<T>&, Closure, ServoAngles<T>&, PlatePose<T>*) noexcept;  \
  template Status<T> plate_pose(const Model<T>&, const HarmonicCommand<T>&, Closure, PlatePose<T>&,                \
                                PoseTrig<T>*) noexcept;                                                            \
  template Status<T> mix(const Model<T>&, const HarmonicCommand<T>&, Closure, ServoAngles<T>&, PlatePose<T>*) noexcept;

SWASHPLATE_INSTANTIATE(double)
SWASHPLATE_INSTANTIATE(float)

}  // namespace swashplate
