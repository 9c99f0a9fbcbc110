// Mechanism parameters: geometry and mass data of MODEL.md, Table 1 defaults in SI.
//
// These are plain data in double precision (what a user writes in a file).
// The real-time core works on a Model<T> built from them (model.hpp).
#pragma once

#include <string>
#include <vector>

namespace swashplate {

// Lengths of MODEL.md ("Lengths"), metres. Table 1 of the paper gives mm.
struct Geometry {
  double L = 25e-3;     // rocker length |A_i C_i|
  double r = 44.5e-3;   // plate radius to the lower balls B_i
  double H = 60e-3;     // reference plate height above the platform
  double l_BC = 60e-3;  // lower rod length |B_i C_i|
  double H_R = 60e-3;   // hub centre Q above the reference plate centre
  double L_R = 30e-3;   // pitch-horn radius |Q E_i| (projected on the blade frame x axis)
  double r_R = 30e-3;   // ring radius to the upper balls D_i
  double l_ED = 60e-3;  // upper rod length |E_i D_i|
};

// Principal moments of inertia about the centre of mass, in the body frame (kg m^2).
struct Inertia {
  double xx = 0, yy = 0, zz = 0;
};

// One rocker (input lever). Table 1: mass and CoM distance from the pivot A_i.
struct RockerMass {
  double mass = 0;          // kg
  double com = 0;           // c_i: CoM distance from A_i along the rocker (m)
  double inertia_z = 0;     // about the CoM, parallel to the rocker axis (kg m^2)
};

// Mass data of MODEL.md, "Bodies and mass data" (Table 1 converted to SI).
struct MassData {
  RockerMass rocker[3] = {
      {1.776e-3, 12.02e-3, 1.776e-3 * 25e-3 * 25e-3 / 12.0},
      {1.702e-3, 11.73e-3, 1.702e-3 * 25e-3 * 25e-3 / 12.0},
      {1.702e-3, 11.73e-3, 1.702e-3 * 25e-3 * 25e-3 / 12.0},
  };
  double plate_mass = 58.53e-3;
  Inertia plate_inertia{13.403e-6, 26.591e-6, 13.403e-6};  // in R_NR
  double ring_mass = 52.32e-3;
  Inertia ring_inertia{9.462e-6, 19.117e-6, 9.793e-6};     // in R_R
  double grip_mass = 85.56e-3;                             // each blade grip
  double grip_com_x = 1.68e-3;                             // c_bx in R_bi
  double grip_com_z = 54.74e-3;                            // c_bz in R_bi
  Inertia grip_inertia{23.282e-6, 26.780e-6, 6.316e-6};    // in R_bi
  double blade_mass = 0.0;                                 // not in Table 1
  double blade_com_z = 0.0;                                // c_b, not in Table 1
  Inertia blade_inertia{793.943e-6, 794.929e-6, 1.048e-6};  // in R_bi
  double lower_rod_mass = 0.0;  // each of B_iC_i; uniform slender bar
  double upper_rod_mass = 0.0;  // each of D_iE_i; uniform slender bar
};

// Travel of one servo (rocker angle phi_i), radians. Not in Table 1: the
// default +-60 deg is a common hobby/industrial servo travel. Must contain 0
// (the reference configuration).
struct ServoRange {
  double min = -1.0471975511965976;
  double max = 1.0471975511965976;
};

struct Params {
  Geometry geometry;
  MassData mass;
  ServoRange servo[3];
  double gravity = 9.81;  // m/s^2, along -Y0

  // Table 1 of the paper in SI (the default-constructed value).
  static Params table1() { return Params{}; }
};

// One reason a parameter set is impossible; `field` is the dotted name used in
// parameter files (e.g. "geometry.l_BC", "mass.plate_inertia.yy").
struct ParamIssue {
  std::string field;
  std::string message;
};

// Every problem found (empty: the parameters describe a mechanism that exists
// and assembles in the reference configuration of MODEL.md).
std::vector<ParamIssue> validate(const Params& p);

// Relative tolerance for the reference-closure checks of validate().
inline constexpr double kClosureTolerance = 1e-9;

}  // namespace swashplate
