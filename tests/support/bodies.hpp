// An independent description of the mechanism's bodies for the dynamics tests:
// every body's CoM and orientation as functions of q = (phi_1..3, theta_t),
// written again from MODEL.md (rotation matrices and points), NOT through the
// library's geometry or Jacobians. Only the position-level constraint solution
// (plate pose by Newton, blade pitch by the closure) comes from the library,
// whose residuals the kinematics tests check.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "swashplate/core/dynamics.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/params.hpp"
#include "swashplate/core/rotor_kinematics.hpp"

namespace swashplate::test {

using V3 = Eigen::Vector3d;
using M3 = Eigen::Matrix3d;
using V4 = Eigen::Vector4d;
using M4 = Eigen::Matrix4d;

inline M3 Rx(double a) { return Eigen::AngleAxisd(a, V3::UnitX()).toRotationMatrix(); }
inline M3 Ry(double a) { return Eigen::AngleAxisd(a, V3::UnitY()).toRotationMatrix(); }
inline M3 Rz(double a) { return Eigen::AngleAxisd(a, V3::UnitZ()).toRotationMatrix(); }

// A rigid body (mass, principal inertia in its frame) or a slender rod (two ends).
struct BodyPose {
  int part;  // swashplate::Part
  double mass;
  V3 inertia;   // principal moments in the body frame (rigid bodies)
  bool rod;     // true: uniform slender bar between p and s
  V3 p, s;      // CoM (rigid) or the two ends (rod)
  M3 R;         // orientation (rigid)
};

struct Configuration {
  PlatePose<double> pose;
  BladePitch<double> pitch;
  std::vector<BodyPose> bodies;
};

// Positions of all bodies at q. `seed` starts the plate's Newton.
inline bool configure(const Params& P, const Model<double>& m, Variant v, const V4& q,
                      const PlatePose<double>& seed, Configuration& c) {
  const Geometry& g = P.geometry;
  const MassData& md = P.mass;
  ServoAngles<double> phi;
  phi.phi = q.head<3>();
  if (!track_pose(m, phi, seed, c.pose, 50)) return false;
  if (!blade_pitch(m, c.pose, q[3], v, c.pitch)) return false;
  const double h = c.pose.h, al = c.pose.alpha, be = c.pose.beta, tt = q[3];
  const V3 O(0, g.H + h, 0), Q(0, g.H + g.H_R, 0);
  const M3 RNR = Rz(al) * Rx(be);
  const M3 RR = RNR * Ry(tt);
  const double c30 = std::sqrt(3.0) / 2;
  const V3 Bp[3] = {V3(g.r, 0, 0), V3(-g.r / 2, 0, g.r * c30), V3(-g.r / 2, 0, -g.r * c30)};
  c.bodies.clear();
  for (int i = 0; i < 3; ++i) {
    const V3 A = Bp[i] + V3(g.L, 0, 0);
    const V3 u(-std::cos(q[i]), std::sin(q[i]), 0);
    // Rocker: rotation by phi about -Z0; only I_z matters for a fixed axis.
    c.bodies.push_back({int(Part::rockers), md.rocker[i].mass, V3(0, 0, md.rocker[i].inertia_z), false,
                        A + md.rocker[i].com * u, V3::Zero(), Rz(-q[i])});
    c.bodies.push_back({int(Part::lower_rods), md.lower_rod_mass, V3::Zero(), true, O + RNR * Bp[i],
                        A + g.L * u, M3::Identity()});
  }
  auto I3 = [](const Inertia& I) { return V3(I.xx, I.yy, I.zz); };
  c.bodies.push_back({int(Part::plate), md.plate_mass, I3(md.plate_inertia), false, O, V3::Zero(), RNR});
  c.bodies.push_back({int(Part::ring), md.ring_mass, I3(md.ring_inertia), false, O, V3::Zero(), RR});
  const double th[2] = {c.pitch.b1, c.pitch.b2};
  for (int i = 0; i < 2; ++i) {
    const M3 Rb = Ry(tt + i * M_PI) * Rz(th[i]);
    c.bodies.push_back({int(Part::grips), md.grip_mass, I3(md.grip_inertia), false,
                        Q + Rb * V3(md.grip_com_x, 0, md.grip_com_z), V3::Zero(), Rb});
    c.bodies.push_back({int(Part::blades), md.blade_mass, I3(md.blade_inertia), false,
                        Q + Rb * V3(0, 0, md.blade_com_z), V3::Zero(), Rb});
    const V3 D = O + RR * V3(i == 0 ? g.r_R : -g.r_R, 0, 0);
    c.bodies.push_back({int(Part::upper_rods), md.upper_rod_mass, V3::Zero(), true, D,
                        Q + Rb * V3(g.L_R, 0, 0), M3::Identity()});
  }
  return true;
}

inline V3 vee(const M3& S) { return V3(S(2, 1) - S(1, 2), S(0, 2) - S(2, 0), S(1, 0) - S(0, 1)) / 2; }

// Fourth-order central difference of a vector function along one parameter.
template <class F>
auto d4(F&& f, double h) {
  return ((-f(2 * h) + 8 * f(h) - 8 * f(-h) + f(-2 * h)) / (12 * h)).eval();
}

}  // namespace swashplate::test
