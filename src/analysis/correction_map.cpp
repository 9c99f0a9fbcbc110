// Correction maps for a stack's linear law and their C header
// (analysis/correction_map.hpp: the map, the envelope and the bound are stated there).
#include "swashplate/analysis/correction_map.hpp"

#include <Eigen/Dense>

#include <cctype>
#include <cmath>
#include <cstdio>

#include "swashplate/analysis/command_grid.hpp"
#include "swashplate/core/mixer.hpp"

namespace swashplate {

namespace {

// The monomials of total degree <= d in 3 variables, by total degree, and
// for each (of degree >= 2) the earlier monomial and the variable whose
// product it is.
void monomials(int d, std::vector<std::array<int, 3>>& e, std::vector<std::array<int, 2>>* parent = nullptr) {
  e.clear();
  for (int t = 0; t <= d; ++t)
    for (int a = t; a >= 0; --a)
      for (int b = t - a; b >= 0; --b) e.push_back({a, b, t - a - b});
  if (!parent) return;
  parent->assign(e.size(), {-1, -1});
  for (std::size_t k = 0; k < e.size(); ++k) {
    const std::array<int, 3>& m = e[k];
    if (m[0] + m[1] + m[2] < 2) continue;
    const int v = m[0] > 0 ? 0 : m[1] > 0 ? 1 : 2;
    std::array<int, 3> p = m;
    --p[std::size_t(v)];
    for (std::size_t j = 0; j < k; ++j)
      if (e[j] == p) (*parent)[k] = {int(j), v};
  }
}

void monomial_values(const std::vector<std::array<int, 3>>& e, const Vec3<double>& z, double* out) {
  for (std::size_t k = 0; k < e.size(); ++k)
    out[k] = std::pow(z[0], e[k][0]) * std::pow(z[1], e[k][1]) * std::pow(z[2], e[k][2]);
}

// The stack's output angles (stack output order) for a command.
Vec4<double> outputs(const StackSetup& s, const PitchCommand<double>& cmd) {
  ServoAngles<double> phi;
  stack_servo_angles(s, cmd, phi);
  Vec4<double> x = Vec4<double>::Zero();
  for (int j = 0; j < s.servo_count; ++j) x[j] = phi[s.servo_of_output[std::size_t(j)]];
  return x;
}

PitchCommand<double> command_of(const Vec3<double>& q) { return {q[0], q[0] + q[1], q[0] + q[2]}; }

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.9g", v);
  std::string s(b);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s + "f";
}

// The proof grid's node (collective i, cyclic magnitude k, direction l).
struct ProofGrid {
  int nc, na, nd;
  std::size_t at(int i, int k, int l) const {
    return (std::size_t(i) * std::size_t(na) + std::size_t(k)) * std::size_t(nd) + std::size_t(l);
  }
};

// The polynomial of the lowest degree (1..max_degree) whose bound meets the
// target, fitted by least squares at every node (the cyclic centre once per
// collective) of z -> the exact angles Y; per output its largest error over
// the grid, and the interpolation between nodes: (1/8) h^2 M with
// M = 2 |Delta^2 e| / h^2, i.e. (1/4) |Delta^2 e| per grid direction.
void fit_polynomials(CorrectionMap& c, const CorrectionOptions& o, const ProofGrid& g, const std::vector<Vec3<double>>& Z,
                     const std::vector<Vec4<double>>& Y, int n) {
  // The fit points: every node once (the cyclic centre once per collective).
  std::vector<std::size_t> fit_nodes;
  for (int i = 0; i < g.nc; ++i)
    for (int k = 0; k < g.na; ++k)
      for (int l = 0; l < (k == 0 ? 1 : g.nd); ++l) fit_nodes.push_back(g.at(i, k, l));

  const long nodes = long(g.nc) * g.na * g.nd;
  std::vector<double> e(static_cast<std::size_t>(nodes));
  for (int degree = 1; degree <= o.max_degree; ++degree) {
    monomials(degree, c.exponents);
    const Eigen::Index K = Eigen::Index(c.exponents.size());
    Eigen::MatrixXd V(Eigen::Index(fit_nodes.size()), K);
    for (std::size_t r = 0; r < fit_nodes.size(); ++r) {
      Eigen::VectorXd row(K);
      monomial_values(c.exponents, Z[fit_nodes[r]], row.data());
      V.row(Eigen::Index(r)) = row.transpose();
    }
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(V);
    c.degree = degree;
    Eigen::VectorXd mono(K);
    for (int j = 0; j < n; ++j) {
      Eigen::VectorXd y(Eigen::Index(fit_nodes.size()));
      for (std::size_t r = 0; r < fit_nodes.size(); ++r) y[Eigen::Index(r)] = Y[fit_nodes[r]][j];
      const Eigen::VectorXd coef = qr.solve(y);
      c.coefficients[std::size_t(j)].assign(coef.data(), coef.data() + K);
      double worst = 0;
      for (long idx = 0; idx < nodes; ++idx) {
        monomial_values(c.exponents, Z[std::size_t(idx)], mono.data());
        e[std::size_t(idx)] = mono.dot(coef) - Y[std::size_t(idx)][j];
        worst = std::fmax(worst, std::abs(e[std::size_t(idx)]));
      }
      // Largest second differences along each grid direction.
      double d2[3] = {0, 0, 0};
      for (int i = 0; i < g.nc; ++i)
        for (int k = 0; k < g.na; ++k)
          for (int l = 0; l < g.nd; ++l) {
            const double mid = e[g.at(i, k, l)];
            if (i > 0 && i < g.nc - 1)
              d2[0] = std::fmax(d2[0], std::abs(e[g.at(i + 1, k, l)] - 2 * mid + e[g.at(i - 1, k, l)]));
            if (k > 0 && k < g.na - 1)
              d2[1] = std::fmax(d2[1], std::abs(e[g.at(i, k + 1, l)] - 2 * mid + e[g.at(i, k - 1, l)]));
            d2[2] = std::fmax(d2[2], std::abs(e[g.at(i, k, (l + 1) % g.nd)] - 2 * mid + e[g.at(i, k, (l + g.nd - 1) % g.nd)]));
          }
      // (1/8) h^2 M with M = 2 |Delta^2 e| / h^2: (1/4) |Delta^2 e| per direction.
      c.grid_error[j] = worst;
      c.interpolation[j] = 0.25 * (d2[0] + d2[1] + d2[2]);
      c.bound[j] = c.grid_error[j] + c.interpolation[j];
    }
    c.bound_max = c.bound.head(n).maxCoeff();
    c.meets_target = c.bound_max + c.float_allowance <= o.target;
    if (o.on_degree) o.on_degree(degree, o.max_degree, c.bound_max + c.float_allowance);
    if (c.meets_target) break;
  }
}

// The integer pulses: the output's quantum, and the input's through the
// map's largest row sum of |d phi / d x| over the proof grid (central
// differences, h = 1e-6).
void pulse_quantisation(CorrectionMap& c, const StackSetup& L, FlightStack stack, const std::vector<Vec3<double>>& Z,
                        double T, double A) {
  const int n = L.servo_count;
  const double q = stack_output_quantum_us(stack);
  for (int j = 0; j < n; ++j)
    c.output_quantisation = std::fmax(c.output_quantisation, q / std::abs(L.calibration[std::size_t(j)].us_per_rad));
  const double h = 1e-6;
  for (std::size_t idx = 0; idx < Z.size(); ++idx) {
    // The node's x = M q + x0 (q from z: the linear law's own inputs).
    const Vec3<double>& z = Z[idx];
    Vec4<double> x = c.x0;
    x.head(n) += c.M.topRows(n) * Vec3<double>(z[0] * T, z[1] * A, z[2] * A);
    std::array<double, 4> row{};
    for (int k = 0; k < n; ++k) {
      double xp[4], xm[4], pp[4], pm[4];
      for (int j = 0; j < 4; ++j) xp[j] = xm[j] = x[j];
      xp[k] += h, xm[k] -= h;
      evaluate_correction(c, xp, pp);
      evaluate_correction(c, xm, pm);
      for (int j = 0; j < n; ++j) row[std::size_t(j)] += std::abs(pp[j] - pm[j]) / (2 * h);
    }
    for (int j = 0; j < n; ++j) c.input_gain = std::fmax(c.input_gain, row[std::size_t(j)]);
  }
}

}  // namespace

Outcome fit_correction(const Model<double>& m, FlightStack stack, const CorrectionOptions& o, CorrectionMap& out) {
  if (o.collective_steps < 2 || o.cyclic_steps < 2 || o.directions < 4)
    return Outcome::invalid("correction grid: at least 2 collectives, 2 cyclic magnitudes and 4 directions");
  if (!(o.target > 0 && std::isfinite(o.target))) return Outcome::invalid("correction target must be > 0", 0, o.target);
  if (o.max_degree < 1 || o.max_degree > 12)
    return Outcome::invalid("correction max_degree must be in 1..12", 0, o.max_degree);
  StackFitOptions fo = o.fit;
  fo.linear_only = true;
  if (!(fo.grid.collective_max > 0 && fo.grid.cyclic_max > 0))
    return Outcome::invalid("correction envelope: collective_max and cyclic_max must be > 0");
  CorrectionMap c;
  c.stack = stack;
  if (Outcome fitted = fit_stack(m, stack, fo, c.fit); !fitted) return fitted;
  // The map reads the stack's output before the firmware's integer cast.
  const StackSetup L = stack_before_output_cast(c.fit.best);
  const int n = L.servo_count;
  c.servo_count = n;
  c.target = o.target;
  c.collective_max = fo.grid.collective_max;
  c.cyclic_max = fo.grid.cyclic_max;
  const double T = c.collective_max, A = c.cyclic_max;

  // The affine law x = M cmd + x0, by differences across the envelope.
  c.x0 = outputs(L, command_of(Vec3<double>::Zero()));
  const double span[3] = {T, A, A};
  for (int d = 0; d < 3; ++d) {
    Vec3<double> q = Vec3<double>::Zero();
    q[d] = span[d] / 2;
    const Vec4<double> hi = outputs(L, command_of(q));
    q[d] = -span[d] / 2;
    c.M.col(d) = (hi - outputs(L, command_of(q))) / span[d];
  }
  const Eigen::MatrixXd Mn = c.M.topRows(n);
  const Eigen::MatrixXd pinv = Mn.completeOrthogonalDecomposition().pseudoInverse();  // 3 x n
  c.W.setZero();
  for (int d = 0; d < 3; ++d) c.W.row(d).head(n) = pinv.row(d) / span[d];

  // The proof grid: z, the exact angles and the stack's own output at every node.
  const int nc = o.collective_steps, na = o.cyclic_steps, nd = o.directions;
  const long nodes = long(nc) * na * nd;
  c.grid_points = nodes;
  c.step_collective = 2 * T / (nc - 1);
  c.step_cyclic = A / (na - 1);
  c.step_direction = 2 * kPi / nd;
  std::vector<Vec3<double>> Z(static_cast<std::size_t>(nodes));
  std::vector<Vec4<double>> Y(static_cast<std::size_t>(nodes));
  const ProofGrid grid{nc, na, nd};
  for (int i = 0; i < nc; ++i)
    for (int k = 0; k < na; ++k)
      for (int l = 0; l < nd; ++l) {
        const double a = grid_value(0, A, na, k), psi = grid_direction(nd, l);
        const Vec3<double> q(grid_value(-T, T, nc, i), a * std::cos(psi), a * std::sin(psi));
        const PitchCommand<double> cmd = command_of(q);
        ServoAngles<double> phi;
        const Status<double> st = mix(m, cmd, Closure::exact, phi);
        if (!st) return st;
        const Vec4<double> x = outputs(L, cmd);
        const Vec4<double> affine = c.M * q + c.x0;
        for (int j = 0; j < n; ++j) c.affine_residual = std::fmax(c.affine_residual, std::abs(x[j] - affine[j]));
        const std::size_t idx = grid.at(i, k, l);
        Z[idx] = c.W * (x - c.x0);
        for (int j = 0; j < n; ++j) {
          Y[idx][j] = phi[L.servo_of_output[std::size_t(j)]];
          c.linear_error[j] = std::fmax(c.linear_error[j], std::abs(x[j] - Y[idx][j]));
        }
      }
  if (c.affine_residual > 1e-9) return Status<double>::fail(Error::not_converged, 0, c.affine_residual);

  fit_polynomials(c, o, ProofGrid{nc, na, nd}, Z, Y, n);
  const int K = int(c.exponents.size());
  c.multiplications = 3 * n + std::max(0, K - 4) + n * (K - 1);
  c.additions = n + 3 * (n - 1) + n * (K - 1);

  pulse_quantisation(c, L, stack, Z, T, A);
  c.input_quantisation = c.input_gain * c.output_quantisation;
  c.bound_at_placement = c.bound_max + c.float_allowance + c.output_quantisation;
  c.bound_fed_integer_pulses = c.bound_at_placement + c.input_quantisation;
  out = std::move(c);
  return Status<double>::success();
}

void evaluate_correction(const CorrectionMap& c, const double* x, double* phi) noexcept {
  Vec4<double> d = Vec4<double>::Zero();
  for (int j = 0; j < c.servo_count; ++j) d[j] = x[j] - c.x0[j];
  const Vec3<double> z = c.W * d;
  const std::size_t K = c.exponents.size();
  double mono[512];
  if (K > 512) return;
  monomial_values(c.exponents, z, mono);
  for (int j = 0; j < c.servo_count; ++j) {
    double s = 0;
    for (std::size_t k = 0; k < K; ++k) s += c.coefficients[std::size_t(j)][k] * mono[k];
    phi[j] = s;
  }
}

std::string correction_header(const CorrectionMap& c, std::string_view label, std::string_view name) {
  const int n = c.servo_count;
  const std::string N = std::to_string(n);
  std::string up(name);
  for (char& ch : up) ch = char(std::toupper(static_cast<unsigned char>(ch)));
  const StackSetup& L = c.fit.best;  // its settings and calibrations (the output cast changes neither)
  char buf[512];
  std::string h;
  h += "/* Correction map for " + std::string(to_string(c.stack)) + "'s linear swashplate mixer on " +
       std::string(label) + ".\n";
  h += " * Generated by swashplate (swash correction); do not edit. C99, float.\n *\n";
  h += " * " + std::string(name) + "(x, phi): x[j] is the arm angle (rad) the stack's linear law commands on\n";
  h += " * its swash output j (output order of the settings below), phi[j] the exact mixer's arm angle\n";
  h += " * for the same command. " + std::string(name) + "_pulses(in_us, out_us) does the same on pulses\n";
  h += " * through the servo calibrations below.\n *\n";
  std::snprintf(buf, sizeof buf,
                " * Envelope: collective |theta_0| <= %.9g rad (%.3f deg), cyclic |c| <= %.9g rad (%.3f deg)\n"
                " * of blade pitch, with the stack at the settings below; outside it the bound does not hold.\n",
                c.collective_max, c.collective_max / kDeg, c.cyclic_max, c.cyclic_max / kDeg);
  h += buf;
  std::snprintf(buf, sizeof buf,
                " * Bound: |phi - exact| <= %.3g rad (%.5f deg) of arm angle over the envelope:\n"
                " * the largest error on a %d x %d x %d grid (collective x cyclic x direction) plus the\n"
                " * interpolation remainder between its nodes, plus %.0e rad for float arithmetic.\n",
                c.bound_max + c.float_allowance, (c.bound_max + c.float_allowance) / kDeg,
                int(std::lround(2 * c.collective_max / c.step_collective)) + 1,
                int(std::lround(c.cyclic_max / c.step_cyclic)) + 1, int(std::lround(2 * kPi / c.step_direction)),
                c.float_allowance);
  h += buf;
  std::snprintf(buf, sizeof buf, " * Without the map the linear law errs by up to %.5f deg of arm angle.\n",
                c.linear_error.head(n).maxCoeff() / kDeg);
  h += buf;
  h += " *\n * Where it runs: " + std::string(stack_correction_placement(c.stack)) + ".\n";
  std::snprintf(buf, sizeof buf,
                " * The firmware's integer pulses: the cast of its output to whole us adds up to %.3g rad\n"
                " * (%.4f deg; 1 us through the calibration): %.3g rad (%.4f deg) in all there. Fed the\n"
                " * integer pulses instead, their 1 us adds up to %.3g rad more (%.4f deg): %.3g rad (%.4f deg).\n",
                c.output_quantisation, c.output_quantisation / kDeg, c.bound_at_placement, c.bound_at_placement / kDeg,
                c.input_quantisation, c.input_quantisation / kDeg, c.bound_fed_integer_pulses,
                c.bound_fed_integer_pulses / kDeg);
  h += buf;
  std::snprintf(buf, sizeof buf, " * Cost: %d multiplications and %d additions per call (degree %d, %zu terms per output).\n *\n",
                c.multiplications, c.additions, c.degree, c.exponents.size());
  h += buf;
  h += " * Output j drives servo";
  for (int j = 0; j < n; ++j) h += " " + std::to_string(L.servo_of_output[std::size_t(j)] + 1);
  h += " of the mechanism (j = 0..." + std::to_string(n - 1) + ").\n";
  h += " * The stack's linear settings:\n";
  const std::string text = stack_settings_text(L);
  std::size_t b = 0;
  while (b < text.size()) {
    const std::size_t e = text.find('\n', b);
    h += " *   " + text.substr(b, e - b) + "\n";
    if (e == std::string::npos) break;
    b = e + 1;
  }
  h += " */\n";
  h += "#ifndef " + up + "_H\n#define " + up + "_H\n\n";
  h += "#define " + up + "_OUTPUTS " + N + "\n";
  h += "#define " + up + "_BOUND_RAD " + num(c.bound_max + c.float_allowance) + "\n";
  h += "#define " + up + "_COLLECTIVE_MAX_RAD " + num(c.collective_max) + "\n";
  h += "#define " + up + "_CYCLIC_MAX_RAD " + num(c.cyclic_max) + "\n\n";

  h += "static inline void " + std::string(name) + "(const float x[" + N + "], float phi[" + N + "])\n{\n";
  for (int j = 0; j < n; ++j)
    h += "  const float d" + std::to_string(j) + " = x[" + std::to_string(j) + "] " + (c.x0[j] < 0 ? "+ " : "- ") +
         num(std::abs(c.x0[j])) + ";\n";
  for (int d = 0; d < 3; ++d) {
    h += "  const float z" + std::to_string(d) + " =";
    for (int j = 0; j < n; ++j)
      h += std::string(j ? " +" : "") + " " + num(c.W(d, j)) + " * d" + std::to_string(j);
    h += ";\n";
  }
  std::vector<std::array<int, 3>> e;
  std::vector<std::array<int, 2>> parent;
  monomials(c.degree, e, &parent);
  auto mono_name = [&](std::size_t k) -> std::string {
    const int t = e[k][0] + e[k][1] + e[k][2];
    if (t == 1) return "z" + std::to_string(e[k][0] ? 0 : e[k][1] ? 1 : 2);
    return "m" + std::to_string(k);
  };
  for (std::size_t k = 0; k < e.size(); ++k) {
    if (e[k][0] + e[k][1] + e[k][2] < 2) continue;
    h += "  const float m" + std::to_string(k) + " = " + mono_name(std::size_t(parent[k][0])) + " * z" +
         std::to_string(parent[k][1]) + ";\n";
  }
  for (int j = 0; j < n; ++j) {
    const std::vector<double>& cf = c.coefficients[std::size_t(j)];
    h += "  phi[" + std::to_string(j) + "] = " + num(cf[0]);
    for (std::size_t k = 1; k < e.size(); ++k) h += "\n      + " + num(cf[k]) + " * " + mono_name(k);
    h += ";\n";
  }
  h += "}\n\n";

  h += "/* Pulses (us) through the calibrations: angle = s (pulse - centre) / us_per_rad, s = -1 if reversed. */\n";
  h += "static inline void " + std::string(name) + "_pulses(const float in_us[" + N + "], float out_us[" + N +
       "])\n{\n";
  h += "  static const float centre[" + N + "] = {";
  for (int j = 0; j < n; ++j) h += std::string(j ? ", " : "") + num(L.calibration[std::size_t(j)].centre_us);
  h += "};\n  static const float scale[" + N + "] = {";
  for (int j = 0; j < n; ++j) {
    const stacks::ServoCalibration& cal = L.calibration[std::size_t(j)];
    h += std::string(j ? ", " : "") + num(cal.reversed ? -cal.us_per_rad : cal.us_per_rad);
  }
  h += "};\n  float x[" + N + "], phi[" + N + "];\n  int j;\n";
  h += "  for (j = 0; j < " + N + "; ++j) x[j] = (in_us[j] - centre[j]) / scale[j];\n";
  h += "  " + std::string(name) + "(x, phi);\n";
  h += "  for (j = 0; j < " + N + "; ++j) out_us[j] = centre[j] + phi[j] * scale[j];\n}\n\n";
  h += "#endif /* " + up + "_H */\n";
  return h;
}

}  // namespace swashplate
