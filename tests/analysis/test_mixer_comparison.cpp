// The linear law against the exact mixer over the command space (analysis/mixer_comparison.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "support/alloc_counter.hpp"
#include "support/test_util.hpp"
#include "swashplate/analysis/mixer_comparison.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/rotor_kinematics.hpp"

namespace swashplate {
namespace {


[[maybe_unused]] PitchCommand<double> cyclic_command(double t0, double a, double psi) {
  return {t0, t0 + a * std::cos(psi), t0 + a * std::sin(psi)};
}

[[maybe_unused]] Vec3<double> as_vec(const PitchCommand<double>& c) { return {c.collective, c.az0, c.az90}; }


// The worst delivered-pitch error of each law on a grid of size e.
struct Errors {
  double linear, arm, horn, exact;
};
Errors errors_at(const Model<double>& m, double e) {
  CompareOptions o;
  o.collective_max = e;
  o.cyclic_max = e;
  o.collective_steps = 3;
  o.cyclic_steps = 2;
  o.directions = 8;
  MixerComparison c;
  EXPECT_TRUE(compare_mixers(m, o, c));
  return {c.linear.error_max, c.linear_arm.error_max, c.linear_arm_horn.error_max, c.exact.error_max};
}

// Halving the command divides the error by 2^order, for e = 0.04 ... 0.005.
void expect_error_order(const Model<double>& m, double order_linear, double order_horn, double slack) {
  Errors prev = errors_at(m, 0.08);
  for (double e = 0.04; e > 0.004; e /= 2) {
    const Errors cur = errors_at(m, e);
    EXPECT_NEAR(std::log2(prev.linear / cur.linear), order_linear, slack) << "e = " << e;
    EXPECT_NEAR(std::log2(prev.arm / cur.arm), order_linear, slack) << "e = " << e;
    EXPECT_NEAR(std::log2(prev.horn / cur.horn), order_horn, slack) << "e = " << e;
    EXPECT_LE(cur.exact, 1e-12);
    prev = cur;
  }
}

TEST(LinearMixer, PitchErrorVanishesQuadraticallyWithTheCommand) {
  // A generic geometry (ring radius r_R != horn radius L_R): the error of
  // every linear law is O(e^2), as the Jacobian's definition promises.
  Params p;
  p.rotor.blade.ring_ball[0] = 22e-3;
  p.rotor.blade.link = std::hypot(p.rotor.blade.horn[0] - p.rotor.blade.ring_ball[0], p.rotor.hub_height);
  const Model<double> m(p);
  ASSERT_TRUE(m.valid);
  expect_error_order(m, 2.0, 2.0, 0.4);  // observed (linear): 2.38, 2.28, 2.18, 2.11 -> 2
}

TEST(LinearMixer, OnTable1TheErrorIsEvenCubic) {
  // Table 1 has r_R = L_R and vertical rods at neutral: every ball height is
  // h + x sin(alpha) - z cos(alpha) sin(beta) (no quadratic term), the rods
  // tilt only at second order (a fourth-order height change), and rockers and
  // horns are sines, so the mixer has no quadratic term at neutral and the
  // linear law errs at O(e^3); the arm-and-horn correction removes both sines'
  // cubic terms too, O(e^4).
  expect_error_order(Model<double>(), 3.0, 4.0, 0.25);
}

TEST(CompareMixers, DefaultGrid) {
  const Model<double> m;
  MixerComparison c;
  ASSERT_TRUE(compare_mixers(m, CompareOptions{}, c));
  const CompareOptions& o = c.options;
  ASSERT_EQ(c.rows.size(), std::size_t(o.collective_steps * o.cyclic_steps * o.directions));
  // The exact mixer is exact: every reachable row, to rounding.
  EXPECT_EQ(c.exact.rows, long(c.rows.size()));
  EXPECT_LE(c.exact.error_max, 1e-12);
  for (const MixerComparisonRow& r : c.rows) {
    EXPECT_TRUE(r.reachable);
    EXPECT_TRUE(r.exact.status);
    EXPECT_LE((as_vec(r.exact.delivered) - as_vec(r.command)).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_NEAR(r.command.az0 - r.command.collective, r.cyclic * std::cos(r.direction), 1e-15);
  }
  // The linear laws are evaluated everywhere and err by a bounded amount.
  for (const LawSummary* s : {&c.linear, &c.linear_arm, &c.linear_arm_horn}) {
    EXPECT_EQ(s->rows, long(c.rows.size()));
    EXPECT_GT(s->error_max, 0.05 * kDeg);
    EXPECT_LT(s->error_max, 2.0 * kDeg);
    ASSERT_GE(s->row, 0);
  }
  // Worst rows: on the edge of the grid.
  const MixerComparisonRow& w = c.rows[std::size_t(c.linear.row)];
  EXPECT_NEAR(w.cyclic, o.cyclic_max, 1e-15);
  EXPECT_DOUBLE_EQ(w.linear.error_max, c.linear.error_max);
  // Plate drop: the exact mixer keeps h(theta_0 = 0) = 0, the linear law does not.
  ASSERT_EQ(c.plate_drop.size(), std::size_t(o.cyclic_steps));
  EXPECT_EQ(c.plate_drop[0].h_exact, 0.0);
  EXPECT_NEAR(c.plate_drop[0].h_linear_min, 0.0, 1e-15);
  EXPECT_LT(c.plate_drop.back().h_linear_min, -1e-6);
  for (std::size_t j = 1; j < c.plate_drop.size(); ++j)
    EXPECT_LE(c.plate_drop[j].h_linear_min, c.plate_drop[j - 1].h_linear_min + 1e-15);
  // Coupling is zero for the exact mixer.
  EXPECT_LE(c.exact.collective_from_cyclic, 1e-12);
  EXPECT_LE(c.exact.cyclic_from_collective, 1e-12);
  EXPECT_GT(c.linear.collective_from_cyclic, 0.0);
  RecordProperty("linear_worst_deg", std::to_string(c.linear.error_max / kDeg));
  RecordProperty("linear_arm_worst_deg", std::to_string(c.linear_arm.error_max / kDeg));
  RecordProperty("linear_arm_horn_worst_deg", std::to_string(c.linear_arm_horn.error_max / kDeg));
}

// Each row's errors, recomputed by another route: the law's servo angles
// through the direct kinematics, blade 1's pitch at azimuth 0 and pi/2 from
// the pose (blade_pitch's azimuth form), the collective as the level plate's
// pitch at the delivered h. error_max is the largest of the three |errors|,
// and each law's summary is the largest over the rows it counts. The grid
// has rows whose worst error is the 90-degree one (counted below), so a
// maximum that forgot it would show.
TEST(CompareMixers, RowErrorsAreTheDeliveredPitchMinusTheCommand) {
  const Model<double> m;
  CompareOptions o;
  o.collective_steps = 3;
  o.cyclic_steps = 3;
  o.directions = 8;
  MixerComparison c;
  ASSERT_TRUE(compare_mixers(m, o, c));
  ASSERT_EQ(c.rows.size(), std::size_t(3 * 3 * 8));
  struct Law {
    LawResult MixerComparisonRow::*result;
    const LawSummary* summary;
    const char* name;
  };
  const Law laws[] = {{&MixerComparisonRow::exact, &c.exact, "exact"},
                      {&MixerComparisonRow::linear, &c.linear, "linear"},
                      {&MixerComparisonRow::linear_arm, &c.linear_arm, "linear_arm"},
                      {&MixerComparisonRow::linear_arm_horn, &c.linear_arm_horn, "linear_arm_horn"}};
  double worst_diff = 0;
  for (const Law& law : laws) {
    double worst = 0;
    long counted = 0, az90_worst = 0;
    for (std::size_t n = 0; n < c.rows.size(); ++n) {
      const MixerComparisonRow& row = c.rows[n];
      const LawResult& r = row.*(law.result);
      ASSERT_TRUE(r.status) << law.name << " row " << n;
      PlatePose<double> x;
      ASSERT_TRUE(direct_kinematics(m, r.phi, x));
      BladePitch<double> b0, b90;
      double level = 0;
      ASSERT_TRUE(blade_pitch(m, x, 0.0, Closure::exact, b0));
      ASSERT_TRUE(blade_pitch(m, x, kPi / 2, Closure::exact, b90));
      ASSERT_TRUE(level_pitch(m, x.h, level));
      const double e[3] = {level - row.command.collective, b0[0] - row.command.az0, b90[0] - row.command.az90};
      const double got[3] = {r.error.collective, r.error.az0, r.error.az90};
      for (int d = 0; d < 3; ++d) worst_diff = std::fmax(worst_diff, std::abs(got[d] - e[d]));
      const double emax = std::fmax(std::abs(e[0]), std::fmax(std::abs(e[1]), std::abs(e[2])));
      EXPECT_NEAR(r.error_max, emax, 1e-14) << law.name << " row " << n;  // as the components
      if (std::abs(e[2]) > std::fmax(std::abs(e[0]), std::abs(e[1])) + 1e-6) ++az90_worst;
      if (row.reachable && r.within_travel) worst = std::fmax(worst, emax), ++counted;
    }
    EXPECT_EQ(law.summary->rows, counted) << law.name;
    EXPECT_NEAR(law.summary->error_max, worst, 1e-14) << law.name;
    // The linear laws have rows whose worst error is at 90 degrees (by more
    // than 1e-6 rad): measured 14, 16, 10 of the 72 rows.
    if (law.summary != &c.exact) {
      EXPECT_GE(az90_worst, 8) << law.name;
    }
    std::cout << "[ measured ] " << law.name << ": " << az90_worst << " of " << c.rows.size()
              << " rows worst at 90 deg\n";
  }
  // The two routes agree to rounding (measured 4.4e-16 rad).
  EXPECT_LE(worst_diff, 1e-14);
  std::cout << "[ measured ] row errors vs direct kinematics + blade pitch: " << worst_diff << " rad\n";
}

TEST(CompareMixers, RejectsBadGrids) {
  const Model<double> m;
  MixerComparison c;
  CompareOptions o;
  o.directions = 0;
  EXPECT_EQ(compare_mixers(m, o, c).error, Error::invalid_argument);
  o = {};
  o.cyclic_max = NAN;
  EXPECT_EQ(compare_mixers(m, o, c).error, Error::invalid_argument);
}
}  // namespace
}  // namespace swashplate
