// Flight-controller subcommands (docs/flight.md): compare-mixers, workspace,
// pitch-curve and servo-loads. Each is one library call on model(); the
// output is JSON (default) or CSV, in SI units and radians, to stdout or
// atomically to --out FILE, and --plot FILE.png|.svg draws it with
// python3 -m swashplate.flight_plots from the same JSON.
//
// Grid ranges and commands are given in degrees (--*-deg) because people
// choose them; everything printed is in radians, metres and N m.
#include <CLI/CLI.hpp>

#include <cctype>
#include <cmath>
#include <functional>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "options.hpp"
#include "output.hpp"
#include "swashplate/analysis/cyclic_workspace.hpp"
#include "swashplate/analysis/mixer_comparison.hpp"
#include "swashplate/analysis/servo_sizing.hpp"
#include "swashplate/core/constants.hpp"
#include "swashplate/core/limiter.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/pitch_curve.hpp"
#include "swashplate/io/describe.hpp"

namespace swash {

namespace sw = swashplate;
using swashplate::kDeg;
using swashplate::kPi;

namespace {

// ------------------------------------------------------------ JSON pieces

void command_json(Json& w, std::string_view key, const sw::PitchCommand<double>& c) {
  w.array(key, [&] { w.value(c.collective).value(c.az0).value(c.az90); });
}

void constraint_json(Json& w, const sw::ActiveConstraint& a) {
  w.field("constraint", sw::to_string(a.kind)).field("index", int(a.index));
}

// The servo travel of the model, [[min, max] per servo] (rad).
void travel_json(Json& w) {
  const sw::Model<double>& m = model();
  w.array("servo_travel", [&] {
    for (int i = 0; i < m.servo_count; ++i)
      w.array([&] { w.value(m.servo[i].travel_min).value(m.servo[i].travel_max); });
  });
}

// The command grid the sweeps share: collective +-MAX in N steps, cyclic
// 0..MAX in N steps (when the grid has one), and N directions.
template <class Grid>
void add_command_grid(Options& options, Grid& g, int max_steps, int max_directions) {
  options.number("--collective-max-deg", g.collective_max, "collective grid +-MAX", "deg", {0, 90}, kDeg)
      .count("--collective-steps", g.collective_steps, "collective values, both ends", 1, max_steps);
  if constexpr (requires { g.cyclic_max; })
    options.number("--cyclic-max-deg", g.cyclic_max, "cyclic magnitude grid 0..MAX", "deg", {0, 90}, kDeg)
        .count("--cyclic-steps", g.cyclic_steps, "cyclic magnitudes, both ends", 1, max_steps);
  options.count("--directions", g.directions, "cyclic directions, every 360/N deg", 1, max_directions);
}

// The first n servo entries.
template <class V>
auto servos(const V& v) {
  return v.head(model().servo_count);
}

// The keys a sweep's JSON starts with: "command", "closure" and "grid", the
// command grid of add_command_grid (in radians), then what `more` adds.
template <class Grid, class More>
void sweep_head_json(Json& w, const char* command, const Grid& g, More&& more) {
  w.field("command", command).field("closure", sw::to_string(g.closure)).field("mechanism", mechanism_label());
  w.field("servo_count", model().servo_count).field("blades", model().rotor.blades);
  w.object("grid", [&] {
    w.field("collective_max", g.collective_max).field("collective_steps", g.collective_steps);
    if constexpr (requires { g.cyclic_max; })
      w.field("cyclic_max", g.cyclic_max).field("cyclic_steps", g.cyclic_steps);
    w.field("directions", g.directions);
    more();
  });
}

// ------------------------------------------------------------ compare-mixers

struct CompareMixers {
  explicit CompareMixers(CLI::App& app) : options(app) {}
  sw::CompareOptions grid;
  bool rows = false;
  ReportOptions output;
  Options options;
};

constexpr const char* kLaws[4] = {"exact", "linear", "linear_arm", "linear_arm_horn"};

const sw::LawResult& law_of(const sw::MixerComparisonRow& r, int k) {
  return k == 0 ? r.exact : k == 1 ? r.linear : k == 2 ? r.linear_arm : r.linear_arm_horn;
}
const sw::LawSummary& summary_of(const sw::MixerComparison& c, int k) {
  return k == 0 ? c.exact : k == 1 ? c.linear : k == 2 ? c.linear_arm : c.linear_arm_horn;
}

// One row per servo of the linear law's 4 x 3 matrix.
void matrix_json(Json& w, std::string_view key, const Eigen::Matrix<double, 4, 3>& k) {
  w.array(key, [&] {
    for (int i = 0; i < model().servo_count; ++i) w.numbers(k.row(i));
  });
}

void law_summary_json(Json& w, const sw::MixerComparison& c, const sw::LawSummary& s) {
  w.field("error_max", s.error_max).field("worst_row", s.row);
  if (s.row >= 0) {
    const sw::MixerComparisonRow& r = c.rows[std::size_t(s.row)];
    command_json(w, "worst_command", r.command);
    w.field("worst_cyclic", r.cyclic).field("worst_direction", r.direction);
  } else {
    w.key("worst_command").null().key("worst_cyclic").null().key("worst_direction").null();
  }
  w.field("rows", s.rows).field("outside_travel", s.outside_travel);
  w.field("collective_from_cyclic", s.collective_from_cyclic).field("cyclic_from_collective", s.cyclic_from_collective);
  if (model().servo_count == 4) w.field("binding_max", s.binding_max);
}

void law_row_json(Json& w, const sw::LawResult& r) {
  w.field("status", status_id(r.status.error)).field("within_travel", r.within_travel);
  w.numbers("phi", servos(r.phi.phi)).numbers("pose", r.pose.vec());
  command_json(w, "delivered", r.delivered);
  command_json(w, "error", r.error);
  w.field("error_max", r.error_max);
  if (model().servo_count == 4) w.field("binding", r.binding);
}

void compare_json(Json& w, const sw::MixerComparison& c, bool rows) {
  const sw::CompareOptions& g = c.options;
  w.object([&] {
    sweep_head_json(w, "compare-mixers", g, [] {});
    travel_json(w);
    w.object("coefficients", [&] {
      matrix_json(w, "paper", c.law.k);
      matrix_json(w, "flight", c.law.flight_coefficients());
    });
    w.object("summary", [&] {
      for (int k = 0; k < 4; ++k) w.object(kLaws[k], [&] { law_summary_json(w, c, summary_of(c, k)); });
    });
    w.array("plate_drop", [&] {
      for (const sw::PlateDrop& d : c.plate_drop)
        w.object([&] {
          w.field("cyclic", d.cyclic).field("h_exact", d.h_exact);
          w.array("h_linear", [&] { w.value(d.h_linear_min).value(d.h_linear_max); });
          w.array("h_arm", [&] { w.value(d.h_arm_min).value(d.h_arm_max); });
          w.array("h_arm_horn", [&] { w.value(d.h_arm_horn_min).value(d.h_arm_horn_max); });
          w.field("samples", d.samples);
        });
    });
    if (!rows) return;
    w.array("rows", [&] {
      for (const sw::MixerComparisonRow& r : c.rows)
        w.object([&] {
          w.field("collective", r.command.collective).field("az0", r.command.az0).field("az90", r.command.az90);
          w.field("cyclic", r.cyclic).field("direction", r.direction).field("reachable", r.reachable);
          for (int k = 0; k < 4; ++k) w.object(kLaws[k], [&] { law_row_json(w, law_of(r, k)); });
        });
    });
  });
}

std::string compare_csv(const sw::MixerComparison& c) {
  const bool four = model().servo_count == 4;
  Csv csv("collective,az0,az90,cyclic,direction,reachable,law,status,within_travel," +
          numbered("phi", model().servo_count) +
          ",h,alpha,beta,delivered_collective,delivered_az0,delivered_az90,error_collective,error_az0,error_az90,"
          "error_max" + (four ? ",binding" : ""));
  for (const sw::MixerComparisonRow& r : c.rows)
    for (int k = 0; k < 4; ++k) {
      const sw::LawResult& l = law_of(r, k);
      csv.num(r.command.collective).num(r.command.az0).num(r.command.az90).num(r.cyclic).num(r.direction);
      csv.flag(r.reachable).field(kLaws[k]).field(status_id(l.status.error)).flag(l.within_travel);
      csv.nums(servos(l.phi.phi)).nums(l.pose.vec());
      csv.num(l.delivered.collective).num(l.delivered.az0).num(l.delivered.az90);
      csv.num(l.error.collective).num(l.error.az0).num(l.error.az90).num(l.error_max);
      if (four) csv.num(l.binding);
      csv.end();
    }
  return csv.take();
}

void add_compare_mixers(CLI::App& root, Registry& registry) {
  CLI::App* sub = nullptr;
  auto c = new_command<CompareMixers>(root, sub, "compare-mixers",
      "Linear mixing (with and without the arm corrections) against the exact mixer over the command grid: "
      "blade-pitch error, plate drop, collective-cyclic coupling");
  add_command_grid(c->options, c->grid, 10000, 10000);
  sub->add_flag("--rows", c->rows, "JSON: also every grid row with each law's servo angles, pose and error");
  c->options.closure("--closure", c->grid.closure, "closure of the exact mixer and of the linear law's coefficients");
  add_report_options(c->options, *sub, c->output, "the error maps, the plate drop and the coupling");
  registry.push_back({sub, [c] {
    c->options.parse();
    check_closure(c->grid.closure);
    const sw::CompareOptions& g = c->grid;
    const double rows = double(g.collective_steps) * g.cyclic_steps * g.directions;
    if (rows > 1e6)
      usage_error("--collective-steps x --cyclic-steps x --directions: " + help_number(rows) +
                  " grid rows, more than 1e6");
    Reporter emit(c->output, "compare-mixers");
    auto r = std::make_shared<sw::MixerComparison>();
    check(sw::compare_mixers(model(), g, *r));
    const bool with_rows = c->rows;
    return emit.finish({
        .json = [r, with_rows](Json& w, bool plot) { compare_json(w, *r, with_rows || plot); },
        .csv = [r] { return compare_csv(*r); },
        .summary = [r](Json& w) {
          w.field("rows", r->rows.size());
          for (int k = 0; k < 4; ++k) w.field(std::string(kLaws[k]) + "_error_max", summary_of(*r, k).error_max);
        },
    });
  }});
}

// ------------------------------------------------------------ workspace

struct Workspace {
  explicit Workspace(CLI::App& app) : options(app) {}
  sw::WorkspaceOptions grid;
  bool progress = false;
  ReportOptions output;
  Options options;
};

void limit_json(Json& w, const sw::CyclicLimit& r, bool with_collective) {
  w.object([&] {
    if (with_collective) w.field("collective", r.collective);
    w.field("direction", r.direction);
    if (with_collective) w.field("collective_feasible", r.collective_feasible);
    w.field("max_cyclic", r.max_cyclic).field("unbounded", r.unbounded);
    constraint_json(w, r.active);
  });
}

void extreme_json(Json& w, std::string_view key, const sw::DirectionExtreme& e) {
  w.object(key, [&] {
    w.field("max_cyclic", e.max_cyclic).field("direction", e.direction);
    constraint_json(w, e.active);
  });
}

void workspace_json(Json& w, const sw::CyclicWorkspace& ws) {
  const sw::WorkspaceOptions& g = ws.options;
  w.object([&] {
    sweep_head_json(w, "workspace", g, [&] {
      w.field("search_max", g.search_max).field("scan_step", g.scan_step).field("tolerance", g.tolerance);
    });
    travel_json(w);
    w.object("collective_range", [&] {
      w.field("min", ws.collective.min).field("max", ws.collective.max);
      w.object("at_min", [&] { constraint_json(w, ws.collective.at_min); });
      w.object("at_max", [&] { constraint_json(w, ws.collective.at_max); });
    });
    w.object("zero_collective", [&] {
      extreme_json(w, "min", ws.zero_min);
      extreme_json(w, "max", ws.zero_max);
      w.array("rows", [&] {
        for (const sw::CyclicLimit& r : ws.zero) limit_json(w, r, false);
      });
    });
    w.array("rows", [&] {
      for (const sw::CyclicLimit& r : ws.rows) limit_json(w, r, true);
    });
  });
}

std::string workspace_csv(const sw::CyclicWorkspace& w) {
  Csv csv("table,collective,direction,collective_feasible,max_cyclic,unbounded,constraint,index");
  auto put = [&](const char* table, const sw::CyclicLimit& r) {
    csv.field(table).num(r.collective).num(r.direction).flag(r.collective_feasible).num(r.max_cyclic);
    csv.flag(r.unbounded).field(sw::to_string(r.active.kind)).num(r.active.index);
    csv.end();
  };
  for (const sw::CyclicLimit& r : w.rows) put("grid", r);
  for (const sw::CyclicLimit& r : w.zero) put("zero", r);
  return csv.take();
}

void add_workspace(CLI::App& root, Registry& registry) {
  CLI::App* sub = nullptr;
  auto c = new_command<Workspace>(root, sub, "workspace",
      "The true cyclic limit: for each collective and direction the largest cyclic the servo travel and the rods allow");
  sw::WorkspaceOptions& g = c->grid;
  add_command_grid(c->options, g, 1000, 100000);
  c->options.number("--search-max-deg", g.search_max, "largest cyclic magnitude tried", "deg", {0, 180, true}, kDeg)
      .number("--scan-step-deg", g.scan_step, "coarse scan step before the bisection", "deg", {0, 180, true}, kDeg)
      // Below ~1e-14 rad the bisection could no longer shrink its bracket in double.
      .number("--tolerance", g.tolerance, "bisection width, of the cyclic magnitude", "rad", {1e-14, 1})
      .closure("--closure", g.closure, "closure of the exact mixer");
  add_report_options(c->options, *sub, c->output, "a polar plot of the cyclic limit, one curve per collective");
  add_progress_options(*sub, c->progress);
  registry.push_back({sub, [c] {
    c->options.parse();
    check_closure(c->grid.closure);
    const sw::WorkspaceOptions& g = c->grid;
    if (g.search_max / g.scan_step > 1e6)
      usage_error("--scan-step-deg: " + help_number(g.search_max / g.scan_step) +
                  " scan steps up to --search-max-deg, more than 1e6");
    if (double(g.collective_steps + 1) * g.directions > 1e6)
      usage_error("--collective-steps x --directions: more than 1e6 rays");
    Reporter emit(c->output, "workspace");
    auto w = std::make_shared<sw::CyclicWorkspace>();
    Progress progress(c->progress, "workspace", 0, "rays");
    sw::WorkspaceOptions run = g;
    run.on_progress = [&progress](std::size_t done, std::size_t total) { progress.update(long(done), long(total)); };
    check(sw::cyclic_workspace(model(), run, *w));
    w->options.on_progress = nullptr;  // the result outlives this run's reporter
    return emit.finish({
        .json = [w](Json& j, bool) { workspace_json(j, *w); },
        .csv = [w] { return workspace_csv(*w); },
        .summary = [w](Json& j) {
          j.array("collective_range", [&] { j.value(w->collective.min).value(w->collective.max); });
          j.array("zero_collective", [&] { j.value(w->zero_min.max_cyclic).value(w->zero_max.max_cyclic); });
          j.field("rows", w->rows.size() + w->zero.size());
        },
    });
  }});
}

// ------------------------------------------------------------ pitch-curve

struct PitchCurve {
  explicit PitchCurve(CLI::App& app) : options(app) {}
  sw::PitchCommand<double> command;  // 0: no collective, no cyclic
  double cyclic = 0, direction = 0;
  int samples = 72;
  sw::Closure mixer = sw::Closure::exact, closure = sw::Closure::exact;
  ReportOptions output;
  Options options;
};

double wrap(double a) {
  while (a > kPi) a -= 2 * kPi;
  while (a <= -kPi) a += 2 * kPi;
  return a;
}

// The curve, its harmonics and the servos of one command (the mixer's).
struct PitchCurveResult {
  sw::PitchCommand<double> cmd;
  double amp = 0, phase = 0;  // of the commanded cyclic
  sw::Closure mixer = sw::Closure::exact, closure = sw::Closure::exact;
  int samples = 0, blades = 0;
  std::vector<double> pitches;  // samples x blades, sample-major
  sw::PitchHarmonics<double> h;
  sw::PlatePose<double> pose;
  sw::ServoAngles<double> phi;
  sw::ActiveConstraint why;
  bool feasible = false;
};

void pitch_curve_json(Json& w, const PitchCurveResult& r) {
  const sw::PitchCommand<double>& cmd = r.cmd;
  const sw::PitchHarmonics<double>& h = r.h;
  const double c0 = cmd.az0 - cmd.collective, c90 = cmd.az90 - cmd.collective;
  const int n = r.samples, nb = r.blades;
  w.object([&] {
    w.field("command", "pitch-curve").field("mixer", sw::to_string(r.mixer)).field("closure", sw::to_string(r.closure));
    w.field("mechanism", mechanism_label()).field("servo_count", model().servo_count).field("blades", nb);
    w.object("input", [&] {
      w.field("collective", cmd.collective).field("az0", cmd.az0).field("az90", cmd.az90);
      w.field("cyclic", r.amp).field("direction", r.phase);
    });
    w.numbers("pose", r.pose.vec());
    w.object("servos", [&] {
      w.numbers("phi", servos(r.phi.phi)).field("within_travel", r.feasible);
      constraint_json(w, r.why);
    });
    w.object("harmonics", [&] {
      w.field("samples", h.samples).field("harmonics", h.harmonics).field("collective", h.collective);
      w.field("cyclic_cos", h.cyclic_cos).field("cyclic_sin", h.cyclic_sin);
      w.field("cyclic_amplitude", h.cyclic_amplitude).field("cyclic_phase", h.cyclic_phase);
      w.array("amplitude", [&] {
        for (int k = 0; k <= h.harmonics; ++k) w.value(h.amplitude[k]);
      });
      w.field("higher_rms", h.higher_rms).field("min", h.min).field("max", h.max);
    });
    w.object("error", [&] {
      w.field("collective", h.collective - cmd.collective).field("cyclic_cos", h.cyclic_cos - c0);
      w.field("cyclic_sin", h.cyclic_sin - c90).field("cyclic_amplitude", h.cyclic_amplitude - r.amp);
      // The phase of no cyclic is no phase: 0 then.
      w.field("cyclic_phase", r.amp > 0 && h.cyclic_amplitude > 0 ? wrap(h.cyclic_phase - r.phase) : 0.0);
    });
    w.array("samples", [&] {
      for (int k = 0; k < n; ++k)
        w.object([&] {
          w.field("azimuth", 2 * kPi * double(k) / double(n));
          w.array("theta_b", [&] {
            for (int j = 0; j < nb; ++j) w.value(r.pitches[std::size_t(k * nb + j)]);
          });
        });
    });
  });
}

std::string pitch_curve_csv(const PitchCurveResult& r) {
  Csv csv("azimuth," + numbered("theta_b", r.blades));
  for (int k = 0; k < r.samples; ++k) {
    csv.num(2 * kPi * double(k) / double(r.samples));
    for (int j = 0; j < r.blades; ++j) csv.num(r.pitches[std::size_t(k * r.blades + j)]);
    csv.end();
  }
  return csv.take();
}

void add_pitch_curve(CLI::App& root, Registry& registry) {
  CLI::App* sub = nullptr;
  auto c = new_command<PitchCurve>(root, sub, "pitch-curve",
      "Blade pitch over one revolution for a command, and the collective and cyclic the mechanism delivers");
  c->options.angle("collective", c->command.collective, "collective theta_0", Angle::pitch)
      .angle("az0", c->command.az0, "pitch of blade 1 at azimuth 0 (with --az90)", Angle::pitch)
      .angle("az90", c->command.az90, "pitch of blade 1 at azimuth 90 deg (with --az0)", Angle::pitch)
      .angle("cyclic", c->cyclic, "or: cyclic magnitude |c| (instead of --az0/--az90)", Angle::pitch)
      .angle("direction", c->direction, "direction of the cyclic, the azimuth of the pitch peak", Angle::azimuth)
      .count("--samples", c->samples, "azimuths over the revolution, every 360/N deg", 4, 100000)
      .closure("--mixer", c->mixer, "closure the mixer solves for the pose")
      .closure("--closure", c->closure, "closure that gives the blade pitch");
  add_report_options(c->options, *sub, c->output, "every blade's pitch against the azimuth");
  registry.push_back({sub, [c] {
    c->options.parse();
    const bool has_az0 = c->options.given("--az0"), has_az90 = c->options.given("--az90");
    if ((has_az0 || has_az90) && (c->options.given("--cyclic") || c->options.given("--direction")))
      usage_error("give the command as --az0/--az90 or as --cyclic/--direction, not both");
    if (has_az0 != has_az90) usage_error(has_az0 ? "--az0 needs --az90" : "--az90 needs --az0");
    if (c->cyclic < 0) usage_error("--cyclic: expected a magnitude >= 0 (turn --direction instead)");
    check_closure(c->mixer);
    check_closure(c->closure);
    Reporter emit(c->output, "pitch-curve");

    auto r = std::make_shared<PitchCurveResult>();
    r->mixer = c->mixer, r->closure = c->closure;
    const double t0 = c->command.collective;
    r->cmd = has_az0 ? c->command
                     : sw::PitchCommand<double>{t0, t0 + c->cyclic * std::cos(c->direction),
                                                t0 + c->cyclic * std::sin(c->direction)};
    r->amp = std::hypot(r->cmd.az0 - t0, r->cmd.az90 - t0);
    r->phase = std::atan2(r->cmd.az90 - t0, r->cmd.az0 - t0);
    r->samples = c->samples, r->blades = model().rotor.blades;
    r->pitches.resize(std::size_t(r->samples * r->blades));
    check(sw::pitch_curve(model(), r->cmd, c->samples, r->pitches.data(), r->h, r->mixer, r->closure));
    check(sw::plate_pose(model(), r->cmd, r->mixer, r->pose));
    // The servos: a command the rods cannot assemble fails like `swash ik`
    // (exit 3); one beyond the servo travel is drawn, and says so.
    r->feasible = sw::command_feasible<double>(model(), r->cmd, r->mixer, &r->phi, &r->why);
    if (!r->feasible && r->why.kind != sw::Constraint::servo_min && r->why.kind != sw::Constraint::servo_max) {
      sw::ServoAngles<double> unused;
      check(sw::mix(model(), r->cmd, r->mixer, unused));
      throw Failure(exit_unreachable, std::string("the command is not feasible: ") + sw::to_string(r->why.kind) +
                                          " " + std::to_string(int(r->why.index)));
    }
    return emit.finish({
        .json = [r](Json& w, bool) { pitch_curve_json(w, *r); },
        .csv = [r] { return pitch_curve_csv(*r); },
        .summary = [r](Json& w) {
          w.field("samples", r->samples).field("collective", r->h.collective);
          w.field("cyclic_amplitude", r->h.cyclic_amplitude).field("cyclic_phase", r->h.cyclic_phase);
        },
    });
  }});
}

// ------------------------------------------------------------ servo-loads

struct ServoLoads {
  explicit ServoLoads(CLI::App& app) : options(app) {}
  sw::SizingGrid grid;
  std::string distribution = sw::to_string(sw::SizingGrid::Distribution::minimum_norm);
  bool breakdown = false, progress = false;
  ReportOptions output;
  Options options;
};

constexpr int kMomentLevels = 5;  // the breakdown's blade-moment amplitudes 0, M/4, ..., M

struct Breakdown {
  std::vector<double> rpm, moment;
  std::vector<std::vector<double>> by_rpm, by_moment;  // signed worst torque per servo
};

std::vector<double> worst(const sw::ServoSizing& s) {
  std::vector<double> t;
  for (int i = 0; i < s.servo_count; ++i) t.push_back(s.servo[i].torque);
  return t;
}

// The worst torques with one rotor speed at a time and with the blade-moment
// amplitude scaled down: what the worst case is made of.
Breakdown breakdown(const sw::SizingGrid& grid, Progress& progress) {
  Breakdown b;
  sw::SizingGrid g = grid;
  g.on_progress = nullptr;  // each run is one step of the breakdown's progress
  for (int r = 0; r < g.rpm_steps; ++r) {
    sw::SizingGrid one = g;
    one.rpm_min = one.rpm_max = g.rpm_steps == 1 ? g.rpm_min : g.rpm_min + (g.rpm_max - g.rpm_min) * r / (g.rpm_steps - 1);
    one.rpm_steps = 1;
    sw::ServoSizing s;
    check(sw::size_servos(model(), one, s));
    b.rpm.push_back(one.rpm_min);
    b.by_rpm.push_back(worst(s));
    progress.step();
  }
  for (int k = 0; k < kMomentLevels; ++k) {
    sw::SizingGrid one = g;
    one.blade_moment_max = g.blade_moment_max * k / (kMomentLevels - 1);
    if (one.blade_moment_max == 0) one.moment_steps = 1;
    sw::ServoSizing s;
    check(sw::size_servos(model(), one, s));
    b.moment.push_back(one.blade_moment_max);
    b.by_moment.push_back(worst(s));
    progress.step();
  }
  return b;
}

void state_json(Json& w, const sw::SizingState& s) {
  w.object("state", [&] {
    command_json(w, "command", s.command);
    w.field("cyclic", s.cyclic).field("direction", s.direction).field("rpm", s.rpm).field("azimuth", s.azimuth);
    w.numbers("loads", s.loads.moment.head(model().rotor.blades));
    w.numbers("phi", servos(s.phi.phi)).numbers("servo_rate", servos(s.servo_rate));
    w.numbers("servo_accel", servos(s.servo_accel));
  });
}

void loads_json(Json& w, const sw::ServoSizing& r, const Breakdown* b) {
  const sw::SizingGrid& g = r.grid;
  w.object([&] {
    sweep_head_json(w, "servo-loads", g, [&] {
      w.field("rpm_min", g.rpm_min).field("rpm_max", g.rpm_max).field("rpm_steps", g.rpm_steps);
      w.field("azimuths", g.azimuths).field("blade_moment_max", g.blade_moment_max);
      w.field("moment_steps", g.moment_steps).field("servo_rate_max", g.servo_rate_max);
      w.field("servo_accel_max", g.servo_accel_max).field("threads", g.threads);
      w.field("distribution", sw::to_string(g.distribution));
    });
    w.object("counts", [&] {
      w.field("commands", r.commands).field("unreachable_commands", r.unreachable_commands);
      w.field("states", r.states).field("failed", r.failed);
    });
    w.key("first_failure");
    if (r.failed > 0) w.value(swashplate::describe(r.first_failure));
    else w.null();
    w.array("servos", [&] {
      for (int i = 0; i < r.servo_count; ++i) {
        const sw::ServoWorst& s = r.servo[i];
        w.object([&] {
          w.field("servo", i + 1).field("found", s.found).field("torque", s.torque);
          w.field("torque_kgcm", s.torque_kgcm);
          state_json(w, s.state);
        });
      }
    });
    if (!b) return;
    w.array("by_rpm", [&] {
      for (std::size_t k = 0; k < b->rpm.size(); ++k)
        w.object([&] { w.field("rpm", b->rpm[k]).numbers("torque", b->by_rpm[k]); });
    });
    w.array("by_moment", [&] {
      for (std::size_t k = 0; k < b->moment.size(); ++k)
        w.object([&] { w.field("blade_moment_max", b->moment[k]).numbers("torque", b->by_moment[k]); });
    });
  });
}

std::string loads_csv(const sw::ServoSizing& r) {
  const int n = r.servo_count, nb = model().rotor.blades;
  Csv csv("servo,found,torque,torque_kgcm,collective,az0,az90,cyclic,direction,rpm,azimuth," + numbered("M_b", nb) +
          "," + numbered("phi", n) + "," + numbered("rate", n) + "," + numbered("accel", n));
  for (int i = 0; i < n; ++i) {
    const sw::ServoWorst& w = r.servo[i];
    const sw::SizingState& s = w.state;
    csv.num(i + 1).flag(w.found).num(w.torque).num(w.torque_kgcm);
    csv.num(s.command.collective).num(s.command.az0).num(s.command.az90).num(s.cyclic).num(s.direction);
    csv.num(s.rpm).num(s.azimuth).nums(s.loads.moment.head(nb));
    csv.nums(s.phi.phi.head(n)).nums(s.servo_rate.head(n)).nums(s.servo_accel.head(n));
    csv.end();
  }
  return csv.take();
}

void add_servo_loads(CLI::App& root, Registry& registry) {
  CLI::App* sub = nullptr;
  auto c = new_command<ServoLoads>(root, sub, "servo-loads",
      "Servo sizing: the worst torque of each servo over a grid of steady states (commands, rotor speeds, "
      "azimuths, blade moments), with the state where it occurs");
  sw::SizingGrid& g = c->grid;
  add_command_grid(c->options, g, 10000, 10000);
  // The range table's rotor speed (io/ranges.def), in rpm.
  const double rpm_limit = sw::quantity_range(sw::Quantity::rotor_speed).limit / sw::kRpm;
  c->options.number("--rpm-min", g.rpm_min, "lowest rotor speed", "rpm", {0, rpm_limit})
      .number("--rpm-max", g.rpm_max, "highest rotor speed", "rpm", {0, rpm_limit})
      .count("--rpm-steps", g.rpm_steps, "rotor speeds, both ends", 1, 10000)
      .count("--azimuths", g.azimuths, "rotor azimuths, every 360/N deg", 1, 100000)
      .number("--blade-moment", g.blade_moment_max,
              "blade pitching moments up to M: 1-2 blades each in [-M, M]; more blades all alike in [-M, M] and "
              "first-harmonic patterns of amplitude M",
              "N m", {0, 1e4})
      .count("--moment-steps", g.moment_steps, "values of each blade moment, both ends", 1, 1000)
      .number("--servo-rate", g.servo_rate_max, "also every servo-rate pattern in {-V, 0, V}^n", "rad/s", {0, 1e4})
      .number("--servo-accel", g.servo_accel_max, "worst servo acceleration in the box |phi_ddot| <= A", "rad/s^2",
              {0, 1e7})
      .count("--threads", g.threads, "worker threads", 1, 64)
      .closure("--closure", g.closure, "closure of the exact mixer and of the dynamics")
      .choice("--distribution", c->distribution,
              {std::begin(sw::kDistributionNames), std::end(sw::kDistributionNames)},
              "4 servos: how the redundant torques are shared (the least-norm torques, or servos 1-3 with servo 4 "
              "free)");
  sub->add_flag("--breakdown", c->breakdown,
                "JSON: also the worst torques per rotor speed (by_rpm) and for 5 blade-moment amplitudes 0..M "
                "(by_moment); implied by --plot");
  add_report_options(c->options, *sub, c->output, "the worst torque of each servo (N mm and kg cm) and its breakdown");
  add_progress_options(*sub, c->progress);
  registry.push_back({sub, [c] {
    c->options.parse();
    check_closure(c->grid.closure);
    require_mass_data();
    sw::from_string(c->distribution, c->grid.distribution);  // --distribution took only these names
    const sw::SizingGrid& g = c->grid;
    if (g.rpm_max < g.rpm_min)
      usage_error("--rpm-max: " + help_number(g.rpm_max) + " is below --rpm-min " + help_number(g.rpm_min));
    // The run's size before it starts (the library would take hours without complaint).
    const double commands = double(g.collective_steps) * (1 + double(g.cyclic_steps - 1) * g.directions);
    const int n = model().servo_count, nb = model().rotor.blades;
    const double moments = nb == 1 ? g.moment_steps : nb == 2 ? double(g.moment_steps) * g.moment_steps
                                                              : g.moment_steps + 8.0;
    const double states = commands * g.rpm_steps * g.azimuths * moments *
                          (g.servo_rate_max > 0 ? std::pow(3.0, n) : 1) * (g.servo_accel_max > 0 ? n + 1 : 1);
    if (states > 1e8) usage_error("the grid has " + help_number(states) + " states, more than 1e8: reduce the steps");
    Reporter emit(c->output, "servo-loads");

    auto r = std::make_shared<sw::ServoSizing>();
    Progress progress(c->progress, "servo-loads", 0, "states");
    sw::SizingGrid run = g;
    run.on_progress = [&progress](std::size_t done, std::size_t total) { progress.update(long(done), long(total)); };
    check(sw::size_servos(model(), run, *r));
    r->grid.on_progress = nullptr;  // the result outlives this run's reporter
    std::shared_ptr<Breakdown> b;
    if (c->breakdown || emit.plotting()) {
      Progress runs(c->progress, "servo-loads", g.rpm_steps + kMomentLevels, "breakdown runs");
      b = std::make_shared<Breakdown>(breakdown(g, runs));
    }
    const bool show = c->breakdown;
    return emit.finish({
        .json = [r, b, show](Json& w, bool plot) { loads_json(w, *r, show || plot ? b.get() : nullptr); },
        .csv = [r] { return loads_csv(*r); },
        .summary = [r](Json& w) {
          w.field("states", r->states).field("failed", r->failed);
          w.numbers("torque", worst(*r));
        },
    });
  }});
}

}  // namespace

void register_flight(CLI::App& root, Registry& registry) {
  add_compare_mixers(root, registry);
  add_workspace(root, registry);
  add_pitch_curve(root, registry);
  add_servo_loads(root, registry);
}

}  // namespace swash
