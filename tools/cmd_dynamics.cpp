// Dynamics subcommands: id (inverse dynamics of one state, split by body) and
// simulate (a scenario sample by sample, as CSV).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "options.hpp"
#include "output.hpp"
#include "swashplate/analysis/simulation.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/dynamics.hpp"
#include "swashplate/io/describe.hpp"

namespace swash {

namespace sw = swashplate;

namespace {

// "name1,name2,...,nameN".
std::string numbered(const std::string& name, int n) {
  std::string s;
  for (int i = 1; i <= n; ++i) s += (i > 1 ? "," : "") + name + std::to_string(i);
  return s;
}

// ------------------------------------------------------------------- id
struct Id {
  explicit Id(CLI::App& app) : options(app) {}
  std::vector<double> q = std::vector<double>(4), qd = std::vector<double>(4), qdd = std::vector<double>(4);
  std::vector<double> moments{sw::BladeMoments<double>{}.b1, sw::BladeMoments<double>{}.b2};
  sw::Variant variant = sw::Variant::exact;
  Options options;
};

// q = (phi_1 .. phi_n, theta_t): servo angles, then the rotor azimuth.
Angle q_kind(std::size_t item, std::size_t count) { return item + 1 < count ? Angle::servo : Angle::azimuth; }

void add_id(CLI::App& root, Registry& registry) {
  CLI::App* sub = root.add_subcommand(
      "id", "Inverse dynamics of one state: servo and shaft torques, split by body (virtual work)");
  auto c = std::make_shared<Id>(*sub);
  c->options.angles("q", c->q, "servo angles and rotor azimuth phi1,phi2,phi3,theta_t", q_kind, true)
      .list("--qd", c->qd, "their rates", "rad/s", true)
      .list("--qdd", c->qdd, "their accelerations", "rad/s^2", true)
      .list("--moments", c->moments, "blade pitching moments M_b1,M_b2 about +theta_b", "N m")
      .variant("--model", c->variant, "rotating-submodule closure");
  registry.push_back({sub, [c] {
    c->options.parse();
    sw::MechanismState<double> s;
    for (int k = 0; k < 4; ++k) s.q[k] = c->q[k], s.qd[k] = c->qd[k], s.qdd[k] = c->qdd[k];
    // The working assembly mode, then the dynamics tracked from it.
    sw::ServoAngles<double> phi;
    phi.phi = s.q.head<3>();
    sw::PlatePose<double> seed;
    check(sw::direct_kinematics(model(), phi, seed));
    sw::InverseDynamics<double> r;
    check(sw::inverse_dynamics(model(), s, sw::BladeMoments<double>{c->moments[0], c->moments[1]}, c->variant, r,
                               seed));
    const sw::DependentMotion<double>& dm = r.motion;
    Json w;
    w.object([&] {
      w.field("model", model_name(c->variant)).numbers("tau", r.total.tau).field("tau_t", r.total.tau_t);
      // The parts, by the library's names (the CSV of simulate uses the same); they sum to tau.
      w.object("parts", [&] {
        for (int p = 0; p < sw::kPartCount; ++p) w.numbers(sw::to_string(sw::Part(p)), r.part(sw::Part(p)).tau);
      });
      w.object("parts_tau_t", [&] {
        for (int p = 0; p < sw::kPartCount; ++p) w.field(sw::to_string(sw::Part(p)), r.part(sw::Part(p)).tau_t);
      });
      w.numbers("simplified", r.simplified().tau).numbers("pose", dm.pose.vec());
      w.numbers("pose_rates", dm.x_dot).numbers("pose_accelerations", dm.x_ddot);
      w.array("theta_b", [&] { w.value(dm.pitch.b1).value(dm.pitch.b2); });
      w.numbers("theta_b_rates", dm.pitch_dot).numbers("theta_b_accelerations", dm.pitch_ddot);
    });
    return w.take();
  }});
}

// ------------------------------------------------------------- simulate
constexpr long kMaxStdoutSamples = 1000000;

struct Simulate {
  explicit Simulate(CLI::App& app) : options(app) {}
  sw::Scenario scenario = sw::Scenario::paper();
  std::string scenario_name = "paper";
  std::vector<std::string> terms[3];
  sw::Variant variant = sw::Variant::exact;
  OutOption out;
  bool progress = false;
  Options options;
};

// "A,W1,W2[,P1,P2]": one term A sin(W1 t + P1) cos(W2 t + P2).
sw::WaveTerm parse_term(const std::string& what, const std::string& token) {
  const std::size_t commas = std::size_t(std::count(token.begin(), token.end(), ','));
  if (commas != 2 && commas != 4)
    usage_error(what + ": expected 3 or 5 comma-separated numbers A,W1,W2[,P1,P2], got " + std::to_string(commas + 1) +
                " items in '" + printable(token) + "'");
  const std::vector<double> v = parse_list(what, token, commas + 1);
  sw::WaveTerm w;
  w.amplitude = v[0], w.w1 = v[1], w.w2 = v[2];
  if (v.size() == 5) w.p1 = v[3], w.p2 = v[4];
  return w;
}

std::string csv_header() {
  std::string h = "t," + numbered("phi", 3) + ",h,alpha,beta," + numbered("theta_b", 2) + "," + numbered("tau", 3) +
                  ",tau_t,theta_t,M_b1,M_b2," + numbered("simplified_tau", 3) + "," + numbered("no_load_tau", 3);
  for (int p = 0; p < sw::kPartCount; ++p) {
    const std::string n = sw::to_string(sw::Part(p));
    h += "," + numbered(n + "_tau", 3) + "," + n + "_tau_t";
  }
  return h;
}

void csv_row(Csv& csv, const sw::SampleResult<double>& r) {
  const sw::DependentMotion<double>& m = r.dynamics.motion;
  csv.num(r.t).nums(r.state.q.head<3>()).nums(m.pose.vec()).num(m.pitch.b1).num(m.pitch.b2);
  csv.nums(r.dynamics.total.tau).num(r.dynamics.total.tau_t);
  csv.num(r.state.q[3]).num(r.loads.b1).num(r.loads.b2);
  csv.nums(r.dynamics.simplified().tau).nums(r.dynamics.without_loads().tau);
  for (int p = 0; p < sw::kPartCount; ++p) {
    const sw::Torques<double> t = r.dynamics.part(sw::Part(p));
    csv.nums(t.tau).num(t.tau_t);
  }
  csv.end();
}

void add_simulate(CLI::App& root, Registry& registry) {
  CLI::App* sub = root.add_subcommand(
      "simulate", "Run a scenario (default: the paper's example) and write its time series as CSV");
  auto c = std::make_shared<Simulate>(*sub);
  sw::Scenario& sc = c->scenario;
  add_scenario_options(c->options, sc, c->scenario_name);
  c->options.number("--t-begin", sc.t_begin, "start time", "s")
      .number("--moment-frequency", sc.moment_frequency, "nu in M_b1 = A_m sin(nu t) cos(nu t)", "rad/s")
      .number("--rotor-speed", sc.rotor_speed, "theta_t rate", "rad/s")
      .angle("rotor-phase", sc.rotor_phase, "theta_t at t = 0", Angle::azimuth);
  for (int i = 0; i < 3; ++i) {
    const std::string n = std::to_string(i + 1);
    sub->add_option("--phi" + n, c->terms[i],
                    "replace servo " + n + "'s trajectory by terms A sin(W1 t + P1) cos(W2 t + P2), rad and rad/s "
                    "(repeatable, at most " + std::to_string(sw::ServoTrajectory::kMaxTerms) + ")")
        ->type_name("A,W1,W2[,P1,P2]");
    c->options.angle("phi" + n + "-offset", sc.servo[i].offset, "constant added to servo " + n, Angle::servo);
  }
  c->options.variant("--model", c->variant, "rotating-submodule closure");
  add_out_option(*sub, c->out, "write the CSV to FILE (atomically) and a JSON summary to stdout");
  add_progress_options(*sub, c->progress);
  registry.push_back({sub, [c] {
    c->options.parse();
    sw::Scenario& sc = c->scenario;
    for (int i = 0; i < 3; ++i) {
      if (c->terms[i].empty()) continue;
      const std::string n = "--phi" + std::to_string(i + 1);
      if (c->terms[i].size() > std::size_t(sw::ServoTrajectory::kMaxTerms))
        usage_error(n + ": at most " + std::to_string(sw::ServoTrajectory::kMaxTerms) + " terms");
      sw::ServoTrajectory& s = sc.servo[i];
      s.count = 0;  // the offset stays
      for (const std::string& t : c->terms[i]) s.term[s.count++] = parse_term(n, t);
    }
    if (const char* why = sc.check(); why[0] != '\0') usage_error(std::string("scenario: ") + why);
    const long n = sc.samples();
    // On stdout the whole CSV is held in memory until it is complete (a
    // failed run must print nothing): about 1 kB a row.
    if (c->out.to_stdout() && n > kMaxStdoutSamples)
      usage_error("scenario: " + std::to_string(n) + " samples, more than " + std::to_string(kMaxStdoutSamples) +
                  " on stdout: use --out FILE");
    DataOut data(c->out);  // an unwritable --out is refused before any work
    Csv csv(csv_header());
    Progress progress(c->progress, "simulate", n, "samples");
    sw::Vec3<double> max_tau = sw::Vec3<double>::Zero();
    double max_tau_t = 0;
    long failed = -1;
    const sw::Status<double> st = sw::run_scenario(
        model(), sc, c->variant,
        [&](const sw::SampleResult<double>& r) {
          csv_row(csv, r);
          data.write(csv.take());
          max_tau = max_tau.cwiseMax(r.dynamics.total.tau.cwiseAbs());
          max_tau_t = std::max(max_tau_t, std::abs(r.dynamics.total.tau_t));
          progress.step();
          return true;
        },
        &failed);
    if (!st) {
      char where[64];
      std::snprintf(where, sizeof where, "at t = %.9g s (sample %ld): ", sc.time(failed), failed);
      throw Failure(exit_code(st.error), where + swashplate::describe(st));
    }
    if (!data.to_file()) return data.finish();
    data.finish();  // rename over the target only now: an interrupted run leaves it intact
    Json w;
    w.object([&] {
      w.field("out", c->out.path).field("model", model_name(c->variant)).field("samples", n);
      w.numbers("max_abs_tau", max_tau).field("max_abs_tau_t", max_tau_t);
    });
    return w.take();
  }});
}

}  // namespace

void add_scenario_options(Options& options, sw::Scenario& sc, std::string& name) {
  options.choice("--scenario", name, {"paper"}, "built-in scenario to start from")
      .number("--t-end", sc.t_end, "end time, included", "s")
      .number("--dt", sc.dt, "time step", "s")
      .number("--am", sc.moment_amplitude, "blade-moment amplitude A_m", "N m");
}

void register_dynamics(CLI::App& root, Registry& registry) {
  add_id(root, registry);
  add_simulate(root, registry);
}

}  // namespace swash
