// Table 1 in the general form, and the one model construction with its checks
// (docs/model.md, sections 1-3).
#include <cmath>
#include <limits>
#include <type_traits>

#include "linalg.hpp"
#include "mixer_detail.hpp"
#include "swashplate/core/constants.hpp"
#include "swashplate/core/geometry.hpp"
#include "swashplate/core/model.hpp"

namespace swashplate {

template <class S>
BasicParams<S> table1_params() noexcept {
  // docs/model.md, section 1: Table 1 of the paper in SI. Lengths (mm):
  // L = 25, r = 44.5, H = H_R = 60, L_R = r_R = 30, l_BC = l_ED = 60; masses
  // (g) and inertias (1e-6 kg m^2) as the table. Servo i's ball sits at
  // azimuth 0, 120, 240 deg on the plate, its rocker pivot L further out.
  const double L = 25e-3, r = 44.5e-3, H = 60e-3;
  const double s30 = 0.5, c30 = std::sqrt(3.0) / 2.0;
  const double bx[3] = {r, -r * s30, -r * s30};
  const double bz[3] = {0.0, r * c30, -r * c30};
  const double rocker_mass[3] = {1.776e-3, 1.702e-3, 1.702e-3};
  const double rocker_com[3] = {12.02e-3, 11.73e-3, 11.73e-3};
  using V = Vec3<S>;
  BasicParams<S> p{ParamsNoInit{}};
  p.gravity = S(9.81);
  p.plate = {S(H), S(0), S(58.53e-3), V(S(13.403e-6), S(26.591e-6), S(13.403e-6))};
  p.servo_count = 3;
  for (int i = 0; i < 3; ++i) {
    ServoDescription<S>& s = p.servo[i];
    s.pivot = V(S(bx[i] + L), S(0), S(bz[i]));
    s.axis = V(S(0), S(0), S(-1));
    s.arm = V(S(-L), S(0), S(0));
    s.ball = V(S(bx[i]), S(0), S(bz[i]));
    s.rod = S(60e-3);
    s.travel_min = S(-60 * kDeg);
    s.travel_max = S(60 * kDeg);
    s.mass = S(rocker_mass[i]);
    s.com = V(S(-rocker_com[i]), S(0), S(0));
    // Not in Table 1: a uniform bar about its CoM, m L^2 / 12.
    s.inertia = S(rocker_mass[i] * L * L / 12.0);
    s.rod_mass = S(0);
  }
  p.servo[3] = ServoDescription<S>{};
  RotorDescription<S>& q = p.rotor;
  q.blades = 2;
  q.hub_height = S(60e-3);
  q.ring_yaw = RingYaw::relative;
  q.driver_azimuth = S(0);
  q.ring_mass = S(52.32e-3);
  q.ring_inertia = V(S(9.462e-6), S(19.117e-6), S(9.793e-6));
  BladeDescription<S>& b = q.blade;
  b.feathering_axis = V(S(0), S(0), S(1));
  b.horn = V(S(30e-3), S(0), S(0));
  b.ring_ball = V(S(30e-3), S(0), S(0));
  b.link = S(60e-3);
  b.link_mass = S(0);
  b.grip_mass = S(85.56e-3);
  b.grip_com = V(S(1.68e-3), S(0), S(54.74e-3));
  b.grip_inertia = V(S(23.282e-6), S(26.780e-6), S(6.316e-6));
  b.blade_mass = S(0);  // not in Table 1
  b.blade_com = V(S(0), S(0), S(0));
  b.blade_inertia = V(S(793.943e-6), S(794.929e-6), S(1.048e-6));
  p.has_mass_data = true;
  return p;
}

template BasicParams<double> table1_params<double>() noexcept;
template BasicParams<float> table1_params<float>() noexcept;

namespace {

// Relative tolerances of the description checks, per scalar.
template <class T>
constexpr T unit_tolerance() noexcept {
  return sizeof(T) >= 8 ? T(1e-9) : T(2e-6);
}
template <class T>
constexpr T topology_tolerance() noexcept {
  return sizeof(T) >= 8 ? T(1e-12) : T(1e-6);
}

template <class T>
struct Checker {
  ParamIssues* out;
  int first = -1;  // the first issue's key
  void add(ParamKey k, int index, int component, ParamProblem p, double amount = 0) noexcept {
    if (first < 0) first = int(k);
    if (out) out->add(k, index, component, p, amount);
  }
  bool finite(ParamKey k, int index, T v) noexcept {
    if (std::isfinite(v)) return true;
    add(k, index, -1, ParamProblem::not_finite);
    return false;
  }
  bool finite(ParamKey k, int index, const Vec3<T>& v) noexcept {
    bool ok = true;
    for (int j = 0; j < 3; ++j)
      if (!std::isfinite(v[j])) add(k, index, j, ParamProblem::not_finite), ok = false;
    return ok;
  }
  bool positive(ParamKey k, int index, T v) noexcept {
    if (!finite(k, index, v)) return false;
    if (v > T(0)) return true;
    add(k, index, -1, ParamProblem::not_positive, double(v));
    return false;
  }
  void non_negative(ParamKey k, int index, T v) noexcept {
    if (finite(k, index, v) && v < T(0)) add(k, index, -1, ParamProblem::negative, double(v));
  }
  // A unit direction (returned normalised).
  bool unit(ParamKey k, int index, const Vec3<T>& v, Vec3<T>& u) noexcept {
    if (!finite(k, index, v)) return false;
    const T n = v.norm();
    if (!(std::abs(n - T(1)) <= unit_tolerance<T>())) {
      add(k, index, -1, ParamProblem::not_unit, double(n));
      return false;
    }
    u = v / n;
    return true;
  }
  // Principal moments: all zero, or all positive with I_a + I_b >= I_c.
  void inertia(ParamKey k, int index, const Vec3<T>& I) noexcept {
    if (!finite(k, index, I)) return;
    if (I.isZero(T(0))) return;  // exactly zero (isZero() alone tolerates 1e-5 in float)
    bool ok = true;
    for (int j = 0; j < 3; ++j)
      if (!(I[j] > T(0))) add(k, index, j, ParamProblem::inertia_sign, double(I[j])), ok = false;
    if (!ok) return;
    for (int j = 0; j < 3; ++j) {
      const T a = I[(j + 1) % 3], b = I[(j + 2) % 3];
      // Relative slack for values rounded in a data sheet.
      if (a + b < I[j] * (T(1) - T(1e-6))) add(k, index, j, ParamProblem::inertia_triangle, double(I[j] - a - b));
    }
  }
};

// Split a lever c about the unit axis a: c = (a.c) a + u, w = a x u.
template <class T>
void split(const Vec3<T>& a, const Vec3<T>& c, Vec3<T>& par, Vec3<T>& u, Vec3<T>& w) noexcept {
  par = a.dot(c) * a;
  u = c - par;
  w = a.cross(u);
}

// The two solutions of a cos t + b sin t = k; the working one has the
// smaller |t| (docs/model.md, eq. 2.5). Returns false if none exists.
template <class T>
bool working_branch(T a, T b, T k, T& sigma, T& angle) noexcept {
  T c1, s1, c2, s2;
  if (!(detail::solve_harmonic(a, b, k, T(1), c1, s1) >= T(0))) return false;
  detail::solve_harmonic(a, b, k, T(-1), c2, s2);
  const T t1 = std::atan2(s1, c1), t2 = std::atan2(s2, c2);
  sigma = std::abs(t1) <= std::abs(t2) ? T(1) : T(-1);
  angle = sigma > T(0) ? t1 : t2;
  return true;
}

template <class T>
Mat3<T> principal(const Vec3<T>& I) noexcept {
  return I.asDiagonal();
}

// The plate (docs/model.md, section 2.2): its height, the guide frame {G}
// and its mass data. `psi_g` receives the guide's azimuth (0 when it is not
// finite); false when the plate's geometry is unusable for the servos' checks.
template <class T>
bool build_plate(const BasicParams<T>& p, Model<T>& o, Checker<T>& c, T& psi_g) noexcept {
  c.positive(ParamKey::plate_height, 0, p.plate.height);
  const bool guide_ok = c.finite(ParamKey::plate_guide_azimuth, 0, p.plate.guide_azimuth);
  psi_g = guide_ok ? p.plate.guide_azimuth : T(0);
  o.H = p.plate.height;
  o.guide_c = std::cos(psi_g);
  o.guide_s = std::sin(psi_g);
  c.non_negative(ParamKey::plate_mass, 0, p.plate.mass);
  c.inertia(ParamKey::plate_inertia, 0, p.plate.inertia);
  {
    // The plate frame seen from {G} is R_NR' Ry(-psi_g): its tensor there.
    const Mat3<T> G = geom::ry(o.guide_c, o.guide_s);
    o.plate = {p.plate.mass, Vec3<T>::Zero(), G.transpose() * principal(p.plate.inertia) * G};
  }
  return guide_ok && p.plate.height > T(0);
}

// Servo i (0-based) of a usable count, into o.servo[i] (eq. 2.3-2.5): its
// checks, its circle in {G}, and at the design pose its working branch and
// phi_ref, which must lie strictly inside its travel. False when its
// geometry fails (or `geometry_ok` was false already): the design pose is
// not computed for it.
template <class T>
bool build_servo(const ServoDescription<T>& d, int i, Model<T>& o, Checker<T>& c, bool geometry_ok) noexcept {
  ServoModel<T>& s = o.servo[i];
  // {0} -> {G}: Ry(-psi_g).
  const T gc = o.guide_c, gs = -o.guide_s;
  auto to_guide = [&](const Vec3<T>& v) { return geom::rotate_y(v, gc, gs); };
  const int id = i + 1;
  bool ok = c.finite(ParamKey::servo_pivot, id, d.pivot);
  Vec3<T> a = Vec3<T>::UnitZ();
  ok = c.unit(ParamKey::servo_axis, id, d.axis, a) && ok;
  ok = c.finite(ParamKey::servo_arm, id, d.arm) && ok;
  ok = c.finite(ParamKey::servo_ball, id, d.ball) && ok;
  ok = c.positive(ParamKey::servo_rod, id, d.rod) && ok;
  const bool travel_ok = c.finite(ParamKey::servo_travel, id, d.travel_min) &&
                         c.finite(ParamKey::servo_travel, id, d.travel_max);
  if (travel_ok && !(d.travel_min < d.travel_max))
    c.add(ParamKey::servo_travel, id, -1, ParamProblem::travel_order, double(d.travel_max - d.travel_min));
  c.non_negative(ParamKey::servo_mass, id, d.mass);
  c.finite(ParamKey::servo_com, id, d.com);
  c.non_negative(ParamKey::servo_inertia, id, d.inertia);
  c.non_negative(ParamKey::servo_rod_mass, id, d.rod_mass);
  s.travel_min = d.travel_min;
  s.travel_max = d.travel_max;
  s.rod = d.rod;
  s.rod2 = d.rod * d.rod;
  s.mass = d.mass;
  s.inertia = d.inertia;
  s.rod_mass = d.rod_mass;
  s.axis = to_guide(a);
  s.pivot = to_guide(d.pivot);
  s.ball = to_guide(d.ball);
  Vec3<T> par;
  split(s.axis, Vec3<T>(to_guide(d.arm)), par, s.u, s.w);
  s.centre = s.pivot + par;
  s.radius2 = s.u.squaredNorm();
  split(s.axis, Vec3<T>(to_guide(d.com)), par, s.u_m, s.w_m);
  s.centre_m = s.pivot + par;
  if (ok && !(std::sqrt(s.radius2) > unit_tolerance<T>() * d.arm.norm() && s.radius2 > T(0))) {
    c.add(ParamKey::servo_arm, id, -1, ParamProblem::parallel,
          d.arm.norm() > T(0) ? double(std::sqrt(s.radius2) / d.arm.norm()) : 0.0);
    ok = false;
  }
  if (!ok || !geometry_ok) return false;
  // The design pose: O' = (0, H, 0), R_NR = I (eq. 2.5).
  const Vec3<T> dv = Vec3<T>(T(0), o.H, T(0)) + s.ball - s.centre;
  const T A = dv.dot(s.u), B = dv.dot(s.w), d2 = dv.squaredNorm();
  const T K = (d2 + s.radius2 - s.rod2) / T(2);
  if (!working_branch(A, B, K, s.branch, s.phi_ref)) {
    c.add(ParamKey::servo_rod, id, -1, ParamProblem::unreachable,
          double(detail::circle_mismatch(s.rod, d2, s.radius2, A, B)));
    return false;
  }
  o.phi_ref[i] = s.phi_ref;
  if (travel_ok && d.travel_min < d.travel_max && !(d.travel_min < s.phi_ref && s.phi_ref < d.travel_max))
    c.add(ParamKey::servo_travel, id, -1, ParamProblem::travel_excludes, double(s.phi_ref));
  o.scale_rod = std::min(o.scale_rod, s.rod);
  o.scale_arm = std::min(o.scale_arm, std::sqrt(s.radius2));
  o.scale_plate = std::min(o.scale_plate, std::sqrt(s.ball[0] * s.ball[0] + s.ball[2] * s.ball[2]));
  return true;
}

// The servos: their count, each servo (build_servo), and the scales of the
// singularity checks (the shortest rod, arm and plate radius; 1 where none).
// False when some servo's geometry failed.
template <class T>
bool build_servos(const BasicParams<T>& p, Model<T>& o, Checker<T>& c, bool geometry_ok) noexcept {
  const int n = p.servo_count;
  if (n < 3 || n > kMaxServos) c.add(ParamKey::servo_tables, 0, -1, ParamProblem::count, double(n));
  o.servo_count = (n >= 3 && n <= kMaxServos) ? n : 3;
  o.scale_rod = o.scale_arm = o.scale_plate = std::numeric_limits<T>::infinity();
  for (int i = 0; i < kMaxServos; ++i) {
    o.servo[i] = ServoModel<T>{};
    o.servo[i].branch = T(1);
    if (i < o.servo_count) geometry_ok = build_servo(p.servo[i], i, o, c, geometry_ok) && geometry_ok;
  }
  if (!(o.scale_plate > T(0)) || !std::isfinite(o.scale_plate)) o.scale_plate = T(1);
  if (!std::isfinite(o.scale_rod)) o.scale_rod = T(1);
  if (!std::isfinite(o.scale_arm)) o.scale_arm = T(1);
  return geometry_ok;
}

// The rotor's geometry (docs/model.md, section 3): blade count, hub, ring
// yaw and driver, blade 1's feathering axis, horn and ring ball in {G}.
// `psi_d` receives the driver's azimuth (0 when it is not finite); false
// when the blade's geometry fails its checks.
template <class T>
bool build_rotor_geometry(const RotorDescription<T>& rd, T psi_g, RotorModel<T>& r, Checker<T>& c, T& psi_d) noexcept {
  r = RotorModel<T>{};
  r.branch = T(-1);
  r.level_root = T(-1);
  r.az0_sign = r.az90_sign = T(1);
  const int nb = rd.blades;
  if (nb < 1 || nb > kMaxBlades) c.add(ParamKey::rotor_blades, 0, -1, ParamProblem::count, double(nb));
  r.blades = (nb >= 1 && nb <= kMaxBlades) ? nb : 2;
  bool rotor_ok = c.positive(ParamKey::rotor_hub_height, 0, rd.hub_height);
  r.hub_height = rd.hub_height;
  r.ring_yaw = rd.ring_yaw;
  if (rd.ring_yaw != RingYaw::relative && rd.ring_yaw != RingYaw::driver) {
    c.add(ParamKey::rotor_ring_yaw, 0, -1, ParamProblem::count, double(int(rd.ring_yaw)));
    r.ring_yaw = RingYaw::relative;
  }
  const bool driver_ok = c.finite(ParamKey::rotor_driver_azimuth, 0, rd.driver_azimuth);
  psi_d = driver_ok ? rd.driver_azimuth : T(0);
  r.driver_c = std::cos(psi_d - psi_g);
  r.driver_s = std::sin(psi_d - psi_g);
  const BladeDescription<T>& bd = rd.blade;
  rotor_ok = c.finite(ParamKey::blade_ring_ball, 0, bd.ring_ball) && rotor_ok;
  for (int k = 0; k < kMaxBlades; ++k) {
    const T off = Constants<T>::two_pi * T(k) / T(r.blades);
    r.offset_c[k] = std::cos(off - psi_g);
    r.offset_s[k] = std::sin(off - psi_g);
    r.driver_ball[k] = geom::rotate_y(bd.ring_ball, std::cos(off - psi_d), std::sin(off - psi_d));
  }
  r.ring_ball = bd.ring_ball;
  Vec3<T> u = Vec3<T>::UnitZ();
  rotor_ok = c.unit(ParamKey::blade_feathering_axis, 0, bd.feathering_axis, u) && rotor_ok;
  rotor_ok = c.finite(ParamKey::blade_horn, 0, bd.horn) && rotor_ok;
  rotor_ok = c.positive(ParamKey::blade_link, 0, bd.link) && rotor_ok;
  r.axis = u;
  if (rd.rotation != Rotation::ccw && rd.rotation != Rotation::cw)
    c.add(ParamKey::rotor_rotation, 0, -1, ParamProblem::count, double(int(rd.rotation)));
  r.rotation_sign = rd.rotation == Rotation::cw ? T(-1) : T(1);
  {
    // Blade 1's azimuth at theta_t = 0: that of s u's horizontal part in {0},
    // psi_1 = atan2(-s u_z, s u_x) (eq. 2.1; 0 for a vertical axis). The
    // first-harmonic basis is s (cos psi_1, sin psi_1) (eq. 4.6).
    const T s = r.rotation_sign;
    const T psi1 = std::atan2(-s * u[2], s * u[0]);
    r.harmonic_c = s * std::cos(psi1);
    r.harmonic_s = s * std::sin(psi1);
  }
  r.axis_cross << T(0), -u[2], u[1], u[2], T(0), -u[0], -u[1], u[0], T(0);
  r.axis_cross2 = r.axis_cross * r.axis_cross;
  split(u, bd.horn, r.horn_par, r.horn_u, r.horn_w);
  r.horn_radius2 = r.horn_u.squaredNorm();
  r.link = bd.link;
  r.link2 = bd.link * bd.link;
  if (rotor_ok && !(std::sqrt(r.horn_radius2) > unit_tolerance<T>() * bd.horn.norm() && r.horn_radius2 > T(0))) {
    c.add(ParamKey::blade_horn, 0, -1, ParamProblem::parallel,
          bd.horn.norm() > T(0) ? double(std::sqrt(r.horn_radius2) / bd.horn.norm()) : 0.0);
    rotor_ok = false;
  }
  return rotor_ok;
}

// The rotor's mass data: ring (its frame per ring yaw), grips, blades, links.
template <class T>
void build_rotor_mass(const RotorDescription<T>& rd, T psi_d, RotorModel<T>& r, Checker<T>& c) noexcept {
  const BladeDescription<T>& bd = rd.blade;
  c.non_negative(ParamKey::rotor_ring_mass, 0, rd.ring_mass);
  c.inertia(ParamKey::rotor_ring_inertia, 0, rd.ring_inertia);
  c.non_negative(ParamKey::blade_link_mass, 0, bd.link_mass);
  c.non_negative(ParamKey::blade_grip_mass, 0, bd.grip_mass);
  c.finite(ParamKey::blade_grip_com, 0, bd.grip_com);
  c.inertia(ParamKey::blade_grip_inertia, 0, bd.grip_inertia);
  c.non_negative(ParamKey::blade_blade_mass, 0, bd.blade_mass);
  c.finite(ParamKey::blade_blade_com, 0, bd.blade_com);
  c.inertia(ParamKey::blade_blade_inertia, 0, bd.blade_inertia);
  {
    // Relative ring: the ring frame seen from {G} is R_NR' Ry(theta_t + offset):
    // principal as given. Driver: Ry(Theta') Rz(a) Rx(b) Ry(-psi_d).
    const Mat3<T> D = geom::ry(std::cos(psi_d), std::sin(psi_d));
    const Mat3<T> I = principal(rd.ring_inertia);
    r.ring = {rd.ring_mass, Vec3<T>::Zero(), r.ring_yaw == RingYaw::driver ? Mat3<T>(D.transpose() * I * D) : I};
  }
  r.grip = {bd.grip_mass, bd.grip_com, principal(bd.grip_inertia)};
  r.blade = {bd.blade_mass, bd.blade_com, principal(bd.blade_inertia)};
  r.link_mass = bd.link_mass;
}

// Which closed forms apply: the paper's rotor topology (its planar closure)
// and the separable mixer (relative ring, blade 1's ring ball on the guide's
// radial).
template <class T>
void classify_rotor(const RotorDescription<T>& rd, const Model<T>& o, RotorModel<T>& r) noexcept {
  const Vec3<T>& u = r.axis;
  const BladeDescription<T>& bd = rd.blade;
  const T tol = topology_tolerance<T>();
  const Vec3<T>& E0 = bd.horn;
  const Vec3<T>& DR = bd.ring_ball;
  r.paper_topology = r.blades == 2 && (u - Vec3<T>::UnitZ()).norm() <= tol && E0[0] > T(0) &&
                     std::abs(E0[1]) <= tol * E0[0] && std::abs(E0[2]) <= tol * E0[0] && DR[0] > T(0) &&
                     std::abs(DR[1]) <= tol * DR[0] && std::abs(DR[2]) <= tol * DR[0];
  r.paper_horn = E0[0];
  r.paper_ring = DR[0];
  const Vec3<T> v = geom::rotate_y(DR, o.guide_c, -o.guide_s);  // Ry(-psi_g) D^R
  r.separable = r.ring_yaw == RingYaw::relative && std::abs(v[0]) > T(0) &&
                std::abs(v[1]) <= tol * std::abs(v[0]) && std::abs(v[2]) <= tol * std::abs(v[0]);
}

// Blade 1's working branch at the design pose (eq. 3.4-3.5) and the working
// root of the collective's quadratic (eq. 4.2).
template <class T>
void build_rotor_branches(const RotorDescription<T>& rd, const Model<T>& o, RotorModel<T>& r, Checker<T>& c) noexcept {
  const BladeDescription<T>& bd = rd.blade;
  const Vec3<T>& u = r.axis;
  // Blade 1 at the design pose and theta_t = 0: D = O' + Ry(-psi_g) D^R,
  // E = Q + Ry(-psi_g) Rot(u, theta) E^0 (eq. 3.4).
  const T cp = o.guide_c, sp = -o.guide_s;
  const Vec3<T> w0 = Vec3<T>(T(0), r.hub_height, T(0)) - geom::rotate_y(r.ring_ball, cp, sp) +
                     geom::rotate_y(r.horn_par, cp, sp);
  const Vec3<T> hu = geom::rotate_y(r.horn_u, cp, sp), hw = geom::rotate_y(r.horn_w, cp, sp);
  const T A = w0.dot(hu), B = w0.dot(hw);
  const T K = (r.link2 - w0.squaredNorm() - r.horn_radius2) / T(2);
  T theta0 = 0;
  if (!working_branch(A, B, K, r.branch, theta0)) {
    c.add(ParamKey::blade_link, 0, -1, ParamProblem::unreachable,
          double(detail::circle_mismatch(r.link, w0.squaredNorm(), r.horn_radius2, -A, -B)));
  } else {
    // The collective's quadratic in h at the design pitch theta0: the root
    // nearer the design height h = 0 is the working one (eq. 4.2).
    const Vec3<T> P = bd.horn.dot(u) * u + std::cos(theta0) * r.horn_u + std::sin(theta0) * r.horn_w - r.ring_ball;
    const T q = r.link2 - P[0] * P[0] - P[2] * P[2];
    const T rq = std::sqrt(q > T(0) ? q : T(0));
    const T h_plus = r.hub_height + P[1] + rq, h_minus = r.hub_height + P[1] - rq;
    r.level_root = std::abs(h_plus) < std::abs(h_minus) ? T(1) : T(-1);
  }
}

}  // namespace

template <class T>
Status<T> build_model(const BasicParams<T>& p, Model<T>& o, ParamIssues* issues) noexcept {
  Checker<T> c{issues};
  if (issues) *issues = ParamIssues{};
  o.valid = false;
  o.has_mass_data = p.has_mass_data;
  o.gravity = p.gravity;
  c.non_negative(ParamKey::gravity, 0, p.gravity);
  T psi_g = T(0), psi_d = T(0);
  bool geometry_ok = build_plate(p, o, c, psi_g);
  geometry_ok = build_servos(p, o, c, geometry_ok);
  const RotorDescription<T>& rd = p.rotor;
  const bool rotor_ok = build_rotor_geometry(rd, psi_g, o.rotor, c, psi_d);
  build_rotor_mass(rd, psi_d, o.rotor, c);
  classify_rotor(rd, o, o.rotor);
  if (rotor_ok && geometry_ok && rd.blades >= 1 && rd.blades <= kMaxBlades) build_rotor_branches(rd, o, o.rotor, c);
  if (c.first < 0) {
    o.valid = true;
    // The branches of the mixer's closed form (mixer.cpp).
    detail::choose_mixer_branches(o);
    return Status<T>::success();
  }
  return Status<T>::fail(Error::invalid_model, 1 + c.first);
}

template <class T>
Model<T>::Model(const Params& p) {
  Model<double> md{ModelNoInit{}};
  build_model(p, md);
  if constexpr (std::is_same_v<T, double>)
    *this = md;
  else
    *this = md.template cast<T>();
}

template struct Model<double>;
template struct Model<float>;
template Status<double> build_model(const BasicParams<double>&, Model<double>&, ParamIssues*) noexcept;
template Status<float> build_model(const BasicParams<float>&, Model<float>&, ParamIssues*) noexcept;

}  // namespace swashplate
