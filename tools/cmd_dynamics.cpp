// Dynamics subcommands: id (inverse dynamics of one state, split by body) and
// simulate (a scenario sample by sample, as CSV).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "options.hpp"
#include "output.hpp"
#include "swashplate/analysis/simulation.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/dynamics.hpp"
#include "swashplate/analysis/commanded_motion.hpp"
#include "swashplate/io/commands_file.hpp"
#include "swashplate/io/describe.hpp"
#include "swashplate/io/numbers.hpp"
#include "swashplate/io/ranges.hpp"
#include "swashplate/io/read_file.hpp"

namespace swash {

namespace sw = swashplate;

namespace {

// ------------------------------------------------------------------- id
struct Id {
  explicit Id(CLI::App& app) : options(app) {}
  // Sized at parse time: n servos + the rotor azimuth, n_b blade moments.
  std::vector<double> q, qd, qdd, moments;
  sw::Closure closure = sw::Closure::exact;
  bool table = false;
  Options options;
};

// q = (phi_1 .. phi_n, theta_t): servo angles, then the rotor azimuth.
Angle q_kind(std::size_t item, std::size_t count) { return item + 1 < count ? Angle::servo : Angle::azimuth; }
// qd = (phi_dot_1 .. phi_dot_n, theta_t_dot): servo rates (no range in the
// table), then the rotor speed (Quantity::rotor_speed).
std::optional<Angle> qd_kind(std::size_t item, std::size_t count) {
  return item + 1 < count ? std::nullopt : std::optional<Angle>(Angle::rotor_speed);
}

void add_id(CLI::App& root, Registry& registry) {
  CLI::App* sub = root.add_subcommand(
      "id", "Inverse dynamics of one state: servo and shaft torques, split by body (virtual work)");
  auto c = std::make_shared<Id>(*sub);
  c->options.angles("q", c->q, "servo angles and rotor azimuth phi_1,...,phi_n,theta_t (n servos + 1)", q_kind, true)
      .list("--qd", c->qd, "their rates (n servos + 1; the last, the rotor speed, within its range)", "rad/s", true,
            qd_kind)
      .list("--qdd", c->qdd, "their accelerations (n servos + 1)", "rad/s^2", true)
      .list("--moments", c->moments, "blade pitching moments M_b1,...,M_bn about +theta_b (one per blade; default 0)",
            "N m")
      .closure("--closure", c->closure, "closure of the rotating side");
  sub->add_flag("--table", c->table, "print a table for people (N mm, mm, degrees) instead of JSON");
  registry.push_back({sub, [c] {
    const sw::Model<double>& m = model();
    const int n = m.servo_count, nb = m.rotor.blades;
    c->q.assign(std::size_t(n + 1), 0.0);
    c->qd.assign(std::size_t(n + 1), 0.0);
    c->qdd.assign(std::size_t(n + 1), 0.0);
    c->moments.assign(std::size_t(nb), 0.0);
    c->options.parse();
    check_closure(c->closure);
    require_mass_data();
    sw::MechanismState<double> s;
    for (int i = 0; i < n; ++i) s.phi[i] = c->q[i], s.phi_dot[i] = c->qd[i], s.phi_ddot[i] = c->qdd[i];
    s.azimuth = c->q[n], s.azimuth_rate = c->qd[n], s.azimuth_accel = c->qdd[n];
    sw::BladeMoments<double> loads;
    for (int k = 0; k < nb; ++k) loads[k] = c->moments[k];
    // The working assembly mode by continuation from the design pose.
    sw::InverseDynamics<double> r;
    check(sw::inverse_dynamics(m, s, loads, c->closure, r));
    const sw::DependentMotion<double>& dm = r.motion;
    if (c->table) {
      // For people: torques in N mm (by body), the pose in mm and degrees, pitches in degrees.
      std::string t = "Inverse dynamics on " + mechanism_label() + ", closure " + sw::to_string(c->closure) +
                      (n == 4 ? " (4 servos: the least-norm torques)" : "") + ":\n";
      char buf[200];
      std::snprintf(buf, sizeof buf, "%-22s", "torque (N mm)");
      t += buf;
      for (int i = 0; i < n; ++i) {
        std::snprintf(buf, sizeof buf, " %11s", ("servo " + std::to_string(i + 1)).c_str());
        t += buf;
      }
      t += "       shaft\n";
      auto row = [&](const std::string& name, const sw::Torques<double>& b) {
        std::snprintf(buf, sizeof buf, "%-22s", name.c_str());
        t += buf;
        for (int i = 0; i < n; ++i) {
          std::snprintf(buf, sizeof buf, " %11.4f", b.tau[i] * 1e3 + 0.0);
          t += buf;
        }
        std::snprintf(buf, sizeof buf, " %11.4f\n", b.tau_t * 1e3 + 0.0);
        t += buf;
      };
      row("total", r.total);
      for (int p = 0; p < sw::kPartCount; ++p) row(std::string("  ") + sw::to_string(sw::Part(p)), r.part(sw::Part(p)));
      row("simplified (loads)", r.simplified());
      const double deg = 1 / sw::kDeg;
      std::snprintf(buf, sizeof buf, "pose: h %.4f mm, alpha %.4f deg, beta %.4f deg\n", dm.pose.h * 1e3 + 0.0,
                    dm.pose.alpha * deg + 0.0, dm.pose.beta * deg + 0.0);
      t += buf;
      t += "blade pitch (deg):";
      for (int k = 0; k < nb; ++k) {
        std::snprintf(buf, sizeof buf, " %.4f", dm.pitch.theta[k] * deg + 0.0);
        t += buf;
      }
      if (n == 4) {
        std::snprintf(buf, sizeof buf, "\nbinding: %.6f mm", dm.binding * 1e3);
        t += buf;
      }
      return t;
    }
    Json w;
    w.object([&] {
      w.field("closure", sw::to_string(c->closure));
      w.numbers("tau", r.total.tau.head(n));
      w.field("tau_t", r.total.tau_t).numbers("pose_force", r.total.pose_force);
      // The parts, by the library's names (the CSV of simulate uses the same); they sum to tau.
      w.object("parts", [&] {
        for (int p = 0; p < sw::kPartCount; ++p) w.numbers(sw::to_string(sw::Part(p)), r.part(sw::Part(p)).tau.head(n));
      });
      w.object("parts_tau_t", [&] {
        for (int p = 0; p < sw::kPartCount; ++p) w.field(sw::to_string(sw::Part(p)), r.part(sw::Part(p)).tau_t);
      });
      w.numbers("simplified", r.simplified().tau.head(n));
      w.numbers("pose", dm.pose.vec()).numbers("pose_rates", dm.x_dot).numbers("pose_accelerations", dm.x_ddot);
      w.numbers("theta_b", dm.pitch.theta.head(nb));
      w.numbers("theta_b_rates", dm.pitch_dot.head(nb));
      w.numbers("theta_b_accelerations", dm.pitch_ddot.head(nb));
      if (n == 4) w.field("binding", dm.binding);
    });
    return w.take();
  }});
}

// ------------------------------------------------------------- simulate
constexpr long kMaxStdoutSamples = 1000000;
// A command history is a flight log of at most this many rows.
constexpr std::size_t kMaxCommandsFileSize = std::size_t(1) << 28;

struct Simulate {
  explicit Simulate(CLI::App& app) : options(app) {}
  sw::Scenario scenario = sw::Scenario::paper();
  std::string scenario_name = "paper";
  std::string commands_file;
  std::vector<std::string> terms[sw::kMaxServos];
  sw::Closure closure = sw::Closure::exact;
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

std::string csv_header(int n, int nb) {
  std::string h = "t," + numbered("phi", n) + ",h,alpha,beta," + numbered("theta_b", nb) + "," + numbered("tau", n) +
                  ",tau_t,theta_t," + numbered("M_b", nb) + "," + numbered("simplified_tau", n) + "," +
                  numbered("no_load_tau", n);
  for (int p = 0; p < sw::kPartCount; ++p) {
    const std::string name = sw::to_string(sw::Part(p));
    h += "," + numbered(name + "_tau", n) + "," + name + "_tau_t";
  }
  if (n == 4) h += ",binding";
  return h;
}

void csv_row(Csv& csv, const sw::SampleResult<double>& r, int n, int nb) {
  const sw::DependentMotion<double>& m = r.dynamics.motion;
  csv.num(r.t).nums(r.state.phi.head(n)).nums(m.pose.vec()).nums(m.pitch.theta.head(nb));
  csv.nums(r.dynamics.total.tau.head(n)).num(r.dynamics.total.tau_t);
  // Every output angle is reduced to (-pi, pi], the rotor azimuth too (the
  // dynamics take it unreduced: only its sine and cosine enter).
  csv.num(std::remainder(r.state.azimuth, 2 * sw::kPi)).nums(r.loads.moment.head(nb));
  csv.nums(r.dynamics.simplified().tau.head(n)).nums(r.dynamics.without_loads().tau.head(n));
  for (int p = 0; p < sw::kPartCount; ++p) {
    const sw::Torques<double> t = r.dynamics.part(sw::Part(p));
    csv.nums(t.tau.head(n)).num(t.tau_t);
  }
  if (n == 4) csv.num(m.binding);
  csv.end();
}

void add_simulate(CLI::App& root, Registry& registry) {
  CLI::App* sub = root.add_subcommand(
      "simulate", "Run a scenario (default: the paper's example) or a command history (--commands) and write its "
                  "time series as CSV");
  auto c = std::make_shared<Simulate>(*sub);
  sw::Scenario& sc = c->scenario;
  add_scenario_options(c->options, sc, c->scenario_name);
  c->options.number("--t-begin", sc.t_begin, "start time", "s")
      .number("--moment-frequency", sc.moment_frequency, "nu in M_bk = A_m sin(nu t - 2 pi (k-1)/n_b) cos(nu t)",
              "rad/s")
      .speed("--rotor-speed", sc.rotor_speed, "theta_t rate", Angle::rotor_speed)
      .angle("rotor-phase", sc.rotor_phase, "theta_t at t = 0 (at the first row of --commands)", Angle::azimuth);
  for (int i = 0; i < sw::kMaxServos; ++i) {
    const std::string n = std::to_string(i + 1);
    // Servo 4 (a 4-servo plate) follows the pose of servos 1-3 unless it is given a trajectory.
    const std::string fourth = i == 3 ? "; 4 servos only: drives servo 4, which otherwise follows the plate" : "";
    sub->add_option("--phi" + n, c->terms[i],
                    "replace servo " + n + "'s trajectory by terms A sin(W1 t + P1) cos(W2 t + P2), rad and rad/s "
                    "(repeatable, at most " + std::to_string(sw::ServoTrajectory::kMaxTerms) + ")" + fourth)
        ->type_name("A,W1,W2[,P1,P2]");
    c->options.angle("phi" + n + "-offset", sc.servo[i].offset, "constant added to servo " + n + fourth,
                     Angle::servo);
  }
  CLI::Option* commands =
      sub->add_option("--commands", c->commands_file,
                      "a command history instead of the scenario: CSV with columns t, collective, az0, az90 (rad; "
                      "or *_deg), optional rotor_speed (rad/s) or rotor_rpm and moment1..momentN (N m); the "
                      "scenario's A_m and nu give the moments when there are no moment columns")
          ->type_name("FILE");
  // What the history replaces: the time grid and the servo trajectories.
  for (const std::string o : {"--t-begin", "--t-end", "--dt", "--scenario"})
    for (CLI::Option* x : sub->get_options([o](const CLI::Option* opt) { return opt->check_lname(o.substr(2)); }))
      commands->excludes(x);
  for (int i = 1; i <= sw::kMaxServos; ++i) {
    const std::string phi = "--phi" + std::to_string(i);
    commands->excludes(sub->get_option(phi));
    for (CLI::Option* x : c->options.cli(phi + "-offset")) commands->excludes(x);
  }
  c->options.closure("--closure", c->closure, "closure of the rotating side");
  add_out_option(*sub, c->out, "write the CSV to FILE (atomically) and a JSON summary to stdout");
  add_progress_options(*sub, c->progress);
  registry.push_back({sub, [c, commands] {
    c->options.parse();
    check_closure(c->closure);
    require_mass_data();
    const sw::Model<double>& m = model();
    const int ns = m.servo_count, nb = m.rotor.blades;
    sw::Scenario& sc = c->scenario;
    const bool fourth = !c->terms[3].empty() || c->options.given("--phi4-offset");
    if (fourth && ns < 4)
      usage_error(std::string(c->terms[3].empty() ? "--phi4-offset" : "--phi4") + ": this mechanism has " +
                  std::to_string(ns) + " servos");
    if (fourth) sc.driven = 4;
    for (int i = 0; i < sw::kMaxServos; ++i) {
      if (c->terms[i].empty()) continue;
      const std::string n = "--phi" + std::to_string(i + 1);
      if (c->terms[i].size() > std::size_t(sw::ServoTrajectory::kMaxTerms))
        usage_error(n + ": at most " + std::to_string(sw::ServoTrajectory::kMaxTerms) + " terms");
      sw::ServoTrajectory& s = sc.servo[i];
      s.count = 0;  // the offset stays
      for (const std::string& t : c->terms[i]) s.term[s.count++] = parse_term(n, t);
    }
    if (const char* why = sc.check(); why[0] != '\0') usage_error(std::string("scenario: ") + why);
    const bool history = commands->count() > 0;
    sw::CommandHistory h;
    if (history)
      h = read_commands(c->commands_file, sc, c->options.given("--rotor-speed"),
                        c->options.given("--am") || c->options.given("--moment-frequency"));
    const long n = history ? long(h.t.size()) : sc.samples();
    // On stdout the whole CSV is held in memory until it is complete (a
    // failed run must print nothing): about 1 kB a row.
    if (c->out.to_stdout() && n > kMaxStdoutSamples)
      usage_error(std::string(history ? "--commands" : "scenario") + ": " + std::to_string(n) +
                  " samples, more than " + std::to_string(kMaxStdoutSamples) + " on stdout: use --out FILE");
    DataOut data(c->out);  // an unwritable --out is refused before any work
    Csv csv(csv_header(ns, nb));
    Progress progress(c->progress, "simulate", n, "samples");
    sw::ServoVector<double> max_tau = sw::ServoVector<double>::Zero();
    double max_tau_t = 0, max_binding = 0;
    run_motion(sc, history ? &h : nullptr, c->commands_file, c->closure, [&](const sw::SampleResult<double>& r) {
      csv_row(csv, r, ns, nb);
      data.write(csv.take());
      max_tau = max_tau.cwiseMax(r.dynamics.total.tau.cwiseAbs());
      max_tau_t = std::max(max_tau_t, std::abs(r.dynamics.total.tau_t));
      max_binding = std::max(max_binding, r.dynamics.motion.binding);
      progress.step();
      return true;
    });
    if (!data.to_file()) return data.finish();
    data.finish();  // rename over the target only now: an interrupted run leaves it intact
    Json w;
    w.object([&] {
      w.field("out", c->out.path).field("closure", sw::to_string(c->closure)).field("samples", n);
      w.numbers("max_abs_tau", max_tau.head(ns));
      w.field("max_abs_tau_t", max_tau_t);
      if (ns == 4) w.field("max_binding", max_binding);
      // A command history's columns the scenario filled in (also warned on stderr).
      if (history && (h.rotor_speed.empty() || h.moments.empty()))
        w.object("assumed", [&] {
          if (h.rotor_speed.empty()) w.field("rotor_speed", h.default_speed);
          if (h.moments.empty()) w.field("moment_amplitude", sc.moment_amplitude).field("moment_frequency", sc.moment_frequency);
        });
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

std::string failed_sample(const sw::Scenario& sc, const sw::CommandHistory* history, const std::string& file,
                          long failed) {
  if (history == nullptr) {
    const std::string t = sw::format_g(sc.time(failed < 0 ? 0 : failed), 9);
    return "at t = " + t + " s (sample " + std::to_string(failed < 0 ? 0 : failed) + "): ";
  }
  if (failed < 0 || failed >= long(history->t.size())) return file + ": ";
  const std::string t = sw::format_g(history->t[std::size_t(failed)], 9);
  return file + " row " + std::to_string(failed + 1) + " (t = " + t + " s): ";
}

void run_motion(const sw::Scenario& sc, const sw::CommandHistory* history, const std::string& file,
                sw::Closure closure, const std::function<bool(const sw::SampleResult<double>&)>& on_sample) {
  const sw::Model<double>& m = model();
  long failed = -1;
  const sw::Status<double> st = history ? sw::run_commands(m, *history, closure, on_sample, &failed)
                                        : sw::run_scenario(m, sc, closure, on_sample, &failed);
  if (st) return;
  throw Failure(exit_code(st.error), failed_sample(sc, history, file, failed) + swashplate::describe(st));
}

sw::CommandHistory read_commands(const std::string& path, const sw::Scenario& sc, bool speed_given,
                                 bool moments_given) {
  std::string text, why;
  if (!sw::read_regular_file(path, kMaxCommandsFileSize, text, why)) usage_error(path + ": " + why);
  sw::CommandHistory h;
  h.default_speed = sc.rotor_speed;
  h.azimuth0 = sc.rotor_phase;
  h.moment_law = sc;
  sw::CommandsFileError err;
  std::vector<sw::CommandsFileError> odd;
  if (!sw::parse_commands(text, path, model().rotor.blades, h, err, &odd)) usage_error(err.what());
  for (const sw::CommandsFileError& w : odd) add_warning(w.what());
  // What the file leaves to the scenario is said, not silently the paper's.
  if (h.rotor_speed.empty() && !speed_given)
    add_warning(path + ": no rotor_speed or rotor_rpm column: assumed " + help_number(h.default_speed) + " rad/s (" +
                help_number(h.default_speed / sw::kRpm) + " rpm), the scenario's --rotor-speed");
  if (h.moments.empty() && !moments_given)
    add_warning(path + ": no moment columns: assumed the scenario's blade moments M_bk = A_m sin(nu t - 2 pi (k-1)/n_b) "
                "cos(nu t) with A_m = " + help_number(sc.moment_amplitude) + " N m (--am), nu = " +
                help_number(sc.moment_frequency) + " rad/s (--moment-frequency)");
  return h;
}

void register_dynamics(CLI::App& root, Registry& registry) {
  add_id(root, registry);
  add_simulate(root, registry);
}

}  // namespace swash
