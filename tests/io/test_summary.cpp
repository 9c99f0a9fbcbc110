// The mechanism summary for people (io/summary.hpp, `swash params
// --summary`): every number recomputed from the vectors by this test's own
// formulas (Rodrigues rotations of the arm, the closure by a scan, the
// stacks' clockwise angles), on every template and a clockwise rotor.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "swashplate/core/constants.hpp"
#include "swashplate/core/plate_kinematics.hpp"
#include "swashplate/io/summary.hpp"
#include "swashplate/io/templates.hpp"

namespace swashplate {
namespace {

using V = Vec3<double>;
constexpr double kPi = 3.14159265358979323846;

V arm_ball(const ServoDescription<double>& s, double phi) {
  return s.pivot + Eigen::AngleAxisd(phi, s.axis.normalized()).toRotationMatrix() * s.arm;
}

TEST(Summary, NumbersRecomputedFromTheVectors) {
  for (const MechanismTemplate& t : mechanism_templates()) {
    for (const bool cw : {false, true}) {
      SCOPED_TRACE(std::string(t.name) + (cw ? " cw" : ""));
      Params p = t.build();
      if (cw) {
        p.rotor.rotation = Rotation::cw;
        p.rotor.blade.feathering_axis = -p.rotor.blade.feathering_axis;
      }
      MechanismSummary s;
      std::string why;
      ASSERT_TRUE(summarise(p, s, why)) << why;
      EXPECT_EQ(s.servo_count, p.servo_count);
      EXPECT_EQ(s.clockwise, cw);
      for (int i = 0; i < p.servo_count; ++i) {
        const ServoDescription<double>& d = p.servo[i];
        const ServoSummary& v = s.servo[i];
        const double az = std::atan2(-d.ball[2], d.ball[0]);
        EXPECT_NEAR(std::remainder(v.azimuth - az, 2 * kPi), 0, 1e-15);  // 180 deg may read -180
        // Clockwise from the nose: ArduPilot in (-180, 180], PX4 in [0, 360).
        EXPECT_NEAR(std::remainder(v.ardupilot_pos + az, 2 * kPi), 0, 1e-14);
        EXPECT_GT(v.ardupilot_pos, -kPi);
        EXPECT_LE(v.ardupilot_pos, kPi);
        EXPECT_NEAR(std::remainder(v.px4_angle + az, 2 * kPi), 0, 1e-14);
        EXPECT_GE(v.px4_angle, 0);
        EXPECT_LT(v.px4_angle, 2 * kPi);
        // phi_ref closes the rod at the design pose and is the smaller root
        // (a scan of the closure over a turn, 0.01 deg).
        const V B = V(0, p.plate.height, 0) + d.ball;
        EXPECT_NEAR((B - arm_ball(d, v.phi_ref)).norm() - d.rod, 0, 1e-15);
        double other = 1e9;
        for (int k = -18000; k < 18000; ++k) {
          const double a = k * 0.01 * kDeg, b = (k + 1) * 0.01 * kDeg;
          const double fa = (B - arm_ball(d, a)).norm() - d.rod, fb = (B - arm_ball(d, b)).norm() - d.rod;
          if (fa * fb <= 0 && std::abs(0.5 * (a + b) - v.phi_ref) > 0.01 * kDeg)
            other = std::min(other, std::abs(0.5 * (a + b)));
        }
        EXPECT_LT(std::abs(v.phi_ref), other);
        // The rod from vertical and the arm against the rod.
        const V C = arm_ball(d, v.phi_ref), rod = B - C;
        const V K = d.pivot + d.axis.dot(d.arm) * d.axis;
        EXPECT_NEAR(v.rod_tilt, std::acos(rod[1] / rod.norm()), 1e-7);
        EXPECT_NEAR(v.arm_rod_angle, std::acos((C - K).normalized().dot(rod.normalized())), 1e-7);
        EXPECT_NEAR(v.travel_below, v.phi_ref - d.travel_min, 1e-15);
        EXPECT_NEAR(v.travel_above, d.travel_max - v.phi_ref, 1e-15);
      }
      // The height range: a level plate works just inside and fails just outside.
      const Model<double> m(p);
      auto works = [&](double h) {
        ServoAngles<double> phi;
        if (!servo_angles(m, PlatePose<double>{h, 0, 0}, phi)) return false;
        for (int i = 0; i < m.servo_count; ++i)
          if (phi[i] < p.servo[i].travel_min || phi[i] > p.servo[i].travel_max) return false;
        return true;
      };
      EXPECT_TRUE(works(s.height_max - 1e-7));
      EXPECT_FALSE(works(s.height_max + 1e-7));
      EXPECT_TRUE(works(s.height_min + 1e-7));
      EXPECT_FALSE(works(s.height_min - 1e-7));
      EXPECT_GT(s.height_max, 0.002);
      EXPECT_LT(s.height_min, -0.002);
      // Blade 1's azimuth: the templates put it on the right.
      EXPECT_NEAR(s.blade_azimuth, -kPi / 2, 1e-15);
      // A template resembles itself.
      EXPECT_NEAR(s.nearest_rms, 0, 1e-12);
      EXPECT_EQ(s.nearest_template, std::string(t.name));
      const std::string text = summary_text(s, std::string(t.name));
      EXPECT_NE(text.find("counter-clockwise from the nose seen from above"), std::string::npos);
      EXPECT_NE(text.find("clockwise from the nose"), std::string::npos);
    }
  }
}

TEST(Summary, DesignCollectiveIsTheBladePitchAtTheDesignPose) {
  // By hand on Table 1: the horn and ring ball both 30 mm out, the link 60 mm
  // = H_R: the link is vertical at zero pitch, so the design collective is 0.
  MechanismSummary s;
  std::string why;
  ASSERT_TRUE(summarise(Params::table1(), s, why));
  EXPECT_NEAR(s.design_collective, 0, 1e-15);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(s.servo[i].phi_ref, 0, 1e-15);
    EXPECT_NEAR(s.servo[i].rod_tilt, 0, 1e-15);
    EXPECT_NEAR(s.servo[i].arm_rod_angle, kPi / 2, 1e-15);
    EXPECT_NEAR(s.servo[i].travel_above, 60 * kDeg, 1e-15);
  }
  // Servo 1 turned 3 deg away from its template's azimuth (40 -> 43 deg): still
  // nearest to h3-140 (h3-135's 45, -45 would be sqrt((2^2 + 5^2) / 3) = 3.1 deg
  // off), RMS 3 / sqrt(3) deg.
  Params p = find_mechanism_template("h3-140")->build();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(3 * kDeg, V::UnitY()).toRotationMatrix();
  ServoDescription<double>& d = p.servo[0];
  d.pivot = R * d.pivot, d.axis = R * d.axis, d.arm = R * d.arm, d.ball = R * d.ball, d.com = R * d.com;
  ASSERT_TRUE(summarise(p, s, why)) << why;
  EXPECT_EQ(s.nearest_template, "h3-140");
  EXPECT_NEAR(s.nearest_rms, 3 * kDeg / std::sqrt(3.0), 1e-12);
}


// Rotorflight's column: the swash type the templates' own descriptions name
// (templates.cpp, written by hand), its elevator servo at the rear as a
// negative pitch rate, each servo's number under it within the mismatch of
// the type's azimuth, and none for 4 servos.
TEST(Summary, RotorflightColumnIsTheTypeTheTemplatesName) {
  for (const MechanismTemplate& t : mechanism_templates()) {
    SCOPED_TRACE(std::string(t.name));
    MechanismSummary s;
    std::string why;
    ASSERT_TRUE(summarise(t.build(), s, why)) << why;
    if (s.servo_count != 3) {
      EXPECT_EQ(s.rotorflight_type, "");
      for (int i = 0; i < s.servo_count; ++i) EXPECT_EQ(s.servo[i].rotorflight_servo, 0);
      continue;
    }
    const std::string names(t.stack_names);
    const std::size_t at = names.find("Rotorflight swash type CP");
    if (at != std::string::npos) {
      EXPECT_EQ(s.rotorflight_type, names.substr(at + 23, 5));
      EXPECT_EQ(s.rotorflight_pitch_flip, names.find("elevator servo at the rear") != std::string::npos);
      EXPECT_FALSE(s.rotorflight_roll_flip);
      EXPECT_LT(s.rotorflight_mismatch, 1 * kDeg);
    } else if (names.find("Rotorflight CP120's azimuths") != std::string::npos) {
      EXPECT_EQ(s.rotorflight_type, "CP120");
      EXPECT_FALSE(s.rotorflight_pitch_flip);
      EXPECT_LT(s.rotorflight_mismatch, 1e-12);
    }
    int seen = 0;
    for (int i = 0; i < 3; ++i) {
      const ServoSummary& v = s.servo[i];
      ASSERT_GE(v.rotorflight_servo, 1);
      ASSERT_LE(v.rotorflight_servo, 3);
      seen |= 1 << (v.rotorflight_servo - 1);
      EXPECT_LE(std::abs(std::remainder(v.rotorflight_azimuth - v.azimuth, 2 * kPi)), s.rotorflight_mismatch + 1e-12);
    }
    EXPECT_EQ(seen, 7);  // each of Rotorflight's servos once
    const std::string text = summary_text(s, std::string(t.name));
    EXPECT_NE(text.find("swash_type " + s.rotorflight_type), std::string::npos);
  }
}

}  // namespace
}  // namespace swashplate
