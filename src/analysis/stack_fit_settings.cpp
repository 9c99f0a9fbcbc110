// The stacks' defaults on a mechanism, the variables of each stack, and the
// optimiser that fits them (analysis/stack_fit.hpp: the objective, the grid
// and the stopping rule are stated there). What is particular to a stack
// (its defaults, its variants and their tunable settings) is the stack's own
// (stacks/registry.hpp); this file turns it into the fit's variables.
// Levenberg-Marquardt works on the stack's continuous relaxation (stacks'
// relax(): ArduPilot's pulse before its integer cast, Rotorflight's phase
// in decidegrees); the rounding of the integer settings (to their
// resolution) and every evaluation that is reported use the law as the
// firmware computes it.
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <variant>

#include "stack_fit_detail.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/mixer.hpp"

namespace swashplate::stackfit {

namespace {

// -0 as 0: a setting prints as "0", never "-0".
double tidy(double x) { return x == 0 ? 0.0 : x; }

// The blade cyclic per unit of roll/pitch input at the neutral command, by
// a difference of two direct kinematics: the starting k.
double response_gain(const Model<double>& m, const StackSetup& s) {
  const PitchCommand<double> zero{};
  StackInputs base = inputs_of(s, zero);
  constexpr double d = 0.02;
  double sum = 0;
  int count = 0;
  for (int axis = 0; axis < 2; ++axis) {
    PitchCommand<double> c[2];
    bool ok = true;
    for (int k = 0; k < 2; ++k) {
      StackInputs in = base;
      (axis == 0 ? in.pitch : in.roll) += k == 0 ? d : -d;
      ServoAngles<double> phi;
      angles_of(s, in, phi, nullptr);
      PlatePose<double> x;
      ok = ok && direct_kinematics(m, phi, x) && deliver(m, x, c[k]);
    }
    if (!ok) continue;
    sum += std::hypot((c[0].az0 - c[0].collective) - (c[1].az0 - c[1].collective),
                      (c[0].az90 - c[0].collective) - (c[1].az90 - c[1].collective)) /
           (2 * d);
    ++count;
  }
  return count && sum > 0 ? sum / count : 0.3;
}

// ------------------------------------------------------------------ variables

struct Var {
  std::string name;
  double lo, hi, scale;
  bool integer = false, wrap = false;  // wrap: degrees taken modulo 360 when applied
  std::function<double(const StackSetup&)> get;
  std::function<void(StackSetup&, double)> set;
  double quantum = 1;  // an integer's resolution: rounded to and stepped by it
};

struct Variant {
  std::string name;
  StackSetup start;
  std::vector<Var> vars;
  std::function<void(StackSetup&)> derive;
  // The stack's continuous relaxation (an integer pulse, a whole-degree
  // phase made continuous): what Levenberg-Marquardt differentiates.
  std::function<void(StackSetup&)> relax;
};

Var field(std::string name, double lo, double hi, double scale, bool integer, std::function<double&(StackSetup&)> ref) {
  Var v{std::move(name), lo, hi, scale, integer, false, nullptr, nullptr, 1};
  v.get = [ref](const StackSetup& s) { return ref(const_cast<StackSetup&>(s)); };
  v.set = [ref](StackSetup& s, double x) { ref(s) = x; };
  return v;
}

Var gain_var(const StackSetup& s) {
  const double k = s.cyclic_gain;
  return field("cyclic_gain", 1e-3 * k, 1e3 * k, 0.02 * k, false, [](StackSetup& t) -> double& { return t.cyclic_gain; });
}

// ------------------------------------------------------------------ the optimiser

struct Problem {
  const Model<double>& m;
  const RowSet& rows;
  const StackFitOptions& o;
  const Variant& variant;
  Eigen::VectorXd v0;   // the starting values (the pull of the regularisation)
  double w;             // regularisation weight
  long& evaluations;
  bool relaxed = false; // evaluate the stack's continuous relaxation
  int stage = 0, stages = 0;  // for o.on_progress
  std::string_view name;

  // o.on_progress with this stage's state.
  void report(int iteration, double data, bool done = false, std::string_view stop = {}) const {
    if (!o.on_progress) return;
    StackFitProgress p;
    p.stage = stage, p.stages = stages, p.name = name, p.iteration = iteration;
    p.max_iterations = o.max_iterations, p.done = done, p.stop = stop;
    p.rms = std::sqrt(std::fmax(data, 0.0)), p.evaluations = evaluations;
    o.on_progress(p);
  }

  int size() const { return int(variant.vars.size()); }

  StackSetup apply(const Eigen::VectorXd& v) const {
    StackSetup s = variant.start;
    for (int j = 0; j < size(); ++j) {
      const Var& x = variant.vars[std::size_t(j)];
      x.set(s, tidy(x.wrap ? stacks::wrap_360(v[j]) : v[j]));
    }
    if (variant.derive) variant.derive(s);
    if (relaxed && variant.relax) variant.relax(s);
    return s;
  }

  // |r|^2 with the residual vector of stack_fit.hpp; `data` receives the mean square error alone.
  double residuals(const Eigen::VectorXd& v, Eigen::VectorXd& r, double* data = nullptr,
                   std::vector<RowResult>* keep = nullptr) const {
    std::vector<RowResult> res;
    evaluate_rows(m, rows, apply(v), o.rod_stiffness, o.threads, res);
    ++evaluations;
    const std::size_t n = res.size();
    const int per_row = m.servo_count == 4 ? 7 : 3;
    const double scale = n ? 1.0 / std::sqrt(double(3 * n)) : 0.0;
    const Eigen::Index tail = Eigen::Index(per_row * n);
    r.resize(tail + size());
    for (std::size_t i = 0; i < n; ++i) {
      double* row = r.data() + per_row * i;
      row_residuals(res[i], m.servo_count, row);
      for (int k = 0; k < per_row; ++k) row[k] *= scale;
    }
    for (int j = 0; j < size(); ++j) r[tail + j] = w * (v[j] - v0[j]) / variant.vars[std::size_t(j)].scale;
    if (data) *data = data_cost(res);
    if (keep) *keep = std::move(res);
    return r.squaredNorm();
  }

  void project(Eigen::VectorXd& v) const {
    for (int j = 0; j < size(); ++j) {
      const Var& x = variant.vars[std::size_t(j)];
      v[j] = std::clamp(v[j], x.lo, x.hi);
    }
  }
};

struct LmResult {
  Eigen::VectorXd v;
  double cost = 0;
  double data = 0;  // the data cost at v (Problem::residuals' `data`)
  int iterations = 0;
  std::string stop;
};

// P.report()s the start and each iteration (the accepted point's data cost).
LmResult levenberg_marquardt(const Problem& P, Eigen::VectorXd v, int max_iterations) {
  LmResult out;
  const int p = P.size();
  Eigen::VectorXd r, rt;
  double data = 0, data_t = 0;
  double cost = P.residuals(v, r, &data);
  P.report(0, data);
  double mu = 1e-3;
  out.stop = "iteration limit";
  bool done = false;
  while (!done && out.iterations < max_iterations) {
    ++out.iterations;
    Eigen::MatrixXd J(r.size(), p);
    for (int j = 0; j < p; ++j) {
      const Var& x = P.variant.vars[std::size_t(j)];
      double h = 1e-4 * x.scale;
      if (v[j] + h > x.hi) h = -h;
      Eigen::VectorXd vt = v;
      vt[j] += h;
      P.residuals(vt, rt);
      J.col(j) = (rt - r) / h;
    }
    const Eigen::MatrixXd A = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    for (;;) {
      Eigen::MatrixXd D = A;
      for (int j = 0; j < p; ++j) D(j, j) += mu * std::fmax(A(j, j), 1e-30);
      const Eigen::VectorXd step = D.ldlt().solve(-g);
      Eigen::VectorXd vt = v + step;
      P.project(vt);
      const double ct = step.allFinite() ? P.residuals(vt, rt, &data_t) : std::numeric_limits<double>::infinity();
      if (ct < cost) {
        double scaled = 0;
        for (int j = 0; j < p; ++j)
          scaled = std::fmax(scaled, std::abs(vt[j] - v[j]) / P.variant.vars[std::size_t(j)].scale);
        const double decrease = (cost - ct) / cost;
        v = vt, r = rt, cost = ct, data = data_t;
        mu = std::fmax(mu / 3, 1e-12);
        if (decrease < 1e-10) out.stop = "relative decrease below 1e-10", done = true;
        else if (scaled < 1e-9) out.stop = "step below 1e-9 of the scales", done = true;
        break;
      }
      mu *= 4;
      if (mu > 1e12) {
        out.stop = "no descent (damping above 1e12)";
        done = true;
        break;
      }
    }
    P.report(out.iterations, data);
  }
  out.v = v;
  out.cost = cost;
  out.data = data;
  return out;
}

// Integer settings rounded, then +-1 coordinate descent on the total cost.
void round_integers(const Problem& P, Eigen::VectorXd& v) {
  bool any = false;
  for (int j = 0; j < P.size(); ++j) {
    const Var& x = P.variant.vars[std::size_t(j)];
    if (x.integer) v[j] = std::round(v[j] / x.quantum) * x.quantum, any = true;
  }
  if (!any) return;
  P.project(v);
  Eigen::VectorXd r;
  double cost = P.residuals(v, r);
  for (int sweep = 0; sweep < 8; ++sweep) {
    bool improved = false;
    for (int j = 0; j < P.size(); ++j) {
      const Var& x = P.variant.vars[std::size_t(j)];
      if (!x.integer) continue;
      for (double d : {x.quantum, -x.quantum}) {
        Eigen::VectorXd vt = v;
        vt[j] += d;
        if (vt[j] < x.lo || vt[j] > x.hi) continue;
        const double ct = P.residuals(vt, r);
        if (ct < cost) {
          v = vt, cost = ct, improved = true;
          break;
        }
      }
    }
    if (!improved) break;
  }
}

Eigen::VectorXd values(const Variant& v) {
  Eigen::VectorXd x(Eigen::Index(v.vars.size()));
  for (std::size_t j = 0; j < v.vars.size(); ++j) x[Eigen::Index(j)] = v.vars[j].get(v.start);
  return x;
}

// The setup of stack parameters p on wiring w: output j's calibration is
// that of our servo w[j].
template <class P>
StackSetup setup_of(const P& p, const stacks::Wiring& w, const Facts& f, const StackFitOptions& o) {
  StackSetup s;
  s.params = p;
  s.servo_count = f.n;
  s.servo_of_output = w;
  for (int j = 0; j < f.n; ++j) s.calibration[std::size_t(j)] = o.calibration[std::size_t(w[std::size_t(j)])];
  s.cyclic_axes = f.R;
  s.collective_low = -o.grid.collective_max;
  s.collective_high = o.grid.collective_max;
  return s;
}

// A tunable setting of the stack as a fit variable: its table row's range
// (unless the tunable narrows it), step and kind.
template <class P>
Var tunable_var(const stacks::Tunable& t) {
  const auto table = parameters(P{});
  const stacks::Param<P>* row = stacks::find_param(table, t.param);
  const stacks::Param<P>* also = t.also.empty() ? nullptr : stacks::find_param(table, t.also);
  if (!row || (!t.also.empty() && !also))
    throw std::logic_error("a stack's variant names a parameter its table lacks: " + std::string(t.param));
  const int i = t.instance;
  Var v{std::string(t.param), t.lo < t.hi ? t.lo : row->lo, t.lo < t.hi ? t.hi : row->hi, row->step,
        row->kind != stacks::Kind::real, t.wrap, nullptr, nullptr, t.quantum};
  v.get = [row, i](const StackSetup& s) { return row->get(s.get<P>(), i); };
  v.set = [row, also, i](StackSetup& s, double x) {
    row->set(s.get<P>(), i, x);
    if (also) also->set(s.get<P>(), i, x);
  };
  return v;
}

template <class P>
Status<double> fit_typed(const Model<double>& m, const Facts& f, const RowSet& rows, const StackFitOptions& o,
                         const P& base, StackFit& fit) {
  const stacks::Mechanism mech = stack_mechanism(f, o);
  const stacks::Defaults<P> dp = defaults(base, mech);
  StackSetup d = setup_of(dp.params, dp.wiring, f, o);
  const bool gain_fitted = fixed_gain(base) == 0;
  long evaluations = 0;
  const std::vector<stacks::Variant<P>> svs = variants(dp, mech);
  const int stages = int(svs.size()) + (gain_fitted ? 1 : 0);

  // The defaults' own cyclic gain (a stack whose inputs have no unit): least squares of k alone.
  const auto relax_setup = [](StackSetup& s) { relax(s.get<P>()); };
  if (gain_fitted) {
    StackSetup relaxed = d;
    relax_setup(relaxed);
    d.cyclic_gain = response_gain(m, relaxed);
    Variant k;
    k.start = d;
    k.vars.push_back(gain_var(d));
    k.relax = relax_setup;
    Problem P_{m, rows, o, k, values(k), 0.0, evaluations, true, 1, stages, "the defaults' cyclic gain"};
    const LmResult r = levenberg_marquardt(P_, values(k), o.max_iterations);
    P_.report(r.iterations, r.data, true, r.stop);
    P_.relaxed = false;
    d = P_.apply(r.v);
  } else {
    d.cyclic_gain = fixed_gain(base);
  }
  std::vector<RowResult> res;
  evaluate_rows(m, rows, d, o.rod_stiffness, o.threads, res);
  ++evaluations;
  fit.defaults = d;
  summarise(rows, res, d, fit.at_defaults);

  std::vector<Variant> candidates;
  for (const stacks::Variant<P>& sv : svs) {
    Variant v;
    v.name = sv.name;
    v.start = setup_of(sv.start, sv.wiring, f, o);
    v.start.cyclic_gain = d.cyclic_gain;
    for (const stacks::Tunable& t : sv.tunables) v.vars.push_back(tunable_var<P>(t));
    if (gain_fitted) v.vars.push_back(gain_var(d));
    if (sv.derive)
      v.derive = [derive = sv.derive, mech](StackSetup& s) { derive(s.get<P>(), mech, s.cyclic_gain); };
    v.relax = relax_setup;
    candidates.push_back(std::move(v));
  }
  double best_cost = fit.at_defaults.objective;
  fit.best = d;
  fit.at_best = fit.at_defaults;
  fit.variant = "the defaults (no variant did better)";
  fit.iterations = 0;
  fit.stop_reason = "defaults kept";
  int stage = gain_fitted ? 1 : 0;
  for (Variant& v : candidates) {
    if (v.derive) v.derive(v.start);
    const Eigen::VectorXd v0 = values(v);
    Problem P_{m, rows, o, v, v0, o.regularisation, evaluations, true, ++stage, stages, v.name};
    LmResult r = levenberg_marquardt(P_, v0, o.max_iterations);
    P_.relaxed = false;
    round_integers(P_, r.v);
    const StackSetup s = P_.apply(r.v);
    evaluate_rows(m, rows, s, o.rod_stiffness, o.threads, res);
    ++evaluations;
    const double cost = data_cost(res);
    P_.report(r.iterations, cost, true, r.stop);
    if (cost < best_cost) {
      best_cost = cost;
      fit.best = s;
      summarise(rows, res, s, fit.at_best);
      fit.variant = v.name;
      fit.iterations = r.iterations;
      fit.stop_reason = r.stop;
    }
  }
  fit.evaluations = evaluations;
  return Status<double>::success();
}

}  // namespace

Status<double> fit_settings(const Model<double>& m, const Facts& f, const RowSet& rows, const StackFitOptions& o,
                            StackFit& fit) {
  return std::visit([&](const auto& base) { return fit_typed(m, f, rows, o, base, fit); },
                    stacks::default_params(fit.stack));
}

}  // namespace swashplate::stackfit
