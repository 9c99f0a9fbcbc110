// The mechanism as a MuJoCo model (MJCF XML, docs/drawing.md): the bodies with
// their masses and inertias, hinges for the servo arms, the hub and the
// grips, the pushrods and pitch links as bars closed by `connect` equality
// constraints, the guide and the ring's yaw as equality constraints, and
// position actuators on the servos and the rotor. Not real-time (it builds a
// std::string).
//
// The model is written at the design state: plate pose h = alpha = beta = 0,
// the servos at their reference angles phi_ref, theta_t = 0 and the blade
// pitches the exact closure gives there (core/mechanism_points.hpp), so that
// MuJoCo's reference configuration qpos0 is assembled and the connect
// constraints, whose second anchor MuJoCo computes at qpos0, hold exactly.
// Every joint's `ref` is its value there, so qpos reads as the library's
// coordinates: servo i's hinge is phi_i, the plate's slide h, its hinges
// alpha and beta (and a yaw the guide holds at 0), the hub's hinge theta_t,
// grip k's hinge theta_k.
//
// Frames: MuJoCo's world is {0} (X0 nose, Y0 up the shaft, Z0 right;
// gravity -g e_y); every body frame is parallel to it at the design state
// (positions relative to the parent body, as MJCF wants them).
//
// The bodies and joints:
//   servo<i>        hinge servo<i> about a_i through A_i
//   pushrod<i>      child of servo<i> at C_i, a universal joint (two hinges
//                   normal to the rod), closed at B_i on the plate by the
//                   connect constraint pushrod<i>
//   plate           slide plate_h along Y0, hinges plate_alpha about
//                   Ry(psi_g) e_z, plate_beta about Ry(psi_g) e_x (turned by
//                   alpha) and plate_yaw about the normal, so that
//                   R = Ry(psi_g) Rz(alpha) Rx(beta) Ry(yaw) Ry(-psi_g);
//                   the joint constraint `guide` holds plate_yaw = 0, which
//                   is the guide's condition (docs/model.md, eq. 2.2): the
//                   plate's radial(psi_g) point stays in the vertical plane
//                   at psi_g exactly when the yaw is zero (|beta| < 90 deg)
//   ring            child of the plate, hinge ring about the plate's normal;
//                   relative (eq. 3.1): the joint constraint ring_yaw holds
//                   ring = rotor; driver (eq. 3.2): a slider body driver on
//                   the hub (two slides, along Y0 and the hub's radial(psi_d))
//                   is connected to the ring's radial(psi_d) point by the
//                   connect constraint `driver`, which keeps that point in
//                   the hub's vertical plane at theta_t + psi_d
//   hub             hinge rotor about Y0 through Q
//   grip<k>         child of the hub, hinge blade<k> about u_k; the blade
//                   is merged into the grip's inertia (it is welded to it)
//   link<k>         child of grip<k> at E_k, a universal joint, closed at D_k
//                   on the ring by the connect constraint link<k>
// Sites mark A_i, C_i, B_i, D_k, E_k, O' and Q (named as in drawings:
// "A1", "C1", ...).
//
// Massless parts (the paper's pushrods and links, the hub, the driver's
// slider, and any body of a description without mass data) get a stand-in
// mass, MjcfOptions::stand_in_mass, as a slender bar or a point: MuJoCo
// needs positive masses on every moving body. A rod's universal joint leaves
// no spin about its own axis, so no axial inertia is needed beyond a
// regularising 1e-3 of the transverse one.
//
// With 4 servos every pushrod is kept: the arms are joints driven by
// position actuators, not prescribed motions, so the constraints are not
// redundant (the constraint Jacobian keeps full row rank); what is
// over-determined is the actuation, as on the real plate: servo angles that
// do not agree with one plate pose make the position actuators fight (the
// binding of core/direct_kinematics.hpp), through the stiffness kp.
#pragma once

#include <string>

#include "swashplate/core/params.hpp"
#include "swashplate/core/status.hpp"

namespace swashplate {

struct MjcfOptions {
  // The step and the constraints' softness that keep MuJoCo's residual below
  // 1e-8 m along the paper's motion on every template (docs/drawing.md, which
  // gives the residual of coarser choices).
  double timestep = 1e-5;            // s, <option timestep>
  std::string integrator = "Euler";  // <option integrator>: Euler, RK4 or implicit
  // The equality constraints: solref = (time constant, damping ratio) and
  // solimp = (impedance, impedance, width). MuJoCo clamps the time constant
  // to at least 2 timesteps and the impedance to [1e-4, 0.9999].
  double constraint_time = 2e-5, constraint_damping = 0.5;  // s, 1
  double impedance = 0.9999;
  double impedance_width = 1e-3;  // m
  double servo_kp = 200.0;        // N m/rad, each servo's position actuator
  double servo_damping = 0.02;    // N m s/rad, joint damping on each servo hinge
  // The rotor's position actuator and joint damping: kp = I w^2 and
  // damping 2 I w, critically damped at the angular frequency w, with I the
  // rotor's moment of inertia about the shaft at the design state.
  double rotor_bandwidth = 200.0;  // rad/s
  double stand_in_mass = 1e-4;     // kg, for a moving body the description gives no mass
  double solver_tolerance = 1e-12;
  int solver_iterations = 200;
  std::string model_name = "swashplate";
};

// The MJCF text of the mechanism `p` at its design state (the contract
// above). Fails with invalid_model (index: 1 + the first issue's ParamKey,
// as build_model), or a failure of the design state's blade pitch
// (upper_rod_unreachable); `xml` is written only on success.
Status<double> write_mjcf(const Params& p, const MjcfOptions& options, std::string& xml);

}  // namespace swashplate
