// The Simbody reference of the swashplate (simbody_model.hpp,
// docs/reference_simbody.md).
//
// Every body, joint and closure is taken from the mechanism's description
// (docs/model.md's points and axes, read from swashplate::Params); nothing of the
// project's closed-form kinematics is used here, nor its guide frame or its
// orientation formulas: the plate is on a general gimbal held by a guide
// constraint, the ring on a pin held by a driver constraint (or driven), and
// Simbody assembles them.
//
// Two Simbody systems are built from the same bodies, in the same order (so
// their q and u have the same layout):
//  - the servo-driven one (the mechanism as it runs: servo angles and theta_t
//    prescribed, everything else follows), which gives the pose, the pitches,
//    the servo torques and tau_t;
//  - the pose-driven one (the plate's slider and gimbal prescribed along the
//    pose the first found, every servo arm free on its pushrod, no guide: the
//    gimbal's third angle is prescribed instead), whose motion forces on the
//    slider and the gimbal are the generalised force the servos must apply to
//    the pose, J^T tau, for any number of servos.
//
// Build notes (CMakeLists.txt): Debian's Simbody is compiled without NDEBUG
// and objects that include its headers with -DNDEBUG are known to crash when
// a State is copied, so this file is compiled with -UNDEBUG; and Simbody
// 3.7's index types make operator== ambiguous under C++20, so the target is
// C++17 (this file needs nothing newer).
#include "swashplate/reference/simbody_model.hpp"

#include <Simbody.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <sstream>
#include <stdexcept>

namespace swashplate::reference {
namespace {

using SimTK::Mat33;
using SimTK::MobilizedBody;
using SimTK::Real;
using SimTK::Rotation;
using SimTK::Stage;
using SimTK::Transform;
using SimTK::UnitVec3;
using V = SimTK::Vec3;

// Simbody's pi, not the library's: the reference shares no code with the
// library, constants included.
const double kPi = SimTK::Pi;

// Largest closure-rate residuals evaluate() accepts (the velocity and
// acceleration constraints are linear: Simbody meets them to round-off).
constexpr double kVelocityTolerance = 1e-10;     // m/s
constexpr double kAccelerationTolerance = 1e-7;  // m/s^2

// Largest servo-angle step of the continuation from the design pose (rad).
constexpr double kWalkStep = 0.05;

// One prescribed coordinate set (up to 3 q) with its first two derivatives.
struct Coord {
  double q[3] = {0, 0, 0}, qd[3] = {0, 0, 0}, qdd[3] = {0, 0, 0};
};

// The values the prescribed Motions and the blade-moment force read.
struct Drive {
  Coord phi[kMaxServos];  // servo angles
  Coord azimuth;          // theta_t (hub, and the `relative` ring)
  Coord lift;             // h (pose-driven system)
  Coord gimbal;           // alpha, beta, yaw (pose-driven system)
  double moment[kMaxBlades] = {0, 0, 0, 0, 0, 0, 0, 0};
};

// A mobilizer whose nq coordinates follow a Coord of the drive. The values do
// not depend on time: evaluate() changes the drive and then invalidates the
// state's Time stage, so they are re-read.
class DrivenCoordinate final : public SimTK::Motion::Custom::Implementation {
 public:
  DrivenCoordinate(const Coord* c, int nq) : c_(c), nq_(nq) {}
  SimTK::Motion::Level getLevel(const SimTK::State&) const override { return SimTK::Motion::Position; }
  void calcPrescribedPosition(const SimTK::State&, int nq, Real* q) const override {
    SimTK_ASSERT_ALWAYS(nq == nq_, "DrivenCoordinate: wrong number of q");
    for (int k = 0; k < nq; ++k) q[k] = c_->q[k];
  }
  void calcPrescribedPositionDot(const SimTK::State&, int nq, Real* qd) const override {
    for (int k = 0; k < nq; ++k) qd[k] = c_->qd[k];
  }
  void calcPrescribedPositionDotDot(const SimTK::State&, int nq, Real* qdd) const override {
    for (int k = 0; k < nq; ++k) qdd[k] = c_->qdd[k];
  }

 private:
  const Coord* c_;
  int nq_;
};

// The blade pitching moments: body torques M_k u_k on the grips, u_k the
// grip's feathering axis (fixed in the grip). Applied by the air, so no
// reaction on the hub.
class BladeMomentForce final : public SimTK::Force::Custom::Implementation {
 public:
  BladeMomentForce(const Drive* d, std::vector<MobilizedBody> grips, const V& axis)
      : d_(d), grip_(std::move(grips)), axis_(axis) {}
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces, SimTK::Vector_<V>&,
                 SimTK::Vector&) const override {
    for (std::size_t k = 0; k < grip_.size(); ++k) {
      const V u = grip_[k].getBodyRotation(s) * axis_;
      grip_[k].applyBodyTorque(s, d_->moment[k] * u, body_forces);
    }
  }
  Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  const Drive* d_;
  std::vector<MobilizedBody> grip_;
  V axis_;
};

V vec(const swashplate::Vec3<double>& e) { return V(e[0], e[1], e[2]); }

// radial(psi) = Ry(psi) e_x = (cos psi, 0, -sin psi): the horizontal direction at azimuth psi.
V radial(double psi) { return V(std::cos(psi), 0, -std::sin(psi)); }
// The normal of the vertical plane through the shaft at azimuth psi: Ry(psi) e_z.
V plane_normal(double psi) { return V(std::sin(psi), 0, std::cos(psi)); }
Rotation Ry(double a) { return Rotation(a, SimTK::YAxis); }

// A frame given by the columns of its rotation matrix.
Rotation columns(const V& x, const V& y, const V& z) {
  Mat33 m;
  for (int r = 0; r < 3; ++r) m(r, 0) = x[r], m(r, 1) = y[r], m(r, 2) = z[r];
  return Rotation(m, true);
}

// A frame whose z is `z` (x, y any completion).
Rotation frame_z(const V& z) { return Rotation(UnitVec3(z), SimTK::ZAxis); }

// A frame whose z is the unit `d` and whose x is `a` made normal to it (for a
// Universal whose first axis should be as close to `a` as possible).
Rotation frame_zx(const V& d, const V& a) {
  const UnitVec3 z(d);
  V x = a - SimTK::dot(a, z) * z;
  if (x.norm() < 1e-9) x = z.perp().asVec3();
  const UnitVec3 ux(x);
  return columns(ux, SimTK::cross(z, ux), z);
}

// Mass properties from a mass, a CoM station (body frame) and the inertia
// about the CoM (body frame). Simbody stores inertia per unit mass, so a
// body with zero mass but non-zero inertia (the blade of Table 1) gets
// SimbodyMechanism::kTinyMass.
SimTK::MassProperties mass_properties(double m, const V& com, const Mat33& central) {
  const bool no_inertia = central.norm() == 0;
  if (m == 0 && no_inertia) return SimTK::MassProperties(0, V(0), SimTK::Inertia(0));
  if (m == 0) m = SimbodyMechanism::kTinyMass;
  return SimTK::MassProperties(m, com, SimTK::Inertia(central).shiftFromMassCenter(com, m));
}
Mat33 diagonal(const V& d) {
  Mat33 m(0);
  for (int k = 0; k < 3; ++k) m(k, k) = d[k];
  return m;
}

std::string what_of(const std::exception& e) {
  std::string w = e.what();
  if (w.size() > 600) w.resize(600);
  return w;
}

std::string num(double x) {
  std::ostringstream o;
  o.precision(3);
  o << x;
  return o.str();
}

// A loop closure: |p_b - p_a| = length (rod), p_b = p_a (ball), or the point
// p_b of body b in the plane through body a's origin normal to a's `pa` (plane).
struct Closure {
  enum Kind { rod, ball, plane } kind;
  std::string name;
  MobilizedBody a;
  V pa;
  MobilizedBody b;
  V pb;
  double length;
  SimTK::Constraint constraint;
  bool link = false;  // a pitch link (the rotating side's loops, one per blade)
};

// Residual of a closure and its first two time derivatives (the latter once
// the state is realized that far), from station kinematics.
void closure_residual(const Closure& c, const SimTK::State& s, double& pos, double& vel, double& acc) {
  const Stage stage = s.getSystemStage();
  const bool v_ok = stage >= Stage::Velocity, a_ok = stage >= Stage::Acceleration;
  pos = vel = acc = 0;
  if (c.kind == Closure::plane) {
    // e = n . (p - o), n = R_a pa, o = a's origin.
    const V n = c.a.getBodyRotation(s) * c.pa;
    const V r = c.b.findStationLocationInGround(s, c.pb) - c.a.getBodyOriginLocation(s);
    pos = SimTK::dot(n, r);
    if (v_ok) {
      const V w = c.a.getBodyAngularVelocity(s);
      const V nd = SimTK::cross(w, n);
      const V rd = c.b.findStationVelocityInGround(s, c.pb) - c.a.getBodyOriginVelocity(s);
      vel = SimTK::dot(nd, r) + SimTK::dot(n, rd);
      if (a_ok) {
        const V al = c.a.getBodyAngularAcceleration(s);
        const V ndd = SimTK::cross(al, n) + SimTK::cross(w, nd);
        const V rdd = c.b.findStationAccelerationInGround(s, c.pb) - c.a.getBodyOriginAcceleration(s);
        acc = SimTK::dot(ndd, r) + 2 * SimTK::dot(nd, rd) + SimTK::dot(n, rdd);
      }
    }
    return;
  }
  const V d = c.b.findStationLocationInGround(s, c.pb) - c.a.findStationLocationInGround(s, c.pa);
  V v(0), a(0);
  if (v_ok) v = c.b.findStationVelocityInGround(s, c.pb) - c.a.findStationVelocityInGround(s, c.pa);
  if (a_ok) a = c.b.findStationAccelerationInGround(s, c.pb) - c.a.findStationAccelerationInGround(s, c.pa);
  if (c.kind == Closure::rod) {
    // |d| = l, d.v = 0, d.a + v.v = 0 (each divided by |d|).
    const double n = d.norm();
    pos = n - c.length;
    vel = SimTK::dot(d, v) / n;
    acc = (SimTK::dot(d, a) + SimTK::dot(v, v)) / n;
  } else {
    pos = d.norm();
    vel = v.norm();
    acc = a.norm();
  }
}

// ------------------------------------------------------------------ one system

struct System {
  enum Mode { servo_driven, pose_driven };

  Mode mode;
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter;
  SimTK::GeneralForceSubsystem forces;

  int n = 3, nb = 2;
  std::vector<MobilizedBody::Pin> arm;
  MobilizedBody::Slider lift;    // h, along Y0
  MobilizedBody::Gimbal plate;   // (alpha, beta, yaw) in the guide's axes
  MobilizedBody::Pin ring, hub;
  std::vector<MobilizedBody::Pin> grip;
  std::vector<MobilizedBody::Weld> blade;
  std::vector<Closure> closures;
  std::vector<std::pair<std::string, MobilizedBody>> named;
  // Stations used by the branch checks, in each body's frame.
  std::vector<V> arm_ball, arm_axis, plate_ball;  // c_i, a_i on arm i; B_i^p on the plate
  V horn, axis;                                   // E^0 and u on every grip
  std::vector<V> ring_ball;                       // Ry(2 pi (k-1)/n_b) D^R on the ring
  V guide_dir, driver_dir;                        // radial(psi_g) on the plate, radial(psi_d) on ring and hub
  SimTK::State fresh;                             // the default State, realized to Model

  System(Mode m, const Params& p, const Drive* d) : mode(m), system(), matter(system), forces(system) {
    build(p, d);
  }
  void build(const Params& p, const Drive* d);
};

// One function although long (about 160 lines): the multibody tree is built
// in Simbody's order, each mobilized body right after its parent and every
// constraint after the bodies it names, and the reference is kept as one
// independent reading of the parameters from top to bottom.
void System::build(const Params& p, const Drive* d) {
  n = p.servo_count;
  nb = p.rotor.blades;
  const V ex(1, 0, 0), ey(0, 1, 0), ez(0, 0, 1);
  MobilizedBody& ground = matter.updGround();
  const double H = p.plate.height;
  const V O0(0, H, 0);                            // O' at the design pose
  const V Q(0, H + p.rotor.hub_height, 0);        // hub centre
  const Rotation R_zy(-SimTK::Pi / 2, SimTK::XAxis);  // maps z to y: a Pin with it turns about y

  // ---- Servo arms: a Pin about a_i through A_i. With F = M = a frame whose
  // z is a_i (F at A_i), the arm turns by Rot(a_i, q): q = phi_i, and the arm's
  // frame has the axes of {0} at phi_i = 0, origin A_i, so its ball is the
  // station c_i and its CoM the station c_i^m.
  for (int i = 0; i < n; ++i) {
    const ServoDescription<double>& sv = p.servo[i];
    const V a = UnitVec3(vec(sv.axis)).asVec3(), c = vec(sv.arm);
    // Only the moment about the axis is given: a slender lever along the
    // arm's part normal to the axis (moment I about a_i and about a_i x lever,
    // 0 along the lever). The axis is fixed, so the other two never matter.
    const UnitVec3 lever(c - SimTK::dot(a, c) * a);
    Mat33 central = sv.inertia * (Mat33(1) - lever.asVec3() * ~lever.asVec3());
    SimTK::Body::Rigid body(mass_properties(sv.mass, vec(sv.com), central));
    const Rotation Ra = frame_z(a);
    arm.push_back(MobilizedBody::Pin(ground, Transform(Ra, vec(sv.pivot)), body, Transform(Ra, V(0))));
    if (mode == servo_driven && i < 3) SimTK::Motion::Custom(arm[i], new DrivenCoordinate(&d->phi[i], 1));
    named.emplace_back("arm" + std::to_string(i + 1), arm[i]);
    arm_ball.push_back(c);
    arm_axis.push_back(a);
    plate_ball.push_back(vec(sv.ball));
  }

  // ---- Plate: O' = (0, H + h, 0). Slider: translation along the x of its
  // frames; F = Rz(pi/2) puts it on Y0.
  const Rotation R_slide(SimTK::Pi / 2, SimTK::ZAxis);
  SimTK::Body::Rigid carrier_body(SimTK::MassProperties(0, V(0), SimTK::Inertia(0)));
  lift = MobilizedBody::Slider(ground, Transform(R_slide, O0), carrier_body, Transform(R_slide, V(0)));
  if (mode == pose_driven) SimTK::Motion::Custom(lift, new DrivenCoordinate(&d->lift, 1));
  // Gimbal: body-fixed x, y, z rotations of its frames. With F = M = Ry(psi_g)
  // (z, x, y) (frame columns: {0}'s z, x, y turned by psi_g), they are the
  // rotations about the guide's vertical plane normal, then the new radial
  // (psi_g), then the new normal: the plate's orientation is
  // Ry(psi_g) Rz(q0) Rx(q1) Ry(q2) Ry(-psi_g) -- docs/model.md's (alpha, beta)
  // and a yaw q2 that nothing in the joint removes: the guide does.
  const double pg = p.plate.guide_azimuth;
  const Rotation R_gimbal = Ry(pg) * columns(ez, ex, ey);
  SimTK::Body::Rigid plate_body(mass_properties(p.plate.mass, V(0), diagonal(vec(p.plate.inertia))));
  plate = MobilizedBody::Gimbal(lift, Transform(R_gimbal, V(0)), plate_body, Transform(R_gimbal, V(0)));
  if (mode == pose_driven) SimTK::Motion::Custom(plate, new DrivenCoordinate(&d->gimbal, 3));
  named.emplace_back("plate", plate);

  // ---- Ring: a Pin on the plate about the plate's normal (its y): ring
  // frame = plate frame turned by q about the normal.
  const RotorDescription<double>& rd = p.rotor;
  SimTK::Body::Rigid ring_body(mass_properties(rd.ring_mass, V(0), diagonal(vec(rd.ring_inertia))));
  ring = MobilizedBody::Pin(plate, Transform(R_zy, V(0)), ring_body, Transform(R_zy, V(0)));
  if (rd.ring_yaw == RingYaw::relative) SimTK::Motion::Custom(ring, new DrivenCoordinate(&d->azimuth, 1));
  named.emplace_back("ring", ring);

  // ---- Hub: turns about +Y0 by theta_t at Q; no mass data.
  SimTK::Body::Rigid hub_body(SimTK::MassProperties(0, V(0), SimTK::Inertia(0)));
  hub = MobilizedBody::Pin(ground, Transform(R_zy, Q), hub_body, Transform(R_zy, V(0)));
  SimTK::Motion::Custom(hub, new DrivenCoordinate(&d->azimuth, 1));

  // ---- Grips on the feathering axes: grip k's frame on the hub is
  // Ry(2 pi (k-1)/n_b) times a frame whose z is u; the Pin turns it about u, so
  // the grip's frame in {0} is Ry(theta_t + 2 pi (k-1)/n_b) Rot(u, theta_k)
  // and every grip carries blade 1's stations (E^0, CoM, u). Blades welded.
  const BladeDescription<double>& bd = rd.blade;
  axis = UnitVec3(vec(bd.feathering_axis)).asVec3();
  horn = vec(bd.horn);
  const Rotation Ru = frame_z(axis);
  for (int k = 0; k < nb; ++k) {
    const double off = 2 * kPi * k / nb;
    SimTK::Body::Rigid grip_body(mass_properties(bd.grip_mass, vec(bd.grip_com), diagonal(vec(bd.grip_inertia))));
    grip.push_back(MobilizedBody::Pin(hub, Transform(Ry(off) * Ru, V(0)), grip_body, Transform(Ru, V(0))));
    named.emplace_back("grip" + std::to_string(k + 1), grip[k]);
    SimTK::Body::Rigid blade_body(
        mass_properties(bd.blade_mass, vec(bd.blade_com), diagonal(vec(bd.blade_inertia))));
    blade.push_back(MobilizedBody::Weld(grip[k], Transform(), blade_body, Transform()));
    named.emplace_back("blade" + std::to_string(k + 1), blade[k]);
    ring_ball.push_back(Ry(off) * vec(bd.ring_ball));
  }

  // ---- Pushrods B_i C_i: the arm's ball c_i to the plate's ball B_i^p.
  for (int i = 0; i < n; ++i) {
    const ServoDescription<double>& sv = p.servo[i];
    const std::string name = "pushrod " + std::to_string(i + 1);
    if (sv.rod_mass > 0) {
      // A uniform slender bar: m l^2/12 across, 0 along (its z). On a
      // Universal at C_i whose z is the rod's direction at the design pose
      // (phi = 0) and whose first axis is the servo axis made normal to it;
      // closed by a Ball at B_i. A bar has no inertia about its own axis, so
      // the spin the Universal removes does no work: this is the ball-ended rod.
      const double m = sv.rod_mass, l = sv.rod, I = m * l * l / 12;
      const V dir = O0 + plate_ball[i] - (vec(sv.pivot) + arm_ball[i]);
      SimTK::Body::Rigid rod_body(mass_properties(m, V(0, 0, l / 2), diagonal(V(I, I, 0))));
      MobilizedBody::Universal rod(arm[i], Transform(frame_zx(dir, arm_axis[i]), arm_ball[i]), rod_body,
                                   Transform());
      SimTK::Constraint::Ball c(rod, V(0, 0, l), plate, plate_ball[i]);
      closures.push_back({Closure::ball, name, rod, V(0, 0, l), plate, plate_ball[i], 0.0, c});
      named.emplace_back("pushrod" + std::to_string(i + 1), rod);
    } else {
      SimTK::Constraint::Rod c(arm[i], arm_ball[i], plate, plate_ball[i], sv.rod);
      closures.push_back({Closure::rod, name, arm[i], arm_ball[i], plate, plate_ball[i], sv.rod, c});
    }
  }

  // ---- Pitch links D_k E_k: grip k's horn E^0 to the ring's ball k.
  for (int k = 0; k < nb; ++k) {
    const std::string name = "pitch link " + std::to_string(k + 1);
    if (bd.link_mass > 0) {
      // As the pushrods: a Universal at E_k (z toward D_k at the design pose,
      // first axis the feathering axis made normal to it), a Ball at D_k.
      const double m = bd.link_mass, l = bd.link, I = m * l * l / 12;
      const V dir = O0 + vec(bd.ring_ball) - (Q + horn);  // blade 1 at the design pose, in its grip's frame
      SimTK::Body::Rigid link_body(mass_properties(m, V(0, 0, l / 2), diagonal(V(I, I, 0))));
      MobilizedBody::Universal link(grip[k], Transform(frame_zx(dir, axis), horn), link_body, Transform());
      SimTK::Constraint::Ball c(link, V(0, 0, l), ring, ring_ball[k]);
      closures.push_back({Closure::ball, name, link, V(0, 0, l), ring, ring_ball[k], 0.0, c, true});
      named.emplace_back("link" + std::to_string(k + 1), link);
    } else {
      SimTK::Constraint::Rod c(grip[k], horn, ring, ring_ball[k], bd.link);
      closures.push_back({Closure::rod, name, grip[k], horn, ring, ring_ball[k], bd.link, c, true});
    }
  }

  // ---- Anti-rotation guide: the plate's point on radial(psi_g) stays in the
  // vertical plane through the shaft at psi_g (normal Ry(psi_g) e_z, through
  // the origin). The pose-driven system prescribes the yaw instead.
  double reach = 0;
  for (int i = 0; i < n; ++i) reach = std::max(reach, plate_ball[i].norm());
  guide_dir = radial(pg);
  if (mode == servo_driven) {
    SimTK::Constraint::PointInPlane c(ground, UnitVec3(plane_normal(pg)), 0, plate, reach * guide_dir);
    closures.push_back({Closure::plane, "guide", ground, plane_normal(pg), plate, reach * guide_dir, 0.0, c});
  }

  // ---- Ring driver: the ring's point on radial(psi_d) stays in the hub's
  // vertical plane at psi_d (through Q, normal Ry(psi_d) e_z in the hub frame),
  // which turns with the hub: the plane at theta_t + psi_d.
  driver_dir = radial(rd.driver_azimuth);
  if (rd.ring_yaw == RingYaw::driver) {
    const double rho = std::max(vec(bd.ring_ball).norm(), 1e-3);
    const V nrm = plane_normal(rd.driver_azimuth);
    SimTK::Constraint::PointInPlane c(hub, UnitVec3(nrm), 0, ring, rho * driver_dir);
    closures.push_back({Closure::plane, "driver", hub, nrm, ring, rho * driver_dir, 0.0, c});
  }

  // ---- Loads: gravity along -Y0, the blade moments.
  SimTK::Force::UniformGravity(forces, matter, V(0, -p.gravity, 0));
  SimTK::Force::Custom(forces, new BladeMomentForce(d, std::vector<MobilizedBody>(grip.begin(), grip.end()), axis));

  system.realizeTopology();
  fresh = system.getDefaultState();
  system.realizeModel(fresh);
}

// The quantity whose sign is a servo's or a blade's assembly branch:
// (B - C) . dC/dphi with dC/dphi = a x (C - A) for a servo (the arm's ball
// moving along the rod or against it), (E - D) . dE/dtheta with
// dE/dtheta = u x (E - Q) for a blade. It is zero at the dead point (rod or
// link tangent to the ball's circle), where the two solutions meet.
double arm_branch(const System& y, const SimTK::State& s, int i) {
  const V C = y.arm[i].findStationLocationInGround(s, y.arm_ball[i]);
  const V A = y.arm[i].getBodyOriginLocation(s);
  const V a = y.arm[i].getBodyRotation(s) * y.arm_axis[i];
  const V B = y.plate.findStationLocationInGround(s, y.plate_ball[i]);
  return SimTK::dot(B - C, SimTK::cross(a, C - A));
}
double horn_branch(const System& y, const SimTK::State& s, int k) {
  const V E = y.grip[k].findStationLocationInGround(s, y.horn);
  const V Q = y.grip[k].getBodyOriginLocation(s);
  const V u = y.grip[k].getBodyRotation(s) * y.axis;
  const V D = y.ring.findStationLocationInGround(s, y.ring_ball[k]);
  return SimTK::dot(E - D, SimTK::cross(u, E - Q));
}

}  // namespace

// ------------------------------------------------------------------ the model

struct SimbodyMechanism::Impl {
  Params p;
  Drive drive;
  std::unique_ptr<System> servo, pose;  // servo-driven and pose-driven systems
  double accuracy = 1e-15;
  double length_scale = 0;  // the longest rod or link (m)
  bool with_pose_force = true;

  std::vector<double> phi_ref;        // servo angles at the design pose
  double pitch_ref = 0;
  std::vector<double> arm_sign, horn_sign;  // branch signs at the design pose
  SimTK::Vector design_q;             // q of the design pose at theta_t = 0
  SimTK::State state;                 // the last assembled state (servo-driven system)

  explicit Impl(const Params& params);

  void set_drive(const reference::State& st);
  double project_positions(System& y, SimTK::State& s, const Closure** which);
  bool assemble_positions(System& y, SimTK::State& s, std::string* error);
  bool assemble(System& y, SimTK::State& s, bool check_branches, std::string* error);
  bool working_branch(const System& y, const SimTK::State& s, std::string* error) const;
  void closure_errors(const System& y, const SimTK::State& s, double& pos, double& vel, double& acc) const;
};

namespace {
void check_params(const Params& p) {
  auto bad = [](const std::string& w) { throw std::invalid_argument("SimbodyMechanism: " + w); };
  if (p.servo_count != 3 && p.servo_count != 4) bad("servo_count must be 3 or 4");
  if (p.rotor.blades < 1 || p.rotor.blades > kMaxBlades) bad("rotor.blades must be 1..8");
  for (int i = 0; i < p.servo_count; ++i) {
    const ServoDescription<double>& s = p.servo[i];
    if (!(s.axis.norm() > 0)) bad("servo " + std::to_string(i + 1) + ": axis of zero length");
    if (!(s.rod > 0)) bad("servo " + std::to_string(i + 1) + ": rod length must be > 0");
    const double along = s.axis.normalized().dot(s.arm);
    if (!((s.arm - along * s.axis.normalized()).norm() > 0))
      bad("servo " + std::to_string(i + 1) + ": arm along its axis");
  }
  if (!(p.rotor.blade.feathering_axis.norm() > 0)) bad("feathering axis of zero length");
  if (!(p.rotor.blade.link > 0)) bad("pitch link length must be > 0");
}

// A description without mass data (kinematics only) still needs masses for
// Simbody to solve the constrained accelerations: the mechanism has no
// degree of freedom left once the servos and theta_t are driven, so any
// stand-in masses give the same motion; the torques are not reported then.
Params with_stand_in_masses(Params q) {
  for (int i = 0; i < q.servo_count; ++i) {
    ServoDescription<double>& s = q.servo[i];
    s.mass = 1e-3, s.com = 0.5 * s.arm, s.inertia = 1e-8, s.rod_mass = 0;
  }
  q.plate.mass = 0.05, q.plate.inertia = {1e-5, 2e-5, 1e-5};
  RotorDescription<double>& r = q.rotor;
  r.ring_mass = 0.05, r.ring_inertia = {1e-5, 2e-5, 1e-5};
  BladeDescription<double>& b = r.blade;
  b.link_mass = 0, b.grip_mass = 0.05, b.grip_com.setZero(), b.grip_inertia = {1e-5, 1e-5, 1e-5};
  b.blade_mass = 0, b.blade_com.setZero(), b.blade_inertia.setZero();
  return q;
}
}  // namespace

SimbodyMechanism::Impl::Impl(const Params& params) : p(params) {
  check_params(p);
  const Params bodies = p.has_mass_data ? p : with_stand_in_masses(p);
  servo = std::make_unique<System>(System::servo_driven, bodies, &drive);
  pose = std::make_unique<System>(System::pose_driven, bodies, &drive);
  for (int i = 0; i < p.servo_count; ++i) length_scale = std::max(length_scale, p.servo[i].rod);
  length_scale = std::max(length_scale, p.rotor.blade.link);

  // The design pose (h = alpha = beta = 0, theta_t = 0) with every arm free:
  // Newton from phi = 0, theta = 0 reaches the working solutions.
  SimTK::State s = pose->fresh;
  std::string why;
  if (!assemble_positions(*pose, s, &why)) throw std::runtime_error("SimbodyMechanism: design pose: " + why);
  for (int i = 0; i < p.servo_count; ++i) {
    phi_ref.push_back(pose->arm[i].getOneQ(s, 0));
    const double b = arm_branch(*pose, s, i);
    if (b == 0) throw std::runtime_error("SimbodyMechanism: servo " + std::to_string(i + 1) + " at its dead point");
    arm_sign.push_back(b > 0 ? 1.0 : -1.0);
  }
  pitch_ref = pose->grip[0].getOneQ(s, 0);
  for (int k = 0; k < p.rotor.blades; ++k) {
    const double b = horn_branch(*pose, s, k);
    if (b == 0) throw std::runtime_error("SimbodyMechanism: horn " + std::to_string(k + 1) + " at its dead point");
    horn_sign.push_back(b > 0 ? 1.0 : -1.0);
  }
  design_q = s.getQ();

  // The same pose in the servo-driven system, with the servos at phi_ref.
  state = servo->fresh;
  state.updQ() = design_q;
  for (int i = 0; i < p.servo_count; ++i) drive.phi[i].q[0] = phi_ref[i];
  if (!assemble_positions(*servo, state, &why))
    throw std::runtime_error("SimbodyMechanism: design pose (servo-driven): " + why);
  servo->system.realize(state, Stage::Position);
}

void SimbodyMechanism::Impl::set_drive(const reference::State& st) {
  for (int i = 0; i < kMaxServos; ++i) {
    drive.phi[i].q[0] = st.phi[i];
    drive.phi[i].qd[0] = st.phi_dot[i];
    drive.phi[i].qdd[0] = st.phi_ddot[i];
  }
  drive.azimuth.q[0] = st.azimuth;
  drive.azimuth.qd[0] = st.azimuth_rate;
  drive.azimuth.qdd[0] = st.azimuth_accel;
  for (int k = 0; k < kMaxBlades; ++k) drive.moment[k] = st.blade_moment[k];
}

void SimbodyMechanism::Impl::closure_errors(const System& y, const SimTK::State& s, double& pos, double& vel,
                                            double& acc) const {
  pos = vel = acc = 0;
  for (const Closure& c : y.closures) {
    double e, ed, edd;
    closure_residual(c, s, e, ed, edd);
    // Written so that a NaN residual propagates (and fails the tolerances).
    if (!(std::abs(e) <= pos)) pos = std::abs(e);
    if (!(std::abs(ed) <= vel)) vel = std::abs(ed);
    if (!(std::abs(edd) <= acc)) acc = std::abs(edd);
  }
}

// The working assembly mode: every servo arm and every horn on the side of
// its dead point it had at the design pose, the plate normal up, the plate's
// guide point on the guide's side of the shaft, the ring's driver point on
// the driver's side. Continuation keeps to it; this guards.
bool SimbodyMechanism::Impl::working_branch(const System& y, const SimTK::State& s, std::string* error) const {
  auto fail = [&](const std::string& w) {
    if (error) *error = "left the working branch: " + w;
    return false;
  };
  for (int i = 0; i < y.n; ++i)
    if (!(arm_branch(y, s, i) * arm_sign[i] > 0))
      return fail("servo " + std::to_string(i + 1) + " arm past its dead point");
  for (int k = 0; k < y.nb; ++k)
    if (!(horn_branch(y, s, k) * horn_sign[k] > 0))
      return fail("horn " + std::to_string(k + 1) + " flipped (past its dead point)");
  const Rotation& Rp = y.plate.getBodyRotation(s);
  if (!(Rp.y()[1] > 0)) return fail("plate upside down");
  if (!(SimTK::dot(Rp * y.guide_dir, y.guide_dir) > 0)) return fail("plate half a turn about the shaft from its guide");
  if (p.rotor.ring_yaw == RingYaw::driver &&
      !(SimTK::dot(y.ring.getBodyRotation(s) * y.driver_dir, y.hub.getBodyRotation(s) * y.driver_dir) > 0))
    return fail("ring half a turn off its driver");
  return true;
}

// Prescribed q from the drive, then the free q onto the closures (Newton,
// Simbody's least-squares projection). Returns the largest closure residual
// after it (m) and which closure has it.
double SimbodyMechanism::Impl::project_positions(System& y, SimTK::State& s, const Closure** which) {
  s.invalidateAll(Stage::Time);  // the drive changed: re-read the Motions
  y.system.realize(s, Stage::Time);
  y.system.prescribeQ(s);
  y.system.realize(s, Stage::Position);
  SimTK::ProjectOptions opt(accuracy);
  opt.setOption(SimTK::ProjectOptions::DontThrow);
  opt.setOption(SimTK::ProjectOptions::UseInfinityNorm);
  opt.setOption(SimTK::ProjectOptions::ForceFullNewton);
  SimTK::ProjectResults res;
  SimTK::Vector no_estimate;
  y.system.projectQ(s, no_estimate, opt, res);
  if (res.getExitStatus() != SimTK::ProjectResults::Succeeded) {
    // A last full-Newton pass from where it stopped (accuracy near round-off).
    opt.setOption(SimTK::ProjectOptions::ForceProjection);
    y.system.projectQ(s, no_estimate, opt, res);
  }
  y.system.realize(s, Stage::Position);
  double worst = 0;
  if (which) *which = nullptr;
  for (const Closure& c : y.closures) {
    if (c.constraint.isDisabled(s)) continue;
    double e, ed, edd;
    closure_residual(c, s, e, ed, edd);
    if (!(std::abs(e) <= worst)) {
      worst = std::abs(e);
      if (which) *which = &c;
    }
  }
  return worst;
}

bool SimbodyMechanism::Impl::assemble_positions(System& y, SimTK::State& s, std::string* error) {
  const SimTK::State start = error ? s : SimTK::State();
  const Closure* which = nullptr;
  const double worst = project_positions(y, s, &which);
  if (worst <= 1e-12 * length_scale) return true;
  if (error) {
    // Which loop cannot close? A least-squares projection spreads the misfit
    // over every closure, so ask Simbody again with parts of them: the
    // servo side alone (every pitch link disabled), then each link alone with it.
    std::string who = which ? which->name : std::string("?");
    double amount = worst;
    SimTK::State t = start;
    for (const Closure& c : y.closures)
      if (c.link) c.constraint.disable(t);
    const Closure* w = nullptr;
    const double side = project_positions(y, t, &w);
    if (!(side <= 1e-12 * length_scale)) {
      who = w ? w->name : who;
      amount = side;
    } else {
      std::string links;
      for (const Closure& c : y.closures) {
        if (!c.link) continue;
        SimTK::State u = t;
        c.constraint.enable(u);
        const double e = project_positions(y, u, nullptr);
        if (!(e <= 1e-12 * length_scale)) {
          links += (links.empty() ? "" : ", ") + c.name;
          amount = std::max(amount, e);
        }
      }
      if (!links.empty()) who = links;
    }
    *error = "position assembly failed: " + who + " cannot close (residual " + num(amount) +
             " m): out of reach, past its dead point";
  }
  return false;
}

bool SimbodyMechanism::Impl::assemble(System& y, SimTK::State& s, bool check_branches, std::string* error) {
  if (!assemble_positions(y, s, error)) return false;
  if (check_branches && !working_branch(y, s, error)) return false;
  y.system.prescribeU(s);
  y.system.realize(s, Stage::Velocity);
  SimTK::ProjectOptions opt(accuracy);
  opt.setOption(SimTK::ProjectOptions::DontThrow);
  opt.setOption(SimTK::ProjectOptions::UseInfinityNorm);
  opt.setOption(SimTK::ProjectOptions::ForceProjection);
  SimTK::ProjectResults res;
  SimTK::Vector no_estimate;
  y.system.projectU(s, no_estimate, opt, res);
  // Simbody 3.7 (Debian) keeps some cache entry stale when a State that was
  // realized to Acceleration is projected again and re-realized: with the
  // previous sample's State reused, the accelerations solved a stale
  // constraint system (Simbody's own acceleration errors looked zero, yet
  // udot differed from a fresh State with the same t, q and u by up to
  // 40 rad/s^2; only the Rod constraints were affected; invalidating down to
  // Instance before the projections did not help). evaluate() therefore
  // starts every sample from a fresh copy of the default State (only the
  // previous q are carried over), and closure_errors() checks the
  // accelerations independently of Simbody's constraint machinery.
  y.system.realize(s, Stage::Acceleration);
  return true;
}

// ------------------------------------------------------------------ public API

SimbodyMechanism::SimbodyMechanism(const Params& p) : impl_(std::make_unique<Impl>(p)) {}
SimbodyMechanism::~SimbodyMechanism() = default;

void SimbodyMechanism::reset() {
  Impl& m = *impl_;
  m.state = m.servo->fresh;
  m.state.updQ() = m.design_q;
  m.servo->system.realize(m.state, Stage::Position);
}

int SimbodyMechanism::servo_count() const { return impl_->p.servo_count; }
int SimbodyMechanism::blades() const { return impl_->p.rotor.blades; }
std::vector<double> SimbodyMechanism::reference_servo_angles() const { return impl_->phi_ref; }
double SimbodyMechanism::reference_pitch() const { return impl_->pitch_ref; }
void SimbodyMechanism::set_assembly_accuracy(double a) { impl_->accuracy = a; }
void SimbodyMechanism::set_pose_force(bool on) { impl_->with_pose_force = on; }

// One function although long (about 170 lines): one sample through
// Simbody's stages in their order (assembly, velocities, accelerations, the
// driving forces, then each body's share) on one realized State, inside the
// one try block that turns Simbody's exceptions into `error`.
bool SimbodyMechanism::evaluate(const State& st, Result& out, std::string* error, Guess guess) {
  Impl& m = *impl_;
  const int n = m.p.servo_count, nb = m.p.rotor.blades;
  const int driven = std::min(n, 3);
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(st.phi[i]) || !std::isfinite(st.phi_dot[i]) || !std::isfinite(st.phi_ddot[i])) {
      if (error) *error = "non-finite state (servo " + std::to_string(i + 1) + ")";
      return false;
    }
  if (!std::isfinite(st.azimuth) || !std::isfinite(st.azimuth_rate) || !std::isfinite(st.azimuth_accel)) {
    if (error) *error = "non-finite state (theta_t)";
    return false;
  }
  for (int k = 0; k < nb; ++k)
    if (!std::isfinite(st.blade_moment[k])) {
      if (error) *error = "non-finite blade moment";
      return false;
    }
  System& y = *m.servo;
  try {
    // Always a fresh State (see assemble()); Guess::previous only lends it
    // the previous sample's q as the starting point of the projection.
    SimTK::State s = y.fresh;
    if (guess == Guess::previous) {
      s.updQ() = m.state.getQ();
    } else {
      // The design pose with the rotor at theta_t: a level plate keeps every
      // pitch at its design value at any azimuth, so only the hub and the
      // ring turn; then walk the driven servos from phi_ref along the
      // straight path in steps of at most kWalkStep.
      s.updQ() = m.design_q;
      y.hub.setOneQ(s, 0, st.azimuth);
      y.ring.setOneQ(s, 0, st.azimuth);
      double span = 0;
      for (int i = 0; i < driven; ++i) span = std::max(span, std::abs(st.phi[i] - m.phi_ref[i]));
      const int steps = std::max(1, int(std::ceil(span / kWalkStep)));
      State walk;
      walk.azimuth = st.azimuth;
      for (int k = 1; k < steps; ++k) {
        for (int i = 0; i < driven; ++i) walk.phi[i] = m.phi_ref[i] + (st.phi[i] - m.phi_ref[i]) * k / steps;
        m.set_drive(walk);
        if (!m.assemble_positions(y, s, error)) return false;
      }
    }
    m.set_drive(st);
    if (!m.assemble(y, s, true, error)) return false;

    Result r;
    r.servo_count = n;
    r.blades = nb;
    // Pose, pitches and their derivatives, straight from the mobilizers
    // (Slider, Gimbal and Pin all have qdot = u).
    r.h = y.lift.getOneQ(s, 0);
    r.alpha = y.plate.getOneQ(s, 0);
    r.beta = y.plate.getOneQ(s, 1);
    r.x_dot[0] = y.lift.getOneU(s, 0);
    r.x_ddot[0] = y.lift.getOneUDot(s, 0);
    for (int k = 0; k < 2; ++k) {
      r.x_dot[k + 1] = y.plate.getOneU(s, k);
      r.x_ddot[k + 1] = y.plate.getOneUDot(s, k);
    }
    for (int k = 0; k < nb; ++k) {
      r.pitch[k] = y.grip[k].getOneQ(s, 0);
      r.pitch_dot[k] = y.grip[k].getOneU(s, 0);
      r.pitch_ddot[k] = y.grip[k].getOneUDot(s, 0);
    }
    for (int i = 0; i < n; ++i) {
      r.phi[i] = y.arm[i].getOneQ(s, 0);
      r.phi_dot[i] = y.arm[i].getOneU(s, 0);
      r.phi_ddot[i] = y.arm[i].getOneUDot(s, 0);
    }

    // Driving torques. findMotionForces() returns the mobility forces of the
    // Motions as reaction forces (Simbody's motion power is -tau.u), so the
    // torque the actuator applies is minus it; checked on the static gravity
    // case (test_reference): about +0.010 N m per servo at phi = 0 on Table 1.
    SimTK::Vector f;
    y.matter.findMotionForces(s, f);
    for (int i = 0; i < driven; ++i) r.tau[i] = -y.arm[i].getOneFromUPartition(s, 0, f);
    r.tau_hub = -y.hub.getOneFromUPartition(s, 0, f);
    r.tau_ring = m.p.rotor.ring_yaw == RingYaw::relative ? -y.ring.getOneFromUPartition(s, 0, f) : 0.0;
    // theta_t drives both mobilizers: delta W = (tau_hub + tau_ring) delta theta_t.
    r.tau_t = r.tau_hub + r.tau_ring;

    if (n == 4) {
      // Servo 4's rod at the requested angle: C_4 = A_4 + Rot(a_4, phi_4) c_4.
      const V A = y.arm[3].getBodyOriginLocation(s);
      const V C = A + Rotation(st.phi[3], UnitVec3(y.arm_axis[3])) * y.arm_ball[3];
      const V B = y.plate.findStationLocationInGround(s, y.plate_ball[3]);
      r.binding = (B - C).norm() - m.p.servo[3].rod;
    }

    // A free body without mass (and nothing with mass outboard of it) leaves
    // Simbody's accelerations undefined: NaN here, refused.
    bool finite = std::isfinite(r.tau_t);
    for (int k = 0; k < 3; ++k) finite = finite && std::isfinite(r.x_ddot[k]);
    for (int k = 0; k < nb; ++k) finite = finite && std::isfinite(r.pitch_ddot[k]);
    for (int i = 0; i < n; ++i) finite = finite && std::isfinite(r.tau[i]) && std::isfinite(r.phi_ddot[i]);
    if (!finite) {
      if (error) *error = "non-finite accelerations or torques: a free body without mass (give it mass data)";
      return false;
    }
    m.closure_errors(y, s, r.position_error, r.velocity_error, r.acceleration_error);
    if (!(r.velocity_error <= kVelocityTolerance && r.acceleration_error <= kAccelerationTolerance)) {
      if (error) {
        std::ostringstream o;
        o << "closure rates not satisfied: velocity " << r.velocity_error << " m/s, acceleration "
          << r.acceleration_error << " m/s^2";
        *error = o.str();
      }
      return false;
    }

    if (m.with_pose_force) {
      // The pose-driven system along the pose just found (the gimbal's yaw
      // with it, which the guide held at zero), every arm free.
      System& z = *m.pose;
      for (int k = 0; k < 3; ++k) {
        m.drive.gimbal.q[k] = y.plate.getOneQ(s, k);
        m.drive.gimbal.qd[k] = y.plate.getOneU(s, k);
        m.drive.gimbal.qdd[k] = y.plate.getOneUDot(s, k);
      }
      m.drive.lift.q[0] = r.h;
      m.drive.lift.qd[0] = r.x_dot[0];
      m.drive.lift.qdd[0] = r.x_ddot[0];
      SimTK::State sp = z.fresh;
      sp.updQ() = s.getQ();
      if (!m.assemble(z, sp, false, error)) {
        if (error) *error = "pose-driven system: " + *error;
        return false;
      }
      double dphi = 0;
      for (int i = 0; i < n; ++i) dphi = std::max(dphi, std::abs(z.arm[i].getOneQ(sp, 0) - r.phi[i]));
      if (!(dphi <= 1e-9)) {
        if (error) *error = "pose-driven system: the servo arms moved by " + num(dphi) + " rad";
        return false;
      }
      double pe, ve, ae;
      m.closure_errors(z, sp, pe, ve, ae);
      if (!(ve <= kVelocityTolerance && ae <= kAccelerationTolerance)) {
        if (error) *error = "pose-driven system: closure rates not satisfied";
        return false;
      }
      SimTK::Vector fp;
      z.matter.findMotionForces(sp, fp);
      r.pose_force[0] = -z.lift.getOneFromUPartition(sp, 0, fp);
      r.pose_force[1] = -z.plate.getOneFromUPartition(sp, 0, fp);
      r.pose_force[2] = -z.plate.getOneFromUPartition(sp, 1, fp);
      r.tau_t_pose_driven = -z.hub.getOneFromUPartition(sp, 0, fp);
      if (m.p.rotor.ring_yaw == RingYaw::relative) r.tau_t_pose_driven -= z.ring.getOneFromUPartition(sp, 0, fp);
      r.has_pose_force = true;
    }

    for (int k = 0; k < 3; ++k) finite = finite && std::isfinite(r.pose_force[k]);
    if (!finite) {
      if (error) *error = "pose-driven system: non-finite pose force (a free body without mass)";
      return false;
    }
    r.has_torques = m.p.has_mass_data;
    if (!r.has_torques) {
      for (double& t : r.tau) t = 0;
      for (double& f : r.pose_force) f = 0;
      r.tau_t = r.tau_hub = r.tau_ring = r.tau_t_pose_driven = 0;
      r.has_pose_force = false;
    }
    out = r;
    m.state = s;
    return true;
  } catch (const std::exception& e) {
    if (error) *error = "Simbody: " + what_of(e);
    return false;
  }
}

std::vector<BodyCom> SimbodyMechanism::body_coms() const {
  const Impl& m = *impl_;
  m.servo->system.realize(m.state, Stage::Position);
  std::vector<BodyCom> out;
  for (const auto& [name, b] : m.servo->named) {
    BodyCom c;
    c.name = name;
    c.mass = b.getBodyMass(m.state);
    const V p = b.findMassCenterLocationInGround(m.state);
    for (int k = 0; k < 3; ++k) c.com[k] = p[k];
    out.push_back(c);
  }
  return out;
}

double SimbodyMechanism::potential_energy() const {
  double energy = 0;
  for (const BodyCom& c : body_coms()) energy += c.mass * impl_->p.gravity * c.com[1];
  return energy;
}

double SimbodyMechanism::kinetic_energy() const {
  const Impl& m = *impl_;
  m.servo->system.realize(m.state, Stage::Velocity);
  return m.servo->system.calcKineticEnergy(m.state);
}

// ------------------------------------------------------------------ scenario

namespace {
// a sin(w t) cos(v t) and its first two time derivatives.
void sin_cos(double a, double w, double v, double t, double& f, double& fd, double& fdd) {
  const double sw = std::sin(w * t), cw = std::cos(w * t), sv = std::sin(v * t), cv = std::cos(v * t);
  f = a * sw * cv;
  fd = a * (w * cw * cv - v * sw * sv);
  fdd = a * (-(w * w + v * v) * sw * cv - 2 * w * v * cw * sv);
}
}  // namespace

State PaperMotion::at(double t) const {
  State s;
  sin_cos(0.4, 13, 12, t, s.phi[0], s.phi_dot[0], s.phi_ddot[0]);
  sin_cos(0.5, 15, 11, t, s.phi[1], s.phi_dot[1], s.phi_ddot[1]);
  sin_cos(0.3, 7, 0, t, s.phi[2], s.phi_dot[2], s.phi_ddot[2]);
  const double w = 5 * kPi;  // 150 rpm
  s.azimuth = w * t, s.azimuth_rate = w, s.azimuth_accel = 0;
  s.blade_moment[0] = amplitude * std::sin(kPi * t) * std::cos(kPi * t);
  s.blade_moment[1] = amplitude * std::sin(kPi * t - kPi) * std::cos(kPi * t);
  return s;
}

bool run_scenario(SimbodyMechanism& m, const std::function<State(double)>& motion, double t0, double t1, double dt,
                  std::vector<Sample>& out, std::string* error) {
  out.clear();
  if (!(dt > 0) || !(t1 >= t0)) {
    if (error) *error = "invalid time grid";
    return false;
  }
  const long n = long(std::floor((t1 - t0) / dt + 1e-9)) + 1;
  out.reserve(std::size_t(n));
  for (long k = 0; k < n; ++k) {
    Sample smp;
    smp.t = t0 + double(k) * dt;
    smp.state = motion(smp.t);
    std::string why;
    if (!m.evaluate(smp.state, smp.result, &why, k == 0 ? Guess::reference : Guess::previous)) {
      if (error) *error = "t = " + std::to_string(smp.t) + " s: " + why;
      return false;
    }
    out.push_back(smp);
  }
  return true;
}

bool run_paper_scenario(SimbodyMechanism& m, const ScenarioOptions& o, std::vector<Sample>& out,
                        std::string* error) {
  const PaperMotion motion = o.motion;
  return run_scenario(
      m, [&motion](double t) { return motion.at(t); }, o.t0, o.t1, o.dt, out, error);
}

}  // namespace swashplate::reference
