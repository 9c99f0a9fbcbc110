// How exact is a helicopter whose description was measured with calipers and
// a protractor (docs/calibration.md): the measured quantities of a
// description, their tolerances, and what those do to the blade pitch the
// exact mixer delivers. Offline layer: double precision, allocates, throws
// std::invalid_argument for options that make no sense; failures of the
// mechanism come back as a Status.
//
// The quantities. Each is one number of the description's measured form
// (docs/params.md, "The measured form"; io/measured.hpp), named by the key a
// builder types there: "servo[2].rod", "servo[1].arm_angle",
// "rotor.blade.link", "rotor.hub_height", "plate.guide_azimuth". Changing
// quantity i by d is typing it d larger in the measured file: the
// description is re-expanded from the changed numbers (measured_quantities()
// lists them, the table is in docs/calibration.md):
//   servo[N].axis_azimuth, axis_distance, axis_height   where the arm's hub is on the output axis
//   servo[N].axis_orientation  the axis's angle from the ball's radial (tangential = 90 deg, radial = 0)
//   servo[N].arm_length, arm_angle   the arm (arm_angle: its angle at phi = 0, where the spline and the
//                              servo's electrical neutral put it; kind `neutral`)
//   servo[N].ball_radius, ball_azimuth, ball_height   the plate's ball (its azimuth also sets the axis's)
//   servo[N].rod               the pushrod
//   plate.guide_azimuth, rotor.hub_height, rotor.driver_azimuth (a driver ring only)
//   rotor.blade.azimuth, horn_length, horn_offset, horn_height, ring_ball_radius, ring_ball_azimuth,
//   ring_ball_height, link     blade 1's grip, horn, ring ball and pitch link
// Every description whose vectors have a measured form (horizontal servo and
// feathering axes, arms normal to their axes) has these quantities; one
// without has none (measured_quantities() is empty).
//
// The pitch error. The exact mixer of the nominal description turns a
// command into servo angles phi(cmd); the real helicopter, whose quantities
// differ by delta, puts its blades at theta(phi(cmd), theta_t; delta). The
// error at an envelope point p = (cmd, theta_t) is
//   e_p(delta) = theta(phi(cmd), theta_t; delta) - theta(phi(cmd), theta_t; 0),
// blade 1 (every blade is blade 1's geometry turned, so blade 1 over the
// rotor azimuths covers them all). Its sensitivity s_p,i = de_p/d delta_i
// (exact first derivatives: dual numbers through the closures and the
// implicit function theorem), and the servo sensitivity dphi_j(cmd)/d delta_i
// of the exact mixer (how far the mixer of a description measured delta_i
// larger would move servo j).
//
// A tolerance t_i is the half-width of a uniform distribution of delta_i on
// [-t_i, t_i] (sigma_i = t_i / sqrt(3)). Over the envelope:
//   worst case   W = max_p sum_i |s_p,i| t_i   (first order, every quantity at its worst);
//   RSS          sigma_p = sqrt(sum_i s_p,i^2 sigma_i^2), reported as max_p sigma_p;
//   Monte Carlo  `samples` draws of delta (seeded), each the exact (nonlinear)
//                e_p by the core's direct kinematics; the standard deviation of
//                e_p at every p, reported as its max over p (equal to the RSS
//                in the linear regime);
//   contribution c_i = 2 sigma_i max_p |s_p,i| (quantity i's 2-sigma at its worst
//                point), the ranking by c_i, and the precision each must be
//                measured to for a target 2-sigma pitch accuracy T: with the
//                quantities sorted by c_i, the fewest k whose improvement
//                leaves R^2 = sum_(j > k) c_j^2 < T^2, each of them given the
//                budget b = sqrt((T^2 - R^2) / k): t_i' = t_i b / c_i (the
//                others keep t_i); `alone` = the tolerance at which quantity
//                i alone would use the whole target (t_i T / c_i).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "swashplate/analysis/thread_pool.hpp"
#include "swashplate/core/constants.hpp"
#include "swashplate/core/params.hpp"
#include "swashplate/core/status.hpp"
#include "swashplate/core/types.hpp"

namespace swashplate {

// What kind of number a quantity is: its default tolerance comes from its kind.
enum class QuantityKind : std::uint8_t {
  length,   // m
  angle,    // rad
  neutral,  // rad: a servo arm's neutral angle, whose tolerance is in spline teeth
};
const char* to_string(QuantityKind k) noexcept;

// Which number of the measured form a quantity is.
enum class QuantityEffect : std::uint8_t {
  axis_azimuth, axis_distance, axis_height, axis_orientation, arm_length, arm_angle,
  ball_radius, ball_azimuth, ball_height, rod,
  guide_azimuth, hub_height, driver_azimuth,
  blade_azimuth, horn_length, horn_offset, horn_height, ring_ball_radius, ring_ball_azimuth, ring_ball_height, link,
};

struct MeasuredQuantity {
  std::string key;      // the measured form's key: "servo[1].rod", "rotor.blade.link"
  std::string name;     // the key's last part: "rod", "link"
  QuantityEffect effect = QuantityEffect::rod;
  QuantityKind kind = QuantityKind::length;
  int servo = -1;       // 0-based servo for servo quantities, else -1
  double nominal = 0;   // the quantity's value in the description (m or rad)
  const char* unit = "m";
};

// The measured quantities of a description, servo 1's first, then the
// plate's and the rotor's (driver_azimuth only with a driver ring;
// axis_azimuth only for a hub off the shaft, ring_ball_azimuth only for a
// ring ball off it). Empty when the description has no measured form.
std::vector<MeasuredQuantity> measured_quantities(const Params& p);

// The key of the quantities' earlier names ("servo2.rod" -> "servo[2].rod",
// "servo1.neutral" -> "servo[1].arm_angle", "rotor.link" ->
// "rotor.blade.link", "height" -> "axis_height"), or empty when `key` is not
// one: what a refusal suggests instead.
std::string renamed_quantity_key(std::string_view key);

// p with each quantity q[i] changed by delta[i]: its measured form with the
// numbers changed, expanded again (each arm's centre of mass keeps its place
// on the arm). Throws std::invalid_argument if the sizes differ.
Params perturbed_params(const Params& p, const std::vector<MeasuredQuantity>& q, const std::vector<double>& delta);

// Default tolerances by kind, and the spline the neutral's is counted in.
struct ToleranceDefaults {
  double length = 1e-4;          // +-0.1 mm: calipers
  double angle = 0.5 * kDeg;     // +-0.5 deg: a protractor or an azimuth marked on a frame
  double neutral_teeth = 1.0;    // +-1 spline tooth: where the arm sits on the spline
  int spline_teeth = 25;         // 25T (Futaba, and most 1:1 heli servos): 14.4 deg a tooth
  double tooth() const noexcept { return Constants<double>::two_pi / double(spline_teeth); }
};

// A tolerance set by key: "servo2.rod" (that quantity), "rod" (every servo's
// rod), or a kind "length", "angle", "neutral" (every quantity of it). A
// later override wins over an earlier one; an exact key wins over a name,
// a name over a kind.
struct ToleranceOverride {
  std::string key;
  double value = 0;  // the half-width, SI (m or rad)
};

// "0.05 mm", "0.05mm", "1e-4" (SI: m or rad), "0.2 deg", "0.5 tooth" (or
// "teeth"; the neutral kind only), "3 um", "0.01 rad". Throws
// std::invalid_argument with the reason for anything else, a negative or
// non-finite value, or a unit of the wrong kind.
double parse_tolerance_value(std::string_view text, QuantityKind kind, const ToleranceDefaults& d);

// The half-width of every quantity: its kind's default, then the overrides.
// Throws std::invalid_argument naming an override key that matches no quantity.
std::vector<double> tolerances_for(const std::vector<MeasuredQuantity>& q, const ToleranceDefaults& d,
                                   const std::vector<ToleranceOverride>& overrides);

// The command envelope: collective theta_0 in [-collective_max,
// collective_max] (collective_steps values), cyclic magnitude a in
// [0, cyclic_max] (cyclic_steps values, a = 0 once per collective) in
// `directions` directions, cmd = cyclic_command(theta_0, a, psi) (commands
// the exact mixer cannot reach are left out), each at `azimuths` rotor
// azimuths theta_t = 2 pi j / azimuths.
struct ToleranceEnvelope {
  double collective_max = 10 * kDeg;
  int collective_steps = 3;
  double cyclic_max = 8 * kDeg;
  int cyclic_steps = 2;
  int directions = 8;
  int azimuths = 12;
};

// One command of the envelope.
struct EnvelopeCommand {
  PitchCommand<double> command;
  double collective = 0, magnitude = 0, direction = 0;  // rad
  ServoAngles<double> phi;     // the nominal exact mixer's servo angles
  PlatePose<double> pose;      // and its pose
};

struct ToleranceOptions {
  ToleranceEnvelope envelope;
  ToleranceDefaults defaults;
  std::vector<ToleranceOverride> overrides;
  double target = 0.1 * kDeg;  // the 2-sigma pitch accuracy wanted (rad)
  int samples = 1000;          // Monte-Carlo draws (0: none)
  std::uint64_t seed = 1;
  ThreadOptions threads;
  // When not empty, the points analysed instead of the envelope's: each its
  // command, the servo angles phi that deliver it (a flight stack's, not
  // necessarily the exact mixer's) and the nominal pose at phi
  // (servo_angle_commands). The blade pitch error is then that of phi held
  // fixed; the servo sensitivities stay those of the exact mixer at the command.
  std::vector<EnvelopeCommand> commands;
};


// One point: a command at a rotor azimuth.
struct EnvelopePoint {
  int command = 0;             // index into ToleranceReport::commands
  double theta_t = 0;          // rad
  double pitch = 0;            // the nominal blade-1 pitch there (rad)
  double worst_case = 0;       // sum_i |s_p,i| t_i (rad)
  double rss = 0;              // sigma_p (rad)
  double mc_sigma = 0, mc_mean = 0, mc_max = 0;  // Monte Carlo: sd, mean and largest |e_p| (rad)
};

struct QuantitySensitivity {
  MeasuredQuantity quantity;
  double tolerance = 0;        // t_i (SI)
  double sigma = 0;            // t_i / sqrt(3)
  double pitch = 0;            // max_p |s_p,i| (rad of pitch per unit of the quantity)
  int pitch_point = -1;        // where (index into ToleranceReport::points)
  double pitch_signed = 0;     // s_p,i there
  // The exact mixer's servo angles: max over commands of |dphi_j/d delta_i|
  // (rad per unit), per servo, and where.
  std::vector<double> servo;
  std::vector<int> servo_command;
  double contribution = 0;     // c_i = 2 sigma_i pitch (rad)
  double worst_case = 0;       // t_i pitch (rad)
  double share = 0;            // c_i^2 / sum_j c_j^2
  double required = 0;         // t_i': the tolerance for the target (SI; = t_i when no change is needed)
  double alone = 0;            // t_i T / c_i (infinite sensitivity 0: reported as 0 = no bound)
};

struct ToleranceReport {
  std::vector<QuantitySensitivity> quantities;  // in the order of measured_quantities()
  std::vector<int> ranking;                     // indices into `quantities`, by contribution, largest first
  int dominant = 0;                             // the fewest of `ranking` whose shares sum to 90 %
  std::vector<EnvelopeCommand> commands;        // the reachable envelope commands
  long unreachable = 0;                         // envelope commands left out
  std::vector<EnvelopePoint> points;            // commands x azimuths, command-major
  // s_p,i, point-major (points.size() rows of quantities.size()).
  std::vector<double> sensitivity;
  // dphi_j/d delta_i per command: [command][servo][quantity] flattened.
  std::vector<double> servo_sensitivity;
  double worst_case = 0;       // max_p W_p (rad)
  int worst_case_point = -1;
  double rss = 0;              // max_p sigma_p (rad)
  int rss_point = -1;
  // Servo angles of the exact mixer: per servo, max over commands of
  // sqrt(sum_i (dphi_j/d delta_i)^2 sigma_i^2) (rad).
  std::vector<double> servo_rss;
  // Monte Carlo (samples > 0).
  long samples = 0, failed = 0;  // draws used; draws whose mechanism did not assemble somewhere (left out)
  double mc_sigma = 0;           // max_p of the sampled sd (rad)
  int mc_point = -1;
  double mc_max = 0;             // the largest |e_p| of any draw (rad)
  double target = 0;
  int to_improve = 0;            // k of the allocation above (0: the target is met as it is)
};

// The analysis over the envelope. Fails with the first failure of the
// nominal mechanism (invalid_model; every envelope command unreachable:
// command_unreachable). Throws std::invalid_argument for nonsense options
// (steps < 1, azimuths < 1, negative samples, bad overrides).
Status<double> analyse_tolerances(const Params& p, const ToleranceOptions& o, ToleranceReport& out);

// The points of `commands` driven by the servo angles `phi` (one each): the
// nominal pose at phi (Newton from the exact mixer's pose of the command,
// else the direct kinematics from the design pose; least squares with 4
// servos). A command whose angles do not assemble is left out and counted in
// `failed`.
std::vector<EnvelopeCommand> servo_angle_commands(const Params& p, const std::vector<PitchCommand<double>>& commands,
                                                  const std::vector<ServoAngles<double>>& phi, long* failed);

// The uncertainty of a flight stack's delivered blade pitch on p: the
// stack's settings `s` held fixed, the analysis at its servo angles
// stack_servo_angles(s, cmd) for each of `commands` (a stack fit's rows) at
// o.envelope.azimuths rotor azimuths: e_p(delta) = theta(phi_s(cmd),
// theta_t; delta) - theta(phi_s(cmd), theta_t; 0), the sensitivities, RSS,
// worst case and Monte Carlo as above. out.unreachable counts the commands
// whose stack angles do not assemble. Fails as analyse_tolerances does.
struct StackSetup;
Status<double> stack_uncertainty(const Params& p, const StackSetup& s, const std::vector<PitchCommand<double>>& commands,
                                 const ToleranceOptions& o, ToleranceReport& out);

// The envelope's commands (reachable by the nominal exact mixer of m's
// description p) and the count left out; used by calibration too.
std::vector<EnvelopeCommand> envelope_commands(const Params& p, const ToleranceEnvelope& e, long* unreachable);

// Blade `blade`'s (0-based) pitch at servo angles phi and rotor azimuth
// theta_t for the description p changed by delta, with its derivative in
// every quantity (d, quantities' size) and in every servo angle (dphi,
// servo_count), by the kinematics of this layer; seed: a pose near the
// answer (the nominal pose at phi). False where the mechanism does not
// assemble. (What calibration's readings are fitted with.)
bool measured_pitch(const Params& p, const std::vector<MeasuredQuantity>& q, const std::vector<double>& delta,
                    const ServoAngles<double>& phi, double theta_t, int blade, const PlatePose<double>& seed,
                    double& pitch, std::vector<double>* d = nullptr, std::vector<double>* dphi = nullptr);

// The exact mixer's servo angles for cmd on p changed by delta, with
// dphi_j/d delta_i (servo-major: d[j * q.size() + i]). False where it fails.
bool measured_mix(const Params& p, const std::vector<MeasuredQuantity>& q, const std::vector<double>& delta,
                  const PitchCommand<double>& cmd, const PlatePose<double>& seed, ServoAngles<double>& phi,
                  std::vector<double>* d = nullptr);

}  // namespace swashplate
