// validate: our model against the independent Simbody reference along a
// scenario, as the paper's Figures 7-9 do against RecurDyn:
//  (7) the servo angles our inverse kinematics recovers from the reference's
//      plate pose, against the prescribed ones;
//  (8) blade pitches, ours (--closure) against the reference;
//  (9) servo torques, our complete and simplified models against the reference
//      (with 4 servos: the force they apply to the plate, J^T tau).
// Any mechanism the reference can model (every valid description).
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
#include "swashplate/io/describe.hpp"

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
  std::string commands_file;
  sw::Closure closure = sw::Closure::exact;
  OutOption out;
  bool table = false, progress = false;
  Options options;
};

constexpr long kMaxValidateSamples = 1000000;

#ifdef SWASH_HAVE_REFERENCE
// With 3 servos the torques are unique and compared one by one. With 4 the
// actuation is redundant (ours: the least-norm torques, the reference's:
// servo 4 torque-free), so what is compared is the generalised force the
// servos apply to the pose, J^T tau, which every distribution shares.
struct Table {
  int servos = 3, blades = 2;
  Worst phi[sw::kMaxServos], pose[3], pitch[sw::kMaxBlades], tau[sw::kMaxServos], pose_force[3], tau_t,
      simplified[sw::kMaxServos];
};

std::string render_table(const Table& w, sw::Closure c, long n) {
  // For people: degrees and N mm, labelled.
  std::string s;
  char buf[256];
  const double deg = 1 / swashplate::kDeg;
  std::snprintf(buf, sizeof buf, "Closure '%s' on %s vs Simbody reference, %ld samples: worst |ours - reference|\n",
                sw::to_string(c), mechanism_label().c_str(), n);
  s += buf;
  std::snprintf(buf, sizeof buf, "%-30s %12s %-5s %12s %-5s %12s\n", "quantity", "worst abs", "", "peak |ref|", "",
                "worst/peak");
  s += buf;
  auto row = [&](const std::string& name, const Worst& x, double k, const char* unit) {
    std::snprintf(buf, sizeof buf, "%-30s %12.4g %-5s %12.4g %-5s %12.3g\n", name.c_str(), x.abs * k, unit,
                  x.peak * k, unit, x.rel());
    s += buf;
  };
  for (int i = 0; i < w.servos; ++i)
    row("servo " + std::to_string(i + 1) + " angle (IK of ref pose)", w.phi[i], deg, "deg");
  row("plate h", w.pose[0], 1e3, "mm");
  row("plate alpha", w.pose[1], deg, "deg");
  row("plate beta", w.pose[2], deg, "deg");
  for (int k = 0; k < w.blades; ++k) row("blade " + std::to_string(k + 1) + " pitch", w.pitch[k], deg, "deg");
  if (w.servos == 3) {
    for (int i = 0; i < 3; ++i) row("servo " + std::to_string(i + 1) + " torque, complete", w.tau[i], 1e3, "N mm");
  } else {
    row("J^T tau on h", w.pose_force[0], 1e3, "mN");
    row("J^T tau on alpha", w.pose_force[1], 1e3, "N mm");
    row("J^T tau on beta", w.pose_force[2], 1e3, "N mm");
  }
  row("shaft torque", w.tau_t, 1e3, "N mm");
  if (w.servos == 3) {
    for (int i = 0; i < 3; ++i)
      row("servo " + std::to_string(i + 1) + " torque, simplified", w.simplified[i], 1e3, "N mm");
    // Not like with like: the reference has no simplified model.
    s += "(the simplified rows compare our simplified model, the blade loads alone, with the reference's complete\n"
         " torque: how far the simplification is from the whole mechanism, not an error of either)\n";
  }
  return s;
}

void worst_json(Json& w, const Worst& x) {
  w.object([&] { w.field("abs", x.abs).field("rel", x.rel()).field("peak", x.peak).field("t", x.at); });
}

void worst_json(Json& w, std::string_view key, const Worst* x, int n) {
  w.array(key, [&] {
    for (int i = 0; i < n; ++i) worst_json(w, x[i]);
  });
}

std::string csv_header(int n, int nb) {
  auto cols = [](const std::string& name, int count, const std::string& suffix = "") {
    return count > 0 ? "," + numbered(name, count, suffix) : std::string();
  };
  std::string h = "t" + cols("phi", n) + cols("phi", n, "_ik") + ",h_ref,alpha_ref,beta_ref,h,alpha,beta" +
                  cols("theta_b", nb, "_ref") + cols("theta_b", nb) + cols("tau", n, "_ref") + ",tau_t_ref" +
                  cols("tau", n) + ",tau_t" + cols("simplified_tau", n);
  if (n == 4) h += ",pose_force_h_ref,pose_force_alpha_ref,pose_force_beta_ref,pose_force_h,pose_force_alpha,"
                   "pose_force_beta";
  return h;
}

std::string run_validate(const Validate& c, const sw::CommandHistory* history, DataOut& data) {
  const sw::Scenario& sc = c.scenario;
  const sw::Model<double>& m = model();
  const int n = m.servo_count, nb = m.rotor.blades;
  Csv csv(csv_header(n, nb));
  std::unique_ptr<sw::reference::SimbodyMechanism> ref;
  try {
    ref = std::make_unique<sw::reference::SimbodyMechanism>(params());
  } catch (const std::exception& e) {
    throw Failure(exit_unreachable, std::string("the reference cannot model this mechanism: ") + e.what());
  }
  ref->set_pose_force(n == 4);
  Table w;
  w.servos = n, w.blades = nb;
  std::string err;
  const long total = history ? long(history->t.size()) : sc.samples();
  Progress progress(c.progress, "validate", total, "samples");
  long count = 0, failed = -1;
  auto on_sample = [&](const sw::SampleResult<double>& r) {
    sw::reference::State rs;
    for (int i = 0; i < n; ++i)
      rs.phi[i] = r.state.phi[i], rs.phi_dot[i] = r.state.phi_dot[i], rs.phi_ddot[i] = r.state.phi_ddot[i];
    rs.azimuth = r.state.azimuth, rs.azimuth_rate = r.state.azimuth_rate, rs.azimuth_accel = r.state.azimuth_accel;
    for (int k = 0; k < nb; ++k) rs.blade_moment[k] = r.loads[k];
    sw::reference::Result rr;
    if (!ref->evaluate(rs, rr, &err))
      throw Failure(exit_unreachable, "the reference failed at t = " + format_number(r.t) + " s: " + err);
    // Figure 7: our IK from the reference's pose.
    sw::ServoAngles<double> ik;
    check(sw::servo_angles(m, sw::PlatePose<double>{rr.h, rr.alpha, rr.beta}, ik));
    const sw::DependentMotion<double>& dm = r.dynamics.motion;
    const sw::Torques<double> simp = r.dynamics.simplified();
    // The core's pose_force is Q_x, the generalised force of the bodies and
    // loads on the pose; the servos balance it: J^T tau = -Q_x.
    const sw::Vec3<double> jt_tau = -r.dynamics.total.pose_force;
    for (int i = 0; i < n; ++i) {
      w.phi[i].add(ik[i], r.state.phi[i], r.t);
      w.tau[i].add(r.dynamics.total.tau[i], rr.tau[i], r.t);
      w.simplified[i].add(simp.tau[i], rr.tau[i], r.t);
    }
    w.pose[0].add(dm.pose.h, rr.h, r.t);
    w.pose[1].add(dm.pose.alpha, rr.alpha, r.t);
    w.pose[2].add(dm.pose.beta, rr.beta, r.t);
    if (n == 4)
      for (int j = 0; j < 3; ++j) w.pose_force[j].add(jt_tau[j], rr.pose_force[j], r.t);
    for (int k = 0; k < nb; ++k) w.pitch[k].add(dm.pitch[k], rr.pitch[k], r.t);
    w.tau_t.add(r.dynamics.total.tau_t, rr.tau_t, r.t);
    csv.num(r.t).nums(r.state.phi.head(n)).nums(ik.phi.head(n));
    csv.num(rr.h).num(rr.alpha).num(rr.beta).nums(dm.pose.vec());
    for (int k = 0; k < nb; ++k) csv.num(rr.pitch[k]);
    csv.nums(dm.pitch.theta.head(nb));
    for (int i = 0; i < n; ++i) csv.num(rr.tau[i]);
    csv.num(rr.tau_t).nums(r.dynamics.total.tau.head(n)).num(r.dynamics.total.tau_t).nums(simp.tau.head(n));
    if (n == 4) csv.num(rr.pose_force[0]).num(rr.pose_force[1]).num(rr.pose_force[2]).nums(jt_tau);
    csv.end();
    const std::string row = csv.take();
    if (c.out.given()) data.write(row);
    ++count;
    progress.step();
    return true;
  };
  const sw::Status<double> st = history ? sw::run_commands(m, *history, c.closure, on_sample, &failed)
                                        : sw::run_scenario(m, sc, c.closure, on_sample, &failed);
  if (!st) throw Failure(exit_code(st.error), failed_sample(sc, history, c.commands_file, failed) + sw::describe(st));
  if (c.out.given() && c.out.to_stdout()) return data.finish();  // --out -: the CSV is the output
  data.finish();
  if (c.table) {
    std::string t = render_table(w, c.closure, count);
    t.pop_back();
    return t;
  }
  Json j;
  j.object([&] {
    j.field("closure", sw::to_string(c.closure)).field("mechanism", mechanism_label()).field("samples", count);
    worst_json(j, "phi_from_ik", w.phi, n);
    worst_json(j, "pose", w.pose, 3);
    worst_json(j, "theta_b", w.pitch, nb);
    if (n == 3) worst_json(j, "tau", w.tau, n);
    else worst_json(j, "pose_force", w.pose_force, 3);
    j.key("tau_t");
    worst_json(j, w.tau_t);
    if (n == 3) worst_json(j, "tau_simplified", w.simplified, n);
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
  c->options.closure("--closure", c->closure, "closure of the rotating side");
  CLI::Option* commands =
      sub->add_option("--commands", c->commands_file,
                      "a command history instead of the scenario (the CSV of `swash simulate --commands`)")
          ->type_name("FILE");
  for (const char* o : {"--t-end", "--dt", "--scenario"})
    for (CLI::Option* x : sub->get_options([o](const CLI::Option* opt) { return opt->check_lname(o + 2); }))
      commands->excludes(x);
  add_out_option(*sub, c->out, "also write the time series as CSV to FILE (atomically)");
  CLI::Option* table = sub->add_flag("--table", c->table, "print a table for people (degrees, N mm) instead of JSON");
  add_progress_options(*sub, c->progress);
  registry.push_back({sub, [c, table, commands]() -> std::string {
    c->options.parse();
    check_closure(c->closure);
    require_mass_data();
    if (c->out.given() && c->out.path == "-" && table->count() > 0)
      usage_error("--table and --out -: the table and the CSV would both go to stdout");
    // The request is checked the same way whether or not the reference is built.
    if (const char* why = c->scenario.check(); why[0] != '\0') usage_error(std::string("scenario: ") + why);
    // The reference costs a Simbody realization per sample: refuse runs that
    // would take hours rather than start them.
    sw::CommandHistory history;
    const bool has_history = commands->count() > 0;
    if (has_history) history = read_commands(c->commands_file, c->scenario);
    if (const long n = has_history ? long(history.t.size()) : c->scenario.samples(); n > kMaxValidateSamples)
      usage_error("scenario: " + std::to_string(n) + " samples, more than " + std::to_string(kMaxValidateSamples) +
                  " (the reference is slow)");
    DataOut data(c->out);  // an unwritable --out is refused before any work
#ifdef SWASH_HAVE_REFERENCE
    return run_validate(*c, has_history ? &history : nullptr, data);
#else
    (void)data;
    usage_error("this swash was built without the Simbody reference (install libsimbody-dev and rebuild)");
#endif
  }});
}

}  // namespace swash
