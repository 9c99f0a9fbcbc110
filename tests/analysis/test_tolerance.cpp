// Tolerances of a measured description (analysis/tolerance.hpp): the
// quantities act on the description as re-measuring it says, the layer's
// kinematics equal the core's, its exact sensitivities equal central finite
// differences of the core's direct kinematics and exact mixer, Monte Carlo
// through the core agrees with the first-order RSS where the tolerances are
// small, and the precision the ranking asks for meets the target.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "swashplate/analysis/stack_fit.hpp"
#include "swashplate/analysis/tolerance.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/rotor_kinematics.hpp"
#include "swashplate/io/measured.hpp"
#include "swashplate/io/templates.hpp"

namespace swashplate {
namespace {

Params named(std::string_view name) {
  Params p;
  EXPECT_TRUE(mechanism_template(name, p)) << name;
  return p;
}

// A small envelope: 2 collectives x (1 + 3 directions) x 4 azimuths.
ToleranceOptions small_options() {
  ToleranceOptions o;
  o.envelope.collective_steps = 2;
  o.envelope.cyclic_steps = 2;
  o.envelope.directions = 3;
  o.envelope.azimuths = 4;
  o.samples = 0;
  return o;
}

// The core's route: the perturbed description built into a Model, Newton
// from the nominal pose at phi, the core's closed-form blade pitch.
double core_pitch(const Params& p, const std::vector<MeasuredQuantity>& q, const std::vector<double>& delta,
                  const ServoAngles<double>& phi, const PlatePose<double>& seed, double theta_t, int blade) {
  const Model<double> m(perturbed_params(p, q, delta));
  EXPECT_TRUE(m.valid);
  PlatePose<double> x;
  EXPECT_TRUE(track_pose(m, phi, seed, x, 60).ok());
  BladePitch<double> b;
  EXPECT_TRUE(blade_pitch(m, x, theta_t, Closure::exact, b).ok());
  return b[blade];
}

// ---------------------------------------------------------------- the quantities

// The number of the measured form (io/measured.hpp) a key names, as the io
// layer's own measure() gives it: the reference the quantities are checked
// against. axis_orientation as an angle from the ball's radial.
double file_value(const MeasuredParams& m, const MeasuredQuantity& q) {
  const MeasuredServo& s = m.servo[q.servo < 0 ? 0 : q.servo];
  const MeasuredBlade& b = m.blade;
  const std::string& k = q.key;
  if (k.rfind("servo[", 0) == 0) {
    if (q.name == "axis_azimuth") return s.axis_azimuth;
    if (q.name == "axis_distance") return s.axis_distance;
    if (q.name == "axis_height") return s.axis_height;
    if (q.name == "axis_orientation")
      return s.orientation == AxisOrientation::tangential ? kPi / 2
             : s.orientation == AxisOrientation::radial   ? 0.0
                                                          : s.axis_angle;
    if (q.name == "arm_length") return s.arm_length;
    if (q.name == "arm_angle") return s.arm_angle;
    if (q.name == "ball_radius") return s.ball_radius;
    if (q.name == "ball_azimuth") return s.ball_azimuth;
    if (q.name == "ball_height") return s.ball_height;
    if (q.name == "rod") return s.rod;
  }
  if (k == "plate.guide_azimuth") return m.base.plate.guide_azimuth;
  if (k == "rotor.hub_height") return m.base.rotor.hub_height;
  if (k == "rotor.driver_azimuth") return m.base.rotor.driver_azimuth;
  if (k == "rotor.blade.azimuth") return b.azimuth;
  if (k == "rotor.blade.horn_length") return b.horn_length;
  if (k == "rotor.blade.horn_offset") return b.horn_offset;
  if (k == "rotor.blade.horn_height") return b.horn_height;
  if (k == "rotor.blade.ring_ball_radius") return b.ring_ball_radius;
  if (k == "rotor.blade.ring_ball_azimuth") return b.ring_ball_azimuth;
  if (k == "rotor.blade.ring_ball_height") return b.ring_ball_height;
  if (k == "rotor.blade.link") return m.base.rotor.blade.link;
  ADD_FAILURE() << "no measured key " << k;
  return 0;
}

double& file_field(MeasuredParams& m, const MeasuredQuantity& q) {
  MeasuredServo& s = m.servo[q.servo < 0 ? 0 : q.servo];
  MeasuredBlade& b = m.blade;
  const std::string& n = q.name;
  if (q.servo >= 0) {
    if (n == "axis_azimuth") return s.axis_azimuth;
    if (n == "axis_distance") return s.axis_distance;
    if (n == "axis_height") return s.axis_height;
    if (n == "axis_orientation") {
      if (s.orientation != AxisOrientation::angle)
        s.axis_angle = s.orientation == AxisOrientation::tangential ? kPi / 2 : 0.0;
      s.orientation = AxisOrientation::angle;
      return s.axis_angle;
    }
    if (n == "arm_length") return s.arm_length;
    if (n == "arm_angle") return s.arm_angle;
    if (n == "ball_radius") return s.ball_radius;
    if (n == "ball_azimuth") return s.ball_azimuth;
    if (n == "ball_height") return s.ball_height;
    return s.rod;
  }
  if (q.key == "plate.guide_azimuth") return m.base.plate.guide_azimuth;
  if (q.key == "rotor.hub_height") return m.base.rotor.hub_height;
  if (q.key == "rotor.driver_azimuth") return m.base.rotor.driver_azimuth;
  if (n == "azimuth") return b.azimuth;
  if (n == "horn_length") return b.horn_length;
  if (n == "horn_offset") return b.horn_offset;
  if (n == "horn_height") return b.horn_height;
  if (n == "ring_ball_radius") return b.ring_ball_radius;
  if (n == "ring_ball_azimuth") return b.ring_ball_azimuth;
  if (n == "ring_ball_height") return b.ring_ball_height;
  return m.base.rotor.blade.link;
}

// The quantities are the measured form's numbers: each nominal is what the
// io layer's measure() reads off the description; changing quantity i by d
// gives the description io's expand() makes of the measured form with that
// number typed d larger (every vector within 1e-15), and measuring it again
// gives nominal_i + d with every other quantity as it was.
TEST(MeasuredQuantities, EachIsTheMeasuredFormsNumber) {
  for (const MechanismTemplate& t : mechanism_templates()) {
    const Params p = t.build();
    const std::vector<MeasuredQuantity> q = measured_quantities(p);
    ASSERT_GE(q.size(), std::size_t(3 * 9 + 9)) << t.name;
    MeasuredParams m0;
    MeasuredError err;
    ASSERT_TRUE(measure(p, m0, err)) << t.name << ": " << err.message;
    for (const MeasuredQuantity& x : q) {
      // Angles modulo a turn; the axis's orientation is a line's, modulo a half turn.
      const double raw = file_value(m0, x) - x.nominal;
      const double diff = x.name == "axis_orientation"        ? std::remainder(raw, kPi)
                          : x.kind != QuantityKind::length ? std::remainder(raw, 2 * kPi)
                                                           : raw;
      // 4e-16 measured; 1e-14 allowed.
      EXPECT_NEAR(diff, 0.0, 1e-14) << t.name << " " << x.key;
    }
    for (std::size_t i = 0; i < q.size(); ++i) {
      const double d = q[i].kind == QuantityKind::length ? 3e-4 : 2 * kDeg;
      std::vector<double> delta(q.size(), 0.0);
      delta[i] = d;
      const Params pp = perturbed_params(p, q, delta);
      // io's expansion of the measured form with the number changed.
      MeasuredParams mf = m0;
      file_field(mf, q[i]) += d;
      Params pe;
      ASSERT_TRUE(expand(mf, pe, err)) << t.name << " " << q[i].key << ": " << err.message;
      for (int j = 0; j < p.servo_count; ++j) {
        const ServoDescription<double>&a = pp.servo[j], &b = pe.servo[j];
        const double e = (a.pivot - b.pivot).norm() + (a.axis - b.axis).norm() + (a.arm - b.arm).norm() +
                         (a.ball - b.ball).norm() + std::abs(a.rod - b.rod) + (a.com - b.com).norm();
        // 3e-16 measured (round-off of two expansions); 1e-14 allowed.
        EXPECT_LT(e, 1e-14) << t.name << " " << q[i].key << " servo " << j + 1;
      }
      const BladeDescription<double>&a = pp.rotor.blade, &b = pe.rotor.blade;
      EXPECT_LT((a.feathering_axis - b.feathering_axis).norm() + (a.horn - b.horn).norm() +
                    (a.ring_ball - b.ring_ball).norm() + std::abs(a.link - b.link) +
                    std::abs(pp.rotor.hub_height - pe.rotor.hub_height) +
                    std::abs(pp.plate.guide_azimuth - pe.plate.guide_azimuth) +
                    std::abs(pp.rotor.driver_azimuth - pe.rotor.driver_azimuth),
                1e-14)
          << t.name << " " << q[i].key;
      // Measured again: this number moved by d, no other.
      const std::vector<MeasuredQuantity> q2 = measured_quantities(pp);
      ASSERT_EQ(q2.size(), q.size());
      for (std::size_t j = 0; j < q.size(); ++j) {
        double diff = q2[j].nominal - q[j].nominal;
        if (q[j].kind != QuantityKind::length)
          diff = std::remainder(diff, q[j].name == "axis_orientation" ? kPi : 2 * kPi);
        // 4e-16 rad of round-off measured; 1e-14 allowed.
        EXPECT_NEAR(diff, i == j ? d : 0.0, 1e-14) << t.name << " " << q[i].key << " -> " << q[j].key;
      }
    }
  }
}

// The earlier names are refused with the key that replaced them.
TEST(MeasuredQuantities, EarlierNamesSuggestTheMeasuredKeys) {
  EXPECT_EQ(renamed_quantity_key("servo2.rod"), "servo[2].rod");
  EXPECT_EQ(renamed_quantity_key("servo1.neutral"), "servo[1].arm_angle");
  EXPECT_EQ(renamed_quantity_key("servo3.azimuth"), "servo[3].axis_azimuth");
  EXPECT_EQ(renamed_quantity_key("rotor.link"), "rotor.blade.link");
  EXPECT_EQ(renamed_quantity_key("rotor.guide_azimuth"), "plate.guide_azimuth");
  EXPECT_EQ(renamed_quantity_key("height"), "axis_height");
  EXPECT_EQ(renamed_quantity_key("servo[2].rod"), "");
  EXPECT_EQ(renamed_quantity_key("rod"), "");
  const std::vector<MeasuredQuantity> q = measured_quantities(named("h3-120"));
  try {
    tolerances_for(q, ToleranceDefaults{}, {{"servo2.rod", 1e-4}});
    ADD_FAILURE() << "an earlier name was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'servo[2].rod'?"), std::string::npos) << e.what();
  }
  // A description without a measured form (a tilted servo axis) has no quantities.
  Params p = named("table1");
  p.servo[0].axis = Vec3<double>(0, 0.6, 0.8);
  p.servo[0].arm = Vec3<double>(0.025, 0, 0);
  EXPECT_TRUE(measured_quantities(p).empty());
}

TEST(MeasuredQuantities, ToleranceValuesAndOverrides) {
  ToleranceDefaults d;
  EXPECT_DOUBLE_EQ(parse_tolerance_value("0.05 mm", QuantityKind::length, d), 5e-5);
  EXPECT_DOUBLE_EQ(parse_tolerance_value("0.05mm", QuantityKind::length, d), 5e-5);
  EXPECT_DOUBLE_EQ(parse_tolerance_value("2e-4", QuantityKind::length, d), 2e-4);
  EXPECT_DOUBLE_EQ(parse_tolerance_value("1deg", QuantityKind::angle, d), kDeg);
  EXPECT_DOUBLE_EQ(parse_tolerance_value("0.5 tooth", QuantityKind::neutral, d), 0.5 * 2 * kPi / 25);
  EXPECT_DOUBLE_EQ(parse_tolerance_value("2 deg", QuantityKind::neutral, d), 2 * kDeg);
  EXPECT_THROW(parse_tolerance_value("1 deg", QuantityKind::length, d), std::invalid_argument);
  EXPECT_THROW(parse_tolerance_value("1 tooth", QuantityKind::angle, d), std::invalid_argument);
  EXPECT_THROW(parse_tolerance_value("-1 mm", QuantityKind::length, d), std::invalid_argument);
  EXPECT_THROW(parse_tolerance_value("1 furlong", QuantityKind::length, d), std::invalid_argument);
  EXPECT_THROW(parse_tolerance_value("x", QuantityKind::length, d), std::invalid_argument);

  const Params p = named("table1");
  const std::vector<MeasuredQuantity> q = measured_quantities(p);
  // Kind, then name, then key: the more specific wins whatever the order.
  const std::vector<double> t =
      tolerances_for(q, d, {{"servo[2].rod", 1e-6}, {"rod", 2e-6}, {"length", 3e-6}, {"neutral", 0.1}});
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (q[i].key == "servo[2].rod") EXPECT_EQ(t[i], 1e-6);
    else if (q[i].name == "rod") EXPECT_EQ(t[i], 2e-6);
    else if (q[i].kind == QuantityKind::length) EXPECT_EQ(t[i], 3e-6);
    else if (q[i].kind == QuantityKind::neutral) EXPECT_EQ(t[i], 0.1);
    else EXPECT_EQ(t[i], 0.5 * kDeg);
  }
  EXPECT_THROW(tolerances_for(q, d, {{"servo[5].rod", 1e-6}}), std::invalid_argument);
}

// ---------------------------------------------------------------- kinematics

// The layer's own statement of the kinematics equals the core's on every
// template, at perturbed descriptions, every blade.
TEST(MeasuredKinematics, PitchEqualsTheCoreOnEveryTemplate) {
  std::mt19937_64 rng(7);
  for (const MechanismTemplate& t : mechanism_templates()) {
    const Params p = t.build();
    const std::vector<MeasuredQuantity> q = measured_quantities(p);
    const Model<double> m(p);
    for (int trial = 0; trial < 3; ++trial) {
      std::vector<double> delta(q.size());
      for (std::size_t i = 0; i < q.size(); ++i) {
        std::uniform_real_distribution<double> u(-1, 1);
        delta[i] = u(rng) * (q[i].kind == QuantityKind::length ? 5e-4 : 3 * kDeg);
      }
      const PitchCommand<double> cmd{4 * kDeg, 4 * kDeg + 5 * kDeg * std::cos(trial), 4 * kDeg + 5 * kDeg * std::sin(trial)};
      ServoAngles<double> phi;
      PlatePose<double> pose;
      ASSERT_TRUE(mix(m, cmd, Closure::exact, phi, &pose).ok()) << t.name;
      for (int k = 0; k < p.rotor.blades; ++k) {
        const double tt = 0.3 + 1.1 * trial;
        double mine = 0;
        ASSERT_TRUE(measured_pitch(p, q, delta, phi, tt, k, pose, mine)) << t.name;
        // 1e-15 rad measured; 1e-12 allowed.
        EXPECT_NEAR(mine, core_pitch(p, q, delta, phi, pose, tt, k), 1e-12) << t.name << " blade " << k + 1;
      }
      // The layer's mixer on the perturbed description equals the core's mixer on it.
      const Model<double> mp(perturbed_params(p, q, delta));
      ServoAngles<double> want, got;
      PlatePose<double> pp;
      ASSERT_TRUE(mix(mp, cmd, Closure::exact, want, &pp).ok()) << t.name;
      ASSERT_TRUE(measured_mix(p, q, delta, cmd, pose, got)) << t.name;
      for (int i = 0; i < p.servo_count; ++i) EXPECT_NEAR(got[i], want[i], 1e-12) << t.name << " servo " << i + 1;
    }
  }
}

// ---------------------------------------------------------------- sensitivities

// d(blade pitch)/d(quantity) at fixed servo angles against central finite
// differences of the core's direct kinematics and blade pitch (h = 1e-6 m or
// rad), at every envelope point of a small envelope, every quantity, every template.
TEST(ToleranceSensitivity, PitchMatchesCentralDifferencesOfTheCore) {
  for (const MechanismTemplate& t : mechanism_templates()) {
    const Params p = named(t.name);
    ToleranceReport r;
    ASSERT_TRUE(analyse_tolerances(p, small_options(), r).ok()) << t.name;
    const std::vector<MeasuredQuantity> q = measured_quantities(p);
    const std::size_t n = q.size();
    double worst = 0;
    for (std::size_t pnt = 0; pnt < r.points.size(); pnt += 3) {
      const EnvelopePoint& pt = r.points[pnt];
      const EnvelopeCommand& c = r.commands[std::size_t(pt.command)];
      for (std::size_t i = 0; i < n; ++i) {
        const double h = 1e-6;
        std::vector<double> dp(n, 0.0), dm(n, 0.0);
        dp[i] = h, dm[i] = -h;
        const double fd = (core_pitch(p, q, dp, c.phi, c.pose, pt.theta_t, 0) -
                           core_pitch(p, q, dm, c.phi, c.pose, pt.theta_t, 0)) /
                          (2 * h);
        const double s = r.sensitivity[pnt * n + i];
        const double scale = q[i].kind == QuantityKind::length ? 30.0 : 1.0;  // rad/m vs rad/rad
        worst = std::max(worst, std::fabs(s - fd) / scale);
        // Measured worst 3e-10 (scaled); 1e-8 allowed.
        EXPECT_NEAR(s, fd, 1e-8 * scale) << t.name << " " << q[i].key << " at point " << pnt;
      }
    }
    RecordProperty(std::string(t.name) + "_worst", std::to_string(worst));
  }
}

// dphi_j/d(quantity) of the exact mixer against central differences of the core's mixer.
TEST(ToleranceSensitivity, ServoAnglesMatchCentralDifferencesOfTheCoreMixer) {
  for (const MechanismTemplate& t : mechanism_templates()) {
    const Params p = named(t.name);
    ToleranceReport r;
    ASSERT_TRUE(analyse_tolerances(p, small_options(), r).ok()) << t.name;
    const std::vector<MeasuredQuantity> q = measured_quantities(p);
    const std::size_t n = q.size(), ns = std::size_t(p.servo_count);
    for (std::size_t c = 0; c < r.commands.size(); c += 2) {
      for (std::size_t i = 0; i < n; ++i) {
        const double h = 1e-6;
        std::vector<double> dp(n, 0.0), dm(n, 0.0);
        dp[i] = h, dm[i] = -h;
        ServoAngles<double> a, b;
        ASSERT_TRUE(mix(Model<double>(perturbed_params(p, q, dp)), r.commands[c].command, Closure::exact, a).ok());
        ASSERT_TRUE(mix(Model<double>(perturbed_params(p, q, dm)), r.commands[c].command, Closure::exact, b).ok());
        const double scale = q[i].kind == QuantityKind::length ? 30.0 : 1.0;
        for (std::size_t j = 0; j < ns; ++j) {
          const double fd = (a[int(j)] - b[int(j)]) / (2 * h);
          // Measured worst 4e-10 (scaled); 1e-8 allowed.
          EXPECT_NEAR(r.servo_sensitivity[(c * ns + j) * n + i], fd, 1e-8 * scale)
              << t.name << " " << q[i].key << " servo " << j + 1 << " command " << c;
        }
      }
    }
  }
}

// ---------------------------------------------------------------- statistics

// Small tolerances (the linear regime): the Monte-Carlo standard deviation
// through the core's nonlinear kinematics equals the first-order RSS at every
// envelope point. 4000 draws: the sd's relative standard error is
// 1/sqrt(2 N) = 1.1 %; 5 % allowed at each point.
TEST(ToleranceStatistics, MonteCarloAgreesWithRss) {
  for (const char* name : {"table1", "h3-140", "h4-90"}) {
    const Params p = named(name);
    ToleranceOptions o = small_options();
    o.samples = 4000;
    o.seed = 11;
    o.overrides = {{"length", 2e-5}, {"angle", 2e-4}, {"neutral", 2e-4}};
    ToleranceReport r;
    ASSERT_TRUE(analyse_tolerances(p, o, r).ok()) << name;
    EXPECT_EQ(r.samples, 4000) << name;
    EXPECT_EQ(r.failed, 0) << name;
    for (const EnvelopePoint& pt : r.points) {
      EXPECT_NEAR(pt.mc_sigma / pt.rss, 1.0, 0.05) << name << " at theta_t " << pt.theta_t;
      EXPECT_LT(std::fabs(pt.mc_mean), 4 * pt.rss / std::sqrt(4000.0)) << name;
    }
    EXPECT_NEAR(r.mc_sigma / r.rss, 1.0, 0.05) << name;
    // The worst case bounds every draw (first order, small tolerances).
    EXPECT_LE(r.mc_max, r.worst_case * 1.001) << name;
  }
}

// The same seed gives the same draws whatever the number of threads.
TEST(ToleranceStatistics, MonteCarloIsReproducible) {
  const Params p = named("h3-120");
  ToleranceOptions o = small_options();
  o.samples = 600;  // three blocks of draws
  o.threads.threads = 1;
  ToleranceReport a, b;
  ASSERT_TRUE(analyse_tolerances(p, o, a).ok());
  o.threads.threads = 3;
  ASSERT_TRUE(analyse_tolerances(p, o, b).ok());
  EXPECT_EQ(a.mc_sigma, b.mc_sigma);
  EXPECT_EQ(a.mc_max, b.mc_max);
}

// Measuring the ranked quantities to the precision the report asks for (and
// the others as they are) brings the 2-sigma pitch uncertainty within the
// target, re-analysed from scratch.
TEST(ToleranceRanking, RequiredPrecisionMeetsTheTarget) {
  for (const char* name : {"table1", "h3-135", "h4-45"}) {
    const Params p = named(name);
    ToleranceOptions o = small_options();
    ToleranceReport r;
    ASSERT_TRUE(analyse_tolerances(p, o, r).ok()) << name;
    ASSERT_GT(r.to_improve, 0) << name << ": the default tolerances already meet 0.1 deg?";
    EXPECT_GT(2 * r.rss, o.target) << name;
    // The ranking is by contribution, and the shares sum to 1.
    double share = 0;
    for (std::size_t k = 0; k < r.ranking.size(); ++k) {
      share += r.quantities[std::size_t(r.ranking[k])].share;
      if (k > 0) {
        EXPECT_GE(r.quantities[std::size_t(r.ranking[k - 1])].contribution,
                  r.quantities[std::size_t(r.ranking[k])].contribution);
      }
    }
    EXPECT_NEAR(share, 1.0, 1e-12);
    for (const QuantitySensitivity& s : r.quantities) o.overrides.push_back({s.quantity.key, s.required});
    ToleranceReport again;
    ASSERT_TRUE(analyse_tolerances(p, o, again).ok()) << name;
    double total = 0;
    for (const QuantitySensitivity& s : again.quantities) total += s.contribution * s.contribution;
    EXPECT_LE(std::sqrt(total), o.target * (1 + 1e-9)) << name;
    EXPECT_LE(2 * again.rss, o.target * (1 + 1e-9)) << name;
    EXPECT_EQ(again.to_improve, 0) << name;
  }
}

// The report's summaries recomputed from its own per-point and per-command
// numbers by tolerance.hpp's definitions: the envelope's commands (the cyclic
// centre once per collective), each servo's RSS (max over commands of
// sqrt(sum_i (dphi_j/d delta_i)^2 sigma_i^2)) and the command where each
// |dphi_j/d delta_i| is largest, the dominant count (the fewest by rank whose
// shares reach 90 %), and `alone`: quantity i at that tolerance contributes
// exactly the target, re-analysed.
TEST(ToleranceReport, SummariesAreTheirDefinitions) {
  const Params p = named("h3-140");
  ToleranceOptions o = small_options();
  ToleranceReport r;
  ASSERT_TRUE(analyse_tolerances(p, o, r).ok());
  // 2 collectives x (the centre + 3 directions), every one reachable.
  EXPECT_EQ(r.unreachable, 0);
  ASSERT_EQ(r.commands.size(), 2u * (1 + 3));
  int centres = 0;
  for (const EnvelopeCommand& c : r.commands) centres += c.magnitude == 0;
  EXPECT_EQ(centres, 2);
  EXPECT_EQ(r.points.size(), r.commands.size() * 4);
  const std::size_t n = r.quantities.size(), ns = std::size_t(p.servo_count);
  for (std::size_t j = 0; j < ns; ++j) {
    double rss = 0;
    for (std::size_t c = 0; c < r.commands.size(); ++c) {
      double v = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const double d = r.servo_sensitivity[(c * ns + j) * n + i], sg = r.quantities[i].tolerance / std::sqrt(3.0);
        v += d * d * sg * sg;
      }
      rss = std::max(rss, std::sqrt(v));
    }
    EXPECT_NEAR(r.servo_rss[j], rss, 1e-14 * rss) << "servo " << j + 1;
    for (std::size_t i = 0; i < n; ++i) {
      const QuantitySensitivity& q = r.quantities[i];
      const std::size_t c = std::size_t(q.servo_command[j]);
      EXPECT_EQ(std::fabs(r.servo_sensitivity[(c * ns + j) * n + i]), q.servo[j]) << q.quantity.key << " servo " << j + 1;
    }
  }
  // The dominant count, on every template.
  for (const MechanismTemplate& t : mechanism_templates()) {
    ToleranceReport d;
    ASSERT_TRUE(analyse_tolerances(named(t.name), o, d).ok()) << t.name;
    double before = 0;
    for (int k = 0; k < d.dominant; ++k) {
      if (k == d.dominant - 1) {
        EXPECT_LT(before, 0.9) << t.name;
      }
      before += d.quantities[std::size_t(d.ranking[std::size_t(k)])].share;
    }
    EXPECT_GE(before, 0.9) << t.name;
    EXPECT_GT(d.dominant, 1) << t.name;
  }
  // `alone`: the tolerance at which the quantity alone uses the whole target.
  for (int k : {r.ranking[0], r.ranking[2]}) {
    const QuantitySensitivity& q = r.quantities[std::size_t(k)];
    ASSERT_GT(q.contribution, 0);
    ToleranceOptions a = o;
    a.overrides.push_back({q.quantity.key, q.alone});
    ToleranceReport again;
    ASSERT_TRUE(analyse_tolerances(p, a, again).ok());
    EXPECT_NEAR(again.quantities[std::size_t(k)].contribution, o.target, 1e-12 * o.target) << q.quantity.key;
  }
}

// Monte Carlo's summaries are those of its draws. With 2 draws e1, e2 at a
// point: mean m = (e1 + e2) / 2, sd = |e1 - e2| / sqrt 2, so the largest
// |e| is |m| + sd / sqrt 2 exactly; the report's mc_sigma and mc_max are the
// largest over the points.
TEST(ToleranceStatistics, MonteCarloSummariesAreThoseOfTheDraws) {
  const Params p = named("table1");
  ToleranceOptions o = small_options();
  o.samples = 2;
  o.seed = 5;
  ToleranceReport r;
  ASSERT_TRUE(analyse_tolerances(p, o, r).ok());
  ASSERT_EQ(r.samples, 2);
  double sigma = 0, largest = 0;
  for (const EnvelopePoint& pt : r.points) {
    EXPECT_NEAR(pt.mc_max, std::fabs(pt.mc_mean) + pt.mc_sigma / std::sqrt(2.0), 1e-15) << "theta_t " << pt.theta_t;
    sigma = std::max(sigma, pt.mc_sigma), largest = std::max(largest, pt.mc_max);
  }
  EXPECT_EQ(r.mc_sigma, sigma);
  EXPECT_EQ(r.mc_max, largest);
  EXPECT_GT(largest, 0.0);
}

TEST(ToleranceOptions, NonsenseIsRefused) {
  const Params p = named("table1");
  ToleranceOptions o = small_options();
  ToleranceReport r;
  o.envelope.azimuths = 0;
  EXPECT_THROW(analyse_tolerances(p, o, r), std::invalid_argument);
  o = small_options();
  o.samples = -1;
  EXPECT_THROW(analyse_tolerances(p, o, r), std::invalid_argument);
  o = small_options();
  o.target = 0;
  EXPECT_THROW(analyse_tolerances(p, o, r), std::invalid_argument);
  o = small_options();
  o.overrides = {{"servo[1].rodd", 1e-4}};
  EXPECT_THROW(analyse_tolerances(p, o, r), std::invalid_argument);
}

// ---------------------------------------------------------------- a stack's servo angles

// The uncertainty of a stack's fitted error: the fitted settings held fixed,
// the points are the stack's own servo angles (not the exact mixer's), each
// point's nominal pitch is the core's there, its sensitivities are central
// differences of the core's direct kinematics and blade pitch at those
// angles, and Monte Carlo through the core agrees with the RSS where the
// tolerances are small.
TEST(StackUncertainty, AtTheStacksAnglesAgainstTheCoreAndMonteCarlo) {
  const Params p = named("h3-120");
  const Model<double> m(p);
  StackFitOptions fo;
  fo.grid.collective_steps = 3;
  fo.grid.cyclic_steps = 2;
  fo.grid.directions = 4;
  fo.max_iterations = 30;
  StackFit f;
  ASSERT_TRUE(fit_stack(m, FlightStack::ardupilot, fo, f).ok());
  ToleranceOptions o = small_options();
  o.samples = 4000;
  o.seed = 5;
  o.overrides = {{"length", 2e-5}, {"angle", 2e-4}, {"neutral", 2e-4}};
  // The defaults, whose angles are furthest from the exact mixer's.
  ToleranceReport r;
  ASSERT_TRUE(stack_uncertainty(p, f.defaults, f.commands, o, r).ok());
  ASSERT_EQ(r.commands.size(), f.commands.size());
  EXPECT_EQ(r.unreachable, 0);
  const std::vector<MeasuredQuantity> q = measured_quantities(p);
  const std::size_t n = q.size(), na = std::size_t(o.envelope.azimuths);
  double off_mixer = 0;
  for (std::size_t c = 0; c < r.commands.size(); ++c) {
    ServoAngles<double> phi;
    stack_servo_angles(f.defaults, f.commands[c], phi);
    ServoAngles<double> exact;
    ASSERT_TRUE(mix(m, f.commands[c], Closure::exact, exact).ok());
    for (int j = 0; j < p.servo_count; ++j) {
      EXPECT_EQ(r.commands[c].phi[j], phi[j]);
      off_mixer = std::max(off_mixer, std::fabs(phi[j] - exact[j]));
    }
    for (std::size_t a = 0; a < na; ++a) {
      const EnvelopePoint& pt = r.points[c * na + a];
      BladePitch<double> th;
      ASSERT_TRUE(blade_pitch(m, r.commands[c].pose, pt.theta_t, Closure::exact, th).ok());
      EXPECT_NEAR(pt.pitch, th[0], 1e-15);
    }
    if (c % 3 != 0) continue;  // central differences on every third command
    for (std::size_t i = 0; i < n; ++i) {
      const double h = 1e-6;
      std::vector<double> dp(n, 0.0), dm(n, 0.0);
      dp[i] = h, dm[i] = -h;
      for (std::size_t a = 0; a < na; ++a) {
        const EnvelopePoint& pt = r.points[c * na + a];
        const double fd = (core_pitch(p, q, dp, phi, r.commands[c].pose, pt.theta_t, 0) -
                           core_pitch(p, q, dm, phi, r.commands[c].pose, pt.theta_t, 0)) /
                          (2 * h);
        const double scale = q[i].kind == QuantityKind::length ? 1e3 : 1.0;
        // Measured: 1.8e-7 rad/m (lengths, scale 1e3), 8.7e-10 rad/rad (angles): the differences'
        // truncation and the core's Newton tolerance; 1e-8 x scale allowed.
        EXPECT_NEAR(r.sensitivity[(c * na + a) * n + i], fd, 1e-8 * scale) << q[i].key << " command " << c;
      }
    }
  }
  // The defaults' angles differ from the exact mixer's (the point of holding them fixed).
  EXPECT_GT(off_mixer, 0.1 * kDeg);
  EXPECT_EQ(r.samples, 4000);
  for (const EnvelopePoint& pt : r.points) EXPECT_NEAR(pt.mc_sigma / pt.rss, 1.0, 0.05) << "theta_t " << pt.theta_t;
  EXPECT_NEAR(r.mc_sigma / r.rss, 1.0, 0.05);
}

}  // namespace
}  // namespace swashplate
