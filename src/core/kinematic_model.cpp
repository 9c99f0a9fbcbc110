// build_kinematic_model: Model<T> from kinematic parameters in T, freestanding.
#include "swashplate/core/kinematic_model.hpp"

#include <cmath>

namespace swashplate {

template <class T>
Status<T> build_kinematic_model(const KinematicParams<T>& p, Model<T>& o) noexcept {
  o.L = p.L, o.r = p.r, o.H = p.H, o.l_BC = p.l_BC;
  o.H_R = p.H_R, o.L_R = p.L_R, o.r_R = p.r_R, o.l_ED = p.l_ED;
  o.gravity = p.gravity;

  // Same construction as Model(const Params&) (model.cpp), in T.
  const T s30 = T(0.5), c30 = std::sqrt(T(3)) / T(2);
  const T bx[3] = {p.r, -p.r * s30, -p.r * s30};
  const T bz[3] = {T(0), p.r * c30, -p.r * c30};
  for (int i = 0; i < 3; ++i) {
    o.B_plate[i] = Vec3<T>(bx[i], T(0), bz[i]);
    o.A[i] = Vec3<T>(bx[i] + p.L, T(0), bz[i]);
    o.servo_min[i] = p.servo_min[i];
    o.servo_max[i] = p.servo_max[i];
    o.rocker_mass[i] = o.rocker_com[i] = o.rocker_Iz[i] = T(0);
  }
  const BodyMass<T> none{T(0), Vec3<T>::Zero(), Vec3<T>::Zero()};
  o.plate = o.ring = o.grip = o.blade = none;
  o.lower_rod_mass = o.upper_rod_mass = T(0);
  o.valid = false;

  const T len[8] = {p.L, p.r, p.H, p.l_BC, p.H_R, p.L_R, p.r_R, p.l_ED};
  for (int k = 0; k < 8; ++k)
    if (!(std::isfinite(len[k]) && len[k] > T(0))) return Status<T>::fail(Error::invalid_model, 1 + k, std::isfinite(len[k]) ? len[k] : T(0));
  const T tol = kKinematicClosureTolerance<T>;
  // Reference configuration (validate()): vertical lower rods of length H ...
  if (!(std::abs(p.l_BC - p.H) <= tol * p.H)) return Status<T>::fail(Error::invalid_model, 9, p.l_BC - p.H);
  // ... and the horn ball at (L_R - r_R, H_R) from D in the blade plane.
  const T ref = std::hypot(p.L_R - p.r_R, p.H_R);
  if (!(std::abs(p.l_ED - ref) <= tol * ref)) return Status<T>::fail(Error::invalid_model, 10, p.l_ED - ref);
  for (int i = 0; i < 3; ++i) {
    const T lo = p.servo_min[i], hi = p.servo_max[i];
    if (!(std::isfinite(lo) && std::isfinite(hi) && lo < T(0) && hi > T(0)))
      return Status<T>::fail(Error::invalid_model, 11 + i);
  }
  if (!(std::isfinite(p.gravity) && p.gravity >= T(0))) return Status<T>::fail(Error::invalid_model, 14);
  o.valid = true;
  return Status<T>::success();
}

template Status<double> build_kinematic_model(const KinematicParams<double>&, Model<double>&) noexcept;
template Status<float> build_kinematic_model(const KinematicParams<float>&, Model<float>&) noexcept;

}  // namespace swashplate
