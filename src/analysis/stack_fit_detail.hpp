// Internals of the stack fit shared by stack_fit.cpp (the comparison),
// stack_fit_settings.cpp (the defaults, the variables, the optimiser) and
// correction_map.cpp. Not installed.
#pragma once

#include <array>
#include <vector>

#include "swashplate/analysis/stack_fit.hpp"

namespace swashplate::stackfit {

// What the fit needs to know about the mechanism, once.
struct Facts {
  int n = 3;
  std::array<double, 4> azimuth{};    // psi of each servo's plate ball in {0} (rad)
  std::array<int, 4> raise_sign{};    // sign of d phi_i / d h at the design pose
  int collective_sign = 1;            // sign of d theta_0 / d h
  Eigen::Matrix2d R = Eigen::Matrix2d::Identity();  // c = R (pitch, roll): the pilots' axes (docs/model.md eq. 4.6)
  double head_phase = 0;              // stacks::Mechanism::head_phase
  double workspace_cyclic = 0;        // the largest cyclic circle inside the workspace at every grid collective
};

// One reachable grid row with the exact mixer's state for it.
struct Row {
  PitchCommand<double> cmd;
  ServoAngles<double> phi;
  PlatePose<double> x;
  int ic = 0, ia = 0, id = 0;  // collective, cyclic and direction indices
};

struct RowSet {
  std::vector<Row> rows;
  long unreachable = 0;
  int zero_collective = 0;  // the grid collective nearest 0
  int full_cyclic = 0;      // the largest grid cyclic
};

struct RowResult {
  bool ok = false, outside = false, limited = false;
  Vec3<double> error = Vec3<double>::Zero();  // delivered - commanded (theta_0, az0, az90)
  double h = 0;        // delivered plate height (m)
  double binding = 0;   // m
  // 4 servos: each rod's mismatch over its arm radius, delta_i / rho_i (rad:
  // the servo angle that would close it), residuals of the fit.
  Vec4<double> mismatch = Vec4<double>::Zero();
  double torque = 0;    // N m
};

Status<double> deliver(const Model<double>& m, const PlatePose<double>& x, PitchCommand<double>& out);
Status<double> mechanism_facts(const Model<double>& m, const StackGrid& g, Facts& f);
void build_rows(const Model<double>& m, const StackGrid& g, RowSet& out);
StackInputs inputs_of(const StackSetup& s, const PitchCommand<double>& cmd);
// The stack's angles in our servo order: output j's angle on servo servo_of_output[j].
void angles_of(const StackSetup& s, const StackInputs& in, ServoAngles<double>& phi, bool* limited);
// The mechanism as the stacks' setup procedures see it.
stacks::Mechanism stack_mechanism(const Facts& f, const StackFitOptions& o);
void evaluate_rows(const Model<double>& m, const RowSet& rows, const StackSetup& s, double stiffness,
                   const ThreadOptions& threads, std::vector<RowResult>& out);
// The fit's data term: the mean square of the rows' error components and,
// with 4 servos, of their rod mismatches delta_i / rho_i, over 3 x rows
// (a row that does not assemble counts kFailedPenalty in each of its 3 components).
double data_cost(const std::vector<RowResult>& r);
// The residuals of one row (3, or 7 with 4 servos), before the 1/sqrt(3 N) scale.
int row_residuals(const RowResult& r, int servo_count, double* out);
inline constexpr double kFailedPenalty = 0.1;
void summarise(const RowSet& rows, const std::vector<RowResult>& r, const StackSetup& s, StackEvaluation& e);

// The defaults and the fit (stack_fit_settings.cpp): fills fit.defaults,
// fit.best, their evaluations, variant, iterations, evaluations, stop_reason.
Status<double> fit_settings(const Model<double>& m, const Facts& f, const RowSet& rows, const StackFitOptions& o,
                            StackFit& fit);

}  // namespace swashplate::stackfit
