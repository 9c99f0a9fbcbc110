// validate(): reject parameter sets that describe no real mechanism.
#include <cmath>
#include <cstdio>
#include <string>

#include "swashplate/core/params.hpp"

namespace swashplate {
namespace {

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

struct Checker {
  std::vector<ParamIssue> issues;

  void add(std::string field, std::string msg) { issues.push_back({std::move(field), std::move(msg)}); }

  bool finite(const std::string& f, double v) {
    if (std::isfinite(v)) return true;
    add(f, "must be a finite number, got " + num(v));
    return false;
  }
  void positive(const std::string& f, double v) {
    if (finite(f, v) && !(v > 0)) add(f, "must be positive, got " + num(v));
  }
  void non_negative(const std::string& f, double v) {
    if (finite(f, v) && v < 0) add(f, "must not be negative, got " + num(v));
  }
  // Principal moments: all zero (a body without rotational inertia) or all
  // positive and satisfying the triangle inequality I_a + I_b >= I_c.
  void inertia(const std::string& f, const Inertia& I) {
    const double v[3] = {I.xx, I.yy, I.zz};
    const char* n[3] = {"xx", "yy", "zz"};
    bool ok = true;
    for (int k = 0; k < 3; ++k) ok = finite(f + "." + n[k], v[k]) && ok;
    if (!ok) return;
    if (v[0] == 0 && v[1] == 0 && v[2] == 0) return;
    for (int k = 0; k < 3; ++k)
      if (!(v[k] > 0)) {
        add(f + "." + n[k], "principal moment must be positive (or all three zero), got " + num(v[k]));
        ok = false;
      }
    if (!ok) return;
    for (int k = 0; k < 3; ++k) {
      const double a = v[(k + 1) % 3], b = v[(k + 2) % 3];
      // Relative slack for values rounded in a data sheet.
      if (a + b < v[k] * (1 - 1e-12))
        add(f + "." + n[k], "breaks the triangle inequality: " + num(a) + " + " + num(b) + " < " +
                                num(v[k]) + " (no rigid body has these principal moments)");
    }
  }
};

}  // namespace

std::vector<ParamIssue> validate(const Params& p) {
  Checker c;
  const Geometry& g = p.geometry;
  c.positive("geometry.L", g.L);
  c.positive("geometry.r", g.r);
  c.positive("geometry.H", g.H);
  c.positive("geometry.l_BC", g.l_BC);
  c.positive("geometry.H_R", g.H_R);
  c.positive("geometry.L_R", g.L_R);
  c.positive("geometry.r_R", g.r_R);
  c.positive("geometry.l_ED", g.l_ED);

  if (c.issues.empty()) {
    // Reference configuration (MODEL.md): at phi = 0, x = 0 every lower rod is
    // vertical with length H, so it closes only if l_BC = H.
    if (std::abs(g.l_BC - g.H) > kClosureTolerance * g.H)
      c.add("geometry.l_BC", "reference configuration does not close: the lower rod must equal H = " +
                                 num(g.H) + " m (got " + num(g.l_BC) + " m)");
    // At theta_b = 0 the horn ball E is (L_R - r_R, H_R) from D in the blade plane.
    const double ref = std::hypot(g.L_R - g.r_R, g.H_R);
    if (std::abs(g.l_ED - ref) > kClosureTolerance * ref)
      c.add("geometry.l_ED", "reference configuration does not close: the upper rod must equal "
                             "sqrt((L_R - r_R)^2 + H_R^2) = " + num(ref) + " m (got " + num(g.l_ED) + " m)");
  }

  const MassData& m = p.mass;
  for (int i = 0; i < 3; ++i) {
    const std::string f = "mass.rocker" + std::to_string(i + 1);
    c.non_negative(f + ".mass", m.rocker[i].mass);
    c.non_negative(f + ".com", m.rocker[i].com);
    c.non_negative(f + ".inertia_z", m.rocker[i].inertia_z);
  }
  c.non_negative("mass.plate_mass", m.plate_mass);
  c.inertia("mass.plate_inertia", m.plate_inertia);
  c.non_negative("mass.ring_mass", m.ring_mass);
  c.inertia("mass.ring_inertia", m.ring_inertia);
  c.non_negative("mass.grip_mass", m.grip_mass);
  c.finite("mass.grip_com_x", m.grip_com_x);
  c.finite("mass.grip_com_z", m.grip_com_z);
  c.inertia("mass.grip_inertia", m.grip_inertia);
  c.non_negative("mass.blade_mass", m.blade_mass);
  c.finite("mass.blade_com_z", m.blade_com_z);
  c.inertia("mass.blade_inertia", m.blade_inertia);
  c.non_negative("mass.lower_rod_mass", m.lower_rod_mass);
  c.non_negative("mass.upper_rod_mass", m.upper_rod_mass);
  for (int i = 0; i < 3; ++i) {
    const std::string f = "servo" + std::to_string(i + 1);
    const bool ok = c.finite(f + ".min", p.servo[i].min) && c.finite(f + ".max", p.servo[i].max);
    if (ok && !(p.servo[i].min < 0 && p.servo[i].max > 0))
      c.add(f, "travel [" + num(p.servo[i].min) + ", " + num(p.servo[i].max) +
                   "] rad must contain the reference angle 0 strictly inside");
  }
  c.non_negative("gravity", p.gravity);
  return c.issues;
}

}  // namespace swashplate
