// compare_mixers: the exact mixer and the linear law against the exact
// mechanism over the command grid (analysis/mixer_comparison.hpp). Offline, double.
#include <cmath>

#include "swashplate/analysis/command_grid.hpp"
#include "swashplate/core/constants.hpp"
#include "swashplate/core/geometry.hpp"
#include "swashplate/core/limiter.hpp"
#include "swashplate/analysis/mixer_comparison.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/rotor_kinematics.hpp"

namespace swashplate {

namespace {


bool within_travel(const Model<double>& m, const ServoAngles<double>& phi) {
  for (int i = 0; i < m.servo_count; ++i)
    if (!(phi[i] > m.servo[i].travel_min && phi[i] < m.servo[i].travel_max)) return false;
  return true;
}

// Drive the exact mechanism with `phi` and read the pitch back in the command's terms.
void deliver(const Model<double>& m, const PitchCommand<double>& cmd, const Status<double>& law,
             const ServoAngles<double>& phi, LawResult& r) {
  r = LawResult{};
  r.status = law;
  if (!law) return;
  r.phi = phi;
  r.within_travel = within_travel(m, phi);
  r.status = direct_kinematics(m, phi, r.pose);
  if (!r.status) return;
  if (m.servo_count == 4) r.binding = binding(m, r.pose, phi);
  const PoseTrig<double> x = geom::trig(r.pose);
  BladePitch<double> b0, b90;
  double level = 0;
  r.status = blade_pitch(m, x, 1.0, 0.0, Closure::exact, b0);
  if (r.status) r.status = blade_pitch(m, x, 0.0, 1.0, Closure::exact, b90);
  if (r.status) r.status = level_pitch(m, r.pose.h, level);
  if (!r.status) return;
  r.delivered = {level, b0[0], b90[0]};
  r.error = {level - cmd.collective, b0[0] - cmd.az0, b90[0] - cmd.az90};
  r.error_max = std::fmax(std::abs(r.error.collective), std::fmax(std::abs(r.error.az0), std::abs(r.error.az90)));
}

bool counted(const MixerComparisonRow& row, const LawResult& r) { return row.reachable && r.status && r.within_travel; }

Vec2<double> cyclic_error(const LawResult& r) {
  return {r.error.az0 - r.error.collective, r.error.az90 - r.error.collective};
}

}  // namespace

Status<double> compare_mixers(const Model<double>& m, const CompareOptions& o, MixerComparison& out) {
  if (o.collective_steps < 1 || o.cyclic_steps < 1 || o.directions < 1)
    return Status<double>::fail(Error::invalid_argument, 1);
  if (!(std::isfinite(o.collective_max) && o.collective_max >= 0 && std::isfinite(o.cyclic_max) && o.cyclic_max >= 0))
    return Status<double>::fail(Error::invalid_argument, 2);
  MixerComparison c;
  c.options = o;
  const Status<double> st = linearize(m, o.closure, c.law);
  if (!st) return st;

  const int nc = o.collective_steps, na = o.cyclic_steps, nd = o.directions;
  auto evaluate = [&](const PitchCommand<double>& cmd, MixerComparisonRow& row) {
    row.command = cmd;
    row.reachable = command_feasible(m, cmd, o.closure);
    ServoAngles<double> phi;
    Status<double> s = mix(m, cmd, o.closure, phi);
    deliver(m, cmd, s, phi, row.exact);
    s = linear_mix(c.law, cmd, ArmCorrection::none, phi);
    deliver(m, cmd, s, phi, row.linear);
    s = linear_mix(c.law, cmd, ArmCorrection::asin, phi);
    deliver(m, cmd, s, phi, row.linear_arm);
    s = linear_mix(c.law, cmd, ArmCorrection::asin_sin, phi);
    deliver(m, cmd, s, phi, row.linear_arm_horn);
  };
  auto command = [](double t0, double a, double psi) { return cyclic_command(t0, a, psi); };

  c.rows.resize(std::size_t(nc) * na * nd);
  for (int i = 0; i < nc; ++i)
    for (int j = 0; j < na; ++j)
      for (int k = 0; k < nd; ++k) {
        MixerComparisonRow& row = c.rows[(std::size_t(i) * na + j) * nd + k];
        row.cyclic = grid_value(0, o.cyclic_max, na, j);
        row.direction = grid_direction(nd, k);
        evaluate(command(grid_value(-o.collective_max, o.collective_max, nc, i), row.cyclic, row.direction), row);
      }

  // Summaries per law.
  int i0 = 0;  // the grid collective nearest zero
  for (int i = 1; i < nc; ++i)
    if (std::abs(grid_value(-o.collective_max, o.collective_max, nc, i)) <
        std::abs(grid_value(-o.collective_max, o.collective_max, nc, i0)))
      i0 = i;
  auto at = [&](int i, int j, int k) -> const MixerComparisonRow& { return c.rows[(std::size_t(i) * na + j) * nd + k]; };
  auto summarize = [&](LawResult MixerComparisonRow::*law, LawSummary& s) {
    s = LawSummary{};
    for (std::size_t n = 0; n < c.rows.size(); ++n) {
      const MixerComparisonRow& row = c.rows[n];
      const LawResult& r = row.*law;
      if (row.reachable && r.status && !r.within_travel) ++s.outside_travel;
      if (!counted(row, r)) continue;
      ++s.rows;
      if (s.row < 0 || r.error_max > s.error_max) s.error_max = r.error_max, s.row = long(n);
      s.binding_max = std::fmax(s.binding_max, r.binding);
    }
    for (int i = 0; i < nc; ++i)
      for (int j = 0; j < na; ++j)
        for (int k = 0; k < nd; ++k) {
          const MixerComparisonRow& row = at(i, j, k);
          if (!counted(row, row.*law)) continue;
          const MixerComparisonRow& flat = at(i, 0, 0);
          if (j > 0 && counted(flat, flat.*law))
            s.collective_from_cyclic = std::fmax(
                s.collective_from_cyclic, std::abs((row.*law).error.collective - (flat.*law).error.collective));
          const MixerComparisonRow& mid = at(i0, j, k);
          if (i != i0 && counted(mid, mid.*law))
            s.cyclic_from_collective =
                std::fmax(s.cyclic_from_collective, (cyclic_error(row.*law) - cyclic_error(mid.*law)).norm());
        }
  };
  summarize(&MixerComparisonRow::exact, c.exact);
  summarize(&MixerComparisonRow::linear, c.linear);
  summarize(&MixerComparisonRow::linear_arm, c.linear_arm);
  summarize(&MixerComparisonRow::linear_arm_horn, c.linear_arm_horn);

  // Plate drop at exactly zero collective.
  c.plate_drop.resize(std::size_t(na));
  for (int j = 0; j < na; ++j) {
    PlateDrop& d = c.plate_drop[std::size_t(j)];
    d.cyclic = grid_value(0, o.cyclic_max, na, j);
    PlatePose<double> x0;
    plate_pose(m, PitchCommand<double>{}, o.closure, x0);
    d.h_exact = x0.h;
    for (int k = 0; k < nd; ++k) {
      MixerComparisonRow row;
      evaluate(command(0.0, d.cyclic, grid_direction(nd, k)), row);
      if (!row.linear.status || !row.linear_arm.status || !row.linear_arm_horn.status) continue;
      const double hl = row.linear.pose.h, ha = row.linear_arm.pose.h, hh = row.linear_arm_horn.pose.h;
      if (d.samples == 0)
        d.h_linear_min = d.h_linear_max = hl, d.h_arm_min = d.h_arm_max = ha, d.h_arm_horn_min = d.h_arm_horn_max = hh;
      d.h_linear_min = std::fmin(d.h_linear_min, hl), d.h_linear_max = std::fmax(d.h_linear_max, hl);
      d.h_arm_min = std::fmin(d.h_arm_min, ha), d.h_arm_max = std::fmax(d.h_arm_max, ha);
      d.h_arm_horn_min = std::fmin(d.h_arm_horn_min, hh), d.h_arm_horn_max = std::fmax(d.h_arm_horn_max, hh);
      ++d.samples;
    }
  }
  out = std::move(c);
  return Status<double>::success();
}

}  // namespace swashplate
