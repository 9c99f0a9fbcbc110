// The kinematics of tolerances and calibration, written over any scalar T
// (double, or ceres::Jet for exact first derivatives): the measured
// quantities' effect on a description, the plate pose at given servo angles,
// blade pitches and the exact mixer's servo angles. Private to the analysis
// layer (src/analysis/tolerance.cpp, calibration.cpp).
//
// This is a second, independent statement of docs/model.md's equations (the
// core's is in src/core): it works on the description itself ({0}, no guide
// frame, no precomputed model), so that derivatives of every result with
// respect to every measured quantity come out of one evaluation with dual
// numbers. Its values equal the core's to round-off (tests).
//
// Derivatives through the iterative solves come from the implicit function
// theorem, not from differentiating the iterations: the pose x solves
// r(x, q) = 0 (the rods' closures), so dx/dq = -(r_x)^+ r_q, taken at the
// converged pose (least squares with 4 servos: (r_x^T r_x)^-1 r_x^T r_q, exact
// where the rods close, as they do at the exact mixer's angles; otherwise the
// Gauss-Newton approximation, whose error is of the order of the binding).
#pragma once

#include <ceres/jet.h>

#include <cmath>
#include <optional>
#include <type_traits>
#include <utility>
#include <vector>

#include "swashplate/analysis/tolerance.hpp"
#include "swashplate/core/constants.hpp"
#include "swashplate/core/model.hpp"
#include "swashplate/core/params.hpp"

namespace swashplate::measured {

// Dual numbers: slots [0, kQuantitySlots) the measured quantities, then the
// servo angles, then the pose (h, alpha, beta).
inline constexpr int kSlots = 64;
inline constexpr int kQuantitySlots = 56;
inline constexpr int kPhiSlot = 56;   // 4 slots
inline constexpr int kPoseSlot = 61;  // 3 slots
using Dual = ceres::Jet<double, kSlots>;
// The Newton solves' own small duals: the pose's three slots alone.
using Dual3 = ceres::Jet<double, 3>;

inline double value(double x) { return x; }
inline double value(const Dual& x) { return x.a; }
inline double value(const Dual3& x) { return x.a; }

template <class T>
T constant(double v) {
  return T(v);
}

// The kinematic part of a description, in {0} (docs/model.md, sections 2-3).
template <class T>
struct Geometry {
  struct Servo {
    Vec3<T> pivot, axis, arm, ball;
    T rod;
    double branch = 1;  // the working solution's sign in eq. 2.5 (fixed by the nominal description)
  };
  int servo_count = 3;
  Servo servo[kMaxServos];
  T H, psi_g;
  int blades = 2;
  T H_R;
  RingYaw ring_yaw = RingYaw::relative;
  T psi_d;
  Vec3<T> u, horn, ring_ball;
  T link;
  double blade_branch = 1;  // the working solution's sign in eq. 3.4
};

template <class T>
Vec3<T> lift(const Vec3<double>& v) {
  return Vec3<T>(T(v[0]), T(v[1]), T(v[2]));
}

template <class T>
Geometry<T> geometry_of(const Params& p) {
  Geometry<T> g;
  g.servo_count = p.servo_count;
  for (int i = 0; i < p.servo_count; ++i) {
    const ServoDescription<double>& s = p.servo[i];
    g.servo[i] = {lift<T>(s.pivot), lift<T>(s.axis), lift<T>(s.arm), lift<T>(s.ball), T(s.rod), 1.0};
  }
  g.H = T(p.plate.height);
  g.psi_g = T(p.plate.guide_azimuth);
  g.blades = p.rotor.blades;
  g.H_R = T(p.rotor.hub_height);
  g.ring_yaw = p.rotor.ring_yaw;
  g.psi_d = T(p.rotor.driver_azimuth);
  g.u = lift<T>(p.rotor.blade.feathering_axis);
  g.horn = lift<T>(p.rotor.blade.horn);
  g.ring_ball = lift<T>(p.rotor.blade.ring_ball);
  g.link = T(p.rotor.blade.link);
  return g;
}

template <class T>
Vec3<double> value(const Vec3<T>& v) {
  return Vec3<double>(value(v[0]), value(v[1]), value(v[2]));
}

// The values of a dual geometry.
template <class T>
Geometry<double> values(const Geometry<T>& g) {
  Geometry<double> o;
  o.servo_count = g.servo_count;
  for (int i = 0; i < g.servo_count; ++i) {
    const auto& s = g.servo[i];
    o.servo[i] = {value(s.pivot), value(s.axis), value(s.arm), value(s.ball), value(s.rod), s.branch};
  }
  o.H = value(g.H);
  o.psi_g = value(g.psi_g);
  o.blades = g.blades;
  o.H_R = value(g.H_R);
  o.ring_yaw = g.ring_yaw;
  o.psi_d = value(g.psi_d);
  o.u = value(g.u);
  o.horn = value(g.horn);
  o.ring_ball = value(g.ring_ball);
  o.link = value(g.link);
  o.blade_branch = g.blade_branch;
  return o;
}

// A double geometry as dual numbers with zero derivatives.
template <class J = Dual>
Geometry<J> as_dual(const Geometry<double>& g) {
  Geometry<J> o;
  o.servo_count = g.servo_count;
  for (int i = 0; i < g.servo_count; ++i) {
    const auto& s = g.servo[i];
    o.servo[i] = {lift<J>(s.pivot), lift<J>(s.axis), lift<J>(s.arm), lift<J>(s.ball), J(s.rod), s.branch};
  }
  o.H = J(g.H);
  o.psi_g = J(g.psi_g);
  o.blades = g.blades;
  o.H_R = J(g.H_R);
  o.ring_yaw = g.ring_yaw;
  o.psi_d = J(g.psi_d);
  o.u = lift<J>(g.u);
  o.horn = lift<J>(g.horn);
  o.ring_ball = lift<J>(g.ring_ball);
  o.link = J(g.link);
  o.blade_branch = g.blade_branch;
  return o;
}

// ------------------------------------------------------------ rotations

// Ry(a) v = (c x + s z, y, -s x + c z) (eq. 2.1).
template <class T, class A>
Vec3<T> rot_y(const A& a, const Vec3<T>& v) {
  using std::cos;
  using std::sin;
  const A c = cos(a), s = sin(a);
  return Vec3<T>(c * v[0] + s * v[2], v[1], -s * v[0] + c * v[2]);
}

// Rodrigues: Rot(u, a) v = v cos a + (u x v) sin a + u (u . v)(1 - cos a).
template <class T, class A>
Vec3<T> rot(const Vec3<T>& u, const A& a, const Vec3<T>& v) {
  using std::cos;
  using std::sin;
  const A c = cos(a), s = sin(a);
  return v * c + u.cross(v) * s + u * (u.dot(v) * (1.0 - c));
}

// The plate's orientation R_NR = Ry(psi_g) Rz(alpha) Rx(beta) Ry(-psi_g) applied to v (eq. 2.2).
template <class T>
Vec3<T> plate_rotate(const T& psi_g, const T& alpha, const T& beta, const Vec3<T>& v) {
  using std::cos;
  using std::sin;
  Vec3<T> w = rot_y<T>(T(-psi_g), v);
  const T cb = cos(beta), sb = sin(beta);
  w = Vec3<T>(w[0], cb * w[1] - sb * w[2], sb * w[1] + cb * w[2]);
  const T ca = cos(alpha), sa = sin(alpha);
  w = Vec3<T>(ca * w[0] - sa * w[1], sa * w[0] + ca * w[1], w[2]);
  return rot_y<T>(psi_g, w);
}

// Wrap to (-pi, pi].
template <class T>
T wrap(T a) {
  while (value(a) > kPi) a -= Constants<double>::two_pi;
  while (value(a) <= -kPi) a += Constants<double>::two_pi;
  return a;
}

// ------------------------------------------------------------ the quantities: the measured form

// The kinematic part of a description in the measured form (docs/params.md,
// "The measured form"; io/measured.hpp), in T: the numbers a builder types,
// each one quantity. The choices (which side the arm points to, the horn's
// side, the rotation) are those of the nominal description and stay fixed.
template <class T>
struct MeasuredForm {
  struct Servo {
    T axis_azimuth, axis_distance, axis_height, axis_orientation, arm_length, arm_angle;
    T ball_radius, ball_azimuth, ball_height, rod;
    double side = 1;  // p = side (e_y x l): the arm's horizontal direction from the axis line l
  };
  Servo servo[kMaxServos];
  T guide_azimuth, hub_height, driver_azimuth;
  T blade_azimuth, horn_length, horn_offset, horn_height, ring_ball_radius, ring_ball_azimuth, ring_ball_height, link;
  double horn_side = 1;  // +1 leading, -1 trailing
  double rotation = 1;   // s: +1 ccw, -1 cw
};

// The number quantity q stands for.
template <class T>
T& field(MeasuredForm<T>& m, const MeasuredQuantity& q) {
  auto& s = m.servo[q.servo < 0 ? 0 : q.servo];
  switch (q.effect) {
    case QuantityEffect::axis_azimuth: return s.axis_azimuth;
    case QuantityEffect::axis_distance: return s.axis_distance;
    case QuantityEffect::axis_height: return s.axis_height;
    case QuantityEffect::axis_orientation: return s.axis_orientation;
    case QuantityEffect::arm_length: return s.arm_length;
    case QuantityEffect::arm_angle: return s.arm_angle;
    case QuantityEffect::ball_radius: return s.ball_radius;
    case QuantityEffect::ball_azimuth: return s.ball_azimuth;
    case QuantityEffect::ball_height: return s.ball_height;
    case QuantityEffect::rod: return s.rod;
    case QuantityEffect::guide_azimuth: return m.guide_azimuth;
    case QuantityEffect::hub_height: return m.hub_height;
    case QuantityEffect::driver_azimuth: return m.driver_azimuth;
    case QuantityEffect::blade_azimuth: return m.blade_azimuth;
    case QuantityEffect::horn_length: return m.horn_length;
    case QuantityEffect::horn_offset: return m.horn_offset;
    case QuantityEffect::horn_height: return m.horn_height;
    case QuantityEffect::ring_ball_radius: return m.ring_ball_radius;
    case QuantityEffect::ring_ball_azimuth: return m.ring_ball_azimuth;
    case QuantityEffect::ring_ball_height: return m.ring_ball_height;
    case QuantityEffect::link: return m.link;
  }
  return m.link;
}

template <class J>
MeasuredForm<J> lift_form(const MeasuredForm<double>& m) {
  MeasuredForm<J> o;
  for (int i = 0; i < kMaxServos; ++i) {
    const auto& s = m.servo[i];
    o.servo[i] = {J(s.axis_azimuth), J(s.axis_distance), J(s.axis_height), J(s.axis_orientation),
                  J(s.arm_length),   J(s.arm_angle),     J(s.ball_radius), J(s.ball_azimuth),
                  J(s.ball_height),  J(s.rod),           s.side};
  }
  o.guide_azimuth = J(m.guide_azimuth), o.hub_height = J(m.hub_height), o.driver_azimuth = J(m.driver_azimuth);
  o.blade_azimuth = J(m.blade_azimuth), o.horn_length = J(m.horn_length), o.horn_offset = J(m.horn_offset);
  o.horn_height = J(m.horn_height), o.ring_ball_radius = J(m.ring_ball_radius);
  o.ring_ball_azimuth = J(m.ring_ball_azimuth), o.ring_ball_height = J(m.ring_ball_height), o.link = J(m.link);
  o.horn_side = m.horn_side, o.rotation = m.rotation;
  return o;
}

// The measured form of p: false where its vectors have none (a servo axis
// or the feathering axis not horizontal, an arm not normal to its axis).
//   K = pivot: axis_distance = |K_xz|, axis_azimuth = atan2(-K_z, K_x), axis_height = K_y;
//   p = e_y x a (the arm's horizontal direction), l = +-a the axis line;
//   axis_orientation g = atan2(a . t(psi_b), a . radial(psi_b)) folded to (-90, 90] deg, side = sign((e_y x l) . p);
//   arm_length = |c|, arm_angle = atan2(c_y, c . p);
//   ball: radius, azimuth psi_b, height;
//   blade: b = s u, azimuth = atan2(-b_z, b_x), e = s (e_y x b),
//   horn = horn_offset b + horn_side horn_length e + horn_height e_y; the ring's ball polar.
inline bool measured_form_of(const Params& p, MeasuredForm<double>& m) {
  using V = Vec3<double>;
  const double tol = 1e-9;
  // Azimuths in (-180, 180] deg, as the measured file writes them.
  auto az = [](const V& v) {
    if (!(std::hypot(v[0], v[2]) > 0)) return 0.0;
    const double a = std::atan2(-v[2], v[0]);
    return a <= -kPi + 1e-12 ? a + 2 * kPi : a;
  };
  for (int i = 0; i < p.servo_count; ++i) {
    const ServoDescription<double>& d = p.servo[i];
    auto& s = m.servo[i];
    const V a = d.axis;
    if (!(std::abs(a[1]) <= tol) || !(std::abs(a.dot(d.arm)) <= tol * std::max(d.arm.norm(), 1e-3))) return false;
    const V pdir(a[2], 0, -a[0]);  // e_y x a
    s.axis_distance = std::hypot(d.pivot[0], d.pivot[2]);
    s.axis_azimuth = az(d.pivot);
    s.axis_height = d.pivot[1];
    s.ball_radius = std::hypot(d.ball[0], d.ball[2]);
    s.ball_azimuth = az(d.ball);
    s.ball_height = d.ball[1];
    const double sb = std::sin(s.ball_azimuth), cb = std::cos(s.ball_azimuth);
    const V rb(cb, 0, -sb), tb(-sb, 0, -cb);
    double g = std::atan2(a.dot(tb), a.dot(rb));
    if (g > kPi / 2 + 1e-12) g -= kPi;
    if (g <= -kPi / 2 + 1e-12) g += kPi;
    s.axis_orientation = g;
    const V l = std::cos(g) * rb + std::sin(g) * tb;
    const V q(l[2], 0, -l[0]);
    s.side = q.dot(pdir) >= 0 ? 1.0 : -1.0;
    s.arm_length = d.arm.norm();
    s.arm_angle = std::atan2(d.arm[1], d.arm.dot(pdir));
    s.rod = d.rod;
  }
  const BladeDescription<double>& b = p.rotor.blade;
  if (!(std::abs(b.feathering_axis[1]) <= tol)) return false;
  m.rotation = p.rotor.rotation == Rotation::cw ? -1.0 : 1.0;
  const V bdir = m.rotation * b.feathering_axis;
  const V e = m.rotation * V(bdir[2], 0, -bdir[0]);
  m.blade_azimuth = az(bdir);
  m.horn_offset = b.horn.dot(bdir);
  const double across = b.horn.dot(e);
  m.horn_side = across >= 0 ? 1.0 : -1.0;
  m.horn_length = std::abs(across);
  m.horn_height = b.horn[1];
  m.ring_ball_radius = std::hypot(b.ring_ball[0], b.ring_ball[2]);
  m.ring_ball_azimuth = az(b.ring_ball);
  m.ring_ball_height = b.ring_ball[1];
  m.link = b.link;
  m.guide_azimuth = p.plate.guide_azimuth;
  m.hub_height = p.rotor.hub_height;
  m.driver_azimuth = p.rotor.driver_azimuth;
  return true;
}

// The vector form of m into g (its servos, blade 1, hub height, guide and
// driver azimuths), by the expansion of io/measured.hpp:
//   K = (axis_distance cos axis_azimuth, axis_height, -axis_distance sin axis_azimuth) = pivot;
//   l = cos g radial(psi_b) + sin g t(psi_b), p = side (e_y x l), axis = p x e_y;
//   arm = arm_length (cos arm_angle p + sin arm_angle e_y);
//   ball = (ball_radius cos psi_b, ball_height, -ball_radius sin psi_b);
//   b = radial(blade_azimuth), u = s b, e = s (e_y x b),
//   horn = horn_offset b + horn_side horn_length e + horn_height e_y,
//   ring_ball = (R cos psi_R, ring_ball_height, -R sin psi_R).
template <class T>
void expand_form(const MeasuredForm<T>& m, Geometry<T>& g) {
  using std::cos;
  using std::sin;
  for (int i = 0; i < g.servo_count; ++i) {
    const auto& s = m.servo[i];
    auto& o = g.servo[i];
    const T sb = sin(s.ball_azimuth), cb = cos(s.ball_azimuth);
    const Vec3<T> rb(cb, T(0), -sb), tb(-sb, T(0), -cb);
    const Vec3<T> l = rb * cos(s.axis_orientation) + tb * sin(s.axis_orientation);
    const Vec3<T> pd = Vec3<T>(l[2], T(0), -l[0]) * s.side;
    o.pivot = Vec3<T>(s.axis_distance * cos(s.axis_azimuth), s.axis_height, -s.axis_distance * sin(s.axis_azimuth));
    o.axis = Vec3<T>(-pd[2], T(0), pd[0]);
    const T ca = cos(s.arm_angle), sa = sin(s.arm_angle);
    o.arm = Vec3<T>(s.arm_length * ca * pd[0], s.arm_length * sa, s.arm_length * ca * pd[2]);
    o.ball = Vec3<T>(s.ball_radius * cb, s.ball_height, -s.ball_radius * sb);
    o.rod = s.rod;
  }
  const T sp = sin(m.blade_azimuth), cp = cos(m.blade_azimuth);
  const Vec3<T> b(cp, T(0), -sp);
  const Vec3<T> e = Vec3<T>(b[2], T(0), -b[0]) * m.rotation;
  g.u = b * m.rotation;
  g.horn = b * m.horn_offset + e * (m.horn_length * m.horn_side) + Vec3<T>(T(0), m.horn_height, T(0));
  g.ring_ball = Vec3<T>(m.ring_ball_radius * cos(m.ring_ball_azimuth), m.ring_ball_height,
                        -m.ring_ball_radius * sin(m.ring_ball_azimuth));
  g.link = m.link;
  g.H_R = m.hub_height;
  g.psi_g = m.guide_azimuth;
  g.psi_d = m.driver_azimuth;
}

// ------------------------------------------------------------ the non-rotating side

// Arm ball C_i(phi) = A_i + Rot(a_i, phi) c_i (eq. 2.3).
template <class T, class P>
Vec3<T> arm_ball(const typename Geometry<T>::Servo& s, const P& phi) {
  return s.pivot + rot<T>(s.axis, phi, s.arm);
}

template <class T>
Vec3<T> plate_ball(const Geometry<T>& g, const typename Geometry<T>::Servo& s, const Vec3<T>& x) {
  Vec3<T> b = plate_rotate<T>(g.psi_g, x[1], x[2], s.ball);
  b[1] += g.H + x[0];
  return b;
}

// The closure residuals |e_i| - l_i, e_i = B_i - C_i (docs/model.md, eq. 2.5;
// with 4 servos the pose minimises their sum of squares, eq. 2.9).
template <class T, class P>
Eigen::Matrix<T, 4, 1> closure(const Geometry<T>& g, const P* phi, const Vec3<T>& x) {
  using std::sqrt;
  Eigen::Matrix<T, 4, 1> r;
  for (int i = 0; i < 4; ++i) r[i] = T(0.0);
  for (int i = 0; i < g.servo_count; ++i) {
    const auto& s = g.servo[i];
    const Vec3<T> e = plate_ball(g, s, x) - arm_ball<T>(s, phi[i]);
    r[i] = sqrt(e.squaredNorm()) - s.rod;
  }
  return r;
}

// x with the pose slots seeded: x_j + eps_j (slots kPoseSlot.. of Dual, 0..2 of Dual3).
inline Vec3<Dual> pose_seeded(const Vec3<double>& x) {
  Vec3<Dual> v;
  for (int j = 0; j < 3; ++j) v[j] = Dual(x[j], kPoseSlot + j);
  return v;
}
inline Vec3<Dual3> pose_seeded3(const Vec3<double>& x) {
  Vec3<Dual3> v;
  for (int j = 0; j < 3; ++j) v[j] = Dual3(x[j], j);
  return v;
}

// The plate pose at servo angles phi: Newton (3 servos) or Gauss-Newton (4)
// on the closures from `seed`, the Jacobian from the pose slots. False if it
// does not converge (residual above 1e-13 m after 40 steps) or is singular.
inline bool solve_pose_values(const Geometry<double>& g, const double* phi, const Vec3<double>& seed,
                              Vec3<double>& x) {
  const Geometry<Dual3> gd = as_dual<Dual3>(g);
  Dual3 phid[kMaxServos];
  for (int i = 0; i < g.servo_count; ++i) phid[i] = Dual3(phi[i]);
  x = seed;
  const int n = g.servo_count;
  for (int it = 0; it < 40; ++it) {
    const Eigen::Matrix<Dual3, 4, 1> r = closure<Dual3>(gd, phid, pose_seeded3(x));
    Eigen::Matrix<double, 4, 3> J = Eigen::Matrix<double, 4, 3>::Zero();
    Eigen::Matrix<double, 4, 1> rv = Eigen::Matrix<double, 4, 1>::Zero();
    for (int i = 0; i < n; ++i) {
      rv[i] = r[i].a;
      for (int j = 0; j < 3; ++j) J(i, j) = r[i].v[j];
    }
    const Eigen::Matrix3d JtJ = J.topRows(n).transpose() * J.topRows(n);
    const Eigen::Vector3d step = JtJ.ldlt().solve(J.topRows(n).transpose() * rv.head(n));
    if (!step.allFinite()) return false;
    x -= step;
    if (step.norm() < 1e-15 && it > 0) break;
  }
  const Eigen::Matrix<double, 4, 1> r = closure<double>(g, phi, x);
  // 4 servos: the least-squares pose need not close; its gradient must vanish.
  if (n == 3) return r.head(3).norm() < 1e-12 && x.allFinite();
  return x.allFinite();
}

// The pose with its derivatives: solve in the values, then
// dx/dq = -(r_x^T r_x)^-1 r_x^T r_q at the solution (r_q: every slot but the pose's).
template <class T, class P>
bool solve_pose(const Geometry<T>& g, const P* phi, const Vec3<double>& seed, Vec3<T>& x) {
  double phiv[kMaxServos];
  for (int i = 0; i < g.servo_count; ++i) phiv[i] = value(phi[i]);
  Vec3<double> xv;
  if (!solve_pose_values(values(g), phiv, seed, xv)) return false;
  if constexpr (std::is_same_v<T, double>) {
    x = xv;
    return true;
  } else {
    const int n = g.servo_count;
    // r at the solution with both the description's slots and the pose's.
    const Eigen::Matrix<Dual, 4, 1> r = closure<Dual>(g, phi, pose_seeded(xv));
    Eigen::Matrix<double, 4, 3> J = Eigen::Matrix<double, 4, 3>::Zero();
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < 3; ++j) J(i, j) = r[i].v[kPoseSlot + j];
    const Eigen::MatrixXd Jn = J.topRows(n);
    const Eigen::MatrixXd G = (Jn.transpose() * Jn).inverse() * Jn.transpose();  // 3 x n
    for (int j = 0; j < 3; ++j) {
      Dual xj(xv[j]);
      for (int i = 0; i < n; ++i) {
        Eigen::Matrix<double, kSlots, 1> ri = r[i].v;
        ri.template segment<3>(kPoseSlot).setZero();
        xj.v -= G(j, i) * ri;
      }
      x[j] = xj;
    }
    return true;
  }
}

// ------------------------------------------------------------ the rotating side

// Blade k's (0-based) pitch at rotor azimuth theta_t for the pose x (docs/model.md,
// eq. 3.1-3.5): the ring ball D_k = O' + R_R Ry(2 pi k / n_b) D^R with the ring's
// yaw set as the description says, the horn E_k = Q + Ry(psi_k) Rot(u, theta) E^0,
// psi_k = theta_t + 2 pi k / n_b, and the closure |E_k - D_k| = l_R as
// A cos(theta) + B sin(theta) = K, theta = atan2(B, A) + sigma acos(K / sqrt(A^2 + B^2)).
// False when the link cannot reach (|K| > sqrt(A^2 + B^2)).
template <class T>
bool blade_pitch(const Geometry<T>& g, const Vec3<T>& x, double theta_t, int k, T& theta) {
  using std::acos;
  using std::asin;
  using std::atan2;
  using std::cos;
  using std::sin;
  using std::sqrt;
  const double off = Constants<double>::two_pi * double(k) / double(g.blades);
  Vec3<T> O = Vec3<T>::Zero();
  O[1] = g.H + x[0];
  const Vec3<T> ring_ball = rot_y<T>(off, g.ring_ball);
  Vec3<T> d;  // D_k - O'
  if (g.ring_yaw == RingYaw::relative) {
    d = plate_rotate<T>(g.psi_g, x[1], x[2], rot_y<T>(theta_t, ring_ball));
  } else {
    const Vec3<T> n = plate_rotate<T>(g.psi_g, x[1], x[2], Vec3<T>(T(0.0), T(1.0), T(0.0)));
    const T yaw = g.psi_d + theta_t;
    const Vec3<T> m = rot_y<T>(T(-yaw), n);
    const T b = asin(m[2]), a = atan2(T(-m[0]), m[1]);
    Vec3<T> v = rot_y<T>(T(-g.psi_d), ring_ball);
    v = Vec3<T>(v[0], cos(b) * v[1] - sin(b) * v[2], sin(b) * v[1] + cos(b) * v[2]);
    v = Vec3<T>(cos(a) * v[0] - sin(a) * v[1], sin(a) * v[0] + cos(a) * v[1], v[2]);
    d = rot_y<T>(yaw, v);
  }
  const Vec3<T> D = O + d;
  Vec3<T> Q = Vec3<T>::Zero();
  Q[1] = g.H + g.H_R;
  const Vec3<T> par = g.u * g.u.dot(g.horn);
  const Vec3<T> perp = g.horn - par;
  const Vec3<T> side = g.u.cross(perp);
  const double psi = theta_t + off;
  const Vec3<T> w = Q - D + rot_y<T>(psi, par);
  const T A = w.dot(rot_y<T>(psi, perp)), B = w.dot(rot_y<T>(psi, side));
  const T K = (g.link * g.link - w.squaredNorm() - perp.squaredNorm()) / 2.0;
  const T R = sqrt(A * A + B * B);
  if (!(value(R) > 0) || std::fabs(value(K) / value(R)) > 1) return false;
  theta = wrap<T>(T(atan2(B, A) + g.blade_branch * acos(K / R)));
  return true;
}

// Servo i's angle that puts its arm ball at rod length from the plate ball B
// (eq. 2.5): a cos(phi) + b sin(phi) = k with d = B - K_i, a = d.u_i, b = d.w_i,
// k = (|d|^2 + |u_i|^2 - l_i^2) / 2, phi = atan2(b, a) + sigma acos(k / sqrt(a^2 + b^2)).
template <class T>
bool servo_angle(const typename Geometry<T>::Servo& s, const Vec3<T>& B, T& phi) {
  using std::acos;
  using std::atan2;
  using std::sqrt;
  const T along = s.axis.dot(s.arm);
  const Vec3<T> centre = s.pivot + s.axis * along;
  const Vec3<T> u = s.arm - s.axis * along;
  const Vec3<T> w = s.axis.cross(u);
  const Vec3<T> d = B - centre;
  const T a = d.dot(u), b = d.dot(w);
  const T k = (d.squaredNorm() + u.squaredNorm() - s.rod * s.rod) / 2.0;
  const T R = sqrt(a * a + b * b);
  if (!(value(R) > 0) || std::fabs(value(k) / value(R)) > 1) return false;
  phi = wrap<T>(T(atan2(b, a) + s.branch * acos(k / R)));
  return true;
}

// The working branches of a description (eq. 2.7, 3.5): at the design pose
// each servo's solution and blade 1's at theta_t = 0 with the smaller |angle|.
inline bool set_branches(Geometry<double>& g) {
  const Vec3<double> x0 = Vec3<double>::Zero();
  for (int i = 0; i < g.servo_count; ++i) {
    double best = 10, sign = 1;
    for (double sg : {1.0, -1.0}) {
      g.servo[i].branch = sg;
      double phi;
      if (servo_angle<double>(g.servo[i], plate_ball(g, g.servo[i], x0), phi) && std::fabs(phi) < best)
        best = std::fabs(phi), sign = sg;
    }
    if (best > 9) return false;
    g.servo[i].branch = sign;
  }
  double best = 10, sign = 1;
  for (double sg : {1.0, -1.0}) {
    g.blade_branch = sg;
    double th;
    if (blade_pitch<double>(g, x0, 0.0, 0, th) && std::fabs(th) < best) best = std::fabs(th), sign = sg;
  }
  g.blade_branch = sign;
  return best < 9;
}

template <class T>
void copy_branches(Geometry<T>& g, const Geometry<double>& from) {
  for (int i = 0; i < g.servo_count; ++i) g.servo[i].branch = from.servo[i].branch;
  g.blade_branch = from.blade_branch;
}

// ------------------------------------------------------------ the exact mixer

// The three-point command's residuals at pose x (docs/model.md, section 4):
// blade 1's pitch with the plate level at height h minus theta_0, and its
// pitch at theta_t = 0 and 90 deg minus theta_az0 and theta_az90.
template <class T>
bool command_residual(const Geometry<T>& g, const PitchCommand<double>& cmd, const Vec3<T>& x, Vec3<T>& F) {
  Vec3<T> level = x;
  level[1] = T(0.0);
  level[2] = T(0.0);
  T t0, t1, t2;
  if (!blade_pitch(g, level, 0.0, 0, t0) || !blade_pitch(g, x, 0.0, 0, t1) ||
      !blade_pitch(g, x, Constants<double>::half_pi, 0, t2))
    return false;
  F = Vec3<T>(T(t0 - cmd.collective), T(t1 - cmd.az0), T(t2 - cmd.az90));
  return true;
}

// The exact mixer: the pose of the command (Newton from `seed`), then each
// servo's angle; derivatives by the implicit function theorem,
// dx/dq = -F_x^-1 F_q. False if the Newton solve fails or a rod cannot reach.
template <class T>
bool mix_angles(const Geometry<T>& g, const PitchCommand<double>& cmd, const Vec3<double>& seed, T* phi,
                Vec3<T>* pose = nullptr) {
  const Geometry<double> gv = values(g);
  const Geometry<Dual3> gd = as_dual<Dual3>(gv);
  Vec3<double> x = seed;
  Eigen::Matrix3d Fx;
  bool converged = false;
  for (int it = 0; it < 40; ++it) {
    Vec3<Dual3> F;
    if (!command_residual<Dual3>(gd, cmd, pose_seeded3(x), F)) return false;
    Eigen::Vector3d Fv;
    for (int i = 0; i < 3; ++i) {
      Fv[i] = F[i].a;
      for (int j = 0; j < 3; ++j) Fx(i, j) = F[i].v[j];
    }
    const Eigen::Vector3d step = Fx.partialPivLu().solve(Fv);
    if (!step.allFinite()) return false;
    x -= step;
    if (step.norm() < 1e-15) {
      converged = Fv.norm() < 1e-12;
      break;
    }
    if (Fv.norm() < 1e-15) {
      converged = true;
      break;
    }
  }
  if (!converged) {
    Vec3<double> F;
    if (!command_residual<double>(gv, cmd, x, F) || F.norm() > 1e-12) return false;
  }
  Vec3<T> xt;
  if constexpr (std::is_same_v<T, double>) {
    xt = x;
  } else {
    Vec3<Dual> F;
    if (!command_residual<Dual>(g, cmd, pose_seeded(x), F)) return false;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) Fx(i, j) = F[i].v[kPoseSlot + j];
    const Eigen::Matrix3d Fi = Fx.inverse();
    for (int j = 0; j < 3; ++j) {
      Dual xj(x[j]);
      for (int i = 0; i < 3; ++i) {
        Eigen::Matrix<double, kSlots, 1> fi = F[i].v;
        fi.template segment<3>(kPoseSlot).setZero();
        xj.v -= Fi(j, i) * fi;
      }
      xt[j] = xj;
    }
  }
  for (int i = 0; i < g.servo_count; ++i)
    if (!servo_angle<T>(g.servo[i], plate_ball(g, g.servo[i], xt), phi[i])) return false;
  if (pose) *pose = xt;
  return true;
}

// ------------------------------------------------------------ a prepared description

// The nominal geometry with its working branches, and the quantities: the
// geometry at any delta, in double or with each delta_i's derivative in slot i.
struct Prepared {
  Geometry<double> nominal;
  MeasuredForm<double> form;
  std::vector<MeasuredQuantity> q;
  bool ok = false;

  Prepared(const Params& p, std::vector<MeasuredQuantity> quantities)
      : nominal(geometry_of<double>(p)), q(std::move(quantities)) {
    ok = measured_form_of(p, form) && set_branches(nominal) && int(q.size()) <= kQuantitySlots;
  }

  // The geometry at delta (none: the nominal), re-expanded from the measured
  // form with each quantity's number changed by delta_i.
  template <class T>
  Geometry<T> at(const double* delta, bool seeded) const {
    Geometry<T> g;
    if constexpr (std::is_same_v<T, double>) g = nominal;
    else g = as_dual<Dual>(nominal);
    copy_branches(g, nominal);
    if (!delta && !seeded) return g;
    MeasuredForm<T> m;
    if constexpr (std::is_same_v<T, double>) m = form;
    else m = lift_form<Dual>(form);
    for (std::size_t i = 0; i < q.size(); ++i) {
      const double d = delta ? delta[i] : 0.0;
      if constexpr (std::is_same_v<T, double>) {
        field(m, q[i]) += d;
      } else {
        field(m, q[i]) += seeded ? Dual(d, int(i)) : Dual(d);
      }
    }
    expand_form(m, g);
    return g;
  }
};

// ------------------------------------------------------------ the analyses' set-up
// What every analysis of a measured description starts from: its model,
// its quantities, their prepared geometry and their tolerances (the kinds'
// defaults, then the overrides; tolerances_for's std::invalid_argument on a
// bad override).
struct MeasuredSetup {
  Model<double> m;
  std::vector<MeasuredQuantity> q;
  Prepared prep;
  std::vector<double> tol;
};
// Fails with invalid_model (out left empty) when the description does not
// build a valid model or its working branches are not found (or it has more
// quantities than the derivative slots).
Status<double> measured_setup(const Params& p, const ToleranceDefaults& defaults,
                              const std::vector<ToleranceOverride>& overrides, std::optional<MeasuredSetup>& out);

}  // namespace swashplate::measured
