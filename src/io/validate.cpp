// validate() and plausibility(): build_model's findings and unit-mistake
// warnings, in words.
#include "swashplate/io/validate.hpp"

#include <algorithm>
#include <cmath>

#include "swashplate/io/numbers.hpp"
#include "swashplate/io/params_schema.hpp"
#include "swashplate/io/ranges.hpp"

namespace swashplate {

namespace {

std::string num(double v) { return format_g(v, 6); }

std::string mm(double metres) { return num(std::abs(metres) * 1e3) + " mm"; }

// "servo 2: " for a servo's key, "" otherwise.
std::string owner(const ParamIssue& i) {
  return i.index > 0 ? "servo " + std::to_string(int(i.index)) + ": " : std::string();
}

std::string what(const ParamIssue& i) {
  const ParamKeyInfo& k = param_key(i.key);
  const std::string name(k.name);
  switch (i.problem) {
    case ParamProblem::not_finite: return name + " must be a finite number";
    case ParamProblem::not_positive: return name + " must be positive, got " + num(i.amount) + " " + std::string(k.unit);
    case ParamProblem::negative: return name + " must not be negative, got " + num(i.amount) + " " + std::string(k.unit);
    case ParamProblem::not_unit: {
      // The core's own tolerance (a file's reader normalises within 1e-6 first).
      char buf[160];
      std::snprintf(buf, sizeof buf, " must be a unit vector: its length %.17g differs from 1 by %.3g (tolerance 1e-09)",
                    i.amount, i.amount - 1.0);
      return name + buf;
    }
    case ParamProblem::parallel:
      return name + " lies along its own axis (its part normal to the axis is " + num(i.amount) +
             " of its length): it cannot swing";
    case ParamProblem::count:
      if (i.key == ParamKey::servo_tables) return "there must be 3 or 4 [[servo]] tables, got " + num(i.amount);
      if (i.key == ParamKey::rotor_blades) return "blades must be 1 to 8, got " + num(i.amount);
      if (i.key == ParamKey::rotor_ring_yaw) return "ring_yaw must be \"relative\" or \"driver\"";
      if (i.key == ParamKey::rotor_rotation) return "rotation must be \"ccw\" or \"cw\"";
      return name + " out of range: " + num(i.amount);
    case ParamProblem::unreachable: {
      const std::string part = i.key == ParamKey::blade_link ? "the pitch link" : "the pushrod";
      return part + " is too " + (i.amount > 0 ? "long" : "short") + " by " + mm(i.amount) +
             " to reach at the design pose";
    }
    case ParamProblem::travel_order: return "travel must be [min, max] with min < max";
    case ParamProblem::travel_excludes:
      return "travel must contain the reference angle phi_ref = " + num(i.amount) + " rad (" +
             num(i.amount * 57.29577951308232) + " deg) strictly inside";
    case ParamProblem::inertia_sign:
      return name + ": principal moments must be all positive or all zero, got " + num(i.amount);
    case ParamProblem::inertia_triangle:
      return name + " breaks the triangle inequality I_a + I_b >= I_c by " + num(i.amount) +
             " kg m^2 (no rigid body has these principal moments)";
    case ParamProblem::singular:
      return "the design pose is singular (" + num(i.amount) + ")";
  }
  return name + ": invalid";
}

}  // namespace

ParamMessage describe_issue(const ParamIssue& i) {
  return {param_key_path(i.key, i.index, i.component), owner(i) + what(i)};
}

std::vector<ParamMessage> validate(const Params& p) {
  ParamIssues issues;
  Model<double> m{ModelNoInit{}};
  build_model(p, m, &issues);
  std::vector<ParamMessage> out;
  for (int k = 0; k < issues.count; ++k) out.push_back(describe_issue(issues.issue[k]));
  if (issues.dropped > 0)
    out.push_back({"", "and " + std::to_string(issues.dropped) + " more problems"});
  return out;
}

std::vector<ParamMessage> plausibility(const Params& p) {
  std::vector<ParamMessage> out;
  auto length = [&](ParamKey k, int servo, double v) {
    if (std::isfinite(v) && std::abs(v) > 1.0)
      out.push_back({param_key_path(k, servo), (servo ? "servo " + std::to_string(servo) + ": " : std::string()) +
                                                   std::string(param_key(k).name) + " = " + num(v) +
                                                   " m: longer than 1 m (millimetres typed as metres?)"});
  };
  auto vec = [&](ParamKey k, int servo, const Vec3<double>& v) {
    for (int j = 0; j < 3; ++j)
      if (std::isfinite(v[j]) && std::abs(v[j]) > 1.0) {
        length(k, servo, v[j]);
        return;
      }
  };
  auto mass = [&](ParamKey k, int servo, double v) {
    if (std::isfinite(v) && v > 10.0)
      out.push_back({param_key_path(k, servo), (servo ? "servo " + std::to_string(servo) + ": " : std::string()) +
                                                   std::string(param_key(k).name) + " = " + num(v) +
                                                   " kg: heavier than 10 kg (grams typed as kilograms?)"});
  };
  // An inertia against its body's mass and size: every mass point of a body
  // within L of its centre of mass gives each principal moment I <= m L^2
  // (I = sum m_j r_j^2, r_j <= L). L is taken generously (about twice the
  // body's known reach), so a moment above m L^2 is far above any real one:
  // mostly kg mm^2 or g cm^2 typed as kg m^2. Massless bodies are left alone.
  auto inertia = [&](ParamKey k, int servo, const char* body, double m, double size, double I, int component) {
    const double bound = m * size * size;
    if (!(m > 0) || !(size > 0) || !std::isfinite(I) || !(I > bound)) return;
    const std::string unit = " kg m^2";
    out.push_back({param_key_path(k, servo, component),
                   (servo ? "servo " + std::to_string(servo) + ": " : std::string()) + std::string(param_key(k).name) +
                       (component >= 0 ? "[" + std::to_string(component) + "]" : std::string()) + " = " + num(I) +
                       unit + " is " + num(I / bound) + " times m L^2 = " + num(bound) + unit + " of a " +
                       num(m * 1e3) + " g " + body + " of size L = " + mm(size) +
                       " (more than any body of that mass and size has: kg mm^2 or g cm^2 typed as kg m^2?)"});
  };
  auto inertia3 = [&](ParamKey k, const char* body, double m, double size, const Vec3<double>& I) {
    for (int j = 0; j < 3; ++j) inertia(k, 0, body, m, size, I[j], j);
  };
  // An angle within its plausible range (io/ranges.def); beyond the hard
  // range the reader has already refused it.
  auto angle = [&](ParamKey k, int servo, int component, Quantity q, double v) {
    const std::string why = plausibility_warning(q, v);
    if (why.empty()) return;
    out.push_back({param_key_path(k, servo, component),
                   (servo ? "servo " + std::to_string(servo) + ": " : std::string()) + std::string(param_key(k).name) +
                       (component >= 0 ? "[" + std::to_string(component) + "]" : std::string()) + " = " + why});
  };
  length(ParamKey::plate_height, 0, p.plate.height);
  angle(ParamKey::plate_guide_azimuth, 0, -1, Quantity::azimuth, p.plate.guide_azimuth);
  angle(ParamKey::rotor_driver_azimuth, 0, -1, Quantity::azimuth, p.rotor.driver_azimuth);
  {
    // The plate's size: the diameter of its balls' circle.
    double radius = 0;
    for (int i = 0; i < p.servo_count && i < kMaxServos; ++i) radius = std::max(radius, p.servo[i].ball.norm());
    inertia3(ParamKey::plate_inertia, "plate", p.plate.mass, 2 * radius, p.plate.inertia);
  }
  mass(ParamKey::plate_mass, 0, p.plate.mass);
  for (int i = 0; i < p.servo_count && i < kMaxServos; ++i) {
    const ServoDescription<double>& s = p.servo[i];
    vec(ParamKey::servo_pivot, i + 1, s.pivot);
    vec(ParamKey::servo_arm, i + 1, s.arm);
    vec(ParamKey::servo_ball, i + 1, s.ball);
    length(ParamKey::servo_rod, i + 1, s.rod);
    mass(ParamKey::servo_mass, i + 1, s.mass);
    mass(ParamKey::servo_rod_mass, i + 1, s.rod_mass);
    angle(ParamKey::servo_travel, i + 1, 0, Quantity::servo, s.travel_min);
    angle(ParamKey::servo_travel, i + 1, 1, Quantity::servo, s.travel_max);
    // The arm: twice the farther of its ball and its centre of mass from the pivot.
    inertia(ParamKey::servo_inertia, i + 1, "servo arm", s.mass, 2 * std::max(s.arm.norm(), s.com.norm()), s.inertia,
            -1);
    // The arm's centre of mass within its reach: at most twice the arm's length from the pivot.
    const double reach = s.arm.norm();
    if (std::isfinite(reach) && reach > 0 && s.com.norm() > 2 * reach)
      out.push_back({param_key_path(ParamKey::servo_com, i + 1),
                     "servo " + std::to_string(i + 1) + ": the arm's centre of mass is " + num(s.com.norm()) +
                         " m from its pivot on a " + mm(reach) + " arm"});
  }
  const RotorDescription<double>& r = p.rotor;
  length(ParamKey::rotor_hub_height, 0, r.hub_height);
  mass(ParamKey::rotor_ring_mass, 0, r.ring_mass);
  // The ring: the diameter of its balls' circle; a grip: twice the farther of
  // its horn and its centre of mass from the hub; a blade: twice its centre of
  // mass's distance from the hub (its mass spreads from the hub to about twice
  // that, so no point is farther than that distance from its centre of mass),
  // at least twice the horn's.
  inertia3(ParamKey::rotor_ring_inertia, "ring", r.ring_mass, 2 * r.blade.ring_ball.norm(), r.ring_inertia);
  inertia3(ParamKey::blade_grip_inertia, "grip", r.blade.grip_mass,
           2 * std::max(r.blade.horn.norm(), r.blade.grip_com.norm()), r.blade.grip_inertia);
  inertia3(ParamKey::blade_blade_inertia, "blade", r.blade.blade_mass,
           2 * std::max(r.blade.blade_com.norm(), r.blade.horn.norm()), r.blade.blade_inertia);
  vec(ParamKey::blade_horn, 0, r.blade.horn);
  vec(ParamKey::blade_ring_ball, 0, r.blade.ring_ball);
  length(ParamKey::blade_link, 0, r.blade.link);
  mass(ParamKey::blade_link_mass, 0, r.blade.link_mass);
  mass(ParamKey::blade_grip_mass, 0, r.blade.grip_mass);
  mass(ParamKey::blade_blade_mass, 0, r.blade.blade_mass);
  // A grip's centre of mass within a few horn lengths of the hub; a blade's within 2 m.
  const double horn = r.blade.horn.norm();
  if (std::isfinite(horn) && horn > 0 && r.blade.grip_com.norm() > 10 * horn)
    out.push_back({param_key_path(ParamKey::blade_grip_com),
                   "the grip's centre of mass is " + num(r.blade.grip_com.norm()) + " m from the hub with a " +
                       mm(horn) + " horn"});
  if (r.blade.blade_com.norm() > 2.0)
    out.push_back({param_key_path(ParamKey::blade_blade_com),
                   "the blade's centre of mass is " + num(r.blade.blade_com.norm()) + " m from the hub"});
  return out;
}

}  // namespace swashplate
