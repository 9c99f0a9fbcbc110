// Independent multibody reference of the whole swashplate, built in Simbody
// (issue 4, first part).
//
// The mechanism is assembled from the bodies, joints and closures of MODEL.md
// alone ("Frames and rotations", "Non-rotating submodule", "Rotating
// submodule", "Bodies and mass data"): Simbody solves the loop closures and
// the constrained dynamics, with none of the project's closed-form
// kinematics (servo_angles, track_pose, blade_pitch, ...) involved. Its only
// input is swashplate::Params. It is therefore a check of the kinematics and
// of inverse_dynamics() (dynamics.hpp), not a real-time component: it
// allocates, may throw inside (caught here) and is slow.
//
// Simbody stays out of this header (pimpl), so any target may include it;
// only the swashplate_reference library links Simbody.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "swashplate/core/params.hpp"

namespace swashplate::reference {

// One state of the generalized coordinates q = (phi_1, phi_2, phi_3, theta_t)
// (MODEL.md "Inverse dynamics") and the blade pitching moments about +u_i
// (positive along +theta_b), N m.
struct State {
  double q[4] = {0, 0, 0, 0};
  double qd[4] = {0, 0, 0, 0};
  double qdd[4] = {0, 0, 0, 0};
  double Mb1 = 0;
  double Mb2 = 0;
};

// What Simbody found at that state.
struct Result {
  // Plate pose (MODEL.md: O' = (0, H + h, 0), R_NR = Rz(alpha) Rx(beta)),
  // read back from the plate's mobilizer, with its rates and accelerations.
  double h = 0, alpha = 0, beta = 0;
  double x_dot[3] = {0, 0, 0};   // (h, alpha, beta)'
  double x_ddot[3] = {0, 0, 0};  // (h, alpha, beta)''
  // Blade pitches theta_b1, theta_b2 (grip pin angles), rates, accelerations.
  double theta_b1 = 0, theta_b2 = 0;
  double pitch_dot[2] = {0, 0};
  double pitch_ddot[2] = {0, 0};
  // Torque each actuator applies to its rocker, positive toward increasing
  // phi_i (a torque vector along -Z0), N m.
  double tau[3] = {0, 0, 0};
  // Generalized force paired with theta_t (about +Y0): the shaft torque on
  // the hub plus the torque that drives the ring relative to the plate
  // (both mobilizers are driven by theta_t): tau_t = tau_hub + tau_ring.
  double tau_t = 0;
  double tau_hub = 0, tau_ring = 0;
  // Largest closure residuals after assembly: distance (m), its rate (m/s)
  // and the largest acceleration-constraint error Simbody reports.
  double position_error = 0, velocity_error = 0, acceleration_error = 0;
};

// Centre of mass of one Simbody body at the last evaluated state, in {0}.
struct BodyCom {
  std::string name;
  double mass = 0;  // as given to Simbody (see SimbodyMechanism notes)
  double com[3] = {0, 0, 0};
};

// Where evaluate() starts the assembly from.
enum class Guess {
  previous,   // the last assembled state (a time series: the previous sample)
  reference,  // the reference configuration phi = 0 <=> x = 0, then continuation in phi
};

// The Simbody model of MODEL.md. Modelling choices (see simbody_mechanism.cpp):
//  - rockers: Pin about an axis through A_i along -Z0, so that its angle is phi_i;
//  - plate: Slider along Y0 (h) -> massless carrier -> Universal Rz(alpha) Rx(beta);
//  - ring: Pin on the plate about the plate normal (R_R = R_NR Ry(theta_t));
//  - hub: massless Pin about +Y0 at Q; grips: Pin on the hub about the
//    feathering axes; blades: Weld to the grips;
//  - massless rods: Constraint::Rod between the ball centres (rod 1 too: with
//    R_NR = Rz(alpha) Rx(beta), B1 stays in the plane z0 = 0 on its own);
//  - rods with mass: a body on a Universal at the rocker tip C_i (resp. the
//    horn ball E_i), first axis along the rocker (resp. feathering) axis,
//    closed at the other ball by a Constraint::Ball. A slender bar has no
//    inertia about its own axis, so the omitted spin does no work: this is
//    the ball-ended rod exactly, and for rod 1 (whose far end stays in
//    z0 = 0) the Universal stays at its first axis: the planar link.
//  - phi_1..3 and theta_t (on both the hub and the ring) follow prescribed
//    Motions; the blade moments are body torques on the grips.
class SimbodyMechanism {
 public:
  explicit SimbodyMechanism(const Params& p);
  ~SimbodyMechanism();
  SimbodyMechanism(const SimbodyMechanism&) = delete;
  SimbodyMechanism& operator=(const SimbodyMechanism&) = delete;

  // Assemble the state (positions, then velocities), solve the constrained
  // accelerations and read back the pose, pitches and driving torques.
  // On success the assembled state becomes the next Guess::previous.
  // On failure returns false, leaves the stored state untouched and, if
  // `error` is given, says why.
  bool evaluate(const State& s, Result& out, std::string* error = nullptr,
                Guess guess = Guess::previous);

  // Forget the stored state: the next Guess::previous starts from the
  // reference configuration.
  void reset();

  // Every body with its mass and centre of mass at the last successful
  // evaluate() (the reference configuration before any).
  std::vector<BodyCom> body_coms() const;

  // Gravitational potential energy sum m g y_cm of those bodies (J).
  double potential_energy() const;

  // Kinetic energy of the last evaluated state (J), from Simbody.
  double kinetic_energy() const;

  // Accuracy asked of the position projection (scaled constraint error).
  void set_assembly_accuracy(double a);

  // Mass given to a body whose Params mass is zero but whose inertia is not
  // (Simbody stores inertia per unit mass): e.g. the blade of Table 1.
  static constexpr double kTinyMass = 1e-12;  // kg

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// ------------------------------------------------------------------ scenario
// The paper's numerical example (MODEL.md, last section).
struct PaperMotion {
  double amplitude = 0.6;  // A_m of the blade moments, N m (0: inertia only)
  // q, qd, qdd and the blade moments at time t (analytic derivatives).
  State at(double t) const;
};

struct ScenarioOptions {
  double t0 = 0.0, t1 = 2.0, dt = 1e-3;  // s
  PaperMotion motion;
};

struct Sample {
  double t = 0;
  State state;
  Result result;
};

// Run the scenario sample by sample, each assembled from the previous one
// (the first from the reference configuration). Returns false (and stops) at
// the first sample that fails; `out` holds the samples done.
bool run_paper_scenario(SimbodyMechanism& m, const ScenarioOptions& o, std::vector<Sample>& out,
                        std::string* error = nullptr);

}  // namespace swashplate::reference
