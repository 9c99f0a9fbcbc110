// R-SM inverse kinematics and the servo mixer a flight controller calls each
// cycle: pitch command (theta_0, theta_az0, theta_az90) -> plate pose -> servo
// angles (MODEL.md "Pitch commands"; paper eq. 26-28, then eq. 7 and 12).
//
// Both variants are closed form:
//  - h from the collective (eq. 27, smaller root), the same in both, because
//    a level plate puts D in the blade plane;
//  - alpha from theta_az0: at azimuth 0 the exact D lies in the plane z = 0, so
//    the exact and planar closures coincide and alpha = sigma_Z (eq. 28);
//  - beta: `paper` solves eq. 28 for sigma_X and applies eq. 20; `exact`
//    solves the exact closure at azimuth 90 deg, which with alpha known is
//    again of the form A cos(beta) + B sin(beta) = K: no iteration is needed
//    (MODEL.md suggests a Newton solve; this is its closed-form limit).
#pragma once

#include "swashplate/core/model.hpp"
#include "swashplate/core/status.hpp"

namespace swashplate {

// Pitch command -> pose. `trig` (optional) receives the pose's sines and
// cosines, computed without trigonometric calls. command_unreachable names
// the input that has no solution (1 collective, 2 az0, 3 az90).
template <class T>
Status<T> plate_pose(const Model<T>& m, const PitchCommand<T>& cmd, Variant v, PlatePose<T>& out,
                     PoseTrig<T>* trig = nullptr) noexcept;

// The full mixer: pitch command -> servo angles (and the pose, if asked).
// Fails with servo_travel_exceeded when an angle leaves Params::servo travel.
template <class T>
Status<T> mix(const Model<T>& m, const PitchCommand<T>& cmd, Variant v, ServoAngles<T>& out,
              PlatePose<T>* pose = nullptr) noexcept;

}  // namespace swashplate
