// Tolerances and calibration (docs/calibration.md): tolerance() over the
// measured quantities of a description (analysis/tolerance.hpp),
// calibrate() from a batch of pitch-gauge readings (analysis/calibration.hpp)
// and stack_uncertainty() at a flight stack's servo angles
// (analysis/stack_fit.hpp's fit, its best and default settings held fixed).
// Each is one library call through Call::once (common.hpp).
// Results are dicts of numpy arrays and plain numbers in SI units and
// radians; tolerances are given as {key: half-width} (SI, or a string with a
// unit: "0.05 mm", "1 deg", "0.5 tooth"), keys as swash tolerance --tol takes them.
#include <pybind11/stl.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "common.hpp"
#include "swashplate/analysis/calibration.hpp"
#include "swashplate/analysis/stack_fit.hpp"
#include "swashplate/analysis/tolerance.hpp"

namespace swashplate::python {

namespace {

using S = Status<double>;

// {key: value} as overrides: a number is SI, a string is parsed with its unit.
std::vector<ToleranceOverride> overrides_of(const Params& p, const py::object& tolerances,
                                            const ToleranceDefaults& d) {
  std::vector<ToleranceOverride> out;
  if (tolerances.is_none()) return out;
  const std::vector<MeasuredQuantity> q = measured_quantities(p);
  for (auto item : tolerances.cast<py::dict>()) {
    const std::string key = py::str(item.first);
    ToleranceOverride o{key, 0};
    if (py::isinstance<py::str>(item.second)) {
      const std::string text = item.second.cast<std::string>();
      bool found = false;
      for (const MeasuredQuantity& x : q)
        if (key == x.key || key == x.name || key == to_string(x.kind)) {
          try {
            o.value = parse_tolerance_value(text, x.kind, d);
          } catch (const std::invalid_argument& e) {
            raise_input("tolerance of '" + key + "': " + e.what());
          }
          found = true;
          break;
        }
      if (!found) o.value = 0;  // tolerances_for names the keys
    } else {
      o.value = item.second.cast<double>();
    }
    out.push_back(o);
  }
  return out;
}

ToleranceEnvelope envelope_of(const py::dict& e) {
  ToleranceEnvelope v;
  for (auto item : e) {
    const std::string k = py::str(item.first);
    if (k == "collective_max") v.collective_max = item.second.cast<double>();
    else if (k == "collective_steps") v.collective_steps = item.second.cast<int>();
    else if (k == "cyclic_max") v.cyclic_max = item.second.cast<double>();
    else if (k == "cyclic_steps") v.cyclic_steps = item.second.cast<int>();
    else if (k == "directions") v.directions = item.second.cast<int>();
    else if (k == "azimuths") v.azimuths = item.second.cast<int>();
    else raise_input("envelope: unknown key '" + k + "'");
  }
  return v;
}

py::dict command_dict(const EnvelopeCommand& c, int servos) {
  py::dict d;
  d["command"] = std::vector<double>{c.command.collective, c.command.az0, c.command.az90};
  d["collective"] = c.collective;
  d["cyclic"] = c.magnitude;
  d["direction"] = c.direction;
  std::vector<double> phi;
  for (int i = 0; i < servos; ++i) phi.push_back(c.phi[i]);
  d["phi"] = phi;
  return d;
}

py::list suggestions_list(const std::vector<SuggestedReading>& v, int servos) {
  py::list l;
  for (const SuggestedReading& s : v) {
    py::dict d = command_dict(s.command, servos);
    d["blade"] = s.blade + 1;
    d["theta_t"] = s.theta_t;
    d["sd"] = s.sd;
    d["envelope_after"] = s.envelope;
    l.append(d);
  }
  return l;
}

// tolerance()'s result: per quantity, per point and per command.
py::dict tolerance_dict(const ToleranceReport& r, int ns) {
  const std::size_t n = r.quantities.size(), np = r.points.size(), nc = r.commands.size();
  py::dict d;
  std::vector<std::string> keys;
  const py::ssize_t nq = py::ssize_t(n), npt = py::ssize_t(np), ncm = py::ssize_t(nc);
  Array tol(nq), sens(nq), contrib(nq), share(nq), req(nq), nominal(nq);
  for (std::size_t i = 0; i < n; ++i) {
    const QuantitySensitivity& q = r.quantities[i];
    keys.push_back(q.quantity.key);
    tol.mutable_data()[i] = q.tolerance;
    sens.mutable_data()[i] = q.pitch_signed;
    contrib.mutable_data()[i] = q.contribution;
    share.mutable_data()[i] = q.share;
    req.mutable_data()[i] = q.required;
    nominal.mutable_data()[i] = q.quantity.nominal;
  }
  d["keys"] = keys;
  d["nominal"] = nominal;
  d["tolerance"] = tol;
  d["pitch_sensitivity"] = sens;
  d["contribution"] = contrib;
  d["share"] = share;
  d["required"] = req;
  std::vector<std::string> ranking;
  for (int i : r.ranking) ranking.push_back(r.quantities[std::size_t(i)].quantity.key);
  d["ranking"] = ranking;
  Array S_({npt, nq});
  std::copy(r.sensitivity.begin(), r.sensitivity.end(), S_.mutable_data());
  d["sensitivity"] = S_;
  Array SS({ncm, py::ssize_t(ns), nq});
  std::copy(r.servo_sensitivity.begin(), r.servo_sensitivity.end(), SS.mutable_data());
  d["servo_sensitivity"] = SS;
  Array cmds({ncm, py::ssize_t(3)}), phis({ncm, py::ssize_t(ns)});
  for (std::size_t c = 0; c < nc; ++c) {
    const PitchCommand<double>& k = r.commands[c].command;
    cmds.mutable_data()[c * 3] = k.collective, cmds.mutable_data()[c * 3 + 1] = k.az0,
    cmds.mutable_data()[c * 3 + 2] = k.az90;
    for (int j = 0; j < ns; ++j) phis.mutable_data()[c * std::size_t(ns) + std::size_t(j)] = r.commands[c].phi[j];
  }
  d["commands"] = cmds;
  d["phi"] = phis;
  Array pc(npt), tt(npt), rss(npt), wc(npt), mc(npt);
  for (std::size_t k = 0; k < np; ++k) {
    pc.mutable_data()[k] = r.points[k].command;
    tt.mutable_data()[k] = r.points[k].theta_t;
    rss.mutable_data()[k] = r.points[k].rss;
    wc.mutable_data()[k] = r.points[k].worst_case;
    mc.mutable_data()[k] = r.points[k].mc_sigma;
  }
  d["point_command"] = pc;
  d["theta_t"] = tt;
  d["rss"] = rss;
  d["worst_case"] = wc;
  d["mc_sigma"] = mc;
  d["worst_case_max"] = r.worst_case;
  d["rss_max"] = r.rss;
  d["mc_sigma_max"] = r.mc_sigma;
  d["mc_max"] = r.mc_max;
  d["samples"] = r.samples;
  d["failed"] = r.failed;
  d["servo_rss"] = r.servo_rss;
  d["dominant"] = r.dominant;
  d["to_improve"] = r.to_improve;
  return d;
}

// calibrate()'s readings: phi (readings, servos), pitch (readings,), and the
// optional blade (1-based) and theta_t arrays; InputError for a wrong shape, a
// blade outside the rotor or a non-finite number.
std::vector<PitchReading> readings_of(const Params& p, const py::object& phi, const py::object& pitch,
                                      const py::object& blade, const py::object& theta_t) {
  const int ns = p.servo_count;
  const Array ph = Array::ensure(phi), pt = Array::ensure(pitch);
  if (!ph || ph.ndim() != 2 || ph.shape(1) != ns)
    raise_input("phi must be an array (readings, " + std::to_string(ns) + ") of servo angles (rad)");
  const py::ssize_t nr = ph.shape(0);
  if (!pt || pt.ndim() != 1 || pt.shape(0) != nr) raise_input("pitch must be an array (readings,) (rad)");
  std::vector<PitchReading> readings(static_cast<std::size_t>(nr));
  Array bl, th;
  const bool has_blade = !blade.is_none(), has_tt = !theta_t.is_none();
  if (has_blade) {
    bl = Array::ensure(blade);
    if (!bl || bl.ndim() != 1 || bl.shape(0) != nr) raise_input("blade must be an array (readings,), 1-based");
  }
  if (has_tt) {
    th = Array::ensure(theta_t);
    if (!th || th.ndim() != 1 || th.shape(0) != nr) raise_input("theta_t must be an array (readings,) (rad)");
  }
  for (py::ssize_t j = 0; j < nr; ++j) {
    PitchReading& r = readings[std::size_t(j)];
    for (int i = 0; i < ns; ++i) r.phi[i] = ph.data()[j * ns + i];
    r.pitch = pt.data()[j];
    if (has_blade) {
      const double b = bl.data()[j];
      if (b != std::floor(b) || b < 1 || b > p.rotor.blades)
        raise_input("blade " + num(b) + " of a " + std::to_string(p.rotor.blades) + "-blade rotor (1-based)");
      r.blade = int(b) - 1;
    }
    if (has_tt) r.theta_t = th.data()[j];
    bool finite = std::isfinite(r.pitch) && std::isfinite(r.theta_t);
    for (int i = 0; i < ns; ++i) finite = finite && std::isfinite(r.phi[i]);
    if (!finite) raise_input("reading " + std::to_string(j + 1) + " is not finite");
  }
  return readings;
}

// calibrate()'s result.
py::dict calibration_dict(const CalibrationResult& c, py::ssize_t nr, int ns) {
  py::dict d;
  const std::size_t n = c.estimates.size();
  std::vector<std::string> keys;
  const py::ssize_t nq = py::ssize_t(n);
  Array est(nq), sd(nq), prior(nq), nominal(nq);
  for (std::size_t k = 0; k < n; ++k) {
    keys.push_back(c.estimates[k].quantity.key);
    est.mutable_data()[k] = c.estimates[k].delta;
    sd.mutable_data()[k] = c.estimates[k].sd;
    prior.mutable_data()[k] = c.estimates[k].prior_sd;
    nominal.mutable_data()[k] = c.estimates[k].quantity.nominal;
  }
  d["keys"] = keys;
  d["nominal"] = nominal;
  d["delta"] = est;
  d["sd"] = sd;
  d["prior_sd"] = prior;
  Array corr({nq, nq});
  std::copy(c.correlation.begin(), c.correlation.end(), corr.mutable_data());
  d["correlation"] = corr;
  d["gauge_offset"] = c.gauge_offset;
  d["gauge_sd"] = c.gauge_sd;
  Array res(nr), z(nr), pred(nr);
  py::array_t<bool> outl(nr);
  for (py::ssize_t j = 0; j < nr; ++j) {
    res.mutable_data()[j] = c.readings[std::size_t(j)].residual;
    z.mutable_data()[j] = c.readings[std::size_t(j)].z;
    pred.mutable_data()[j] = c.readings[std::size_t(j)].predicted;
    outl.mutable_data()[j] = c.readings[std::size_t(j)].outlier;
  }
  d["residual"] = res;
  d["z"] = z;
  d["predicted"] = pred;
  d["outlier"] = outl;
  d["rms"] = c.rms;
  d["rank"] = c.rank;
  d["unknowns"] = c.unknowns;
  d["condition"] = c.condition;
  py::list groups;
  for (const std::vector<int>& g : c.indistinguishable) {
    std::vector<std::string> gk;
    for (int i : g) gk.push_back(std::size_t(i) < keys.size() ? keys[std::size_t(i)] : "gauge_offset");
    groups.append(gk);
  }
  d["indistinguishable"] = groups;
  std::vector<std::string> und;
  for (int i : c.undetermined) und.push_back(keys[std::size_t(i)]);
  d["undetermined"] = und;
  d["envelope_before"] = c.envelope_prior;
  d["envelope_after"] = c.envelope_posterior;
  d["suggestions"] = suggestions_list(c.suggestions, ns);
  d["calibrated"] = c.calibrated;
  return d;
}

// stack_uncertainty()'s grid= and calibration= dicts (StackGrid; one
// ServoCalibration for every servo), unknown keys an InputError.
StackGrid grid_of(const py::dict& g) {
  StackGrid v;
  for (auto item : g) {
    const std::string k = py::str(item.first);
    if (k == "collective_max") v.collective_max = item.second.cast<double>();
    else if (k == "collective_steps") v.collective_steps = item.second.cast<int>();
    else if (k == "cyclic_max") v.cyclic_max = item.second.cast<double>();
    else if (k == "cyclic_steps") v.cyclic_steps = item.second.cast<int>();
    else if (k == "directions") v.directions = item.second.cast<int>();
    else raise_input("grid: unknown key '" + k + "'");
  }
  return v;
}

stacks::Calibrations calibration_of(const py::dict& c) {
  stacks::ServoCalibration v;
  for (auto item : c) {
    const std::string k = py::str(item.first);
    if (k == "us_per_rad") v.us_per_rad = item.second.cast<double>();
    else if (k == "center_us") v.centre_us = item.second.cast<double>();
    else raise_input("calibration: unknown key '" + k + "'");
  }
  if (!std::isfinite(v.us_per_rad) || v.us_per_rad <= 0 || !std::isfinite(v.centre_us))
    raise_input("calibration: us_per_rad must be finite and > 0, center_us finite");
  stacks::Calibrations cal;
  cal.fill(v);
  return cal;
}

// One setting's uncertainty (the members swash stack-fit's JSON "uncertainty"
// has, by the same names), with the per-point and per-quantity arrays.
py::dict stack_report_dict(const ToleranceReport& r, double error_max) {
  py::dict d;
  d["points"] = r.points.size();
  d["unreachable"] = r.unreachable;
  d["worst_case"] = r.worst_case;
  d["rss_2sigma"] = 2 * r.rss;
  d["samples"] = r.samples;
  d["failed"] = r.failed;
  d["mc_2sigma"] = 2 * r.mc_sigma;
  d["error_max"] = error_max;
  d["bound"] = error_max + 2 * std::max(r.rss, r.mc_sigma);
  std::vector<double> servo;
  for (double v : r.servo_rss) servo.push_back(2 * v);
  d["exact_mixer_servo_2sigma"] = servo;
  std::vector<std::string> dominant, keys;
  for (std::size_t k = 0; k < r.ranking.size() && k < 3; ++k)
    dominant.push_back(r.quantities[std::size_t(r.ranking[k])].quantity.key);
  d["dominant"] = dominant;
  const py::ssize_t nq = py::ssize_t(r.quantities.size()), np = py::ssize_t(r.points.size());
  Array tol(nq), contrib(nq), S({np, nq}), rss(np), mc(np), tt(np);
  for (py::ssize_t i = 0; i < nq; ++i) {
    keys.push_back(r.quantities[std::size_t(i)].quantity.key);
    tol.mutable_data()[i] = r.quantities[std::size_t(i)].tolerance;
    contrib.mutable_data()[i] = r.quantities[std::size_t(i)].contribution;
  }
  std::copy(r.sensitivity.begin(), r.sensitivity.end(), S.mutable_data());
  for (py::ssize_t k = 0; k < np; ++k) {
    rss.mutable_data()[k] = r.points[std::size_t(k)].rss;
    mc.mutable_data()[k] = r.points[std::size_t(k)].mc_sigma;
    tt.mutable_data()[k] = r.points[std::size_t(k)].theta_t;
  }
  d["keys"] = keys;
  d["tolerance"] = tol;
  d["contribution"] = contrib;
  d["sensitivity"] = S;
  d["rss"] = rss;
  d["mc_sigma"] = mc;
  d["theta_t"] = tt;
  return d;
}

// ---------------------------------------------------------------- the functions

void def_measured_quantities(py::module_& m) {
  using py::arg;
  m.def(
      "measured_quantities",
      [](const ModelLike& model) {
        const Call call(model);
        py::list l;
        for (const MeasuredQuantity& q : measured_quantities(call.model_arg().params())) {
          py::dict d;
          d["key"] = q.key;
          d["kind"] = to_string(q.kind);
          d["unit"] = q.unit;
          d["nominal"] = q.nominal;
          l.append(d);
        }
        return l;
      },
      py::kw_only(), arg("model") = py::none(),
      "The measured quantities of a description (analysis/tolerance.hpp): a list of dicts\n"
      "'key', 'kind' (length, angle, neutral), 'unit', 'nominal' (SI).");
}

void def_tolerance(py::module_& m) {
  using py::arg;
  m.def(
      "tolerance",
      [](const TolerancesOrNone& tolerances, double target, int samples, unsigned long long seed, int spline_teeth,
         const py::dict& envelope, const ModelLike& model) {
        const Call call(model);
        const Params& p = call.model_arg().params();
        ToleranceOptions o;
        o.defaults.spline_teeth = spline_teeth;
        if (spline_teeth < 4) raise_input("spline_teeth must be at least 4");
        o.overrides = overrides_of(p, tolerances, o.defaults);
        o.target = target;
        o.samples = samples;
        o.seed = seed;
        o.envelope = envelope_of(envelope);
        ToleranceReport r;
        call.once([&] { return analyse_tolerances(p, o, r); });
        return tolerance_dict(r, p.servo_count);
      },
      arg("tolerances") = py::none(), py::kw_only(), arg("target") = 0.1 * kDeg, arg("samples") = 1000,
      arg("seed") = 1, arg("spline_teeth") = 25, arg("envelope") = py::dict(), arg("model") = py::none(),
      "The blade-pitch uncertainty of the exact mixer from the tolerances of the measured\n"
      "description (analysis/tolerance.hpp, docs/calibration.md). tolerances: {key: half-width}\n"
      "(SI, or '0.05 mm', '1 deg', '0.5 tooth'; keys, key names or kinds as swash tolerance\n"
      "--tol). envelope: {collective_max, collective_steps, cyclic_max, cyclic_steps,\n"
      "directions, azimuths}. Returns per quantity ('keys' order) 'tolerance',\n"
      "'pitch_sensitivity' (at its worst point), 'contribution' (2 sigma), 'share', 'required';\n"
      "'sensitivity' (points, quantities), 'servo_sensitivity' (commands, servos, quantities),\n"
      "per point 'rss', 'worst_case', 'mc_sigma', and their maxima.");
}

void def_calibrate(py::module_& m) {
  using py::arg;
  m.def(
      "calibrate",
      [](const ArrayLike& phi, const ArrayLike& pitch, const ArrayLikeOrNone& blade, const ArrayLikeOrNone& theta_t,
         const TolerancesOrNone& tolerances, const std::vector<std::string>& fit, double noise, double servo_noise,
         bool gauge_offset, double outlier_sigma, int suggestions, int spline_teeth, const ModelLike& model) {
        const Call call(model);
        const Params& p = call.model_arg().params();
        const std::vector<PitchReading> readings = readings_of(p, phi, pitch, blade, theta_t);
        CalibrationOptions o;
        o.defaults.spline_teeth = spline_teeth;
        if (spline_teeth < 4) raise_input("spline_teeth must be at least 4");
        o.overrides = overrides_of(p, tolerances, o.defaults);
        o.fit = fit;
        o.noise = noise;
        o.servo_noise = servo_noise;
        o.gauge_offset = gauge_offset;
        o.outlier_sigma = outlier_sigma;
        o.suggestions = suggestions;
        CalibrationResult c;
        call.once([&] { return calibrate(p, readings, o, c); });
        return calibration_dict(c, py::ssize_t(readings.size()), p.servo_count);
      },
      arg("phi"), arg("pitch"), py::kw_only(), arg("blade") = py::none(), arg("theta_t") = py::none(),
      arg("tolerances") = py::none(), arg("fit") = std::vector<std::string>{}, arg("noise") = 0.1 * kDeg,
      arg("servo_noise") = 0.0, arg("gauge_offset") = true, arg("outlier_sigma") = 5.0, arg("suggestions") = 3,
      arg("spline_teeth") = 25, arg("model") = py::none(),
      "Estimate the measured quantities (and the gauge's zero) from a batch of pitch-gauge\n"
      "readings (analysis/calibration.hpp): phi (readings, servos) rad, pitch (readings,) rad,\n"
      "blade (1-based) and theta_t (rad) optional arrays. Returns per fitted quantity\n"
      "('keys') 'delta' (estimate - nominal), 'sd', 'prior_sd', the 'correlation' matrix,\n"
      "'gauge_offset', 'gauge_sd', per reading 'residual', 'z', 'outlier', the identifiability\n"
      "('rank', 'condition', 'indistinguishable', 'undetermined'), the envelope's 2-sigma\n"
      "'envelope_before'/'envelope_after', 'suggestions' and 'calibrated' (a Params).");
}

void def_stack_uncertainty(py::module_& m) {
  using py::arg;
  m.def(
      "stack_uncertainty",
      [](const std::string& stack, const TolerancesOrNone& tolerances, int samples, unsigned long long seed,
         int spline_teeth, const py::dict& grid, const py::dict& calibration, int max_iterations, bool linear_only,
         const ModelLike& model) {
        const Call call(model);
        const Params& p = call.model_arg().params();
        FlightStack s;
        if (!parse_flight_stack(stack, s))
          raise_input("stack must be " + stacks::stack_names() + ", got '" + stack + "'");
        if (max_iterations < 0) raise_input("max_iterations must be at least 0");
        StackFitOptions fo;
        fo.grid = grid_of(grid);
        fo.calibration = calibration_of(calibration);
        fo.max_iterations = max_iterations;
        fo.linear_only = linear_only;
        std::string why;
        if (!stack_supports(s, call.model(), &why)) raise_input(why);
        StackFit f;
        run_outcome([&] { return fit_stack(call.model(), s, fo, f); });  // an Outcome: its reason as the message
        ToleranceOptions o;
        o.defaults.spline_teeth = spline_teeth;
        if (spline_teeth < 4) raise_input("spline_teeth must be at least 4");
        o.overrides = overrides_of(p, tolerances, o.defaults);
        o.samples = samples;
        o.seed = seed;
        ToleranceReport best, defaults;
        call.once([&] { return stack_uncertainty(p, f.best, f.commands, o, best); });
        call.once([&] { return stack_uncertainty(p, f.defaults, f.commands, o, defaults); });
        py::dict d;
        d["stack"] = std::string(to_string(s));
        d["variant"] = f.variant;
        Array cmds({py::ssize_t(f.commands.size()), py::ssize_t(3)});
        for (std::size_t k = 0; k < f.commands.size(); ++k) {
          cmds.mutable_data()[3 * k] = f.commands[k].collective;
          cmds.mutable_data()[3 * k + 1] = f.commands[k].az0;
          cmds.mutable_data()[3 * k + 2] = f.commands[k].az90;
        }
        d["commands"] = cmds;
        d["best"] = stack_report_dict(best, f.at_best.error_max);
        d["defaults"] = stack_report_dict(defaults, f.at_defaults.error_max);
        return d;
      },
      arg("stack"), py::kw_only(), arg("tolerances") = py::none(), arg("samples") = 200, arg("seed") = 1,
      arg("spline_teeth") = 25, arg("grid") = py::dict(), arg("calibration") = py::dict(),
      arg("max_iterations") = 60, arg("linear_only") = false, arg("model") = py::none(),
      "The blade-pitch uncertainty a flight stack delivers on this helicopter, as swash\n"
      "stack-fit --uncertainty reports it: the stack fitted (analysis/stack_fit.hpp; grid:\n"
      "{collective_max, collective_steps, cyclic_max, cyclic_steps, directions}, calibration:\n"
      "{us_per_rad, center_us}), then its best and its default settings each held fixed and\n"
      "the tolerances' effect on the pitch at their servo angles over every grid row at 12\n"
      "rotor azimuths (analysis/tolerance.hpp, stack_uncertainty). tolerances as tolerance().\n"
      "Returns 'stack', 'variant', 'commands' (rows, 3) and per setting ('best', 'defaults'):\n"
      "'rss_2sigma', 'mc_2sigma', 'worst_case', 'error_max' (its fitted worst error), 'bound'\n"
      "(error_max + the larger 2 sigma), 'exact_mixer_servo_2sigma', 'dominant', and per\n"
      "point 'rss', 'mc_sigma', 'theta_t', 'sensitivity' (points, quantities; 'keys' order).");
}

}  // namespace

void bind_tolerance(py::module_& m) {
  def_measured_quantities(m);
  def_tolerance(m);
  def_calibrate(m);
  def_stack_uncertainty(m);
}

}  // namespace swashplate::python
