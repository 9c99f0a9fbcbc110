// The Simbody reference of the swashplate (see reference.hpp).
//
// Every body, joint and closure is taken from MODEL.md; nothing of the
// project's closed-form kinematics is used here (only swashplate::Params).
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

namespace swashplate::reference {
namespace {

using SimTK::Mat33;
using SimTK::MobilizedBody;
using SimTK::Real;
using SimTK::Rotation;
using SimTK::Stage;
using SimTK::Transform;
using SimTK::Vec3;

// Its own pi: the reference shares no code with the library, constants included.
constexpr double kPi = 3.14159265358979323846;

// Largest closure-rate residuals evaluate() accepts (the velocity and
// acceleration constraints are linear: Simbody meets them to round-off,
// measured along the paper's motion: <= 7e-16 m/s and <= 2.1e-12 m/s^2).
constexpr double kVelocityTolerance = 1e-10;      // m/s
constexpr double kAccelerationTolerance = 1e-7;  // m/s^2

// The values the prescribed Motions and the blade-moment force read: the
// state being evaluated (q = phi_1..3, theta_t; MODEL.md "Inverse dynamics").
struct Drive {
  double q[4] = {0, 0, 0, 0};
  double qd[4] = {0, 0, 0, 0};
  double qdd[4] = {0, 0, 0, 0};
  double Mb[2] = {0, 0};
};

// A one-q mobilizer whose angle is generalized coordinate k of the drive.
// The values do not depend on time: evaluate() changes the drive and then
// invalidates the state's Time stage, so they are re-read.
class DrivenCoordinate final : public SimTK::Motion::Custom::Implementation {
 public:
  DrivenCoordinate(const Drive* d, int k) : d_(d), k_(k) {}
  SimTK::Motion::Level getLevel(const SimTK::State&) const override { return SimTK::Motion::Position; }
  void calcPrescribedPosition(const SimTK::State&, int nq, Real* q) const override {
    SimTK_ASSERT_ALWAYS(nq == 1, "DrivenCoordinate: one q expected");
    q[0] = d_->q[k_];
  }
  void calcPrescribedPositionDot(const SimTK::State&, int, Real* qd) const override { qd[0] = d_->qd[k_]; }
  void calcPrescribedPositionDotDot(const SimTK::State&, int, Real* qdd) const override {
    qdd[0] = d_->qdd[k_];
  }

 private:
  const Drive* d_;
  int k_;
};

// The blade pitching moments M_b1, M_b2 (MODEL.md "Inverse dynamics"): body
// torques on the grips about the feathering axes u_i, which are the grips'
// local z axes (R_bi = Ry(psi_i) Rz(theta_bi), so R_bi e_z = Ry(psi_i) e_z = u_i).
// Applied by the air, so no reaction on the hub.
class BladeMomentForce final : public SimTK::Force::Custom::Implementation {
 public:
  BladeMomentForce(const Drive* d, const MobilizedBody& g1, const MobilizedBody& g2) : d_(d), grip_{g1, g2} {}
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<Vec3>&, SimTK::Vector&) const override {
    for (int i = 0; i < 2; ++i) {
      const Vec3 u = grip_[i].getBodyRotation(s).z().asVec3();
      grip_[i].applyBodyTorque(s, d_->Mb[i] * u, body_forces);
    }
  }
  Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  const Drive* d_;
  MobilizedBody grip_[2];
};

// Mass properties from a mass, a CoM station (body frame) and central
// principal moments (body frame). Simbody stores inertia per unit mass, so a
// body with zero mass but non-zero inertia (the blade of Table 1) gets
// SimbodyMechanism::kTinyMass.
SimTK::MassProperties mass_properties(double m, const Vec3& com, const Vec3& central) {
  if (m == 0 && central == Vec3(0)) return SimTK::MassProperties(0, Vec3(0), SimTK::Inertia(0));
  if (m == 0) m = SimbodyMechanism::kTinyMass;
  return SimTK::MassProperties(m, com, SimTK::Inertia(central).shiftFromMassCenter(com, m));
}

// A frame given by the columns of its rotation matrix (each a unit axis of {0}
// or of the parent body).
Rotation columns(const Vec3& x, const Vec3& y, const Vec3& z) {
  Mat33 m;
  for (int r = 0; r < 3; ++r) m(r, 0) = x[r], m(r, 1) = y[r], m(r, 2) = z[r];
  return Rotation(m, true);
}

std::string what_of(const std::exception& e) {
  std::string w = e.what();
  if (w.size() > 600) w.resize(600);
  return w;
}

}  // namespace

struct SimbodyMechanism::Impl {
  // A loop closure: |p_b - p_a| = length (a Rod), or p_b = p_a (length 0, a Ball).
  struct Closure {
    MobilizedBody a;
    Vec3 pa;
    MobilizedBody b;
    Vec3 pb;
    double length;
  };

  Params p;
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter;
  SimTK::GeneralForceSubsystem forces;
  Drive drive;

  MobilizedBody::Pin rocker[3];
  MobilizedBody::Slider lift;         // h, along Y0
  MobilizedBody::Universal plate;     // Rz(alpha) Rx(beta)
  MobilizedBody::Pin ring, hub, grip[2];
  MobilizedBody::Weld blade[2];
  std::vector<MobilizedBody> lower_rod, upper_rod;  // only when they have mass
  std::vector<Closure> closures;
  std::vector<std::pair<std::string, MobilizedBody>> named;

  SimTK::State reference_state;  // the default State: phi = 0 <=> x = 0, all q = 0
  SimTK::State state;            // the last assembled state
  double accuracy = 1e-15;

  explicit Impl(const Params& params) : p(params), system(), matter(system), forces(system) { build(); }

  void build();
  bool assemble_positions(SimTK::State& s, std::string* error);
  bool assemble(SimTK::State& s, std::string* error);
  void set_drive(const reference::State& st) {
    for (int k = 0; k < 4; ++k) drive.q[k] = st.q[k], drive.qd[k] = st.qd[k], drive.qdd[k] = st.qdd[k];
    drive.Mb[0] = st.Mb1, drive.Mb[1] = st.Mb2;
  }
  // Closure residuals from the bodies' station kinematics (not from
  // Simbody's constraint errors): distance (m), its first and second time
  // derivatives (m/s, m/s^2), the latter two once s is realized that far.
  void closure_errors(const SimTK::State& s, double& pos, double& vel, double& acc) const;
  bool working_mode(const SimTK::State& s, std::string* error) const;
};

void SimbodyMechanism::Impl::build() {
  const Geometry& g = p.geometry;
  const MassData& md = p.mass;
  const Vec3 ex(1, 0, 0), ey(0, 1, 0), ez(0, 0, 1);
  const double s30 = 0.5, c30 = std::sqrt(3.0) / 2;
  MobilizedBody& ground = matter.updGround();

  // A frame whose x, y, z are the parent's z, x, y: a Universal mounted with
  // it turns first about the parent's z, then about the new x, and its z
  // (= the parent's y at q = 0) points along the outboard body.
  const Rotation R_zxy = columns(ez, ex, ey);

  // ---- Rockers (MODEL.md "Non-rotating submodule"): A_i, axis through A_i
  // along Z0, C_i = A_i + L (-cos phi, sin phi, 0) = A_i + Rz(-phi) (-L, 0, 0).
  // A Pin turns about its frames' z; with F = M = Rx(pi), z_F = -Z0, so the
  // body rotation is Rx(pi) Rz(q) Rx(pi)^T = Rz(-q): q = phi_i. Rocker frame:
  // origin A_i, axes of {0} at phi = 0.
  const Vec3 A[3] = {Vec3(g.L + g.r, 0, 0), Vec3(g.L - g.r * s30, 0, g.r * c30),
                     Vec3(g.L - g.r * s30, 0, -g.r * c30)};
  const Rotation R_flip(SimTK::Pi, SimTK::XAxis);
  for (int i = 0; i < 3; ++i) {
    // Table 1: CoM at A_i + c_i (-cos phi, sin phi, 0); only I_z (about the
    // CoM, along the rocker axis) is given: a slender lever, I_x = 0 along it.
    const RockerMass& rm = md.rocker[i];
    SimTK::Body::Rigid body(mass_properties(rm.mass, Vec3(-rm.com, 0, 0), Vec3(0, rm.inertia_z, rm.inertia_z)));
    rocker[i] = MobilizedBody::Pin(ground, Transform(R_flip, A[i]), body, Transform(R_flip, Vec3(0)));
    SimTK::Motion::Custom(rocker[i], new DrivenCoordinate(&drive, i));
    named.emplace_back("rocker" + std::to_string(i + 1), rocker[i]);
  }

  // ---- Plate: O' = (0, H + h, 0), R_NR = Rz(alpha) Rx(beta).
  // Slider: translation along the x of its frames; F = Rz(pi/2) puts it on Y0.
  const Rotation R_slide(SimTK::Pi / 2, SimTK::ZAxis);
  SimTK::Body::Rigid carrier_body(SimTK::MassProperties(0, Vec3(0), SimTK::Inertia(0)));
  lift = MobilizedBody::Slider(ground, Transform(R_slide, Vec3(0, g.H, 0)), carrier_body,
                               Transform(R_slide, Vec3(0)));
  // Universal: Rx(q0) then Ry(q1) of its frames; re-expressed through R_zxy
  // (x_F = Z0, y_F = X0) it is Rz(q0) Rx(q1) in {0}: q0 = alpha, q1 = beta.
  SimTK::Body::Rigid plate_body(mass_properties(
      md.plate_mass, Vec3(0), Vec3(md.plate_inertia.xx, md.plate_inertia.yy, md.plate_inertia.zz)));
  plate = MobilizedBody::Universal(lift, Transform(R_zxy, Vec3(0)), plate_body, Transform(R_zxy, Vec3(0)));
  named.emplace_back("plate", plate);

  // ---- Ring: R_R = R_NR Ry(theta_t) (paper eq. 23). Pin about the plate's y:
  // F = M = Rx(-pi/2) maps z to y, so the relative rotation is Ry(q), q = theta_t.
  const Rotation R_zy(-SimTK::Pi / 2, SimTK::XAxis);
  SimTK::Body::Rigid ring_body(
      mass_properties(md.ring_mass, Vec3(0), Vec3(md.ring_inertia.xx, md.ring_inertia.yy, md.ring_inertia.zz)));
  ring = MobilizedBody::Pin(plate, Transform(R_zy, Vec3(0)), ring_body, Transform(R_zy, Vec3(0)));
  SimTK::Motion::Custom(ring, new DrivenCoordinate(&drive, 3));
  named.emplace_back("ring", ring);

  // ---- Hub: turns about +Y0 by theta_t at Q = (0, H + H_R, 0); no mass data.
  SimTK::Body::Rigid hub_body(SimTK::MassProperties(0, Vec3(0), SimTK::Inertia(0)));
  hub = MobilizedBody::Pin(ground, Transform(R_zy, Vec3(0, g.H + g.H_R, 0)), hub_body, Transform(R_zy, Vec3(0)));
  SimTK::Motion::Custom(hub, new DrivenCoordinate(&drive, 3));

  // ---- Grips on the feathering axes: R_bi = Ry(theta_t + (i-1) pi) Rz(theta_bi),
  // a Pin about the grip's z (hub frame Ry(theta_t); grip 2 mounted on Ry(pi)).
  // Blades welded to them: CoM Q + R_bi (0, 0, c_b); inertias diagonal in R_bi.
  const Rotation R_half(SimTK::Pi, SimTK::YAxis);
  for (int i = 0; i < 2; ++i) {
    SimTK::Body::Rigid grip_body(mass_properties(md.grip_mass, Vec3(md.grip_com_x, 0, md.grip_com_z),
                                                 Vec3(md.grip_inertia.xx, md.grip_inertia.yy, md.grip_inertia.zz)));
    grip[i] = MobilizedBody::Pin(hub, Transform(i == 0 ? Rotation() : R_half, Vec3(0)), grip_body, Transform());
    named.emplace_back("grip" + std::to_string(i + 1), grip[i]);
    SimTK::Body::Rigid blade_body(mass_properties(md.blade_mass, Vec3(0, 0, md.blade_com_z),
                                                  Vec3(md.blade_inertia.xx, md.blade_inertia.yy, md.blade_inertia.zz)));
    blade[i] = MobilizedBody::Weld(grip[i], Transform(), blade_body, Transform());
    named.emplace_back("blade" + std::to_string(i + 1), blade[i]);
  }

  // ---- Lower rods B_iC_i. Ball centres: C_i = (-L, 0, 0) on rocker i,
  // B_i on the plate at (r, 0, 0), (-r sin30, 0, r cos30), (-r sin30, 0, -r cos30).
  const Vec3 B[3] = {Vec3(g.r, 0, 0), Vec3(-g.r * s30, 0, g.r * c30), Vec3(-g.r * s30, 0, -g.r * c30)};
  const Vec3 C(-g.L, 0, 0);
  for (int i = 0; i < 3; ++i) {
    if (md.lower_rod_mass > 0) {
      // Uniform slender bar: m l^2/12 across, 0 along (its z). On a Universal
      // at C_i (first axis: the rocker axis Z0), closed by a Ball at B_i.
      const double m = md.lower_rod_mass, l = g.l_BC, I = m * l * l / 12;
      SimTK::Body::Rigid rod_body(mass_properties(m, Vec3(0, 0, l / 2), Vec3(I, I, 0)));
      MobilizedBody::Universal rod(rocker[i], Transform(R_zxy, C), rod_body, Transform());
      SimTK::Constraint::Ball(rod, Vec3(0, 0, l), plate, B[i]);
      closures.push_back({rod, Vec3(0, 0, l), plate, B[i], 0.0});
      lower_rod.push_back(rod);
      named.emplace_back("lower_rod" + std::to_string(i + 1), rod);
    } else {
      SimTK::Constraint::Rod(rocker[i], C, plate, B[i], g.l_BC);
      closures.push_back({rocker[i], C, plate, B[i], g.l_BC});
    }
  }

  // ---- Upper rods D_iE_i: D_i = (+-r_R, 0, 0) on the ring, E_i = (L_R, 0, 0)
  // on grip i.
  const Vec3 D[2] = {Vec3(g.r_R, 0, 0), Vec3(-g.r_R, 0, 0)};
  const Vec3 E(g.L_R, 0, 0);
  for (int i = 0; i < 2; ++i) {
    if (md.upper_rod_mass > 0) {
      // On a Universal at E_i (first axis: the feathering axis, the grip's z;
      // the rod's z points down, to D_i), closed by a Ball at D_i.
      const double m = md.upper_rod_mass, l = g.l_ED, I = m * l * l / 12;
      SimTK::Body::Rigid rod_body(mass_properties(m, Vec3(0, 0, l / 2), Vec3(I, I, 0)));
      MobilizedBody::Universal rod(grip[i], Transform(columns(ez, -ex, -ey), E), rod_body, Transform());
      SimTK::Constraint::Ball(rod, Vec3(0, 0, l), ring, D[i]);
      closures.push_back({rod, Vec3(0, 0, l), ring, D[i], 0.0});
      upper_rod.push_back(rod);
      named.emplace_back("upper_rod" + std::to_string(i + 1), rod);
    } else {
      SimTK::Constraint::Rod(grip[i], E, ring, D[i], g.l_ED);
      closures.push_back({grip[i], E, ring, D[i], g.l_ED});
    }
  }

  // ---- Loads: gravity along -Y0, the blade moments.
  SimTK::Force::UniformGravity(forces, matter, Vec3(0, -p.gravity, 0));
  SimTK::Force::Custom(forces, new BladeMomentForce(&drive, grip[0], grip[1]));

  system.realizeTopology();
  reference_state = system.getDefaultState();
  system.realizeModel(reference_state);
  system.realize(reference_state, Stage::Position);
  state = reference_state;
}

void SimbodyMechanism::Impl::closure_errors(const SimTK::State& s, double& pos, double& vel, double& acc) const {
  pos = vel = acc = 0;
  const Stage stage = s.getSystemStage();
  for (const Closure& c : closures) {
    const Vec3 d = c.b.findStationLocationInGround(s, c.pb) - c.a.findStationLocationInGround(s, c.pa);
    Vec3 v(0), a(0);
    if (stage >= Stage::Velocity)
      v = c.b.findStationVelocityInGround(s, c.pb) - c.a.findStationVelocityInGround(s, c.pa);
    if (stage >= Stage::Acceleration)
      a = c.b.findStationAccelerationInGround(s, c.pb) - c.a.findStationAccelerationInGround(s, c.pa);
    if (c.length > 0) {
      // |d| = l, d.v = 0, d.a + v.v = 0 (each divided by |d|).
      const double n = d.norm();
      pos = std::max(pos, std::abs(n - c.length));
      vel = std::max(vel, std::abs(SimTK::dot(d, v) / n));
      acc = std::max(acc, std::abs((SimTK::dot(d, a) + SimTK::dot(v, v)) / n));
    } else {
      pos = std::max(pos, d.norm());
      vel = std::max(vel, v.norm());
      acc = std::max(acc, a.norm());
    }
  }
}

// The working assembly mode (MODEL.md "Assembly mode"): lower rods pointing up
// from C_i to B_i, the plate normal up, the horns on the outer side
// (|theta_b| < 90 deg). Continuation keeps to it; this only guards.
bool SimbodyMechanism::Impl::working_mode(const SimTK::State& s, std::string* error) const {
  const Vec3 C(-p.geometry.L, 0, 0);
  const double r = p.geometry.r, s30 = 0.5, c30 = std::sqrt(3.0) / 2;
  const Vec3 B[3] = {Vec3(r, 0, 0), Vec3(-r * s30, 0, r * c30), Vec3(-r * s30, 0, -r * c30)};
  for (int i = 0; i < 3; ++i) {
    const double up = plate.findStationLocationInGround(s, B[i])[1] - rocker[i].findStationLocationInGround(s, C)[1];
    if (!(up > 0)) {
      if (error) *error = "left the working assembly mode: rod " + std::to_string(i + 1) + " points down";
      return false;
    }
  }
  if (!(plate.getBodyRotation(s).y()[1] > 0)) {
    if (error) *error = "left the working assembly mode: plate upside down";
    return false;
  }
  for (int i = 0; i < 2; ++i)
    if (!(std::cos(grip[i].getOneQ(s, 0)) > 0)) {
      if (error) *error = "left the working assembly mode: horn " + std::to_string(i + 1) + " flipped";
      return false;
    }
  return true;
}

// Prescribed q from the drive, then the free q onto the closures (Newton,
// Simbody's least-squares projection).
bool SimbodyMechanism::Impl::assemble_positions(SimTK::State& s, std::string* error) {
  s.invalidateAll(Stage::Time);  // the drive changed: re-read the Motions
  system.realize(s, Stage::Time);
  system.prescribeQ(s);
  system.realize(s, Stage::Position);
  SimTK::ProjectOptions opt(accuracy);
  opt.setOption(SimTK::ProjectOptions::DontThrow);
  opt.setOption(SimTK::ProjectOptions::UseInfinityNorm);
  opt.setOption(SimTK::ProjectOptions::ForceFullNewton);
  SimTK::ProjectResults res;
  SimTK::Vector no_estimate;
  system.projectQ(s, no_estimate, opt, res);
  if (res.getExitStatus() != SimTK::ProjectResults::Succeeded) {
    // A last full-Newton pass from where it stopped (accuracy near round-off).
    opt.setOption(SimTK::ProjectOptions::ForceProjection);
    system.projectQ(s, no_estimate, opt, res);
  }
  system.realize(s, Stage::Position);
  double pos = 0, vel = 0, acc = 0;
  closure_errors(s, pos, vel, acc);
  const double tol = 1e-12 * std::max(p.geometry.l_BC, p.geometry.l_ED);
  if (!(pos <= tol)) {
    if (error) {
      std::ostringstream o;
      o << "position assembly failed (Simbody status " << int(res.getExitStatus()) << ", closure error " << pos
        << " m)";
      *error = o.str();
    }
    return false;
  }
  return true;
}

bool SimbodyMechanism::Impl::assemble(SimTK::State& s, std::string* error) {
  if (!assemble_positions(s, error)) return false;
  if (!working_mode(s, error)) return false;
  system.prescribeU(s);
  system.realize(s, Stage::Velocity);
  SimTK::ProjectOptions opt(accuracy);
  opt.setOption(SimTK::ProjectOptions::DontThrow);
  opt.setOption(SimTK::ProjectOptions::UseInfinityNorm);
  opt.setOption(SimTK::ProjectOptions::ForceProjection);
  SimTK::ProjectResults res;
  SimTK::Vector no_estimate;
  system.projectU(s, no_estimate, opt, res);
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
  system.realize(s, Stage::Acceleration);
  return true;
}

// ------------------------------------------------------------------ public API

SimbodyMechanism::SimbodyMechanism(const Params& p) : impl_(std::make_unique<Impl>(p)) {}
SimbodyMechanism::~SimbodyMechanism() = default;

void SimbodyMechanism::reset() {
  impl_->state = impl_->reference_state;
  impl_->system.realize(impl_->state, Stage::Position);
}

void SimbodyMechanism::set_assembly_accuracy(double a) { impl_->accuracy = a; }

bool SimbodyMechanism::evaluate(const State& st, Result& out, std::string* error, Guess guess) {
  for (int k = 0; k < 4; ++k)
    if (!std::isfinite(st.q[k]) || !std::isfinite(st.qd[k]) || !std::isfinite(st.qdd[k])) {
      if (error) *error = "non-finite state";
      return false;
    }
  if (!std::isfinite(st.Mb1) || !std::isfinite(st.Mb2)) {
    if (error) *error = "non-finite blade moment";
    return false;
  }
  Impl& m = *impl_;
  try {
    // Always a fresh State (see assemble()); Guess::previous only lends it
    // the previous sample's q as the starting point of the projection.
    SimTK::State s = m.reference_state;
    if (guess == Guess::previous) s.updQ() = m.state.getQ();
    if (guess == Guess::reference) {
      // The reference configuration with the rotor at theta_t is assembled
      // exactly (level plate: theta_b = 0 for every azimuth, MODEL.md); then
      // walk phi from 0 in steps of at most 0.05 rad.
      State walk;
      walk.q[3] = st.q[3];
      const double span = std::max({std::abs(st.q[0]), std::abs(st.q[1]), std::abs(st.q[2])});
      const int n = std::max(1, int(std::ceil(span / 0.05)));
      for (int k = 0; k < n; ++k) {
        for (int i = 0; i < 3; ++i) walk.q[i] = st.q[i] * k / n;
        m.set_drive(walk);
        if (!m.assemble_positions(s, error)) return false;
      }
    }
    m.set_drive(st);
    if (!m.assemble(s, error)) return false;

    // Pose, pitches and their derivatives, straight from the mobilizers
    // (all of them have qdot = u).
    out.h = m.lift.getOneQ(s, 0);
    out.alpha = m.plate.getOneQ(s, 0);
    out.beta = m.plate.getOneQ(s, 1);
    out.x_dot[0] = m.lift.getOneU(s, 0);
    out.x_dot[1] = m.plate.getOneU(s, 0);
    out.x_dot[2] = m.plate.getOneU(s, 1);
    out.x_ddot[0] = m.lift.getOneUDot(s, 0);
    out.x_ddot[1] = m.plate.getOneUDot(s, 0);
    out.x_ddot[2] = m.plate.getOneUDot(s, 1);
    out.theta_b1 = m.grip[0].getOneQ(s, 0);
    out.theta_b2 = m.grip[1].getOneQ(s, 0);
    for (int i = 0; i < 2; ++i) {
      out.pitch_dot[i] = m.grip[i].getOneU(s, 0);
      out.pitch_ddot[i] = m.grip[i].getOneUDot(s, 0);
    }

    // Driving torques. findMotionForces() returns the mobility forces of the
    // Motions as reaction forces (Simbody's motion power is -tau.u), so the
    // torque the actuator applies is minus it; checked on the static gravity
    // case (tests/test_reference.cpp): about +0.010 N m per actuator at phi = 0.
    SimTK::Vector f;
    m.matter.findMotionForces(s, f);
    for (int i = 0; i < 3; ++i) out.tau[i] = -m.rocker[i].getOneFromUPartition(s, 0, f);
    out.tau_hub = -m.hub.getOneFromUPartition(s, 0, f);
    out.tau_ring = -m.ring.getOneFromUPartition(s, 0, f);
    // theta_t drives both mobilizers: delta W = (tau_hub + tau_ring) delta theta_t.
    out.tau_t = out.tau_hub + out.tau_ring;

    m.closure_errors(s, out.position_error, out.velocity_error, out.acceleration_error);
    if (!(out.velocity_error <= kVelocityTolerance && out.acceleration_error <= kAccelerationTolerance)) {
      if (error) {
        std::ostringstream o;
        o << "closure rates not satisfied: velocity " << out.velocity_error << " m/s, acceleration "
          << out.acceleration_error << " m/s^2";
        *error = o.str();
      }
      return false;
    }

    m.state = s;
    return true;
  } catch (const std::exception& e) {
    if (error) *error = "Simbody: " + what_of(e);
    return false;
  }
}

std::vector<BodyCom> SimbodyMechanism::body_coms() const {
  const Impl& m = *impl_;
  m.system.realize(m.state, Stage::Position);
  std::vector<BodyCom> out;
  for (const auto& [name, b] : m.named) {
    BodyCom c;
    c.name = name;
    c.mass = b.getBodyMass(m.state);
    const Vec3 p = b.findMassCenterLocationInGround(m.state);
    for (int k = 0; k < 3; ++k) c.com[k] = p[k];
    out.push_back(c);
  }
  return out;
}

double SimbodyMechanism::potential_energy() const {
  double V = 0;
  for (const BodyCom& c : body_coms()) V += c.mass * impl_->p.gravity * c.com[1];
  return V;
}

double SimbodyMechanism::kinetic_energy() const {
  const Impl& m = *impl_;
  m.system.realize(m.state, Stage::Velocity);
  return m.system.calcKineticEnergy(m.state);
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
  sin_cos(0.4, 13, 12, t, s.q[0], s.qd[0], s.qdd[0]);
  sin_cos(0.5, 15, 11, t, s.q[1], s.qd[1], s.qdd[1]);
  sin_cos(0.3, 7, 0, t, s.q[2], s.qd[2], s.qdd[2]);
  const double w = 5 * kPi;  // 150 rpm
  s.q[3] = w * t, s.qd[3] = w, s.qdd[3] = 0;
  const double pi = kPi;
  s.Mb1 = amplitude * std::sin(pi * t) * std::cos(pi * t);
  s.Mb2 = amplitude * std::sin(pi * t - pi) * std::cos(pi * t);
  return s;
}

bool run_paper_scenario(SimbodyMechanism& m, const ScenarioOptions& o, std::vector<Sample>& out,
                        std::string* error) {
  out.clear();
  if (!(o.dt > 0) || !(o.t1 >= o.t0)) {
    if (error) *error = "invalid time grid";
    return false;
  }
  const long n = long(std::floor((o.t1 - o.t0) / o.dt + 1e-9)) + 1;
  out.reserve(std::size_t(n));
  for (long k = 0; k < n; ++k) {
    Sample smp;
    smp.t = o.t0 + double(k) * o.dt;
    smp.state = o.motion.at(smp.t);
    std::string why;
    if (!m.evaluate(smp.state, smp.result, &why, k == 0 ? Guess::reference : Guess::previous)) {
      if (error) *error = "t = " + std::to_string(smp.t) + " s: " + why;
      return false;
    }
    out.push_back(smp);
  }
  return true;
}

}  // namespace swashplate::reference
