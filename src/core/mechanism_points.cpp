// The points of the mechanism at one state, in {0} (core/mechanism_points.hpp).
#include "swashplate/core/mechanism_points.hpp"

#include <algorithm>
#include <cmath>

#include "linalg.hpp"
#include "swashplate/core/geometry.hpp"
#include "swashplate/core/plate_kinematics.hpp"
#include "swashplate/core/rotor_kinematics.hpp"

namespace swashplate {

template <class T>
Status<T> mechanism_points(const Model<T>& m, const PlatePose<T>& x, const ServoAngles<T>& phi, T azimuth, Closure c,
                           MechanismPoints<T>& out) noexcept {
  if (!m.valid) return Status<T>::fail(Error::invalid_model);
  if (!all_finite(x)) return Status<T>::fail(Error::non_finite_input, first_non_finite(x));
  const int n = m.servo_count;
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(phi[i])) return Status<T>::fail(Error::non_finite_input, 4 + i);
  if (!std::isfinite(azimuth)) return Status<T>::fail(Error::non_finite_input, 4 + n);

  const PoseTrig<T> xt = geom::trig(x);
  RotorLoops<T> rl;
  BladePitch<T> pitch;
  const Status<T> s = blade_pitch(m, xt, std::cos(azimuth), std::sin(azimuth), c, pitch, &rl);
  if (!s) return s;
  PlateLoops<T> pl;
  evaluate_loops(m, xt, phi, pl);

  auto world = [&](const Vec3<T>& v) { return geom::to_world(m, v); };
  const Mat3<T> G = geom::ry(m.guide_c, m.guide_s);  // {G} -> {0}
  MechanismPoints<T> o;
  o.servo_count = n;
  o.blades = m.rotor.blades;
  o.pose = x;
  o.phi = phi;
  o.azimuth = azimuth;
  o.closure = c;
  o.ring_yaw = rl.ring_yaw;
  o.plate_centre = geom::plate_centre(m, x.h);
  o.hub_centre = geom::hub_centre(m);
  o.plate_normal = world(pl.normal);
  o.plate_rotation = G * pl.R * G.transpose();
  // ring_rotation() maps the ring frame of {G}; with a driver that frame is
  // turned by psi_d - psi_g (rotor_kinematics.cpp, place_ring).
  const Mat3<T> ring_G = ring_rotation(rl);
  o.ring_rotation = rl.ring_yaw == RingYaw::driver
                        ? Mat3<T>(G * ring_G * geom::ry(m.rotor.driver_c, -m.rotor.driver_s) * G.transpose())
                        : Mat3<T>(G * ring_G);

  T plate_radius = T(0);
  for (int i = 0; i < n; ++i) {
    const ServoModel<T>& sm = m.servo[i];
    ServoPoints<T>& p = o.servo[i];
    p.pivot = world(sm.pivot);
    p.axis = world(sm.axis);
    p.centre = world(sm.centre);
    p.arm_ball = world(pl.C[i]);
    p.plate_ball = world(pl.B[i]);
    p.residual = pl.e[i].norm() - sm.rod;
    plate_radius = std::max(plate_radius, T(std::hypot(sm.ball[0], sm.ball[2])));
  }
  const Vec3<T>& DR = m.rotor.ring_ball;
  o.plate_radius = plate_radius;
  o.ring_radius = std::hypot(DR[0], DR[2]);

  const T cg = m.guide_c, sg = m.guide_s;
  o.guide_radial = geom::radial(cg, sg);
  o.guide_point = o.plate_centre + T(kPinRadius) * o.plate_radius * (o.plate_rotation * o.guide_radial);
  o.driver_point = o.driver_radial = Vec3<T>::Zero();
  if (rl.ring_yaw == RingYaw::driver) {
    // psi_d in {0} is (psi_d - psi_g) + psi_g.
    const T cd = m.rotor.driver_c * cg - m.rotor.driver_s * sg, sd = m.rotor.driver_s * cg + m.rotor.driver_c * sg;
    o.driver_point = o.plate_centre + T(kPinRadius) * o.ring_radius * (o.ring_rotation * geom::radial(cd, sd));
    o.driver_radial = geom::radial(T(std::cos(azimuth) * cd - std::sin(azimuth) * sd),
                                   T(std::sin(azimuth) * cd + std::cos(azimuth) * sd));
  }

  for (int k = 0; k < o.blades; ++k) {
    const BladeLoop<T>& b = rl.blade[k];
    BladePoints<T>& p = o.blade[k];
    // The blade's azimuth in {0}: its {G} azimuth plus psi_g.
    const T cpsi = b.cpsi * cg - b.spsi * sg, spsi = b.spsi * cg + b.cpsi * sg;
    p.azimuth = std::atan2(spsi, cpsi);
    p.pitch = pitch[k];
    p.axis = world(b.axis);
    p.span = m.rotor.rotation_sign * p.axis;
    p.ring_ball = world(b.D);
    p.horn_ball = world(b.E);
    p.grip = G * geom::grip_rotation(m.rotor, b.cpsi, b.spsi, b.cth, b.sth);
  }
  out = o;
  return Status<T>::success();
}

#define SWASHPLATE_INSTANTIATE(T)                                                                            \
  template Status<T> mechanism_points(const Model<T>&, const PlatePose<T>&, const ServoAngles<T>&, T, Closure, \
                                      MechanismPoints<T>&) noexcept;

SWASHPLATE_INSTANTIATE(double)
SWASHPLATE_INSTANTIATE(float)

}  // namespace swashplate
