// The linear law against the exact mixer over the command space (analysis/mixer_comparison.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "support/alloc_counter.hpp"
#include "support/test_util.hpp"
#include "swashplate/analysis/mixer_comparison.hpp"
#include "swashplate/core/mixer.hpp"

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
