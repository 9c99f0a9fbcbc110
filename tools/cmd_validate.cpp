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

#include "commands.hpp"
#include "options.hpp"
#include "output.hpp"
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

struct Validate {
  explicit Validate(CLI::App& app) : options(app) {}
  sw::Scenario scenario = sw::Scenario::paper();
  std::string scenario_name = "paper";
  sw::Variant variant = sw::Variant::exact;
  OutOption out;
  bool table = false, progress = false;
  Options options;
};

constexpr long kMaxValidateSamples = 1000000;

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

void worst_json(Json& w, const Worst& x) {
  w.object([&] { w.field("abs", x.abs).field("rel", x.rel()).field("peak", x.peak).field("t", x.at); });
}

template <std::size_t N>
void worst_json(Json& w, std::string_view key, const Worst (&x)[N]) {
  w.array(key, [&] {
    for (const Worst& e : x) worst_json(w, e);
  });
}

std::string run_validate(const Validate& c, DataOut& data) {
  const sw::Scenario& sc = c.scenario;
  Csv csv(
      "t,phi1,phi2,phi3,phi1_ik,phi2_ik,phi3_ik,h_ref,alpha_ref,beta_ref,h,alpha,beta,"
      "theta_b1_ref,theta_b2_ref,theta_b1,theta_b2,tau1_ref,tau2_ref,tau3_ref,tau_t_ref,"
      "tau1,tau2,tau3,tau_t,simplified_tau1,simplified_tau2,simplified_tau3");
  sw::reference::SimbodyMechanism ref(params());
  Table w;
  std::string err;
  Progress progress(c.progress, "validate", sc.samples(), "samples");
  long count = 0;
  const sw::Status<double> st = sw::run_scenario(model(), sc, c.variant, [&](const sw::SampleResult<double>& r) {
    sw::reference::State rs;
    for (int k = 0; k < 4; ++k) rs.q[k] = r.state.q[k], rs.qd[k] = r.state.qd[k], rs.qdd[k] = r.state.qdd[k];
    rs.Mb1 = r.loads.b1;
    rs.Mb2 = r.loads.b2;
    sw::reference::Result rr;
    if (!ref.evaluate(rs, rr, &err))
      throw Failure(exit_unreachable, "the reference failed at t = " + format_number(r.t) + " s: " + err);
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
    csv.num(r.t).nums(r.state.q.head<3>()).nums(ik.phi);
    csv.num(rr.h).num(rr.alpha).num(rr.beta).nums(m.pose.vec());
    csv.num(rr.theta_b1).num(rr.theta_b2).num(m.pitch.b1).num(m.pitch.b2);
    csv.nums(rr.tau).num(rr.tau_t).nums(r.dynamics.total.tau).num(r.dynamics.total.tau_t).nums(simp.tau);
    csv.end();
    const std::string row = csv.take();
    if (c.out.given()) data.write(row);
    ++count;
    progress.step();
    return true;
  });
  check(st);
  if (c.out.given() && c.out.to_stdout()) return data.finish();  // --out -: the CSV is the output
  data.finish();
  if (c.table) {
    std::string t = render_table(w, c.variant, count);
    t.pop_back();
    return t;
  }
  Json j;
  j.object([&] {
    j.field("model", model_name(c.variant)).field("samples", count);
    worst_json(j, "phi_from_ik", w.phi);
    worst_json(j, "pose", w.pose);
    worst_json(j, "theta_b", w.pitch);
    worst_json(j, "tau", w.tau);
    j.key("tau_t");
    worst_json(j, w.tau_t);
    worst_json(j, "tau_simplified", w.simplified);
  });
  return j.take();
}
#endif

}  // namespace

void register_validate(CLI::App& root, Registry& registry) {
  CLI::App* sub = root.add_subcommand(
      "validate", "Compare our model with the independent Simbody reference along a scenario (paper Figs. 7-9)");
  auto c = std::make_shared<Validate>(*sub);
  sw::Scenario& sc = c->scenario;
  add_scenario_options(c->options, sc, c->scenario_name);
  c->options.variant("--model", c->variant, "rotating-submodule closure");
  add_out_option(*sub, c->out, "also write the time series as CSV to FILE (atomically)");
  CLI::Option* table = sub->add_flag("--table", c->table, "print a table for people (degrees, N mm) instead of JSON");
  add_progress_options(*sub, c->progress);
  registry.push_back({sub, [c, table] {
    c->options.parse();
    if (c->out.given() && c->out.path == "-" && table->count() > 0)
      usage_error("--table and --out -: the table and the CSV would both go to stdout");
    // The request is checked the same way whether or not the reference is built.
    if (const char* why = c->scenario.check(); why[0] != '\0') usage_error(std::string("scenario: ") + why);
    // The reference costs a Simbody realization per sample: refuse runs that
    // would take hours rather than start them.
    if (const long n = c->scenario.samples(); n > kMaxValidateSamples)
      usage_error("scenario: " + std::to_string(n) + " samples, more than " + std::to_string(kMaxValidateSamples) +
                  " (the reference is slow)");
    DataOut data(c->out);  // an unwritable --out is refused before any work
#ifdef SWASH_HAVE_REFERENCE
    return run_validate(*c, data);
#else
    usage_error("this swash was built without the Simbody reference (install libsimbody-dev and rebuild)");
#endif
  }});
}

}  // namespace swash
