// The constant model (pinocchio-style): parameters cast to the working scalar
// plus the constant points of MODEL.md, built once, shared by every call.
#pragma once

#include "swashplate/core/params.hpp"
#include "swashplate/core/types.hpp"

namespace swashplate {

template <class T>
struct BodyMass {
  T mass = T(0);
  Vec3<T> com = Vec3<T>::Zero();      // in the body frame, from the frame origin
  Vec3<T> inertia = Vec3<T>::Zero();  // principal moments about the CoM, body frame
};

struct ModelNoInit {};

template <class T>
struct Model {
  // Geometry (MODEL.md "Lengths").
  T L, r, H, l_BC, H_R, L_R, r_R, l_ED;
  T gravity;

  // Servo travel (rad).
  T servo_min[3], servo_max[3];

  // Constant points (MODEL.md "Non-rotating submodule").
  Vec3<T> B_plate[3];  // lower balls in the plate frame
  Vec3<T> A[3];        // rocker pivots in {0}

  // Mass data (MODEL.md "Bodies and mass data").
  T rocker_mass[3], rocker_com[3], rocker_Iz[3];
  BodyMass<T> plate, ring, grip, blade;
  T lower_rod_mass, upper_rod_mass;

  // False when the parameters failed validate(): every call then returns
  // Error::invalid_model instead of computing with impossible data.
  bool valid = false;

  Model() : Model(Params{}) {}
  explicit Model(const Params& p);

  // The same model in another scalar (no validation, no allocation).
  template <class U>
  Model<U> cast() const noexcept {
    Model<U> o(ModelNoInit{});
    o.L = U(L), o.r = U(r), o.H = U(H), o.l_BC = U(l_BC);
    o.H_R = U(H_R), o.L_R = U(L_R), o.r_R = U(r_R), o.l_ED = U(l_ED);
    o.gravity = U(gravity);
    for (int i = 0; i < 3; ++i) {
      o.B_plate[i] = B_plate[i].template cast<U>();
      o.A[i] = A[i].template cast<U>();
      o.rocker_mass[i] = U(rocker_mass[i]);
      o.rocker_com[i] = U(rocker_com[i]);
      o.rocker_Iz[i] = U(rocker_Iz[i]);
      o.servo_min[i] = U(servo_min[i]);
      o.servo_max[i] = U(servo_max[i]);
    }
    auto body = [](const BodyMass<T>& b) {
      return BodyMass<U>{U(b.mass), b.com.template cast<U>(), b.inertia.template cast<U>()};
    };
    o.plate = body(plate), o.ring = body(ring), o.grip = body(grip), o.blade = body(blade);
    o.lower_rod_mass = U(lower_rod_mass);
    o.upper_rod_mass = U(upper_rod_mass);
    o.valid = valid;
    return o;
  }

  explicit Model(ModelNoInit) noexcept {}
};

extern template struct Model<double>;
extern template struct Model<float>;

}  // namespace swashplate
