// The true cyclic limit by scan and bisection with the exact mixer (cyclic_workspace.hpp).
#include "swashplate/analysis/cyclic_workspace.hpp"

#include "swashplate/analysis/command_grid.hpp"

#include <cmath>

namespace swashplate {

namespace {


bool check(const WorkspaceOptions& o) {
  return std::isfinite(o.search_max) && o.search_max > 0 && std::isfinite(o.scan_step) && o.scan_step > 0 &&
         std::isfinite(o.tolerance) && o.tolerance > 0 && o.directions >= 1 && o.collective_steps >= 1 &&
         std::isfinite(o.collective_max) && o.collective_max >= 0;
}

template <class F>
void first_crossing(F&& feasible, const WorkspaceOptions& o, double& boundary, bool& unbounded,
                    ActiveConstraint& active) {
  swashplate::first_crossing(feasible, o.search_max, o.scan_step, o.tolerance, boundary, unbounded, active);
}

}  // namespace

Status<double> cyclic_limit(const Model<double>& m, double collective, double direction, const WorkspaceOptions& o,
                            CyclicLimit& out) {
  if (!m.valid) return Status<double>::fail(Error::invalid_model);
  if (!check(o) || !std::isfinite(collective) || !std::isfinite(direction))
    return Status<double>::fail(Error::invalid_argument);
  CyclicLimit r;
  r.collective = collective;
  r.direction = direction;
  r.collective_feasible = command_feasible<double>(m, cyclic_command(collective, 0, 0), o.closure, nullptr, &r.active);
  if (r.collective_feasible) {
    auto feasible = [&](double a, ActiveConstraint& w) {
      return command_feasible<double>(m, cyclic_command(collective, a, direction), o.closure, nullptr, &w);
    };
    first_crossing(feasible, o, r.max_cyclic, r.unbounded, r.active);
  }
  out = r;
  return Status<double>::success();
}

Status<double> collective_range(const Model<double>& m, const WorkspaceOptions& o, CollectiveRange& out) {
  if (!m.valid) return Status<double>::fail(Error::invalid_model);
  if (!check(o)) return Status<double>::fail(Error::invalid_argument);
  CollectiveRange r;
  bool unbounded;
  for (int sign = -1; sign <= 1; sign += 2) {
    auto feasible = [&](double a, ActiveConstraint& w) {
      const double t = sign * a;
      return command_feasible<double>(m, cyclic_command(t, 0, 0), o.closure, nullptr, &w);
    };
    double b;
    first_crossing(feasible, o, b, unbounded, sign < 0 ? r.at_min : r.at_max);
    (sign < 0 ? r.min : r.max) = sign * b;
  }
  out = r;
  return Status<double>::success();
}

Status<double> cyclic_workspace(const Model<double>& m, const WorkspaceOptions& o, CyclicWorkspace& out) {
  CyclicWorkspace w;
  w.options = o;
  Status<double> st = collective_range(m, o, w.collective);
  if (!st) return st;
  const int nc = o.collective_steps, nd = o.directions;
  w.rows.resize(std::size_t(nc) * nd);
  w.zero.resize(std::size_t(nd));
  for (int k = 0; k < nd; ++k) {
    const double psi = grid_direction(nd, k);
    for (int i = 0; i < nc; ++i) {
      const double t0 = grid_value(-o.collective_max, o.collective_max, nc, i);
      st = cyclic_limit(m, t0, psi, o, w.rows[std::size_t(i) * nd + k]);
      if (!st) return st;
    }
    st = cyclic_limit(m, 0.0, psi, o, w.zero[std::size_t(k)]);
    if (!st) return st;
    const CyclicLimit& z = w.zero[std::size_t(k)];
    if (k == 0 || z.max_cyclic < w.zero_min.max_cyclic) w.zero_min = {z.max_cyclic, psi, z.active};
    if (k == 0 || z.max_cyclic > w.zero_max.max_cyclic) w.zero_max = {z.max_cyclic, psi, z.active};
    if (o.on_progress) o.on_progress(std::size_t(k + 1) * std::size_t(nc + 1), std::size_t(nd) * std::size_t(nc + 1));
  }
  out = std::move(w);
  return Status<double>::success();
}

}  // namespace swashplate
