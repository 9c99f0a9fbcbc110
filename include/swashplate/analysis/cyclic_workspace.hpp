// The true cyclic limit: for each collective and cyclic direction, the
// largest cyclic magnitude the servos (travel servo_min / servo_max) and the
// rods (reachability) allow, with the exact mixer as the feasibility test
// (core/limiter.hpp defines feasibility, analysis/command_grid.hpp the cyclic vector). Offline (double,
// std::vector); the real-time counterpart is limit_command().
//
// Along each ray cmd(a) = (theta_0, theta_0 + a cos psi, theta_0 + a sin psi)
// the magnitude is scanned from 0 in steps of `scan_step` up to
// `search_max`; the first infeasible sample and the feasible one before it
// bracket the boundary, which bisection narrows to `tolerance` (rad of cyclic
// magnitude). The result is the first boundary crossing of the ray: the ray
// is feasible on [0, max_cyclic) up to the scan's resolution.
#pragma once

#include <vector>

#include "swashplate/analysis/thread_pool.hpp"
#include "swashplate/core/constants.hpp"
#include "swashplate/core/limiter.hpp"

namespace swashplate {

struct WorkspaceOptions {
  double collective_max = 12.0 * kDeg;  // grid theta_0 in [-max, max]
  int collective_steps = 9;
  int directions = 72;                                   // psi = 2 pi k / directions
  double search_max = 90.0 * kDeg;       // largest magnitude tried (rad)
  double scan_step = 0.25 * kDeg;        // coarse scan step (rad)
  double tolerance = 1e-10;                              // bisection width (rad)
  Closure closure = Closure::exact;
  // When set (cyclic_workspace), called after each direction with the rays
  // done and the total, (collective_steps + 1) x directions.
  ProgressHook on_progress = nullptr;
};

struct CyclicLimit {
  double collective = 0, direction = 0;
  bool collective_feasible = false;  // (theta_0, 0 cyclic) is feasible; else max_cyclic = 0
  double max_cyclic = 0;             // rad; the boundary (last feasible bracket end)
  bool unbounded = false;            // still feasible at search_max
  ActiveConstraint active;           // constraint violated just beyond the boundary
};

// The collective range at zero cyclic, by the same scan-and-bisect from 0.
struct CollectiveRange {
  double min = 0, max = 0;
  ActiveConstraint at_min, at_max;
};

struct DirectionExtreme {
  double max_cyclic = 0, direction = 0;
  ActiveConstraint active;
};

struct CyclicWorkspace {
  WorkspaceOptions options;
  CollectiveRange collective;
  std::vector<CyclicLimit> rows;  // collective-major: rows[i * directions + k]
  std::vector<CyclicLimit> zero;  // at theta_0 = 0 exactly, every direction
  DirectionExtreme zero_min, zero_max;  // over `zero`
};

// One ray. invalid_argument for non-finite inputs or a non-positive step,
// tolerance or search range.
Status<double> cyclic_limit(const Model<double>& m, double collective, double direction, const WorkspaceOptions& o,
                            CyclicLimit& out);

Status<double> collective_range(const Model<double>& m, const WorkspaceOptions& o, CollectiveRange& out);

// The whole table (collective grid x directions), the zero-collective row and
// the collective range.
Status<double> cyclic_workspace(const Model<double>& m, const WorkspaceOptions& o, CyclicWorkspace& out);

}  // namespace swashplate
