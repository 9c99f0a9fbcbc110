// Independent multibody reference of the whole swashplate, built in Simbody
// (docs/reference_simbody.md).
//
// Any mechanism that swashplate::Params describes (3 or 4 servos with their
// own pivots, axes, arms and pushrods; an anti-rotation guide at psi_g; a
// ring whose yaw is `relative` or set by a driver at psi_d; 1 to 8 blades)
// is assembled from bodies, joints and closures alone: Simbody solves the
// loop closures and the constrained dynamics, with none of the project's
// closed-form kinematics (servo_angles, track_pose, blade_pitch, ...) and
// none of its frames (no guide frame, no R_NR formula) involved. Its only
// input is swashplate::Params. It is a check of the kinematics and of
// inverse_dynamics() (core/dynamics.hpp), not a real-time component: it
// allocates, may throw inside (caught by evaluate()) and is slow.
//
// Simbody stays out of this header (pimpl), so any target may include it;
// only the swashplate_reference library links Simbody.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "swashplate/core/params.hpp"

namespace swashplate::reference {

// One state of the generalised coordinates q = (phi_1..phi_n, theta_t) and
// the blade pitching moments about +u_k (positive along +theta_k), N m.
// Only the first n servo entries and the first n_b moments are read.
struct State {
  double phi[kMaxServos] = {0, 0, 0, 0};       // servo angles (rad)
  double phi_dot[kMaxServos] = {0, 0, 0, 0};   // rad/s
  double phi_ddot[kMaxServos] = {0, 0, 0, 0};  // rad/s^2
  double azimuth = 0, azimuth_rate = 0, azimuth_accel = 0;  // theta_t (rad, rad/s, rad/s^2)
  double blade_moment[kMaxBlades] = {0, 0, 0, 0, 0, 0, 0, 0};
};

// What Simbody found at that state.
struct Result {
  int servo_count = 0, blades = 0;
  // Plate pose (h, alpha, beta) as docs/model.md defines it, O' = (0, H + h, 0),
  // R_NR = Ry(psi_g) Rz(alpha) Rx(beta) Ry(-psi_g): the first two angles of
  // the plate's gimbal (whose frames are the guide's), its third (the yaw) is
  // held at zero by the guide constraint. Rates and accelerations likewise.
  double h = 0, alpha = 0, beta = 0;
  double x_dot[3] = {0, 0, 0};   // (h, alpha, beta)'
  double x_ddot[3] = {0, 0, 0};  // (h, alpha, beta)''
  // Blade pitches theta_1..theta_nb (grip pin angles), rates, accelerations.
  double pitch[kMaxBlades] = {0, 0, 0, 0, 0, 0, 0, 0};
  double pitch_dot[kMaxBlades] = {0, 0, 0, 0, 0, 0, 0, 0};
  double pitch_ddot[kMaxBlades] = {0, 0, 0, 0, 0, 0, 0, 0};
  // The servo arms' angles as assembled: the requested ones for driven
  // servos; with 4 servos, servo 4 follows its pushrod (see `tau`), and its
  // angle, rate and acceleration are what the plate gives it.
  double phi[kMaxServos] = {0, 0, 0, 0};
  double phi_dot[kMaxServos] = {0, 0, 0, 0};
  double phi_ddot[kMaxServos] = {0, 0, 0, 0};
  // The torque each servo applies to its arm, positive toward increasing
  // phi_i (right-handed about a_i), N m. 3 servos: the torques. 4 servos: the
  // actuation is redundant; here servos 1-3 are driven and servo 4's arm
  // follows its pushrod torque-free (tau[3] = 0): one of the distributions
  // with J^T tau = pose_force. Compare pose_force, not individual torques.
  double tau[kMaxServos] = {0, 0, 0, 0};
  // False for a description without mass data (Params::has_mass_data): the
  // kinematics are solved with stand-in masses and every torque is zero.
  bool has_torques = true;
  // J^T tau: the generalised force the servo torques apply to the pose
  // (h, alpha, beta), N, N m, N m; independent of how the torques are shared.
  // Found with the plate's slider and gimbal driven along the pose (and every
  // arm free): their motion forces. Zero when not computed (see
  // SimbodyMechanism::set_pose_force).
  double pose_force[3] = {0, 0, 0};
  bool has_pose_force = false;
  // Generalised force paired with theta_t (about +Y0): the shaft torque on
  // the hub plus, with the `relative` ring, the torque that turns the ring
  // relative to the plate (both mobilizers are driven by theta_t):
  // tau_t = tau_hub + tau_ring. With a driver the hub alone is driven and
  // the driver pin carries the ring: tau_ring = 0.
  double tau_t = 0;
  double tau_hub = 0, tau_ring = 0;
  // tau_t found again with the pose driven instead of the servos (equal to
  // tau_t: phi does not depend on theta_t); 0 without the pose force.
  double tau_t_pose_driven = 0;
  // 4 servos: servo 4's rod-length mismatch |B_4 - C_4(phi_4)| - l_4 at the
  // requested phi_4 (m, > 0 too long): 0 when the four angles agree.
  double binding = 0;
  // Largest closure residuals after assembly (pushrods, links, guide,
  // driver): distance (m), its rate (m/s) and acceleration (m/s^2), from the
  // bodies' station kinematics, not from Simbody's constraint errors.
  double position_error = 0, velocity_error = 0, acceleration_error = 0;
};

// Centre of mass of one Simbody body at the last evaluated state, in {0}.
struct BodyCom {
  std::string name;
  double mass = 0;  // as given to Simbody (see SimbodyMechanism::kTinyMass)
  double com[3] = {0, 0, 0};
};

// Where evaluate() starts the assembly from.
enum class Guess {
  previous,   // the last assembled state (a time series: the previous sample)
  reference,  // the design pose (h = alpha = beta = 0) with the servos at their
              // reference angles, then continuation in phi along the straight path
};

// The Simbody model of a Params description. Modelling choices
// (docs/reference_simbody.md):
//  - servo arms: Pin about a_i through A_i, angle phi_i, driven by Motions;
//  - plate: Slider along Y0 (h) -> massless carrier -> Gimbal whose frames
//    are {0} turned by psi_g with axes (z, x, y), so its angles are (alpha,
//    beta, yaw); the anti-rotation guide is a Constraint::PointInPlane that
//    keeps the plate's radial(psi_g) point in the vertical plane through the
//    shaft at psi_g (it makes the yaw zero);
//  - ring: Pin on the plate about its normal; `relative`: driven by theta_t;
//    `driver`: free, with a PointInPlane keeping the ring's radial(psi_d)
//    point in the hub's vertical plane at psi_d (which turns with theta_t);
//  - hub: massless Pin about +Y0 at Q driven by theta_t; grips: Pins on the
//    hub about Ry(2 pi (k-1)/n_b) u; blades: Weld to the grips;
//  - massless pushrods and links: Constraint::Rod between the ball centres;
//    with mass: a slender-bar body on a Universal at the arm's (horn's) ball,
//    closed at the other ball by a Constraint::Ball;
//  - 4 servos: servos 1-3 driven, servo 4's arm free (it follows its rod);
//  - the blade moments: body torques M_k u_k on the grips.
class SimbodyMechanism {
 public:
  // Builds both Simbody systems and assembles the design pose. Throws
  // std::invalid_argument for a description it cannot model (servo_count
  // not 3 or 4, blades not 1..8, an axis of zero length, a rod or link of
  // non-positive length) and std::runtime_error if the design pose does not
  // assemble.
  explicit SimbodyMechanism(const Params& p);
  ~SimbodyMechanism();
  SimbodyMechanism(const SimbodyMechanism&) = delete;
  SimbodyMechanism& operator=(const SimbodyMechanism&) = delete;

  // Assemble the state (positions, then velocities), solve the constrained
  // accelerations and read back the pose, pitches and driving torques; then
  // (unless switched off) drive the pose instead to find J^T tau.
  // On success the assembled state becomes the next Guess::previous.
  // On failure returns false, leaves the stored state untouched and, if
  // `error` is given, says why: a closure that does not close (named: "pushrod
  // 2", "pitch link 1", "guide", "driver"), a servo arm or a horn past its dead
  // point ("horn 1 flipped: ..."), the plate upside down, the ring half a turn
  // off its driver, a non-finite input, or Simbody's own exception.
  bool evaluate(const State& s, Result& out, std::string* error = nullptr, Guess guess = Guess::previous);

  // Forget the stored state: the next Guess::previous starts from the design pose.
  void reset();

  int servo_count() const;
  int blades() const;

  // The servo angles at the design pose (the working solutions Simbody's
  // assembly reaches from phi = 0: zero for Table 1) and the blade pitch there.
  std::vector<double> reference_servo_angles() const;
  double reference_pitch() const;

  // Every body with its mass and centre of mass at the last successful
  // evaluate() (the design pose before any). Without mass data, the
  // stand-in masses the kinematics were solved with.
  std::vector<BodyCom> body_coms() const;

  // Gravitational potential energy sum m g y_cm of those bodies (J).
  double potential_energy() const;

  // Kinetic energy of the last evaluated state (J), from Simbody.
  double kinetic_energy() const;

  // Accuracy asked of the position projection (scaled constraint error).
  void set_assembly_accuracy(double a);

  // Whether evaluate() also finds J^T tau (a second assembly; default true).
  void set_pose_force(bool on);

  // Mass given to a body whose Params mass is zero but whose inertia is not
  // (Simbody stores inertia per unit mass): e.g. the blade of Table 1.
  static constexpr double kTinyMass = 1e-12;  // kg

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// ------------------------------------------------------------------ scenario
// The paper's numerical example (docs/model.md, last section), for 3 servos and 2
// blades: phi_1..3 and theta_t, the moments M_b1, M_b2.
struct PaperMotion {
  double amplitude = 0.6;  // A_m of the blade moments, N m (0: inertia only)
  // q, its rates and accelerations and the blade moments at time t (analytic derivatives).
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

// Run a motion sample by sample, each assembled from the previous one (the
// first from the design pose). Returns false (and stops) at the first sample
// that fails; `out` holds the samples done.
bool run_scenario(SimbodyMechanism& m, const std::function<State(double)>& motion, double t0, double t1, double dt,
                  std::vector<Sample>& out, std::string* error = nullptr);

// The paper's scenario (run_scenario with o.motion).
bool run_paper_scenario(SimbodyMechanism& m, const ScenarioOptions& o, std::vector<Sample>& out,
                        std::string* error = nullptr);

}  // namespace swashplate::reference
