// The true cyclic limit and collective range (analysis/cyclic_workspace.hpp) against brute-force scans.
#include <gtest/gtest.h>

#include <cmath>

#include "support/alloc_counter.hpp"
#include "support/test_util.hpp"
#include "swashplate/analysis/cyclic_workspace.hpp"
#include "swashplate/core/mixer.hpp"

namespace swashplate {
namespace {


[[maybe_unused]] PitchCommand<double> cyclic_command(double t0, double a, double psi) {
  return {t0, t0 + a * std::cos(psi), t0 + a * std::sin(psi)};
}

[[maybe_unused]] Vec3<double> as_vec(const PitchCommand<double>& c) { return {c.collective, c.az0, c.az90}; }

TEST(Workspace, CyclicLimitAgreesWithABruteForceScan) {
  const Model<double> m;
  WorkspaceOptions o;
  const double step = 0.01 * kDeg;
  for (Closure v : {Closure::exact, Closure::paper}) {
    o.closure = v;
    for (double t0 : {-12 * kDeg, 0.0, 7 * kDeg})
      for (int k = 0; k < 12; ++k) {
        const double psi = 2 * M_PI * k / 12 + 0.1;
        CyclicLimit lim;
        ASSERT_TRUE(cyclic_limit(m, t0, psi, o, lim));
        ASSERT_TRUE(lim.collective_feasible);
        ASSERT_FALSE(lim.unbounded);
        double a = 0;
        while (command_feasible(m, cyclic_command(t0, a + step, psi), v)) a += step;
        // The first infeasible sample of the fine scan lies in (a, a + step].
        EXPECT_GE(lim.max_cyclic, a - 1e-9) << t0 << " " << psi;
        EXPECT_LE(lim.max_cyclic, a + step + 1e-9) << t0 << " " << psi;
        // Tight: feasible at the limit, infeasible just beyond, and the named
        // constraint is the one violated there.
        EXPECT_TRUE(command_feasible(m, cyclic_command(t0, lim.max_cyclic, psi), v));
        ActiveConstraint why;
        EXPECT_FALSE(command_feasible(m, cyclic_command(t0, lim.max_cyclic + 1e-9, psi), v, nullptr, &why));
        EXPECT_EQ(why.kind, lim.active.kind);
        EXPECT_EQ(why.index, lim.active.index);
      }
  }
}

TEST(Workspace, TableAndCollectiveRange) {
  const Model<double> m;
  WorkspaceOptions o;
  o.directions = 36;
  CyclicWorkspace w;
  ASSERT_TRUE(cyclic_workspace(m, o, w));
  ASSERT_EQ(w.rows.size(), std::size_t(o.collective_steps * o.directions));
  ASSERT_EQ(w.zero.size(), std::size_t(o.directions));
  EXPECT_LT(w.collective.min, -12 * kDeg);
  EXPECT_GT(w.collective.max, 12 * kDeg);
  auto level = [](double t) { return PitchCommand<double>{t, t, t}; };
  EXPECT_TRUE(command_feasible(m, level(w.collective.max), o.closure));
  EXPECT_FALSE(command_feasible(m, level(w.collective.max + 1e-9), o.closure));
  EXPECT_TRUE(command_feasible(m, level(w.collective.min), o.closure));
  EXPECT_FALSE(command_feasible(m, level(w.collective.min - 1e-9), o.closure));
  EXPECT_NE(w.collective.at_max.kind, Constraint::none);
  double lo = 1e9, hi = 0;
  for (const CyclicLimit& z : w.zero) {
    EXPECT_EQ(z.collective, 0.0);
    EXPECT_NE(z.active.kind, Constraint::none);
    lo = std::min(lo, z.max_cyclic), hi = std::max(hi, z.max_cyclic);
  }
  EXPECT_EQ(w.zero_min.max_cyclic, lo);
  EXPECT_EQ(w.zero_max.max_cyclic, hi);
  EXPECT_GT(lo, 10 * kDeg);  // the default grids' 10 deg of cyclic are reachable everywhere
  // An infeasible collective has no cyclic room.
  CyclicLimit lim;
  ASSERT_TRUE(cyclic_limit(m, w.collective.max + 0.01, 0.0, o, lim));
  EXPECT_FALSE(lim.collective_feasible);
  EXPECT_EQ(lim.max_cyclic, 0.0);
  WorkspaceOptions bad;
  bad.scan_step = 0;
  EXPECT_EQ(cyclic_limit(m, 0, 0, bad, lim).error, Error::invalid_argument);
  EXPECT_EQ(cyclic_limit(m, NAN, 0, o, lim).error, Error::invalid_argument);
}

// The table's grid: row i * directions + k is the collective
// -max + 2 max i / (steps - 1) (both ends: the first row is -max, the last
// +max exactly) at the direction 2 pi k / directions, and holds that ray's
// own cyclic_limit. The grid is written out here by hand, not through
// command_grid.hpp.
TEST(Workspace, RowsAreTheRequestedGrid) {
  const Model<double> m;
  WorkspaceOptions o;
  o.collective_max = 10 * kDeg;
  o.collective_steps = 5;  // -10, -5, 0, 5, 10 deg
  o.directions = 6;        // every 60 deg
  CyclicWorkspace w;
  ASSERT_TRUE(cyclic_workspace(m, o, w));
  ASSERT_EQ(w.rows.size(), std::size_t(5 * 6));
  const double want[5] = {-10 * kDeg, -5 * kDeg, 0.0, 5 * kDeg, 10 * kDeg};
  for (int i = 0; i < 5; ++i)
    for (int k = 0; k < 6; ++k) {
      const CyclicLimit& r = w.rows[std::size_t(i) * 6 + std::size_t(k)];
      EXPECT_NEAR(r.collective, want[i], 1e-16) << i << " " << k;  // a few ulps of 0.17 (2.8e-17 each)
      EXPECT_NEAR(r.direction, k * kPi / 3, 1e-15) << i << " " << k;
      CyclicLimit ref;
      ASSERT_TRUE(cyclic_limit(m, want[i], k * kPi / 3, o, ref));
      EXPECT_NEAR(r.max_cyclic, ref.max_cyclic, 2 * o.tolerance) << i << " " << k;
    }
  // The ends exactly: the top row is the top collective.
  EXPECT_EQ(w.rows.front().collective, -o.collective_max);
  EXPECT_EQ(w.rows.back().collective, o.collective_max);
  // One collective: the row at -max (command_grid.hpp's n = 1 case).
  o.collective_steps = 1;
  ASSERT_TRUE(cyclic_workspace(m, o, w));
  ASSERT_EQ(w.rows.size(), std::size_t(6));
  for (const CyclicLimit& r : w.rows) EXPECT_EQ(r.collective, -o.collective_max);
}

// A tolerance below the double spacing must not hang the bisection.
TEST(Workspace, TinyToleranceTerminates) {
  const Model<double> m;
  WorkspaceOptions o;
  o.tolerance = 1e-300;
  CyclicLimit lim;
  ASSERT_TRUE(cyclic_limit(m, 0.0, 0.0, o, lim));
  WorkspaceOptions ref;
  CyclicLimit lim_ref;
  ASSERT_TRUE(cyclic_limit(m, 0.0, 0.0, ref, lim_ref));
  EXPECT_NEAR(lim.max_cyclic, lim_ref.max_cyclic, 2 * ref.tolerance);
}
}  // namespace
}  // namespace swashplate
