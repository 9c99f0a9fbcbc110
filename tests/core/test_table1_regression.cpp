// Table 1 in the general form (Params{}) gives the answers of the core before
// the generalisation: the outputs of the pre-generalisation core (commit
// f95d546, the paper's machine with flat parameters) for 40 seeded inputs,
// recorded in table1_before_general.inc, against today's calls. Every angle
// and pose to 1e-12 (rad, and metres over the 60 mm rod), Jacobians and
// biases to 1e-12 of their largest entry, torques to 1e-12 of their largest
// (the measured worst of each is printed: round-off).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "support/printers.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/dynamics.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/plate_kinematics.hpp"
#include "swashplate/core/rotor_kinematics.hpp"

namespace swashplate {
namespace {

struct Recorded {
  int ok;
  double x[3], az[1], v[3], azd[1], cmd[3], q[4], qd[4], qdd[4], loads[2];
  double phi[3], J[9], xi[3], dk[3];
  double pitch_exact[2], pitch_paper[2];
  double JR_exact[8], JR_paper[8], xiR_exact[2], xiR_paper[2];
  double mix_exact[3], mix_paper[3], pose_exact[3], pose_paper[3];
  double tau_exact[4], tau_paper[4], tau_without_loads[4];
};

// The rows are written as {ok, {x}, {az}, ...}, in this order.
const Recorded kRecorded[] = {
#include "table1_before_general.inc"
};

struct Worst {
  double angle = 0, matrix = 0, torque = 0;
};

void angles(const double* expect, const double* got, int n, double scale_h, Worst& w, const char* what, int row) {
  for (int i = 0; i < n; ++i) {
    const double e = std::abs(expect[i] - got[i]) / (i == 0 && scale_h > 0 ? scale_h : 1.0);
    w.angle = std::max(w.angle, e);
    EXPECT_LE(e, 1e-12) << what << "[" << i << "] row " << row;
  }
}
void relative(const double* expect, const double* got, int n, double& worst, const char* what, int row) {
  double scale = 0;
  for (int i = 0; i < n; ++i) scale = std::max(scale, std::abs(expect[i]));
  for (int i = 0; i < n; ++i) {
    const double e = std::abs(expect[i] - got[i]) / std::max(scale, 1e-300);
    worst = std::max(worst, e);
    EXPECT_LE(e, 1e-12) << what << "[" << i << "] row " << row << ": " << expect[i] << " vs " << got[i];
  }
}

TEST(Table1Regression, GivesTheAnswersOfTheCoreBeforeTheGeneralisation) {
  const Model<double> m;  // Params{} is Table 1
  Worst w;
  int row = 0;
  for (const Recorded& r : kRecorded) {
    ASSERT_EQ(r.ok, 1) << "the recorded core failed on row " << row;
    const PlatePose<double> x{r.x[0], r.x[1], r.x[2]};
    const Vec3<double> v(r.v[0], r.v[1], r.v[2]);
    ServoAngles<double> phi;
    ASSERT_TRUE(servo_angles(m, x, phi).ok()) << row;
    angles(r.phi, phi.phi.data(), 3, 0, w, "servo_angles", row);
    ServoJacobian<double> J;
    ServoVector<double> xi;
    ASSERT_TRUE(servo_jacobian(m, x, phi, J).ok());
    ASSERT_TRUE(servo_bias(m, x, phi, v, xi).ok());
    double Jv[9];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) Jv[i * 3 + j] = J(i, j) * (j == 0 ? 0.0445 : 1.0);  // h column per plate radius
    double Je[9];
    for (int k = 0; k < 9; ++k) Je[k] = r.J[k] * (k % 3 == 0 ? 0.0445 : 1.0);
    relative(Je, Jv, 9, w.matrix, "servo_jacobian", row);
    relative(r.xi, xi.data(), 3, w.matrix, "servo_bias", row);
    PlatePose<double> dk;
    ASSERT_TRUE(direct_kinematics(m, phi, dk).ok());
    const double d[3] = {dk.h, dk.alpha, dk.beta};
    angles(r.dk, d, 3, 0.06, w, "direct_kinematics", row);
    for (int c = 0; c < 2; ++c) {
      const Closure cl = c ? Closure::paper : Closure::exact;
      SCOPED_TRACE(closure_name(cl));
      BladePitch<double> b;
      ASSERT_TRUE(blade_pitch(m, x, r.az[0], cl, b).ok());
      angles(c ? r.pitch_paper : r.pitch_exact, b.theta.data(), 2, 0, w, "blade_pitch", row);
      RotorJacobian<double> JR;
      ASSERT_TRUE(rotor_jacobian(m, x, r.az[0], cl, JR).ok());
      double jr[8], je[8];
      const double* rec = c ? r.JR_paper : r.JR_exact;
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 4; ++j) {
          jr[i * 4 + j] = JR(i, j) * (j == 0 ? 0.03 : 1.0);
          je[i * 4 + j] = rec[i * 4 + j] * (j == 0 ? 0.03 : 1.0);
        }
      relative(je, jr, 8, w.matrix, "rotor_jacobian", row);
      BladeVector<double> xr;
      ASSERT_TRUE(rotor_bias(m, x, r.az[0], cl, v, r.azd[0], xr).ok());
      relative(c ? r.xiR_paper : r.xiR_exact, xr.data(), 2, w.matrix, "rotor_bias", row);
      ServoAngles<double> p;
      PlatePose<double> y;
      ASSERT_TRUE(mix(m, PitchCommand<double>{r.cmd[0], r.cmd[1], r.cmd[2]}, cl, p, &y).ok());
      angles(c ? r.mix_paper : r.mix_exact, p.phi.data(), 3, 0, w, "mix", row);
      const double yp[3] = {y.h, y.alpha, y.beta};
      angles(c ? r.pose_paper : r.pose_exact, yp, 3, 0.06, w, "mix pose", row);
      MechanismState<double> st;
      st.phi.head<3>() << r.q[0], r.q[1], r.q[2];
      st.phi_dot.head<3>() << r.qd[0], r.qd[1], r.qd[2];
      st.phi_ddot.head<3>() << r.qdd[0], r.qdd[1], r.qdd[2];
      st.azimuth = r.q[3], st.azimuth_rate = r.qd[3], st.azimuth_accel = r.qdd[3];
      BladeMoments<double> L;
      L[0] = r.loads[0], L[1] = r.loads[1];
      InverseDynamics<double> id;
      ASSERT_TRUE(inverse_dynamics(m, st, L, cl, id).ok());
      const double t[4] = {id.total.tau[0], id.total.tau[1], id.total.tau[2], id.total.tau_t};
      relative(c ? r.tau_paper : r.tau_exact, t, 4, w.torque, "inverse_dynamics", row);
      if (c == 0) {
        const Torques<double> nl = id.without_loads();
        const double u[4] = {nl.tau[0], nl.tau[1], nl.tau[2], nl.tau_t};
        relative(r.tau_without_loads, u, 4, w.torque, "without_loads", row);
      }
    }
    ++row;
  }
  EXPECT_EQ(row, 40);
  RecordProperty("table1_regression_worst_angle", std::to_string(w.angle));
  std::cout << "[ measured ] Table 1 vs the core before the generalisation (" << row << " rows): worst angle/pose "
            << w.angle << ", Jacobian/bias " << w.matrix << " relative, torque " << w.torque << " relative\n";
}

}  // namespace
}  // namespace swashplate
