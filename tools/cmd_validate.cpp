// validate: our model against the independent Simbody reference along a
// scenario, as the paper's Figures 7-9 do against RecurDyn:
//  (7) the servo angles our inverse kinematics recovers from the reference's
//      plate pose, against the prescribed ones;
//  (8) blade pitches, ours (--model) against the reference;
//  (9) servo torques, our complete and simplified models against the reference.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "atomic_file.hpp"
#include "commands.hpp"
#include "json.hpp"
#include "swashplate/core/constants.hpp"
#include "swashplate/core/plate_kinematics.hpp"
#include "swashplate/analysis/simulation.hpp"

#ifdef SWASH_HAVE_REFERENCE
#include "swashplate/reference/simbody_model.hpp"
#endif

namespace swash {

namespace sw = swashplate;

namespace {

// Worst absolute difference of one quantity and the peak of the reference,
// so the relative error is worst / peak (pointwise relative errors blow up
// where a curve crosses zero).
struct Worst {
  double abs = 0, peak = 0, at = 0;
  void add(double ours, double ref, double t) {
    const double d = std::abs(ours - ref);
    if (d > abs) abs = d, at = t;
    peak = std::max(peak, std::abs(ref));
  }
  double rel() const { return peak > 0 ? abs / peak : 0.0; }
};

struct ValidateOptions {
  std::string scenario = "paper", t_end, dt, am, model, out;
  bool table = false;
};

constexpr long kMaxValidateSamples = 1000000;

// The request, checked the same way whether or not the reference is built.
sw::Scenario parse_scenario(const ValidateOptions& o) {
  if (o.scenario != "paper") usage_error("--scenario: unknown scenario '" + printable(o.scenario) + "' (expected: paper)");
  sw::Scenario sc = sw::Scenario::paper();
  if (!o.t_end.empty()) sc.t_end = parse_number("--t-end", o.t_end);
  if (!o.dt.empty()) sc.dt = parse_number("--dt", o.dt);
  if (!o.am.empty()) sc.moment_amplitude = parse_number("--am", o.am);
  if (const char* why = sc.check(); why[0] != '\0') usage_error(std::string("scenario: ") + why);
  // The reference costs a Simbody realization per sample: refuse runs that
  // would take hours rather than start them.
  if (const long n = sc.samples(); n > kMaxValidateSamples)
    usage_error("scenario: " + std::to_string(n) + " samples, more than " + std::to_string(kMaxValidateSamples) +
                " (the reference is slow)");
  return sc;
}

#ifdef SWASH_HAVE_REFERENCE
struct Table {
  Worst phi[3], pose[3], pitch[2], tau[3], tau_t, simplified[3];
};

std::string render_table(const Table& w, sw::Variant v, long n) {
  // For people: degrees and N mm, labelled.
  std::string s;
  char buf[256];
  const double deg = 1 / swashplate::kDeg;
  std::snprintf(buf, sizeof buf, "Model '%s' vs Simbody reference, %ld samples: worst |ours - reference|\n",
                model_name(v), n);
  s += buf;
  s += "quantity                          worst abs          peak |ref|       worst/peak\n";
  auto row = [&](const std::string& name, const Worst& x, double k, const char* unit) {
    std::snprintf(buf, sizeof buf, "%-28s %12.4g %-5s %12.4g %-5s %12.3g\n", name.c_str(), x.abs * k, unit,
                  x.peak * k, unit, x.rel());
    s += buf;
  };
  for (int i = 0; i < 3; ++i) row("servo " + std::to_string(i + 1) + " angle (IK of ref pose)", w.phi[i], deg, "deg");
  row("plate h", w.pose[0], 1e3, "mm");
  row("plate alpha", w.pose[1], deg, "deg");
  row("plate beta", w.pose[2], deg, "deg");
  for (int i = 0; i < 2; ++i) row("blade " + std::to_string(i + 1) + " pitch", w.pitch[i], deg, "deg");
  for (int i = 0; i < 3; ++i) row("servo " + std::to_string(i + 1) + " torque, complete", w.tau[i], 1e3, "N mm");
  row("shaft torque", w.tau_t, 1e3, "N mm");
  for (int i = 0; i < 3; ++i)
    row("servo " + std::to_string(i + 1) + " torque, simplified", w.simplified[i], 1e3, "N mm");
  return s;
}

json::Object worst_json(const Worst& w) {
  return json::Object().add("abs", w.abs).add("rel", w.rel()).add("peak", w.peak).add("t", w.at);
}

std::string run_validate(const ValidateOptions& o, const sw::Scenario& sc, sw::Variant v, AtomicFile* file) {
  if (file) {
    file->write(
        "t,phi1,phi2,phi3,phi1_ik,phi2_ik,phi3_ik,h_ref,alpha_ref,beta_ref,h,alpha,beta,"
        "theta_b1_ref,theta_b2_ref,theta_b1,theta_b2,tau1_ref,tau2_ref,tau3_ref,tau_t_ref,"
        "tau1,tau2,tau3,tau_t,simplified_tau1,simplified_tau2,simplified_tau3\n");
  }
  sw::reference::SimbodyMechanism ref(params());
  Table w;
  std::string line, err;
  char buf[32];
  auto put = [&](double x) {
    std::snprintf(buf, sizeof buf, "%.17g", x + 0.0);
    if (!line.empty()) line += ',';
    line += buf;
  };
  long count = 0;
  const sw::Status<double> st = sw::run_scenario(model(), sc, v, [&](const sw::SampleResult<double>& r) {
    sw::reference::State rs;
    for (int k = 0; k < 4; ++k) rs.q[k] = r.state.q[k], rs.qd[k] = r.state.qd[k], rs.qdd[k] = r.state.qdd[k];
    rs.Mb1 = r.loads.b1;
    rs.Mb2 = r.loads.b2;
    sw::reference::Result rr;
    if (!ref.evaluate(rs, rr, &err))
      throw Failure(exit_unreachable, "the reference failed at t = " + json::number(r.t) + " s: " + err);
    // Figure 7: our IK from the reference's pose.
    sw::ServoAngles<double> ik;
    check(sw::servo_angles(model(), sw::PlatePose<double>{rr.h, rr.alpha, rr.beta}, ik));
    const sw::DependentMotion<double>& m = r.dynamics.motion;
    const sw::Torques<double> simp = r.dynamics.simplified();
    for (int i = 0; i < 3; ++i) {
      w.phi[i].add(ik[i], r.state.q[i], r.t);
      w.tau[i].add(r.dynamics.total.tau[i], rr.tau[i], r.t);
      w.simplified[i].add(simp.tau[i], rr.tau[i], r.t);
    }
    w.pose[0].add(m.pose.h, rr.h, r.t);
    w.pose[1].add(m.pose.alpha, rr.alpha, r.t);
    w.pose[2].add(m.pose.beta, rr.beta, r.t);
    w.pitch[0].add(m.pitch.b1, rr.theta_b1, r.t);
    w.pitch[1].add(m.pitch.b2, rr.theta_b2, r.t);
    w.tau_t.add(r.dynamics.total.tau_t, rr.tau_t, r.t);
    if (file) {
      line.clear();
      put(r.t);
      for (int i = 0; i < 3; ++i) put(r.state.q[i]);
      for (int i = 0; i < 3; ++i) put(ik[i]);
      put(rr.h), put(rr.alpha), put(rr.beta), put(m.pose.h), put(m.pose.alpha), put(m.pose.beta);
      put(rr.theta_b1), put(rr.theta_b2), put(m.pitch.b1), put(m.pitch.b2);
      for (int i = 0; i < 3; ++i) put(rr.tau[i]);
      put(rr.tau_t);
      for (int i = 0; i < 3; ++i) put(r.dynamics.total.tau[i]);
      put(r.dynamics.total.tau_t);
      for (int i = 0; i < 3; ++i) put(simp.tau[i]);
      line += '\n';
      file->write(line);
    }
    ++count;
    return true;
  });
  check(st);
  if (file) file->commit();
  if (o.table) {
    std::string t = render_table(w, v, count);
    t.pop_back();
    return t;
  }
  auto arr = [&](const Worst* x, int n) {
    std::string s = "[";
    for (int i = 0; i < n; ++i) s += (i ? "," : "") + worst_json(x[i]).str();
    return s + "]";
  };
  return json::Object()
      .add("model", model_name(v))
      .add("samples", double(count))
      .add_raw("phi_from_ik", arr(w.phi, 3))
      .add_raw("pose", arr(w.pose, 3))
      .add_raw("theta_b", arr(w.pitch, 2))
      .add_raw("tau", arr(w.tau, 3))
      .add("tau_t", worst_json(w.tau_t))
      .add_raw("tau_simplified", arr(w.simplified, 3))
      .str();
}
#endif

}  // namespace

void register_validate(CLI::App& root, Registry& registry) {
  auto o = std::make_shared<ValidateOptions>();
  CLI::App* sub = root.add_subcommand(
      "validate", "Compare our model with the independent Simbody reference along a scenario (paper Figs. 7-9)");
  sub->add_option("--scenario", o->scenario, "built-in scenario: paper")->capture_default_str();
  sub->add_option("--t-end", o->t_end, "end time, included (s; default 2)")->type_name("S");
  sub->add_option("--dt", o->dt, "time step (s; default 0.001)")->type_name("S");
  sub->add_option("--am", o->am, "blade-moment amplitude A_m (N m; default 0.6)")->type_name("NM");
  add_model_option(*sub, o->model);
  sub->add_option("--out", o->out, "write the time series as CSV to FILE (atomically)")->type_name("FILE");
  sub->add_flag("--table", o->table, "print a table for people (degrees, N mm) instead of JSON");
  registry.push_back({sub, [o, sub] {
    if (sub->get_option("--out")->count() > 0 && o->out.empty()) usage_error("--out: empty file name");
    const sw::Scenario sc = parse_scenario(*o);
    const sw::Variant v = parse_model(o->model);
    std::unique_ptr<AtomicFile> file;  // an unwritable --out is refused before any work
    if (!o->out.empty()) file = std::make_unique<AtomicFile>(o->out);
#ifdef SWASH_HAVE_REFERENCE
    return run_validate(*o, sc, v, file.get());
#else
    (void)sc, (void)v;
    usage_error("this swash was built without the Simbody reference (install libsimbody-dev and rebuild)");
    return std::string();
#endif
  }});
}

}  // namespace swash
