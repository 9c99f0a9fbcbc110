// Calibration from pitch-gauge readings (docs/calibration.md): the measured
// quantities of a description (analysis/tolerance.hpp) and an optional gauge
// zero offset estimated from blade-pitch readings taken at known servo
// angles, by regularised nonlinear least squares (Ceres), with the
// uncertainty that remains, the readings that disagree with every geometry,
// and the readings that would help most. Offline layer: double precision,
// allocates, throws std::invalid_argument for options that make no sense;
// failures of the mechanism come back as a Status.
//
// The model of a reading j (servo angles phi_j, blade k_j, rotor azimuth
// theta_t,j, gauge reading y_j):
//   y_j = theta_kj(phi_j, theta_t,j; delta) + g + noise,
// noise of standard deviation sigma_j, sigma_j^2 = noise^2 + sum_i
// (d theta / d phi_i)^2 servo_noise^2 (the gauge's own noise and the servo
// angles' quantisation, propagated at the nominal description). The
// estimate minimises
//   sum_j ((theta_kj + g - y_j) / sigma_j)^2 + sum_i (delta_i / s_i)^2 + (g / s_g)^2
// over the fitted quantities delta and g: the readings' misfit plus the
// tolerances as Gaussian priors toward the nominal description, s_i = t_i /
// sqrt(3) (the standard deviation of the tolerance's uniform distribution).
// Levenberg-Marquardt from the nominal description with exact Jacobians
// (dual numbers through the closures); the covariance P of (delta, g) is
// Ceres' at the solution (Gauss-Newton: (J^T J)^-1 with the prior rows).
//
// What the readings determine: the scaled data Jacobian J_s (rows / sigma_j,
// columns x s_i) has singular values sv; a direction with sv >= 1 is one the
// readings determine better than the tolerance did (`rank` counts them).
// Quantities whose posterior sd is still above 0.9 of the prior's are
// `undetermined`; unknowns whose columns of J_s the readings see (norm >=
// 0.1) and that are parallel within |cos| > 0.99 are `indistinguishable`:
// the readings fix their combination only, whatever the priors then split.
//
// Outliers: after a fit, each reading's leave-one-out residual
// z_j = r_j / (sigma_j sqrt(1 - h_j)), h_j = J_j P J_j^T (its leverage, J_j
// the reading's normalised Jacobian row): how far it lies from what every
// other reading and the tolerances allow. The worst beyond outlier_sigma is
// flagged and left out, and the fit repeated, while at most a third of the
// readings are flagged.
//
// The next readings: candidates are the envelope's commands at rotor
// azimuths 0, 90, 180, 270 deg, blade 1, at the servo angles of the
// calibrated exact mixer; each greedy pick maximises the drop of
// sum_p var_p over the envelope points p (var_p = s_p^T P s_p, the blade-pitch
// variance left, of the tolerance report's sensitivities s_p), P updated by
// the pick as a new reading would (P -= P j j^T P / (sigma^2 + j P j^T)).
#pragma once

#include <string>
#include <vector>

#include "swashplate/analysis/tolerance.hpp"

namespace swashplate {

struct PitchReading {
  ServoAngles<double> phi;  // the servo angles commanded (rad)
  double pitch = 0;         // the gauge's reading (rad)
  int blade = 0;            // 0-based
  double theta_t = 0;       // rotor azimuth (rad)
};

struct CalibrationOptions {
  ToleranceDefaults defaults;
  std::vector<ToleranceOverride> overrides;
  // Which quantities to estimate: keys, names or kinds as ToleranceOverride
  // matches them; empty: every quantity. The others stay nominal.
  std::vector<std::string> fit;
  bool gauge_offset = true;             // estimate the gauge's zero offset g
  // s_g (rad): a gauge zeroed on the hub's flat (docs/calibration.md). The
  // zero's error passes for a collective offset (every neutral turned
  // alike), which no reading separates: it is the floor of the collective's accuracy.
  double gauge_offset_prior = 0.1 * kDeg;
  double noise = 0.1 * kDeg;            // the gauge's standard deviation (rad)
  double servo_noise = 0;               // each servo angle's standard deviation (rad): quantisation step / sqrt(12)
  double outlier_sigma = 5;             // |z| beyond this is an outlier
  int suggestions = 3;                  // next readings to suggest
  ToleranceEnvelope envelope;           // for the uncertainty left and the suggestions
  double target = 0.1 * kDeg;           // 2-sigma pitch accuracy wanted (rad), for plan_readings
  int max_iterations = 100;
};

struct CalibrationEstimate {
  MeasuredQuantity quantity;
  double tolerance = 0, prior_sd = 0;  // t_i, s_i
  double delta = 0, sd = 0;            // the estimate's change from nominal and its standard deviation
  bool determined = false;             // sd < 0.9 prior_sd
};

struct ReadingFit {
  double nominal = 0;    // the nominal description's prediction (rad)
  double predicted = 0;  // the calibrated description's, with the gauge offset (rad)
  double residual = 0;   // reading - predicted (rad)
  double sigma = 0;      // sigma_j (rad)
  double z = 0;          // leave-one-out z (fitted readings), prediction z r / (sigma sqrt(1 + h)) (outliers)
  bool outlier = false;
};

struct SuggestedReading {
  EnvelopeCommand command;  // the command whose calibrated servo angles to set
  ServoAngles<double> phi;  // those angles (rad)
  double theta_t = 0;       // rotor azimuth to turn blade `blade` to (rad)
  int blade = 0;            // 0-based
  double sd = 0;            // the reading's predicted standard deviation before it (rad)
  double envelope = 0;      // max_p 2 sqrt(var_p) after it (rad)
};

struct CalibrationResult {
  std::vector<CalibrationEstimate> estimates;  // the fitted quantities
  std::vector<double> correlation;             // their posterior correlation, row-major
  bool gauge_fitted = false;
  double gauge_offset = 0, gauge_sd = 0;       // rad
  std::vector<ReadingFit> readings;            // in the input's order
  long outliers = 0;
  double rms = 0;                              // RMS of the fitted readings' residuals (rad)
  double chi2 = 0;                             // sum of their (residual / sigma)^2
  int rank = 0;                                // directions the readings determine (sv >= 1)
  int unknowns = 0;                            // fitted quantities + the gauge offset
  double condition = 0;                        // sv_max / sv_min of J_s (0 without readings)
  std::vector<double> singular_values;
  // Groups of indices into `estimates`; the index estimates.size() is the gauge offset.
  std::vector<std::vector<int>> indistinguishable;
  std::vector<int> undetermined;                    // indices into `estimates`
  double envelope_prior = 0;      // max_p 2 sigma_p before the readings (rad)
  double envelope_posterior = 0;  // and after (rad)
  std::vector<SuggestedReading> suggestions;
  Params calibrated;              // the description with the estimates applied
  int iterations = 0;
  std::string termination;        // Ceres' termination
};

// Fails with invalid_model for a nominal description that is not one,
// not_converged if the solver stops without a usable solution. Throws
// std::invalid_argument for bad options, a reading's blade out of range,
// or a `fit` entry that matches no quantity.
Status<double> calibrate(const Params& p, const std::vector<PitchReading>& readings, const CalibrationOptions& o,
                         CalibrationResult& out);

// The readings to take, greedily as calibrate() suggests them, from no
// reading until the envelope's 2-sigma pitch uncertainty falls below
// o.target or max_readings are planned: the count needed (-1 if not reached),
// each reading, and the uncertainty before any reading (envelope[0]) and
// after each.
struct ReadingPlan {
  std::vector<SuggestedReading> readings;
  std::vector<double> envelope;
  int needed = -1;
};
Status<double> plan_readings(const Params& p, const CalibrationOptions& o, int max_readings, ReadingPlan& out);

// A synthetic bench, to rehearse a calibration: a helicopter drawn within
// the tolerances (every quantity uniform in [-t_i, t_i], the gauge's zero
// normal with sd gauge_offset_prior when o.gauge_offset, from `seed`), read
// at each planned reading: the servo angles set to multiples of servo_step
// (0: exactly) and landing uniformly within half a step of them, the
// blade's pitch by the core's direct kinematics and blade pitch of the true
// description, plus the gauge's offset and normal noise of sd o.noise.
// Fails where the true helicopter does not assemble at a planned reading.
struct SyntheticBench {
  std::vector<double> delta;   // truth - nominal, per quantity of measured_quantities()
  double gauge_offset = 0;
  Params truth;
  std::vector<PitchReading> readings;
};
Status<double> synthetic_bench(const Params& p, const std::vector<SuggestedReading>& plan,
                               const CalibrationOptions& o, double servo_step, std::uint64_t seed,
                               SyntheticBench& out);

}  // namespace swashplate
