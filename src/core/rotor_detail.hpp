// Private to the core: one blade's closure alone (the mixer's Newton needs
// blade 1 only, at two azimuths) and its Jacobian row.
#pragma once

#include "swashplate/core/rotor_kinematics.hpp"

namespace swashplate::detail {

// Fills L (plate, ring) and L.blade[k] at pose x and rotor azimuth (ct, st).
template <class T>
Status<T> blade_loop(const Model<T>& m, const PoseTrig<T>& x, T ct, T st, Closure c, int k, RotorLoops<T>& L) noexcept;

// d theta_k / d(h, alpha, beta, theta_t) of an evaluated blade loop.
template <class T>
Eigen::Matrix<T, 1, 4> pitch_gradient(const BladeLoop<T>& b) noexcept;

}  // namespace swashplate::detail
