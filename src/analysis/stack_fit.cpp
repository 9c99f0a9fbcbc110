// A flight stack's law against the exact mixer, and its best settings
// (analysis/stack_fit.hpp, docs/flight_stacks.md "Fitting a stack to a helicopter").
#include "swashplate/analysis/stack_fit.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <optional>
#include <variant>

#include "stack_fit_detail.hpp"
#include "swashplate/analysis/command_grid.hpp"
#include "swashplate/analysis/cyclic_workspace.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/geometry.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/plate_kinematics.hpp"
#include "swashplate/core/rotor_kinematics.hpp"
#include "swashplate/core/tilt.hpp"

namespace swashplate {

const char* to_string(FlightStack s) noexcept { return stacks::name(s).data(); }

bool parse_flight_stack(std::string_view name, FlightStack& out) noexcept {
  const std::optional<FlightStack> s = stacks::stack_named(name);
  if (s) out = *s;
  return s.has_value();
}

namespace stackfit {

namespace {

double wrap_pi(double a) { return std::remainder(a, 2 * kPi); }

}  // namespace

// ------------------------------------------------------------------ the mechanism

Status<double> deliver(const Model<double>& m, const PlatePose<double>& x, PitchCommand<double>& out) {
  const PoseTrig<double> t = geom::trig(x);
  BladePitch<double> b0, b90;
  double level = 0;
  Status<double> s = blade_pitch(m, t, 1.0, 0.0, Closure::exact, b0);
  if (s) s = blade_pitch(m, t, 0.0, 1.0, Closure::exact, b90);
  if (s) s = level_pitch(m, x.h, level);
  if (s) out = {level, b0[0], b90[0]};
  return s;
}

Status<double> mechanism_facts(const Model<double>& m, const StackGrid& g, Facts& f) {
  f = Facts{};
  f.n = m.servo_count;
  const double guide = std::atan2(m.guide_s, m.guide_c);
  for (int i = 0; i < f.n; ++i) {
    const Vec3<double>& b = m.servo[i].ball;
    f.azimuth[i] = wrap_pi(std::atan2(-b[2], b[0]) + guide);
  }
  const PlatePose<double> design{};
  ServoJacobian<double> J;
  Status<double> s = servo_jacobian(m, design, m.phi_ref, J);
  if (!s) return s;
  for (int i = 0; i < f.n; ++i) f.raise_sign[i] = J(i, 0) >= 0 ? 1 : -1;
  double theta = 0, dtheta = 0;
  s = level_pitch(m, 0.0, theta, &dtheta);
  if (!s) return s;
  f.collective_sign = dtheta >= 0 ? 1 : -1;

  // The pilots' axes (docs/model.md eq. 4.6): c = (theta(0) - theta_0,
  // theta(90 deg) - theta_0) of theta = theta_0 + s (lat cos psi - lon sin
  // psi), psi = theta_t + psi_1, is c = R (lon, lat) with (hc, hs) =
  // s (cos psi_1, sin psi_1):
  //   R = [-hs  hc]
  //       [-hc -hs]   (a rotation: det = hc^2 + hs^2 = 1).
  const double hc = m.rotor.harmonic_c, hs = m.rotor.harmonic_s;
  f.R << -hs, hc, -hc, -hs;

  // The head's phase. G = d c / d(tan sigma_z, tan sigma_x) at the design
  // pose (central differences) has the polar factor P: the cyclic of a
  // plate tilted nose up (sigma_z > 0) and left up (sigma_x > 0), whose
  // high point is at azimuth atan2(sigma_x, sigma_z). The pilots' input
  // (pitch, roll) needs the tilt P^T R (pitch, roll), turned by
  // delta' = angle(P^T R) from the plate's own axes; servos told they sit at
  // azimuth + delta turn the tilt by -delta: delta = -delta'.
  Eigen::Matrix2d G;
  const double step = 1e-6;
  for (int col = 0; col < 2; ++col) {
    Vec2<double> c[2];
    for (int k = 0; k < 2; ++k) {
      const double d = k == 0 ? step : -step;
      TiltAngles<double> tilt{col == 0 ? std::atan(d) : 0.0, col == 1 ? std::atan(d) : 0.0};
      PlatePose<double> x{};
      pose_from_tilt(m, tilt, x.alpha, x.beta);
      PitchCommand<double> cmd;
      s = deliver(m, x, cmd);
      if (!s) return s;
      c[k] = {cmd.az0 - cmd.collective, cmd.az90 - cmd.collective};
    }
    G.col(col) = (c[0] - c[1]) / (2 * step);
  }
  Eigen::JacobiSVD<Eigen::Matrix2d> svd(G, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix2d turn = (svd.matrixU() * svd.matrixV().transpose()).transpose() * f.R;
  f.head_phase = -std::atan2(turn(1, 0), turn(0, 0));

  // The largest cyclic circle inside the workspace at every grid collective.
  WorkspaceOptions wo;
  wo.scan_step = 0.25 * kDeg;
  wo.tolerance = 1e-7;
  wo.search_max = 60 * kDeg;
  constexpr int kDirections = 72;
  f.workspace_cyclic = std::numeric_limits<double>::infinity();
  for (int i = 0; i < g.collective_steps; ++i) {
    const double t0 = grid_value(-g.collective_max, g.collective_max, g.collective_steps, i);
    for (int k = 0; k < kDirections; ++k) {
      CyclicLimit lim;
      s = cyclic_limit(m, t0, grid_direction(kDirections, k), wo, lim);
      if (!s) return s;
      if (!lim.collective_feasible) break;  // this collective is out of reach: its rows are left out
      f.workspace_cyclic = std::fmin(f.workspace_cyclic, lim.max_cyclic);
    }
  }
  if (!std::isfinite(f.workspace_cyclic)) f.workspace_cyclic = 0;
  return Status<double>::success();
}

void build_rows(const Model<double>& m, const StackGrid& g, RowSet& out) {
  out = RowSet{};
  const int nc = g.collective_steps, na = g.cyclic_steps, nd = g.directions;
  double nearest = std::numeric_limits<double>::infinity();
  for (int i = 0; i < nc; ++i) {
    const double t0 = grid_value(-g.collective_max, g.collective_max, nc, i);
    if (std::abs(t0) < nearest) nearest = std::abs(t0), out.zero_collective = i;
  }
  out.full_cyclic = na - 1;
  for (int i = 0; i < nc; ++i)
    for (int j = 0; j < na; ++j)
      for (int k = 0; k < (j == 0 ? 1 : nd); ++k) {
        Row r;
        r.ic = i, r.ia = j, r.id = k;
        r.cmd = cyclic_command(grid_value(-g.collective_max, g.collective_max, nc, i),
                               grid_value(0, g.cyclic_max, na, j), grid_direction(nd, k));
        if (!mix(m, r.cmd, Closure::exact, r.phi, &r.x)) {
          ++out.unreachable;
          continue;
        }
        out.rows.push_back(r);
      }
}

// ------------------------------------------------------------------ the stack's outputs

StackInputs inputs_of(const StackSetup& s, const PitchCommand<double>& cmd) {
  const Vec2<double> c(cmd.az0 - cmd.collective, cmd.az90 - cmd.collective);
  const Vec2<double> u = s.cyclic_axes.transpose() * c;  // (pitch, roll) as blade cyclic (rad)
  const stacks::Interpretation k{s.cyclic_gain, s.collective_low, s.collective_high};
  return std::visit([&](const auto& p) { return interpret(p, k, cmd.collective, u[0], u[1]); }, s.params);
}

namespace {

// The stack's law on its parameters p (prepared: its configure step) and
// the wiring: phi[servo_of_output[j]] = output j's angle.
template <class P, class Prepared>
void drive_wired(const StackSetup& s, const P& p, const Prepared& prepared, const StackInputs& in,
                 ServoAngles<double>& phi, bool* limited) {
  stacks::PerServo<double> angle{};
  bool lim = false;
  const int n = drive(p, prepared, in, s.calibration, angle, lim);
  phi = ServoAngles<double>{};
  for (int j = 0; j < n; ++j) phi[s.servo_of_output[std::size_t(j)]] = angle[std::size_t(j)];
  if (limited) *limited = lim;
}

}  // namespace

void angles_of(const StackSetup& s, const StackInputs& in, ServoAngles<double>& phi, bool* limited) {
  std::visit([&](const auto& p) { drive_wired(s, p, prepare(p), in, phi, limited); }, s.params);
}

stacks::Mechanism stack_mechanism(const Facts& f, const StackFitOptions& o) {
  stacks::Mechanism m;
  m.servo_count = f.n;
  for (int i = 0; i < f.n; ++i) {
    m.azimuth[std::size_t(i)] = f.azimuth[std::size_t(i)];
    // A larger command must raise the ball: reverse where the calibration's
    // sign and the servo's raise sign disagree.
    const int cal = o.calibration[std::size_t(i)].reversed ? -1 : 1;
    m.reverse[std::size_t(i)] = cal * f.raise_sign[std::size_t(i)] < 0;
  }
  m.collective_sign = f.collective_sign;
  m.collective_max = o.grid.collective_max;
  m.workspace_cyclic = f.workspace_cyclic;
  m.head_phase = f.head_phase;
  m.linear_only = o.linear_only;
  return m;
}

// ------------------------------------------------------------------ one row

namespace {

template <class P, class Prepared>
void evaluate_row(const Model<double>& m, const Row& row, const StackSetup& s, const P& p, const Prepared& prepared,
                  double stiffness, RowResult& out) {
  out = RowResult{};
  ServoAngles<double> phi;
  drive_wired(s, p, prepared, inputs_of(s, row.cmd), phi, &out.limited);
  for (int i = 0; i < m.servo_count; ++i)
    if (!(phi[i] >= m.servo[i].travel_min && phi[i] <= m.servo[i].travel_max)) out.outside = true;
  PlatePose<double> x;
  if (!follow_pose(m, row.phi, row.x, phi, x)) return;
  PitchCommand<double> d;
  if (!deliver(m, x, d)) return;
  out.ok = true;
  out.error = {d.collective - row.cmd.collective, d.az0 - row.cmd.az0, d.az90 - row.cmd.az90};
  out.h = x.h;
  if (m.servo_count == 4) {
    const ServoVector<double> res = closure_residual(m, x, phi);
    out.binding = res.head(4).cwiseAbs().maxCoeff();
    for (int i = 0; i < 4; ++i) out.mismatch[i] = res[i] / std::sqrt(m.servo[i].radius2);
    if (stiffness > 0) {
      PlateLoops<double> loops;
      evaluate_loops(m, geom::trig(x), phi, loops);
      for (int i = 0; i < 4; ++i) {
        const Vec3<double> e = loops.e[i] / loops.e[i].norm();
        out.torque = std::fmax(out.torque, std::abs(stiffness * res[i] * e.dot(loops.dC[i])));
      }
    }
  }
}

}  // namespace

void evaluate_rows(const Model<double>& m, const RowSet& rows, const StackSetup& s, double stiffness,
                   const ThreadOptions& threads, std::vector<RowResult>& out) {
  out.resize(rows.rows.size());
  // The stack's configure step once, outside the rows.
  std::visit(
      [&](const auto& p) {
        const auto prepared = prepare(p);
        parallel_for(rows.rows.size(), threads,
                     [&](std::size_t i) { evaluate_row(m, rows.rows[i], s, p, prepared, stiffness, out[i]); });
      },
      s.params);
}

int row_residuals(const RowResult& r, int servo_count, double* out) {
  const int n = servo_count == 4 ? 7 : 3;
  for (int k = 0; k < n; ++k) out[k] = 0;
  if (!r.ok) {
    out[0] = out[1] = out[2] = kFailedPenalty;
    return n;
  }
  for (int k = 0; k < 3; ++k) out[k] = r.error[k];
  if (n == 7)
    for (int k = 0; k < 4; ++k) out[3 + k] = r.mismatch[k];
  return n;
}

double data_cost(const std::vector<RowResult>& r) {
  double sum = 0;
  for (const RowResult& x : r) sum += x.ok ? x.error.squaredNorm() + x.mismatch.squaredNorm()
                                           : 3 * kFailedPenalty * kFailedPenalty;
  return r.empty() ? 0.0 : sum / double(3 * r.size());
}

double stack_cyclic_limit(const StackSetup& s) {
  return std::visit([&](const auto& p) { return cyclic_limit(p, s.cyclic_gain); }, s.params);
}

void summarise(const RowSet& rows, const std::vector<RowResult>& r, const StackSetup& s, StackEvaluation& e) {
  e = StackEvaluation{};
  e.rows = long(r.size());
  e.row_error.assign(r.size(), Vec3<double>::Constant(std::numeric_limits<double>::quiet_NaN()));
  double sum = 0;
  long components = 0;
  std::vector<long> flat(std::size_t(std::max(1, rows.rows.empty() ? 1 : rows.rows.back().ic + 1)), -1);
  for (std::size_t i = 0; i < r.size(); ++i)
    if (rows.rows[i].ia == 0 && r[i].ok) flat[std::size_t(rows.rows[i].ic)] = long(i);
  bool drop_first = true;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const RowResult& x = r[i];
    const Row& row = rows.rows[i];
    if (x.outside) ++e.outside_travel;
    if (x.limited) ++e.limited;
    if (!x.ok) {
      ++e.failed;
      continue;
    }
    e.row_error[i] = x.error;
    const double worst = x.error.cwiseAbs().maxCoeff();
    if (e.worst_row < 0 || worst > e.error_max) e.error_max = worst, e.worst_row = long(i);
    sum += x.error.squaredNorm();
    components += 3;
    const long f = flat[std::size_t(row.ic)];
    if (row.ia > 0 && f >= 0)
      e.collective_from_cyclic = std::fmax(e.collective_from_cyclic, std::abs(x.error[0] - r[std::size_t(f)].error[0]));
    if (row.ic == rows.zero_collective && row.ia == rows.full_cyclic && row.ia > 0 && f >= 0) {
      const double drop = x.h - r[std::size_t(f)].h;
      e.drop_collective = row.cmd.collective;
      e.drop_cyclic = std::hypot(row.cmd.az0 - row.cmd.collective, row.cmd.az90 - row.cmd.collective);
      if (drop_first) e.drop_min = e.drop_max = drop, drop_first = false;
      e.drop_min = std::fmin(e.drop_min, drop);
      e.drop_max = std::fmax(e.drop_max, drop);
      ++e.drop_samples;
    }
    e.binding_max = std::fmax(e.binding_max, x.binding);
    e.binding_torque_max = std::fmax(e.binding_torque_max, x.torque);
  }
  e.error_rms = components ? std::sqrt(sum / double(components)) : 0.0;
  e.cyclic_limit = stack_cyclic_limit(s);
  e.objective = data_cost(r);
}

}  // namespace stackfit

using namespace stackfit;

StackInputs stack_inputs(const StackSetup& s, const PitchCommand<double>& cmd) noexcept { return inputs_of(s, cmd); }

void stack_servo_angles(const StackSetup& s, const PitchCommand<double>& cmd, ServoAngles<double>& phi,
                        bool* limited) noexcept {
  angles_of(s, inputs_of(s, cmd), phi, limited);
}

void stack_input_angles(const StackSetup& s, const StackInputs& in, ServoAngles<double>& phi, bool* limited) noexcept {
  angles_of(s, in, phi, limited);
}

stacks::Settings stack_settings(const StackSetup& s) {
  return std::visit([](const auto& p) { return settings(p); }, s.params);
}

std::string stack_settings_text(const StackSetup& s) {
  return std::visit([](const auto& p) { return settings_text(p); }, s.params);
}

std::vector<std::string> stack_notes(const StackSetup& s) {
  return std::visit([](const auto& p) { return notes(p); }, s.params);
}

namespace {

// A trait of stack s, read from its default parameters' type.
template <class F>
auto stack_trait(FlightStack s, F&& f) {
  return std::visit([&](const auto& p) { return f(p); }, stacks::default_params(s));
}

}  // namespace

bool stack_gain_fitted(FlightStack s) noexcept {
  return stack_trait(s, [](const auto& p) { return fixed_gain(p) == 0; });
}

bool stack_has_cyclic_limit(FlightStack s) noexcept {
  return stack_trait(s, [](const auto& p) { return has_cyclic_limit(p); });
}

std::string stack_qgc_text(const StackSetup& s) {
  return std::visit([](const auto& p) { return qgc_text(p); }, s.params);
}

StackSetup stack_before_output_cast(const StackSetup& s) {
  StackSetup out = s;
  std::visit([](auto& p) { before_output_cast(p); }, out.params);
  return out;
}

std::string_view stack_correction_placement(FlightStack s) noexcept {
  return stack_trait(s, [](const auto& p) { return correction_placement(p); });
}

double stack_output_quantum_us(FlightStack s) noexcept {
  return stack_trait(s, [](const auto& p) { return output_quantum_us(p); });
}

bool stack_supports(FlightStack s, const Model<double>& m, std::string* why) {
  return stack_trait(s, [&](const auto& p) { return supports(p, m.servo_count, why); });
}

namespace {

// The options' checks: the first that fails, as an invalid_argument Outcome
// (index: the servo, for a calibration).
Outcome check_options(const Model<double>& m, const StackFitOptions& o) {
  const StackGrid& g = o.grid;
  if (g.collective_steps < 1 || g.cyclic_steps < 1 || g.directions < 1)
    return Outcome::invalid("stack grid: every count must be at least 1");
  if (!(std::isfinite(g.collective_max) && g.collective_max >= 0 && std::isfinite(g.cyclic_max) && g.cyclic_max >= 0))
    return Outcome::invalid("stack grid: the ranges must be finite and >= 0");
  for (int i = 0; i < m.servo_count; ++i)
    if (!(std::isfinite(o.calibration[i].us_per_rad) && o.calibration[i].us_per_rad != 0 &&
          std::isfinite(o.calibration[i].centre_us)))
      return Outcome::invalid(
          "servo " + std::to_string(i + 1) + " calibration: us_per_rad must be finite and non-zero, centre_us finite",
          i + 1);
  if (!(std::isfinite(o.rod_stiffness) && o.rod_stiffness >= 0))
    return Outcome::invalid("rod stiffness must be finite and >= 0", 0, o.rod_stiffness);
  if (o.max_iterations < 0) return Outcome::invalid("max_iterations must be >= 0", 0, o.max_iterations);
  if (!(std::isfinite(o.regularisation) && o.regularisation >= 0))
    return Outcome::invalid("regularisation must be finite and >= 0", 0, o.regularisation);
  return {};
}

}  // namespace

Outcome evaluate_stack(const Model<double>& m, const StackSetup& s, const StackFitOptions& o, StackEvaluation& out) {
  if (Outcome bad = check_options(m, o); !bad) return bad;
  RowSet rows;
  build_rows(m, o.grid, rows);
  std::vector<RowResult> r;
  evaluate_rows(m, rows, s, o.rod_stiffness, o.threads, r);
  summarise(rows, r, s, out);
  return Status<double>::success();
}

Outcome fit_stack(const Model<double>& m, FlightStack stack, const StackFitOptions& o, StackFit& out) {
  if (Outcome bad = check_options(m, o); !bad) return bad;
  std::string why;
  if (!stack_supports(stack, m, &why)) return Outcome::invalid(why, 0, m.servo_count);
  if (!m.valid) return Status<double>::fail(Error::invalid_model);
  Facts f;
  Status<double> s = mechanism_facts(m, o.grid, f);
  if (!s) return s;
  StackFit fit;
  fit.stack = stack;
  fit.options = o;
  fit.workspace_cyclic = f.workspace_cyclic;
  RowSet rows;
  build_rows(m, o.grid, rows);
  fit.unreachable = rows.unreachable;
  for (const Row& r : rows.rows) {
    fit.commands.push_back(r.cmd);
    fit.points.push_back({r.ic, r.ia, r.id, grid_value(0, o.grid.cyclic_max, o.grid.cyclic_steps, r.ia),
                          grid_direction(o.grid.directions, r.id)});
  }
  s = fit_settings(m, f, rows, o, fit);
  if (!s) return s;
  out = std::move(fit);
  return Status<double>::success();
}

}  // namespace swashplate
