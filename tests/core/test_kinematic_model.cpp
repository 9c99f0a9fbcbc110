// The freestanding model construction (core/kinematic_model.hpp) against Model(Params).
#include <gtest/gtest.h>

#include <cmath>

#include "support/alloc_counter.hpp"
#include "support/test_util.hpp"
#include "swashplate/core/kinematic_model.hpp"
#include "swashplate/core/mixer.hpp"

namespace swashplate {
namespace {


[[maybe_unused]] PitchCommand<double> cyclic_command(double t0, double a, double psi) {
  return {t0, t0 + a * std::cos(psi), t0 + a * std::sin(psi)};
}

[[maybe_unused]] Vec3<double> as_vec(const PitchCommand<double>& c) { return {c.collective, c.az0, c.az90}; }

TEST(KinematicModel, DoubleEqualsTheParamsModel) {
  Model<double> k{ModelNoInit{}};
  ASSERT_TRUE(build_kinematic_model(KinematicParams<double>{}, k));
  const Model<double> p(Params::table1());
  EXPECT_TRUE(k.valid);
  EXPECT_EQ(k.L, p.L);
  EXPECT_EQ(k.r, p.r);
  EXPECT_EQ(k.H, p.H);
  EXPECT_EQ(k.l_BC, p.l_BC);
  EXPECT_EQ(k.H_R, p.H_R);
  EXPECT_EQ(k.L_R, p.L_R);
  EXPECT_EQ(k.r_R, p.r_R);
  EXPECT_EQ(k.l_ED, p.l_ED);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(k.B_plate[i], p.B_plate[i]) << i;
    EXPECT_EQ(k.A[i], p.A[i]) << i;
    EXPECT_EQ(k.servo_min[i], p.servo_min[i]);
    EXPECT_EQ(k.servo_max[i], p.servo_max[i]);
  }
}

TEST(KinematicModel, FloatAgreesWithTheCastParamsModel) {
  Model<float> k{ModelNoInit{}};
  ASSERT_TRUE(build_kinematic_model(KinematicParams<float>{}, k));
  const Model<float> p = Model<double>(Params::table1()).cast<float>();
  for (int i = 0; i < 3; ++i) {
    EXPECT_LE((k.B_plate[i] - p.B_plate[i]).cwiseAbs().maxCoeff(), 1e-8f);
    EXPECT_LE((k.A[i] - p.A[i]).cwiseAbs().maxCoeff(), 1e-8f);
  }
}

TEST(KinematicModel, RejectsImpossibleParametersAndMarksTheModelInvalid) {
  auto fails = [](KinematicParams<double> p, int index) {
    Model<double> m{ModelNoInit{}};
    const Status<double> s = build_kinematic_model(p, m);
    EXPECT_EQ(s.error, Error::invalid_model);
    EXPECT_EQ(s.index, index);
    EXPECT_TRUE(std::isfinite(s.amount));
    EXPECT_FALSE(m.valid);
    ServoAngles<double> phi;
    EXPECT_EQ(mix(m, PitchCommand<double>{}, Variant::exact, phi).error, Error::invalid_model);
  };
  KinematicParams<double> p;
  p.L = -1;
  fails(p, 1);
  p = {};
  p.l_ED = NAN;
  fails(p, 8);
  p = {};
  p.l_BC = 0.061;
  fails(p, 9);
  p = {};
  p.r_R = 0.031;
  fails(p, 10);
  p = {};
  p.servo_max[1] = -0.1;
  fails(p, 12);
  p = {};
  p.gravity = NAN;
  fails(p, 14);
}
}  // namespace
}  // namespace swashplate
