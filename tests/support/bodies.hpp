// An independent description of the mechanism's bodies for the dynamics tests:
// every body's centre of mass, orientation and inertia as functions of four
// coordinates, written again from docs/model.md (rotation matrices and points of
// support/mechanism.hpp, in {0}), NOT through the library's geometry, frames
// or Jacobians. Only the position-level constraint solution comes from the
// library (the plate pose by track_pose or the servo angles by servo_angles,
// the blade pitches by blade_pitch), whose residuals the kinematics tests
// check against support/mechanism.hpp.
//
// Coordinates q (4 numbers):
//   Coords::servos  q = (phi_1, phi_2, phi_3, theta_t)  (3 servos: the paper's q)
//   Coords::pose    q = (h, alpha, beta, theta_t)        (any servo count; with
//                   4 servos the only independent set)
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "support/mechanism.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/dynamics.hpp"
#include "swashplate/core/plate_kinematics.hpp"
#include "swashplate/core/rotor_kinematics.hpp"

namespace swashplate::test {

using V4 = Eigen::Vector4d;
using M4 = Eigen::Matrix4d;

// A rigid body (mass, inertia tensor about its CoM in its own frame) or a
// uniform slender rod (mass, two ends).
struct BodyPose {
  int part;  // swashplate::Part
  double mass;
  M3 inertia;  // rigid bodies: about the CoM, body frame
  bool rod;    // true: a uniform slender bar between p and s
  V3 p, s;     // CoM (rigid) or the two ends (rod)
  M3 R;        // orientation (rigid): body frame -> {0}
};

struct Configuration {
  PlatePose<double> pose;
  ServoAngles<double> phi;
  BladePitch<double> pitch;
  std::vector<BodyPose> bodies;
};

enum class Coords { servos, pose };

// Positions of all bodies at q. `seed` starts the plate's Newton (Coords::servos).
inline bool configure(const Mechanism& M, const Model<double>& m, Closure closure, Coords coords, const V4& q,
                      const PlatePose<double>& seed, Configuration& c) {
  const Params& P = M.P;
  const int n = P.servo_count, nb = P.rotor.blades;
  if (coords == Coords::servos) {
    c.phi = ServoAngles<double>{};
    c.phi.phi.head<3>() = q.head<3>();
    if (!track_pose(m, c.phi, seed, c.pose, 50)) return false;
  } else {
    c.pose = {q[0], q[1], q[2]};
    if (!servo_angles(m, c.pose, c.phi)) return false;
  }
  if (!blade_pitch(m, c.pose, q[3], closure, c.pitch)) return false;
  const double h = c.pose.h, al = c.pose.alpha, be = c.pose.beta, tt = q[3];
  c.bodies.clear();
  for (int i = 0; i < n; ++i) {
    const ServoDescription<double>& s = P.servo[i];
    const V3 a = M.axis(i);
    const M3 R = M.R_arm(i, c.phi[i]);
    // Only the moment about the (fixed) axis is given: the tensor I a a^T.
    c.bodies.push_back({int(Part::arms), s.mass, s.inertia * a * a.transpose(), false, M.A(i) + R * s.com,
                        V3::Zero(), R});
    c.bodies.push_back({int(Part::lower_rods), s.rod_mass, M3::Zero(), true, M.B(i, h, al, be), M.C(i, c.phi[i]),
                        M3::Identity()});
  }
  const RotorDescription<double>& r = P.rotor;
  const BladeDescription<double>& b = r.blade;
  c.bodies.push_back({int(Part::plate), P.plate.mass, M3(P.plate.inertia.asDiagonal()), false, M.O(h), V3::Zero(),
                      M.R_NR(al, be)});
  // Under the paper closure the ring keeps eq. 23's frame and the links end
  // on the planar point (that of the driver-0 ring).
  const RingModel ring_frame = closure == Closure::paper ? RingModel::relative : M.exact_ring();
  const RingModel ring_ball = closure == Closure::paper ? RingModel::paper : M.exact_ring();
  c.bodies.push_back({int(Part::ring), r.ring_mass, M3(r.ring_inertia.asDiagonal()), false, M.O(h), V3::Zero(),
                      M.R_ring(al, be, tt, ring_frame)});
  for (int k = 0; k < nb; ++k) {
    const M3 Rb = M.R_grip(k, tt, c.pitch[k]);
    c.bodies.push_back({int(Part::grips), b.grip_mass, M3(b.grip_inertia.asDiagonal()), false, M.Q() + Rb * b.grip_com,
                        V3::Zero(), Rb});
    c.bodies.push_back({int(Part::blades), b.blade_mass, M3(b.blade_inertia.asDiagonal()), false,
                        M.Q() + Rb * b.blade_com, V3::Zero(), Rb});
    c.bodies.push_back({int(Part::upper_rods), b.link_mass, M3::Zero(), true, M.D(k, h, al, be, tt, ring_ball),
                        M.E(k, tt, c.pitch[k]), M3::Identity()});
  }
  return true;
}

// Potential energy V = sum m g y_cm (rods: their midpoint), g along -Y0.
inline double potential(const Params& P, const Configuration& c) {
  double V = 0;
  for (const BodyPose& b : c.bodies) V += b.mass * P.gravity * (b.rod ? (b.p[1] + b.s[1]) / 2 : b.p[1]);
  return V;
}

// Kinetic energy from the bodies' velocities: v (CoM or end p), vs (end s),
// w (angular velocity in {0}).
inline double kinetic(const BodyPose& B, const V3& v, const V3& vs, const V3& w) {
  if (B.rod) return B.mass / 6 * (v.squaredNorm() + v.dot(vs) + vs.squaredNorm());
  const V3 wb = B.R.transpose() * w;
  return B.mass / 2 * v.squaredNorm() + wb.dot(B.inertia * wb) / 2;
}

}  // namespace swashplate::test
