// Model<T>: parameters cast to T plus the constant points of MODEL.md.
#include "swashplate/core/model.hpp"

#include <cmath>

namespace swashplate {

template <class T>
Model<T>::Model(const Params& p) {
  const Geometry& g = p.geometry;
  L = T(g.L);
  r = T(g.r);
  H = T(g.H);
  l_BC = T(g.l_BC);
  H_R = T(g.H_R);
  L_R = T(g.L_R);
  r_R = T(g.r_R);
  l_ED = T(g.l_ED);
  gravity = T(p.gravity);

  // Lower balls at 0, 120, 240 degrees about the plate normal (MODEL.md):
  // B1 = (r, 0, 0), B2 = (-r sin30, 0, r cos30), B3 = (-r sin30, 0, -r cos30).
  const double s30 = 0.5, c30 = std::sqrt(3.0) / 2.0;
  const double bx[3] = {g.r, -g.r * s30, -g.r * s30};
  const double bz[3] = {0.0, g.r * c30, -g.r * c30};
  for (int i = 0; i < 3; ++i) {
    B_plate[i] = Vec3<T>(T(bx[i]), T(0), T(bz[i]));
    // Pivots A_i = B_i^plate + (L, 0, 0): at phi = 0 every rod is vertical.
    A[i] = Vec3<T>(T(bx[i] + g.L), T(0), T(bz[i]));
  }

  for (int i = 0; i < 3; ++i) {
    servo_min[i] = T(p.servo[i].min);
    servo_max[i] = T(p.servo[i].max);
  }

  const MassData& md = p.mass;
  for (int i = 0; i < 3; ++i) {
    rocker_mass[i] = T(md.rocker[i].mass);
    rocker_com[i] = T(md.rocker[i].com);
    rocker_Iz[i] = T(md.rocker[i].inertia_z);
  }
  auto inertia = [](const Inertia& I) { return Vec3<T>(T(I.xx), T(I.yy), T(I.zz)); };
  plate = {T(md.plate_mass), Vec3<T>::Zero(), inertia(md.plate_inertia)};
  ring = {T(md.ring_mass), Vec3<T>::Zero(), inertia(md.ring_inertia)};
  grip = {T(md.grip_mass), Vec3<T>(T(md.grip_com_x), T(0), T(md.grip_com_z)),
          inertia(md.grip_inertia)};
  blade = {T(md.blade_mass), Vec3<T>(T(0), T(0), T(md.blade_com_z)), inertia(md.blade_inertia)};
  lower_rod_mass = T(md.lower_rod_mass);
  upper_rod_mass = T(md.upper_rod_mass);

  valid = validate(p).empty();
}

template struct Model<double>;
template struct Model<float>;

}  // namespace swashplate
