// Params: Table 1 of the paper in SI, validate(), and what an invalid model does.
//
// Reference values are typed here from MODEL.md ("Bodies and mass data",
// "Lengths") in the paper's units (mm, g, 1e-6 kg m^2) and converted in the
// test, so a unit slip in params.hpp shows up as a factor of 1000.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "swashplate/core/mixer.hpp"
#include "swashplate/core/model.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/plate_kinematics.hpp"
#include "swashplate/core/params.hpp"
#include "swashplate/core/rotor_kinematics.hpp"
#include "support/printers.hpp"

using namespace swashplate;

namespace {

constexpr double mm = 1e-3;   // m
constexpr double g = 1e-3;    // kg
constexpr double uI = 1e-6;   // kg m^2 (Table 1 lists inertia in 1e-6 kg m^2)
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Table values are decimal literals; converting 25 * 1e-3 and writing 25e-3
// can differ by one rounding, so compare to 2 ulp (relative 4.4e-16).
#define EXPECT_SI(actual, expected) EXPECT_NEAR(actual, expected, 4.5e-16 * std::abs(expected)) << #actual

bool names(const std::vector<ParamIssue>& issues, const std::string& field) {
  return std::any_of(issues.begin(), issues.end(), [&](const ParamIssue& i) { return i.field == field; });
}

std::string list(const std::vector<ParamIssue>& issues) {
  std::string s;
  for (const auto& i : issues) s += "[" + i.field + ": " + i.message + "] ";
  return s.empty() ? "(no issue)" : s;
}

// validate() must reject p and name `field` (and every issue must carry a message).
void expect_rejected(const Params& p, const std::string& field, const std::string& what) {
  const auto issues = validate(p);
  EXPECT_TRUE(names(issues, field)) << what << ": expected an issue naming " << field << ", got " << list(issues);
  for (const auto& i : issues) EXPECT_FALSE(i.message.empty()) << what << ": " << i.field;
  EXPECT_FALSE(Model<double>(p).valid) << what;
  EXPECT_FALSE(Model<float>(p).valid) << what;
}

}  // namespace

TEST(Params, Table1InSI) {
  const Params p = Params::table1();
  const Geometry& G = p.geometry;
  // Lengths (mm): L = 25, r = 44.5, H = H_R = 60, L_R = 30, r_R = 30, l_BC = l_ED = 60.
  EXPECT_SI(G.L, 25 * mm);
  EXPECT_SI(G.r, 44.5 * mm);
  EXPECT_SI(G.H, 60 * mm);
  EXPECT_SI(G.l_BC, 60 * mm);
  EXPECT_SI(G.H_R, 60 * mm);
  EXPECT_SI(G.L_R, 30 * mm);
  EXPECT_SI(G.r_R, 30 * mm);
  EXPECT_SI(G.l_ED, 60 * mm);

  const MassData& M = p.mass;
  const double rm[3] = {1.776, 1.702, 1.702}, rc[3] = {12.02, 11.73, 11.73};
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE("rocker " + std::to_string(i + 1));
    EXPECT_SI(M.rocker[i].mass, rm[i] * g);
    EXPECT_SI(M.rocker[i].com, rc[i] * mm);
    // Not in Table 1: MODEL.md's default m L^2 / 12.
    EXPECT_SI(M.rocker[i].inertia_z, rm[i] * g * (25 * mm) * (25 * mm) / 12);
  }
  EXPECT_SI(M.plate_mass, 58.53 * g);
  EXPECT_SI(M.plate_inertia.xx, 13.403 * uI);
  EXPECT_SI(M.plate_inertia.yy, 26.591 * uI);
  EXPECT_SI(M.plate_inertia.zz, 13.403 * uI);
  EXPECT_SI(M.ring_mass, 52.32 * g);
  EXPECT_SI(M.ring_inertia.xx, 9.462 * uI);
  EXPECT_SI(M.ring_inertia.yy, 19.117 * uI);
  EXPECT_SI(M.ring_inertia.zz, 9.793 * uI);
  EXPECT_SI(M.grip_mass, 85.56 * g);
  EXPECT_SI(M.grip_com_x, 1.68 * mm);
  EXPECT_SI(M.grip_com_z, 54.74 * mm);
  EXPECT_SI(M.grip_inertia.xx, 23.282 * uI);
  EXPECT_SI(M.grip_inertia.yy, 26.780 * uI);
  EXPECT_SI(M.grip_inertia.zz, 6.316 * uI);
  EXPECT_EQ(M.blade_mass, 0.0);   // not in Table 1, default 0
  EXPECT_EQ(M.blade_com_z, 0.0);  // not given, default 0
  EXPECT_SI(M.blade_inertia.xx, 793.943 * uI);
  EXPECT_SI(M.blade_inertia.yy, 794.929 * uI);
  EXPECT_SI(M.blade_inertia.zz, 1.048 * uI);
  EXPECT_EQ(M.lower_rod_mass, 0.0);  // rods neglected, as in the paper
  EXPECT_EQ(M.upper_rod_mass, 0.0);
  EXPECT_SI(p.gravity, 9.81);

  // table1() is the default-constructed value.
  const Params d{};
  EXPECT_EQ(d.geometry.L, G.L);
  EXPECT_EQ(d.mass.plate_mass, M.plate_mass);
}

TEST(Params, Table1Validates) {
  const auto issues = validate(Params::table1());
  EXPECT_TRUE(issues.empty()) << list(issues);
  EXPECT_TRUE(Model<double>(Params::table1()).valid);
  EXPECT_TRUE(Model<float>(Params::table1()).valid);
  EXPECT_TRUE(Model<double>().valid);
  EXPECT_TRUE(Model<double>().cast<float>().valid);
}

TEST(Params, RejectsNonPositiveOrNonFiniteLength) {
  struct F {
    const char* name;
    double Geometry::*field;
  };
  const F fields[] = {{"geometry.L", &Geometry::L},         {"geometry.r", &Geometry::r},
                      {"geometry.H", &Geometry::H},         {"geometry.l_BC", &Geometry::l_BC},
                      {"geometry.H_R", &Geometry::H_R},     {"geometry.L_R", &Geometry::L_R},
                      {"geometry.r_R", &Geometry::r_R},     {"geometry.l_ED", &Geometry::l_ED}};
  for (const F& f : fields)
    for (double bad : {0.0, -0.0, -25e-3, -1e-300, kNaN, kInf, -kInf}) {
      Params p;
      p.geometry.*f.field = bad;
      expect_rejected(p, f.name, std::string(f.name) + " = " + std::to_string(bad));
    }
}

TEST(Params, RejectsReferenceConfigurationThatDoesNotClose) {
  // l_BC must equal H (kClosureTolerance = 1e-9 relative).
  {
    Params p;
    p.geometry.l_BC = 60.001 * mm;
    expect_rejected(p, "geometry.l_BC", "l_BC = 60.001 mm");
  }
  {
    Params p;
    p.geometry.H = 59.9 * mm;  // H changed alone: the lower rod no longer closes
    expect_rejected(p, "geometry.l_BC", "H = 59.9 mm");
  }
  {
    Params p;
    p.geometry.l_BC = 60 * mm * (1 + 1e-6);
    expect_rejected(p, "geometry.l_BC", "l_BC off by 1e-6 relative");
  }
  {
    Params p;  // within the 1e-9 relative closure tolerance: accepted
    p.geometry.l_BC = 60 * mm * (1 + 1e-12);
    EXPECT_TRUE(validate(p).empty()) << list(validate(p));
  }
  // l_ED must equal sqrt((L_R - r_R)^2 + H_R^2).
  {
    Params p;
    p.geometry.l_ED = 61 * mm;
    expect_rejected(p, "geometry.l_ED", "l_ED = 61 mm");
  }
  {
    Params p;
    p.geometry.L_R = 40 * mm;  // L_R changed alone
    expect_rejected(p, "geometry.l_ED", "L_R = 40 mm");
    p.geometry.l_ED = std::sqrt(10.0 * 10.0 + 60.0 * 60.0) * mm;  // now it closes again
    EXPECT_TRUE(validate(p).empty()) << list(validate(p));
  }
  {
    Params p;
    p.geometry.H_R = 50 * mm;
    expect_rejected(p, "geometry.l_ED", "H_R = 50 mm");
    p.geometry.l_ED = 50 * mm;
    EXPECT_TRUE(validate(p).empty()) << list(validate(p));
  }
  {
    Params p;  // a different but consistent mechanism is accepted
    p.geometry.H = p.geometry.l_BC = 80 * mm;
    p.geometry.r_R = 25 * mm;
    p.geometry.l_ED = std::hypot(30.0 - 25.0, 60.0) * mm;
    EXPECT_TRUE(validate(p).empty()) << list(validate(p));
  }
}

TEST(Params, RejectsNegativeMass) {
  struct F {
    const char* name;
    std::function<double&(Params&)> ref;
  };
  const F fields[] = {
      {"mass.rocker1.mass", [](Params& p) -> double& { return p.mass.rocker[0].mass; }},
      {"mass.rocker2.mass", [](Params& p) -> double& { return p.mass.rocker[1].mass; }},
      {"mass.rocker3.mass", [](Params& p) -> double& { return p.mass.rocker[2].mass; }},
      {"mass.plate_mass", [](Params& p) -> double& { return p.mass.plate_mass; }},
      {"mass.ring_mass", [](Params& p) -> double& { return p.mass.ring_mass; }},
      {"mass.grip_mass", [](Params& p) -> double& { return p.mass.grip_mass; }},
      {"mass.blade_mass", [](Params& p) -> double& { return p.mass.blade_mass; }},
      {"mass.lower_rod_mass", [](Params& p) -> double& { return p.mass.lower_rod_mass; }},
      {"mass.upper_rod_mass", [](Params& p) -> double& { return p.mass.upper_rod_mass; }},
  };
  for (const F& f : fields) {
    for (double bad : {-1e-3, -1e-300, kNaN, -kInf}) {
      Params p;
      f.ref(p) = bad;
      expect_rejected(p, f.name, std::string(f.name) + " = " + std::to_string(bad));
    }
    Params p;  // zero mass is allowed (a neglected body)
    f.ref(p) = 0.0;
    EXPECT_TRUE(validate(p).empty()) << f.name << ": " << list(validate(p));
  }
}

TEST(Params, RejectsImpossibleInertia) {
  struct F {
    const char* name;
    Inertia MassData::*field;
  };
  const F bodies[] = {{"mass.plate_inertia", &MassData::plate_inertia},
                      {"mass.ring_inertia", &MassData::ring_inertia},
                      {"mass.grip_inertia", &MassData::grip_inertia},
                      {"mass.blade_inertia", &MassData::blade_inertia}};
  for (const F& b : bodies) {
    const std::string n = b.name;
    auto with = [&](double xx, double yy, double zz) {
      Params p;
      p.mass.*b.field = Inertia{xx, yy, zz};
      return p;
    };
    // Not positive (one moment zero or negative while the others are not all zero).
    expect_rejected(with(-1e-6, 2e-6, 2e-6), n + ".xx", n + " xx < 0");
    expect_rejected(with(1e-6, 0.0, 1e-6), n + ".yy", n + " yy = 0");
    expect_rejected(with(1e-6, 1e-6, -1e-9), n + ".zz", n + " zz < 0");
    expect_rejected(with(kNaN, 1e-6, 1e-6), n + ".xx", n + " xx NaN");
    expect_rejected(with(1e-6, kInf, 1e-6), n + ".yy", n + " yy inf");
    // Triangle inequality: I_a + I_b >= I_c for every c.
    expect_rejected(with(3e-6, 1e-6, 1e-6), n + ".xx", n + " xx > yy + zz");
    expect_rejected(with(1e-6, 2.1e-6, 1e-6), n + ".yy", n + " yy > xx + zz");
    expect_rejected(with(1e-6, 1e-6, 2.000001e-6), n + ".zz", n + " zz > xx + yy");
    // Accepted: all zero (no rotational inertia), the equality (a thin lamina),
    // and a moment within the 1e-12 rounding slack.
    for (const Params& ok : {with(0, 0, 0), with(1e-6, 1e-6, 2e-6), with(1e-6, 1e-6, 2e-6 * (1 + 1e-13)),
                             with(5e-6, 4e-6, 3e-6)})
      EXPECT_TRUE(validate(ok).empty()) << n << ": " << list(validate(ok));
  }
}

TEST(Params, InvalidModelMakesEveryCallFail) {
  Params p;
  p.geometry.l_BC = 61 * mm;  // does not close
  ASSERT_FALSE(validate(p).empty());

  auto check = [](auto zero) {
    using T = decltype(zero);
    Params bad;
    bad.geometry.l_BC = 61 * mm;
    const Model<T> m(bad);
    ASSERT_FALSE(m.valid);
    const Model<T> good;  // to build loops for the loop-taking overloads
    const PlatePose<T> x{T(1e-3), T(0.05), T(-0.02)};
    const PoseTrig<T> xt{x.h, std::cos(x.alpha), std::sin(x.alpha), std::cos(x.beta), std::sin(x.beta)};
    ServoAngles<T> phi;
    phi.phi << T(0.1), T(-0.05), T(0.02);
    const Vec3<T> xd(T(0.01), T(0.5), T(-0.3));
    auto expect_invalid = [](Status<T> s, const char* what) {
      EXPECT_EQ(s.error, Error::invalid_model) << what << " returned " << s;
    };
    ServoAngles<T> phi_out;
    expect_invalid(servo_angles(m, x, phi_out), "servo_angles(pose)");
    expect_invalid(servo_angles(m, xt, phi_out), "servo_angles(trig)");
    Mat3<T> J;
    expect_invalid(nr_jacobian(m, x, phi, J), "nr_jacobian");
    Vec3<T> xi;
    expect_invalid(nr_bias(m, x, phi, xd, xi), "nr_bias");
    BladePitch<T> tb;
    Mat24<T> JR;
    Vec2<T> xiR;
    for (Variant v : {Variant::exact, Variant::paper}) {
      expect_invalid(blade_pitch(m, x, T(0.3), v, tb), "blade_pitch(pose)");
      expect_invalid(blade_pitch(m, xt, std::cos(T(0.3)), std::sin(T(0.3)), v, tb), "blade_pitch(trig)");
      expect_invalid(rotor_jacobian(m, x, T(0.3), v, JR), "rotor_jacobian");
      expect_invalid(rotor_bias(m, x, T(0.3), v, xd, T(15.7), xiR), "rotor_bias");
      // The overload that takes the model and loops already evaluated (by a
      // valid model) must still refuse an invalid model.
      RotorLoops<T> L;
      ASSERT_TRUE(blade_pitch(good, xt, std::cos(T(0.3)), std::sin(T(0.3)), v, tb, &L).ok());
      expect_invalid(rotor_bias(m, L, xd, T(15.7), xiR), "rotor_bias(loops)");
      PlatePose<T> pose;
      const PitchCommand<T> cmd{T(0.05), T(0.02), T(-0.03)};
      expect_invalid(plate_pose(m, cmd, v, pose), "plate_pose");
      expect_invalid(mix(m, cmd, v, phi_out), "mix");
    }
    PlatePose<T> out;
    expect_invalid(track_pose(m, phi, x, out), "track_pose");
    expect_invalid(direct_kinematics(m, phi, out), "direct_kinematics");
    AssemblyModes<T> modes;
    expect_invalid(assembly_modes(m, phi, modes), "assembly_modes");
    // cast() keeps the flag.
    EXPECT_FALSE(m.template cast<double>().valid);
  };
  {
    SCOPED_TRACE("double");
    check(0.0);
  }
  {
    SCOPED_TRACE("float");
    check(0.0f);
  }
}
