// Tolerances and calibration (docs/calibration.md): tolerance() over the
// measured quantities of a description (analysis/tolerance.hpp) and
// calibrate() from a batch of pitch-gauge readings (analysis/calibration.hpp).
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

// The library call without the GIL; its std::invalid_argument raised as
// InputError once the GIL is held again (a Python exception needs it).
template <class F>
S library(F&& f) {
  std::string error;
  S s;
  {
    py::gil_scoped_release release;
    try {
      s = f();
    } catch (const std::invalid_argument& e) {
      error = e.what();
    }
  }
  if (!error.empty()) raise_input(error);
  return s;
}

void check(const S& s) {
  if (!s.ok()) raise_status(s, {});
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

}  // namespace

void bind_tolerance(py::module_& m) {
  using py::arg;
  m.def(
      "measured_quantities",
      [](const ModelLike& model) {
        const ModelArg a(model);
        py::list l;
        for (const MeasuredQuantity& q : measured_quantities(a.params())) {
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

  m.def(
      "tolerance",
      [](const TolerancesOrNone& tolerances, double target, int samples, unsigned long long seed, int spline_teeth,
         const py::dict& envelope, const ModelLike& model) {
        const ModelArg a(model);
        ToleranceOptions o;
        o.defaults.spline_teeth = spline_teeth;
        if (spline_teeth < 4) raise_input("spline_teeth must be at least 4");
        o.overrides = overrides_of(a.params(), tolerances, o.defaults);
        o.target = target;
        o.samples = samples;
        o.seed = seed;
        o.envelope = envelope_of(envelope);
        ToleranceReport r;
        check(library([&] { return analyse_tolerances(a.params(), o, r); }));
        const std::size_t n = r.quantities.size(), np = r.points.size(), nc = r.commands.size();
        const int ns = a.params().servo_count;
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

  m.def(
      "calibrate",
      [](const ArrayLike& phi, const ArrayLike& pitch, const ArrayLikeOrNone& blade, const ArrayLikeOrNone& theta_t,
         const TolerancesOrNone& tolerances, const std::vector<std::string>& fit, double noise, double servo_noise,
         bool gauge_offset, double outlier_sigma, int suggestions, int spline_teeth, const ModelLike& model) {
        const ModelArg a(model);
        const Params& p = a.params();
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
        check(library([&] { return calibrate(p, readings, o, c); }));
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

}  // namespace swashplate::python
