// Dynamics subcommands: id (inverse dynamics of one state, split by body) and
// simulate (a scenario sample by sample, as CSV).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "atomic_file.hpp"
#include "commands.hpp"
#include "json.hpp"
#include "swashplate/io/describe.hpp"
#include "swashplate/core/dynamics.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/analysis/simulation.hpp"

namespace swash {

namespace sw = swashplate;

namespace {

json::Array vec3(const sw::Vec3<double>& v) { return {v[0], v[1], v[2]}; }

// ------------------------------------------------------------------- id
struct IdOptions {
  std::string q, qd, qdd, moments = "0,0", model;
};

void add_id(CLI::App& root, Registry& registry) {
  auto o = std::make_shared<IdOptions>();
  CLI::App* sub = root.add_subcommand(
      "id", "Inverse dynamics of one state: servo and shaft torques, split by body (virtual work)");
  sub->add_option("--q", o->q, "phi1,phi2,phi3,theta_t (rad)")->required()->type_name("P1,P2,P3,TT");
  sub->add_option("--qd", o->qd, "their rates (rad/s)")->required()->type_name("D1,D2,D3,DT");
  sub->add_option("--qdd", o->qdd, "their accelerations (rad/s^2)")->required()->type_name("A1,A2,A3,AT");
  sub->add_option("--moments", o->moments, "blade pitching moments M_b1,M_b2 about +theta_b (N m)")
      ->type_name("M1,M2")
      ->capture_default_str();
  add_model_option(*sub, o->model);
  registry.push_back({sub, [o] {
    sw::MechanismState<double> s;
    const auto q = parse_array<4>("--q", o->q), qd = parse_array<4>("--qd", o->qd),
               qdd = parse_array<4>("--qdd", o->qdd);
    const auto mb = parse_array<2>("--moments", o->moments);
    for (int k = 0; k < 4; ++k) s.q[k] = q[k], s.qd[k] = qd[k], s.qdd[k] = qdd[k];
    const sw::Variant v = parse_model(o->model);

    // The working assembly mode, then the dynamics tracked from it.
    sw::ServoAngles<double> phi;
    phi.phi = s.q.head<3>();
    sw::PlatePose<double> seed;
    check(sw::direct_kinematics(model(), phi, seed));
    sw::InverseDynamics<double> r;
    check(sw::inverse_dynamics(model(), s, sw::BladeMoments<double>{mb[0], mb[1]}, v, r, seed));

    // "rods" joins the lower and upper rods (the CLI contract); parts sum to tau.
    json::Object parts, parts_t;
    for (int p = 0; p < sw::kPartCount; ++p) {
      const sw::Part part = sw::Part(p);
      if (part == sw::Part::upper_rods) continue;
      sw::Torques<double> t = r.part(part);
      const char* name = sw::to_string(part);
      if (part == sw::Part::lower_rods) {
        t += r.part(sw::Part::upper_rods);
        name = "rods";
      }
      parts.add(name, vec3(t.tau));
      parts_t.add(name, t.tau_t);
    }
    const sw::DependentMotion<double>& dm = r.motion;
    return json::Object()
        .add("model", model_name(v))
        .add("tau", vec3(r.total.tau))
        .add("tau_t", r.total.tau_t)
        .add("parts", parts)
        .add("parts_tau_t", parts_t)
        .add("simplified", vec3(r.simplified().tau))
        .add("pose", json::Array{dm.pose.h, dm.pose.alpha, dm.pose.beta})
        .add("pose_rates", vec3(dm.x_dot))
        .add("pose_accelerations", vec3(dm.x_ddot))
        .add("theta_b", json::Array{dm.pitch.b1, dm.pitch.b2})
        .add("theta_b_rates", json::Array{dm.pitch_dot[0], dm.pitch_dot[1]})
        .add("theta_b_accelerations", json::Array{dm.pitch_ddot[0], dm.pitch_ddot[1]})
        .str();
  }});
}

// ------------------------------------------------------------- simulate
constexpr long kMaxStdoutSamples = 1000000;

struct SimOptions {
  std::string scenario = "paper", t_begin, t_end, dt, am, nu, rotor_speed, rotor_phase, model, out;
  std::vector<std::string> terms[3];
  std::string offset[3];
  bool progress = false, quiet = false;
};

// "A,W1,W2[,P1,P2]": one term A sin(W1 t + P1) cos(W2 t + P2).
sw::WaveTerm parse_term(const std::string& what, const std::string& token) {
  std::vector<double> v;
  const std::size_t commas = std::size_t(std::count(token.begin(), token.end(), ','));
  if (commas == 2) v = parse_list(what, token, 3);
  else if (commas == 4) v = parse_list(what, token, 5);
  else
    usage_error(what + ": expected 3 or 5 comma-separated numbers A,W1,W2[,P1,P2], got " + std::to_string(commas + 1) +
                " items in '" + printable(token) + "'");
  sw::WaveTerm w;
  w.amplitude = v[0], w.w1 = v[1], w.w2 = v[2];
  if (v.size() == 5) w.p1 = v[3], w.p2 = v[4];
  return w;
}

std::string csv_header() {
  std::string h = "t,phi1,phi2,phi3,h,alpha,beta,theta_b1,theta_b2,tau1,tau2,tau3,tau_t";
  h += ",theta_t,M_b1,M_b2,simplified_tau1,simplified_tau2,simplified_tau3,no_load_tau1,no_load_tau2,no_load_tau3";
  for (int p = 0; p < sw::kPartCount; ++p) {
    const std::string n = sw::to_string(sw::Part(p));
    h += "," + n + "_tau1," + n + "_tau2," + n + "_tau3," + n + "_tau_t";
  }
  return h + "\n";
}

void csv_row(std::string& line, const sw::SampleResult<double>& r) {
  char buf[32];
  auto put = [&](double v) {
    std::snprintf(buf, sizeof buf, "%.17g", v + 0.0);  // + 0.0: print -0 as 0
    if (!line.empty()) line += ',';
    line += buf;
  };
  line.clear();
  const sw::DependentMotion<double>& m = r.dynamics.motion;
  put(r.t);
  for (int i = 0; i < 3; ++i) put(r.state.q[i]);
  put(m.pose.h), put(m.pose.alpha), put(m.pose.beta), put(m.pitch.b1), put(m.pitch.b2);
  for (int i = 0; i < 3; ++i) put(r.dynamics.total.tau[i]);
  put(r.dynamics.total.tau_t);
  put(r.state.q[3]), put(r.loads.b1), put(r.loads.b2);
  const sw::Torques<double> simp = r.dynamics.simplified(), nl = r.dynamics.without_loads();
  for (int i = 0; i < 3; ++i) put(simp.tau[i]);
  for (int i = 0; i < 3; ++i) put(nl.tau[i]);
  for (int p = 0; p < sw::kPartCount; ++p) {
    const sw::Torques<double> t = r.dynamics.part(sw::Part(p));
    for (int i = 0; i < 3; ++i) put(t.tau[i]);
    put(t.tau_t);
  }
  line += '\n';
}

void add_simulate(CLI::App& root, Registry& registry) {
  auto o = std::make_shared<SimOptions>();
  CLI::App* sub = root.add_subcommand(
      "simulate", "Run a scenario (default: the paper's example) and write its time series as CSV");
  sub->add_option("--scenario", o->scenario, "built-in scenario to start from: paper")->capture_default_str();
  sub->add_option("--t-begin", o->t_begin, "start time (s; default 0)")->type_name("S");
  sub->add_option("--t-end", o->t_end, "end time, included (s; default 2)")->type_name("S");
  sub->add_option("--dt", o->dt, "time step (s; default 0.001)")->type_name("S");
  sub->add_option("--am", o->am, "blade-moment amplitude A_m (N m; default 0.6)")->type_name("NM");
  sub->add_option("--moment-frequency", o->nu, "nu in M_b1 = A_m sin(nu t) cos(nu t) (rad/s; default pi)")
      ->type_name("RAD/S");
  sub->add_option("--rotor-speed", o->rotor_speed, "theta_t rate (rad/s; default 5 pi = 150 rpm)")
      ->type_name("RAD/S");
  sub->add_option("--rotor-phase", o->rotor_phase, "theta_t at t = 0 (rad; default 0)")->type_name("RAD");
  for (int i = 0; i < 3; ++i) {
    const std::string n = std::to_string(i + 1);
    sub->add_option("--phi" + n, o->terms[i],
                    "replace servo " + n + "'s trajectory by terms A sin(W1 t + P1) cos(W2 t + P2) (repeatable)")
        ->type_name("A,W1,W2[,P1,P2]");
    sub->add_option("--phi" + n + "-offset", o->offset[i], "constant added to servo " + n + " (rad)")
        ->type_name("RAD");
  }
  add_model_option(*sub, o->model);
  sub->add_option("--out", o->out, "write the CSV to FILE (atomically) and a JSON summary to stdout")
      ->type_name("FILE");
  sub->add_flag("--progress", o->progress, "report progress on stderr (default: runs over 20000 samples)");
  sub->add_flag("--quiet", o->quiet, "no progress report");
  registry.push_back({sub, [o, sub] {
    if (sub->get_option("--out")->count() > 0 && o->out.empty()) usage_error("--out: empty file name");
    if (o->scenario != "paper") usage_error("--scenario: unknown scenario '" + printable(o->scenario) + "' (expected: paper)");
    sw::Scenario sc = sw::Scenario::paper();
    if (!o->t_begin.empty()) sc.t_begin = parse_number("--t-begin", o->t_begin);
    if (!o->t_end.empty()) sc.t_end = parse_number("--t-end", o->t_end);
    if (!o->dt.empty()) sc.dt = parse_number("--dt", o->dt);
    if (!o->am.empty()) sc.moment_amplitude = parse_number("--am", o->am);
    if (!o->nu.empty()) sc.moment_frequency = parse_number("--moment-frequency", o->nu);
    if (!o->rotor_speed.empty()) sc.rotor_speed = parse_number("--rotor-speed", o->rotor_speed);
    if (!o->rotor_phase.empty()) sc.rotor_phase = parse_number("--rotor-phase", o->rotor_phase);
    for (int i = 0; i < 3; ++i) {
      const std::string n = "--phi" + std::to_string(i + 1);
      if (!o->terms[i].empty()) {
        if (o->terms[i].size() > std::size_t(sw::ServoTrajectory::kMaxTerms))
          usage_error(n + ": at most " + std::to_string(sw::ServoTrajectory::kMaxTerms) + " terms");
        sc.servo[i] = sw::ServoTrajectory{};
        for (const std::string& t : o->terms[i]) sc.servo[i].term[sc.servo[i].count++] = parse_term(n, t);
      }
      if (!o->offset[i].empty()) sc.servo[i].offset = parse_number(n + "-offset", o->offset[i]);
    }
    if (const char* why = sc.check(); why[0] != '\0') usage_error(std::string("scenario: ") + why);
    const sw::Variant v = parse_model(o->model);

    const long n = sc.samples();
    // Without --out the whole CSV is held in memory until it is complete (a
    // failed run must print nothing): about 1 kB a row.
    if (o->out.empty() && n > kMaxStdoutSamples)
      usage_error("scenario: " + std::to_string(n) + " samples, more than " + std::to_string(kMaxStdoutSamples) +
                  " on stdout: use --out FILE");
    const bool progress = !o->quiet && (o->progress || n > 20000);
    std::unique_ptr<AtomicFile> file;
    if (!o->out.empty()) file = std::make_unique<AtomicFile>(o->out);  // throws Failure on error
    std::string csv = csv_header(), line;
    if (file) file->write(csv), csv.clear();

    double max_tau[3] = {0, 0, 0}, max_tau_t = 0;
    long failed = -1, done = 0, next_report = n / 10;
    const sw::Status<double> st = sw::run_scenario(
        model(), sc, v,
        [&](const sw::SampleResult<double>& r) {
          csv_row(line, r);
          if (file) file->write(line);
          else csv += line;
          for (int i = 0; i < 3; ++i) max_tau[i] = std::max(max_tau[i], std::abs(r.dynamics.total.tau[i]));
          max_tau_t = std::max(max_tau_t, std::abs(r.dynamics.total.tau_t));
          ++done;
          if (progress && done >= next_report) {
            std::fprintf(stderr, "swash simulate: %ld of %ld samples (%.0f%%)\n", done, n, 100.0 * done / n);
            next_report += n / 10;
          }
          return true;
        },
        &failed);
    if (!st) {
      char where[64];
      std::snprintf(where, sizeof where, "at t = %.9g s (sample %ld): ", sc.time(failed), failed);
      throw Failure(exit_code(st.error), where + swashplate::describe(st));
    }
    if (!file) {
      csv.pop_back();  // main() adds the final newline
      return csv;
    }
    file->commit();  // rename over the target only now: an interrupted run leaves it intact
    return json::Object()
        .add("out", o->out)
        .add("model", model_name(v))
        .add("samples", double(n))
        .add("max_abs_tau", json::Array{max_tau[0], max_tau[1], max_tau[2]})
        .add("max_abs_tau_t", max_tau_t)
        .str();
  }});
}

}  // namespace

void register_dynamics(CLI::App& root, Registry& registry) {
  add_id(root, registry);
  add_simulate(root, registry);
}

}  // namespace swash
