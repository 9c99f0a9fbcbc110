// The mechanism as MJCF XML at its design state (io/mjcf.hpp, docs/drawing.md).
#include "swashplate/io/mjcf.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "swashplate/core/geometry.hpp"
#include "swashplate/core/mechanism_points.hpp"
#include "swashplate/core/model.hpp"
#include "swashplate/io/numbers.hpp"

namespace swashplate {

namespace {

using V = Vec3<double>;
using M = Mat3<double>;

std::string num(double v) { return format_machine(v); }
std::string vec(const V& v) { return num(v[0]) + " " + num(v[1]) + " " + num(v[2]); }

// A body's mass data about its centre of mass, in the (world-parallel) body frame.
struct Inertial {
  double mass = 0;
  V com = V::Zero();  // from the body's origin
  M tensor = M::Zero();
};

// <inertial> with fullinertia = (Ixx, Iyy, Izz, Ixy, Ixz, Iyz).
std::string inertial(const Inertial& in) {
  const M& I = in.tensor;
  return "<inertial pos=\"" + vec(in.com) + "\" mass=\"" + num(in.mass) + "\" fullinertia=\"" + num(I(0, 0)) + " " +
         num(I(1, 1)) + " " + num(I(2, 2)) + " " + num(I(0, 1)) + " " + num(I(0, 2)) + " " + num(I(1, 2)) + "\"/>";
}

// A point mass of radius r (a small sphere), for stand-ins.
Inertial point(double mass, const V& at, double r) {
  return {mass, at, M::Identity() * (0.4 * mass * r * r)};
}

// A uniform slender bar from the body's origin along `span`: m l^2 / 12
// across it, 1e-3 of that along it (see io/mjcf.hpp).
Inertial bar(double mass, const V& span) {
  const double l2 = span.squaredNorm();
  const V e = span.normalized();
  const double I = mass * l2 / 12;
  return {mass, span / 2, I * (M::Identity() - e * e.transpose()) + 1e-3 * I * e * e.transpose()};
}

// The shift of a tensor about a centre of mass to another point at offset d from it.
M parallel_axis(double mass, const V& d) { return mass * (d.squaredNorm() * M::Identity() - d * d.transpose()); }

V normal_to(const V& e, const V& hint) {
  V n = e.cross(hint);
  if (n.norm() < 0.1 * hint.norm()) n = e.cross(std::abs(e[0]) < 0.9 ? V::UnitX() : V::UnitZ());
  return n.normalized();
}

struct Writer {
  std::string out;
  int depth = 0;
  void line(const std::string& s) { out += std::string(std::size_t(2 * depth), ' ') + s + "\n"; }
  void open(const std::string& s) {
    line(s);
    ++depth;
  }
  void close(const std::string& s) {
    --depth;
    line(s);
  }
};

std::string capsule(const V& a, const V& b, double r, const char* rgba) {
  return "<geom type=\"capsule\" fromto=\"" + vec(a) + " " + vec(b) + "\" size=\"" + num(r) + "\" rgba=\"" + rgba +
         "\"/>";
}
std::string site(const std::string& name, const V& at, double r) {
  return "<site name=\"" + name + "\" pos=\"" + vec(at) + "\" size=\"" + num(r) + "\"/>";
}
// Two hinges normal to the bar `e` at the body's origin: a universal joint.
void universal(Writer& w, const std::string& name, const V& e, const V& hint) {
  const V n1 = normal_to(e.normalized(), hint), n2 = e.normalized().cross(n1);
  w.line("<joint name=\"" + name + "_u1\" type=\"hinge\" axis=\"" + vec(n1) + "\"/>");
  w.line("<joint name=\"" + name + "_u2\" type=\"hinge\" axis=\"" + vec(n2) + "\"/>");
}

// What every part of the file needs: the description, the options, the
// model and its points at the design state, and the drawing sizes.
struct Scene {
  const Params& p;
  const MjcfOptions& o;
  const Model<double>& m;
  const MechanismPoints<double>& pts;
  bool mass;               // the description's mass data is used
  double stand_in;         // the mass of a body that has none
  double scale, thin, ball;  // drawing sizes
  int n, nb;
  V O, Q;                  // plate and hub centres
};

// The header: compiler, option (timestep, gravity, solver), defaults.
void write_header(Writer& w, const Scene& sc) {
  const Params& p = sc.p;
  const MjcfOptions& o = sc.o;
  const Model<double>& m = sc.m;
  const bool mass = sc.mass;
  const double thin = sc.thin;
  const V Q = sc.Q;
  w.line("<!-- " + o.model_name +
         ": a swashplate mechanism written by swashplate (docs/drawing.md) at its design state; SI units, "
         "{0} frame: X nose, Y up the shaft, Z right -->");
  w.open("<mujoco model=\"" + o.model_name + "\">");
  w.line("<compiler angle=\"radian\" inertiafromgeom=\"false\"/>");
  w.line("<option timestep=\"" + num(o.timestep) + "\" gravity=\"0 " + num(mass ? -p.gravity : 0.0) +
         " 0\" integrator=\"" + o.integrator + "\" tolerance=\"" + num(o.solver_tolerance) + "\" iterations=\"" +
         std::to_string(o.solver_iterations) + "\"/>");
  w.line("<size njmax=\"200\" nconmax=\"10\"/>");
  w.open("<default>");
  w.line("<geom contype=\"0\" conaffinity=\"0\"/>");
  const std::string soft = "solref=\"" + num(o.constraint_time) + " " + num(o.constraint_damping) + "\" solimp=\"" +
                           num(o.impedance) + " " + num(o.impedance) + " " + num(o.impedance_width) + "\"";
  w.line("<equality " + soft + "/>");
  w.close("</default>");

  w.open("<worldbody>");
  w.line("<light pos=\"0 " + num(4 * Q[1]) + " " + num(4 * Q[1]) + "\" dir=\"0 -1 -1\"/>");
  w.line(capsule(V::Zero(), Q + V(0, 0.25 * m.rotor.hub_height, 0), thin * 1.5, "0.5 0.5 0.5 1"));
}

// Servo i's arm (a hinge at its pivot) and its pushrod (a universal joint at
// the arm's ball), with their mass data or stand-ins.
void write_servo(Writer& w, const Scene& sc, int i) {
  const Params& p = sc.p;
  const MjcfOptions& o = sc.o;
  const Model<double>& m = sc.m;
  const MechanismPoints<double>& pts = sc.pts;
  const bool mass = sc.mass;
  const double stand_in = sc.stand_in, thin = sc.thin, ball = sc.ball;
  const ServoDescription<double>& d = p.servo[i];
  const ServoPoints<double>& sp = pts.servo[i];
  const ServoModel<double>& sm = m.servo[i];
  const std::string id = std::to_string(i + 1);
  const V A = sp.pivot, C = sp.arm_ball, B = sp.plate_ball, a = sp.axis;
  w.open("<body name=\"servo" + id + "_arm\" pos=\"" + vec(A) + "\">");
  Inertial arm;
  const double cr = std::cos(sm.phi_ref), sr = std::sin(sm.phi_ref);
  const V com = geom::to_world(m, V(sm.centre_m + cr * sm.u_m + sr * sm.w_m));
  arm.mass = mass && d.mass > 0 ? d.mass : stand_in;
  arm.com = mass && d.mass > 0 ? V(com - A) : V((C - A) / 2);
  double Ia = mass ? d.inertia : 0.0;
  if (!(Ia > 0)) Ia = arm.mass * (C - sp.centre).squaredNorm() / 12;
  arm.tensor = Ia * a * a.transpose() + 0.6 * Ia * (M::Identity() - a * a.transpose());
  w.line(inertial(arm));
  w.line("<joint name=\"servo" + id + "\" type=\"hinge\" axis=\"" + vec(a) + "\" ref=\"" + num(sm.phi_ref) +
         "\" limited=\"true\" range=\"" + num(d.travel_min) + " " + num(d.travel_max) + "\" damping=\"" +
         num(o.servo_damping) + "\"/>");
  w.line(capsule(-0.4 * (C - sp.centre).norm() * a, 0.4 * (C - sp.centre).norm() * a, thin, "0.2 0.2 0.2 1"));
  w.line(capsule(sp.centre - A, C - A, thin * 1.4, "0.8 0.3 0.1 1"));
  w.line(site("A" + id, V::Zero(), ball));
  w.line(site("C" + id, C - A, ball));
  w.open("<body name=\"pushrod" + id + "\" pos=\"" + vec(C - A) + "\">");
  w.line(inertial(bar(mass && d.rod_mass > 0 ? d.rod_mass : stand_in, B - C)));
  universal(w, "pushrod" + id, B - C, a);
  w.line(capsule(V::Zero(), B - C, thin, "0.7 0.7 0.7 1"));
  w.close("</body>");
  w.close("</body>");
}

// The plate (slide, two tilts and the yaw the guide holds) and the ring in it.
void write_plate(Writer& w, const Scene& sc) {
  const Params& p = sc.p;
  const Model<double>& m = sc.m;
  const MechanismPoints<double>& pts = sc.pts;
  const bool mass = sc.mass;
  const double stand_in = sc.stand_in, thin = sc.thin, ball = sc.ball;
  const int n = sc.n, nb = sc.nb;
  const V O = sc.O;
  const double psi_g = p.plate.guide_azimuth;
  const V ez_g = geom::rotate_y(V(V::UnitZ()), std::cos(psi_g), std::sin(psi_g));
  const V ex_g = geom::rotate_y(V(V::UnitX()), std::cos(psi_g), std::sin(psi_g));
  const double r_plate = pts.plate_radius, r_ring = pts.ring_radius;
  w.open("<body name=\"plate\" pos=\"" + vec(O) + "\">");
  {
    Inertial in;
    const bool has = mass && p.plate.mass > 0;
    in.mass = has ? p.plate.mass : stand_in;
    in.tensor = has ? M(p.plate.inertia.asDiagonal()) : M(V(0.25, 0.5, 0.25).asDiagonal() * in.mass * r_plate * r_plate);
    w.line(inertial(in));
  }
  w.line("<joint name=\"plate_h\" type=\"slide\" axis=\"0 1 0\"/>");
  w.line("<joint name=\"plate_alpha\" type=\"hinge\" axis=\"" + vec(ez_g) + "\"/>");
  w.line("<joint name=\"plate_beta\" type=\"hinge\" axis=\"" + vec(ex_g) + "\"/>");
  w.line("<joint name=\"plate_yaw\" type=\"hinge\" axis=\"0 1 0\"/>");
  w.line("<geom type=\"cylinder\" size=\"" + num(r_plate) + " " + num(thin) +
         "\" zaxis=\"0 1 0\" rgba=\"0.6 0.6 0.7 0.6\"/>");
  w.line(site("O'", V::Zero(), ball));
  for (int i = 0; i < n; ++i) w.line(site("B" + std::to_string(i + 1), pts.servo[i].plate_ball - O, ball));
  w.line(site("G", pts.guide_point - O, ball));
  w.open("<body name=\"ring\" pos=\"0 0 0\">");
  {
    Inertial in;
    const bool has = mass && p.rotor.ring_mass > 0;
    in.mass = has ? p.rotor.ring_mass : stand_in;
    in.tensor =
        has ? M(p.rotor.ring_inertia.asDiagonal()) : M(V(0.25, 0.5, 0.25).asDiagonal() * in.mass * r_ring * r_ring);
    w.line(inertial(in));
  }
  w.line("<joint name=\"ring\" type=\"hinge\" axis=\"0 1 0\"/>");
  const double y_ring = nb > 0 ? (pts.blade[0].ring_ball - O)[1] : 0.0;
  w.line("<geom type=\"cylinder\" pos=\"0 " + num(y_ring) + " 0\" size=\"" + num(r_ring) + " " + num(thin) +
         "\" zaxis=\"0 1 0\" rgba=\"0.6 0.4 0.2 0.6\"/>");
  for (int k = 0; k < nb; ++k) w.line(site("D" + std::to_string(k + 1), pts.blade[k].ring_ball - O, ball));
  if (m.rotor.ring_yaw == RingYaw::driver) w.line(site("P", pts.driver_point - O, ball));
  w.close("</body>");
  w.close("</body>");
}

// Each grip with its blade (welded to it) as one body's mass data, into
// grip[k]; returns the rotor's inertia about the shaft (Y0 through Q), with
// the hub's stand-in.
double grip_inertials(const Scene& sc, Inertial (&grip)[kMaxBlades]) {
  const BladeDescription<double>& bd = sc.p.rotor.blade;
  const MechanismPoints<double>& pts = sc.pts;
  const bool mass = sc.mass;
  const double stand_in = sc.stand_in, scale = sc.scale;
  const int nb = sc.nb;
  double rotor_inertia = 0.4 * stand_in * (0.1 * scale) * (0.1 * scale);  // the hub's stand-in
  for (int k = 0; k < nb; ++k) {
    const M& R = pts.blade[k].grip;
    const double mg = mass ? bd.grip_mass : 0.0, mb = mass ? bd.blade_mass : 0.0;
    const V cg = R * bd.grip_com, cb = R * bd.blade_com;
    const M Ig = R * M(bd.grip_inertia.asDiagonal()) * R.transpose();
    const M Ib = R * M(bd.blade_inertia.asDiagonal()) * R.transpose();
    Inertial& in = grip[k];
    if (mg + mb > 0) {
      in.mass = mg + mb;
      in.com = (mg * cg + mb * cb) / in.mass;
      in.tensor = Ig + Ib + parallel_axis(mg, cg - in.com) + parallel_axis(mb, cb - in.com);
    } else {
      in.mass = stand_in;
      in.com = cg;
      in.tensor = mass && (Ig + Ib).trace() > 0 ? M(Ig + Ib) : M(M::Identity() * (0.4 * stand_in * scale * scale));
    }
    // About the shaft (Y0 through Q): its I_yy plus its mass at its CoM's radius.
    rotor_inertia += in.tensor(1, 1) + in.mass * (in.com[0] * in.com[0] + in.com[2] * in.com[2]);
  }
  return rotor_inertia;
}

// The hub (the rotor's hinge, damped by the rotor bandwidth), each grip with
// its pitch link, and a driver ring's slider.
void write_rotor(Writer& w, const Scene& sc, const Inertial (&grip)[kMaxBlades], double rotor_inertia) {
  const BladeDescription<double>& bd = sc.p.rotor.blade;
  const MjcfOptions& o = sc.o;
  const Model<double>& m = sc.m;
  const MechanismPoints<double>& pts = sc.pts;
  const bool mass = sc.mass;
  const double stand_in = sc.stand_in, scale = sc.scale, thin = sc.thin, ball = sc.ball;
  const int nb = sc.nb;
  const V Q = sc.Q;
  w.open("<body name=\"hub\" pos=\"" + vec(Q) + "\">");
  w.line(inertial(point(stand_in, V::Zero(), 0.1 * scale)));
  w.line("<joint name=\"rotor\" type=\"hinge\" axis=\"0 1 0\" damping=\"" + num(2 * rotor_inertia * o.rotor_bandwidth) +
         "\"/>");
  w.line("<geom type=\"sphere\" size=\"" + num(2 * ball) + "\" rgba=\"0.5 0.5 0.5 1\"/>");
  w.line(site("Q", V::Zero(), ball));
  for (int k = 0; k < nb; ++k) {
    const BladePoints<double>& b = pts.blade[k];
    const std::string id = std::to_string(k + 1);
    w.open("<body name=\"grip" + id + "\" pos=\"0 0 0\">");
    w.line(inertial(grip[k]));
    const double theta = b.pitch;
    w.line("<joint name=\"blade" + id + "\" type=\"hinge\" axis=\"" + vec(b.axis) + "\" ref=\"" + num(theta) + "\"/>");
    const V E = b.horn_ball - Q, foot = E.dot(b.axis) * b.axis;
    const double length = std::max({1.6 * std::abs(E.dot(b.axis)), 1.2 * E.norm(), 0.8 * scale});
    // The grip's capsule along the blade's outward direction s u_k (a cw
    // rotor's feathering axis points inward: docs/model.md 3.9).
    w.line(capsule(V::Zero(), length * b.span, thin * 1.6, "0.2 0.4 0.8 1"));
    w.line(capsule(foot, E, thin, "0.2 0.4 0.8 1"));
    w.line(site("E" + id, E, ball));
    w.open("<body name=\"link" + id + "\" pos=\"" + vec(E) + "\">");
    const V DE = b.ring_ball - b.horn_ball;
    w.line(inertial(bar(mass && bd.link_mass > 0 ? bd.link_mass : stand_in, DE)));
    universal(w, "link" + id, DE, b.axis);
    w.line(capsule(V::Zero(), DE, thin, "0.7 0.7 0.7 1"));
    w.close("</body>");
    w.close("</body>");
  }
  if (m.rotor.ring_yaw == RingYaw::driver) {
    // The slider of the driver: free along Y0 and the hub's radial(psi_d), pinned to the ring's point.
    w.open("<body name=\"driver\" pos=\"" + vec(pts.driver_point - Q) + "\">");
    w.line(inertial(point(stand_in, V::Zero(), 0.1 * scale)));
    w.line("<joint name=\"driver_y\" type=\"slide\" axis=\"0 1 0\"/>");
    w.line("<joint name=\"driver_r\" type=\"slide\" axis=\"" + vec(pts.driver_radial) + "\"/>");
    w.line("<geom type=\"box\" size=\"" + num(ball) + " " + num(3 * ball) + " " + num(ball) +
           "\" rgba=\"0.1 0.1 0.1 1\"/>");
    w.close("</body>");
  }
  w.close("</body>");
  w.close("</worldbody>");
}

// The closures (pushrods to the plate, links to the ring), the guide, the
// ring's yaw, and the actuators (servo positions, the rotor's speed).
void write_constraints(Writer& w, const Scene& sc, double rotor_inertia) {
  const Params& p = sc.p;
  const MjcfOptions& o = sc.o;
  const Model<double>& m = sc.m;
  const MechanismPoints<double>& pts = sc.pts;
  const int n = sc.n, nb = sc.nb;
  w.open("<equality>");
  for (int i = 0; i < n; ++i) {
    const std::string id = std::to_string(i + 1);
    w.line("<connect name=\"pushrod" + id + "\" body1=\"pushrod" + id + "\" body2=\"plate\" anchor=\"" +
           vec(pts.servo[i].plate_ball - pts.servo[i].arm_ball) + "\"/>");
  }
  for (int k = 0; k < nb; ++k) {
    const std::string id = std::to_string(k + 1);
    w.line("<connect name=\"link" + id + "\" body1=\"link" + id + "\" body2=\"ring\" anchor=\"" +
           vec(pts.blade[k].ring_ball - pts.blade[k].horn_ball) + "\"/>");
  }
  w.line("<joint name=\"guide\" joint1=\"plate_yaw\" polycoef=\"0 0 0 0 0\"/>");
  if (m.rotor.ring_yaw == RingYaw::driver)
    w.line("<connect name=\"driver\" body1=\"driver\" body2=\"ring\" anchor=\"0 0 0\"/>");
  else
    w.line("<joint name=\"ring_yaw\" joint1=\"ring\" joint2=\"rotor\" polycoef=\"0 1 0 0 0\"/>");
  w.close("</equality>");

  w.open("<actuator>");
  for (int i = 0; i < n; ++i) {
    const std::string id = std::to_string(i + 1);
    w.line("<position name=\"servo" + id + "\" joint=\"servo" + id + "\" kp=\"" + num(o.servo_kp) +
           "\" ctrllimited=\"true\" ctrlrange=\"" + num(p.servo[i].travel_min) + " " + num(p.servo[i].travel_max) +
           "\" forcelimited=\"false\"/>");
  }
  w.line("<position name=\"rotor\" joint=\"rotor\" kp=\"" + num(rotor_inertia * o.rotor_bandwidth * o.rotor_bandwidth) +
         "\"/>");
  w.close("</actuator>");
  w.close("</mujoco>");
}

}  // namespace

Status<double> write_mjcf(const Params& p, const MjcfOptions& o, std::string& xml) {
  const Model<double> m(p);
  if (!m.valid) {
    Model<double> probe{ModelNoInit{}};
    return build_model(p, probe);
  }
  MechanismPoints<double> pts;
  const Status<double> s = mechanism_points(m, PlatePose<double>{}, m.phi_ref, 0.0, Closure::exact, pts);
  if (!s) return s;
  const double scale = std::max(pts.plate_radius, 1e-3);
  const Scene sc{p, o, m, pts, p.has_mass_data, o.stand_in_mass, scale, 0.025 * scale, 0.045 * scale,
                 m.servo_count, m.rotor.blades, pts.plate_centre, pts.hub_centre};
  Writer w;
  write_header(w, sc);
  for (int i = 0; i < sc.n; ++i) write_servo(w, sc, i);
  write_plate(w, sc);
  Inertial grip[kMaxBlades];
  const double rotor_inertia = grip_inertials(sc, grip);
  write_rotor(w, sc, grip, rotor_inertia);
  write_constraints(w, sc, rotor_inertia);
  xml = std::move(w.out);
  return Status<double>::success();
}

}  // namespace swashplate
