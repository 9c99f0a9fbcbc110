// Flight-stack subcommands (docs/flight_stacks.md, docs/cli.md "stack-fit,
// setup, correction"): stack-fit (a stack's best settings for this
// helicopter), setup (bench: neutral angles, rod and link changes, pulses),
// correction (a correction map for a stack's linear mixer, as a C header),
// stack-params (a stack's parameter table).
// Each is one library call on model(); the report is JSON on stdout (or a
// human table with --table), in SI units and radians; --out FILE writes the
// stack's settings or the C header atomically ("-": that text on stdout
// instead of the report). stack-fit --plot FILE.png|.svg draws the report
// (with its rows) with python3 -m swashplate.flight_plots.
#include <CLI/CLI.hpp>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "options.hpp"
#include "output.hpp"
#include "python_module.hpp"
#include "stack_options.hpp"
#include "tolerance_report.hpp"
#include "swashplate/analysis/bench_setup.hpp"
#include "swashplate/analysis/calibration.hpp"
#include "swashplate/analysis/correction_map.hpp"
#include "swashplate/analysis/stack_fit.hpp"
#include "swashplate/core/constants.hpp"

namespace swash {

namespace sw = swashplate;
using swashplate::kDeg;

namespace {

// ------------------------------------------------------------ shared options

// The stack-fit grid options (bound to StackGrid).
void add_stack_grid(Options& o, sw::StackGrid& g) {
  o.number("--collective-max-deg", g.collective_max, "collective grid +-MAX", "deg", {0, 90}, kDeg)
      .count("--collective-steps", g.collective_steps, "collective values, both ends", 1, 1000)
      .number("--cyclic-max-deg", g.cyclic_max, "cyclic magnitude grid 0..MAX", "deg", {0, 90}, kDeg)
      .count("--cyclic-steps", g.cyclic_steps, "cyclic magnitudes, both ends", 1, 1000)
      .count("--directions", g.directions, "cyclic directions, every 360/N deg", 1, 3600);
}

// --progress of a fit (stack-fit, correction's linear fit): one stderr line
// at each stage's start, every 10th Levenberg-Marquardt iteration and each
// stage's end (docs/cli.md "Progress"):
//   swash stack-fit: stage 2 of 7 (VARIANT): start, RMS 1.2345 deg
//   swash stack-fit: stage 2 of 7 (VARIANT): iteration 10 of at most 60, RMS 0.4123 deg
//   swash stack-fit: stage 2 of 7 (VARIANT): done after 14 iterations (WHY), RMS 0.0123 deg, 5210 grid evaluations
// Nothing on stdout: the report is byte for byte the same with and without it.
sw::StackFitHook fit_progress(bool enabled, const std::string& command) {
  if (!enabled) return nullptr;
  return [command](const sw::StackFitProgress& p) {
    if (!p.done && p.iteration != 0 && p.iteration % 10 != 0) return;
    const std::string what = p.done ? "done after " + std::to_string(p.iteration) + " iteration" +
                                    (p.iteration == 1 ? "" : "s") + " (" + std::string(p.stop) + ")"
                       : p.iteration == 0 ? std::string("start")
                                          : "iteration " + std::to_string(p.iteration) + " of at most " +
                                                std::to_string(p.max_iterations);
    std::fprintf(stderr, "swash %s: stage %d of %d (%.*s): %s, RMS %.4f deg", command.c_str(), p.stage, p.stages,
                 int(p.name.size()), p.name.data(), what.c_str(), p.rms / kDeg);
    if (p.done) std::fprintf(stderr, ", %ld grid evaluations", p.evaluations);
    std::fputc('\n', stderr);
  };
}

void grid_json(Json& w, const sw::StackGrid& g, long rows, long unreachable) {
  w.object("grid", [&] {
    w.field("collective_max", g.collective_max).field("collective_steps", g.collective_steps);
    w.field("cyclic_max", g.cyclic_max).field("cyclic_steps", g.cyclic_steps).field("directions", g.directions);
    w.field("rows", rows).field("unreachable", unreachable);
  });
}

// The wiring as servo numbers (1-based), per stack output.
std::vector<double> wiring(const sw::StackSetup& s) {
  std::vector<double> v;
  for (int j = 0; j < s.servo_count; ++j) v.push_back(s.servo_of_output[std::size_t(j)] + 1);
  return v;
}

void settings_json(Json& w, const sw::StackSetup& s) {
  w.array("settings", [&] {
    for (const sw::stacks::Setting& x : sw::stack_settings(s))
      w.object([&] { w.field("name", x.name).field("value", x.value); });
  });
}

// The text of --out '-': without its final newline (main() adds one).
std::string without_final_newline(std::string s) {
  if (!s.empty() && s.back() == '\n') s.pop_back();
  return s;
}

// --out FILE opened before the computation (a bad path costs no time).
struct TextOut {
  explicit TextOut(const OutOption& o) : option(o) {
    if (o.given() && !o.to_stdout()) file = std::make_unique<AtomicFile>(o.path, "--out");
  }
  const OutOption& option;
  std::unique_ptr<AtomicFile> file;
  bool to_stdout() const { return option.given() && option.to_stdout(); }
};

// ------------------------------------------------------------ the remaining uncertainty

// --uncertainty, --samples, --seed: the blade pitch's uncertainty from the
// measured quantities' tolerances (the --params file's [tolerance] table, as
// swash calibrate leaves it, over the default tolerances), reported whenever
// the file has that table or --uncertainty asks.
struct Uncertainty {
  bool asked = false;
  int samples = 200, seed = 1;
  bool on = false;
  std::string source;
  sw::ToleranceOptions options;
  sw::ToleranceReport report;
  sw::ToleranceReport at_defaults;  // stack-fit: the same at the stack's default settings

  void add(CLI::App& sub, Options& o) {
    sub.add_flag("--uncertainty", asked,
                 "also report the blade pitch's remaining uncertainty from the measured quantities' tolerances (the "
                 "file's [tolerance] table over the defaults; on whenever the file has one)");
    o.count("--samples", samples, "with the uncertainty: Monte-Carlo draws (0: RSS only)", 0, 100000)
        .count("--seed", seed, "with the uncertainty: the Monte-Carlo seed", 0, 1 << 30);
  }
  // After parsing: whether to compute it, and the tolerances.
  void prepare() {
    bool table = false;
    options.overrides = file_tolerance_overrides(options.defaults, table);
    on = asked || table;
    source = table ? "the [tolerance] table of " + params_file() : "the default tolerances";
    options.samples = samples;
    options.seed = std::uint64_t(seed);
  }
};

// ------------------------------------------------------------ stack-fit

struct StackFitCommand {
  explicit StackFitCommand(CLI::App& app) : options(app) {}
  StackOption stack;
  sw::StackFitOptions fit;
  CalibrationOption calibration;
  int threads = 0;
  bool table = false, rows = false, progress = false;
  OutOption out;
  std::string plot, qgc;
  CLI::Option* plot_option = nullptr;
  CLI::Option* qgc_option = nullptr;
  Uncertainty uncertainty;
  Options options;
};

// A row's error (rad), null for a failed row.
void row_error_json(Json& w, std::string_view key, const swashplate::Vec3<double>& e) {
  w.key(key);
  if (std::isnan(e[0])) w.null();
  else w.array([&] { w.value(e[0]).value(e[1]).value(e[2]); });
}

// Every row: where it lies on the grid, its command, and the error of the
// defaults and of the best settings (the library's, row by row).
void rows_json(Json& w, const sw::StackFit& f) {
  w.array("rows", [&] {
    for (std::size_t i = 0; i < f.commands.size(); ++i) {
      const sw::StackGridPoint& p = f.points[i];
      const sw::PitchCommand<double>& c = f.commands[i];
      w.object([&] {
        w.array("index", [&] { w.value(p.collective).value(p.cyclic).value(p.direction); });
        w.field("collective", c.collective).field("cyclic", p.magnitude).field("direction", p.psi);
        w.array("command", [&] { w.value(c.collective).value(c.az0).value(c.az90); });
        row_error_json(w, "defaults", f.at_defaults.row_error[i]);
        row_error_json(w, "best", f.at_best.row_error[i]);
      });
    }
  });
}

void evaluation_json(Json& w, const sw::StackFit& f, const sw::StackEvaluation& e, const sw::StackSetup& s,
                     bool stiffness) {
  w.field("rows", e.rows).field("failed", e.failed).field("outside_travel", e.outside_travel);
  w.field("limited", e.limited).field("error_max", e.error_max).field("error_rms", e.error_rms);
  w.key("worst_command");
  if (e.worst_row >= 0) {
    const sw::PitchCommand<double>& c = f.commands[std::size_t(e.worst_row)];
    w.array([&] { w.value(c.collective).value(c.az0).value(c.az90); });
  } else {
    w.null();
  }
  w.field("collective_from_cyclic", e.collective_from_cyclic);
  w.object("swash_drop", [&] {
    w.field("collective", e.drop_collective).field("cyclic", e.drop_cyclic);
    w.field("min", e.drop_min).field("max", e.drop_max).field("samples", e.drop_samples);
  });
  if (s.servo_count == 4) {
    w.field("binding_max", e.binding_max);
    if (stiffness) w.field("binding_torque_max", e.binding_torque_max);
  }
  w.field("cyclic_limit", e.cyclic_limit);
  if (sw::stack_gain_fitted(s.stack())) w.field("cyclic_gain", s.cyclic_gain);
  w.numbers("servo_of_output", wiring(s));
  settings_json(w, s);
}

std::string stack_fit_json(const StackFitCommand& c, const sw::StackFit& f, const std::string& settings_text,
                           bool with_rows) {
  Json w;
  const bool stiffness = c.fit.rod_stiffness > 0;
  w.object([&] {
    w.field("command", "stack-fit").field("stack", sw::to_string(f.stack)).field("mechanism", mechanism_label());
    w.field("servo_count", model().servo_count).field("blades", model().rotor.blades);
    grid_json(w, c.fit.grid, long(f.commands.size()), f.unreachable);
    calibration_json(w, c.calibration);
    if (stiffness) w.field("rod_stiffness", c.fit.rod_stiffness);
    w.field("linear_only", c.fit.linear_only).field("workspace_cyclic", f.workspace_cyclic);
    w.object("fit", [&] {
      w.field("variant", f.variant).field("iterations", f.iterations).field("evaluations", f.evaluations);
      w.field("stop", f.stop_reason);
    });
    w.object("defaults", [&] { evaluation_json(w, f, f.at_defaults, f.defaults, stiffness); });
    w.object("best", [&] { evaluation_json(w, f, f.at_best, f.best, stiffness); });
    if (c.uncertainty.on)
      uncertainty_json(w, c.uncertainty.report, c.uncertainty.source, f.at_best.error_max,
                       {&c.uncertainty.at_defaults, f.at_defaults.error_max});
    if (c.out.given()) w.field("out", c.out.path);
    else w.field("settings_text", settings_text);
    if (with_rows) rows_json(w, f);
  });
  return w.take();
}

// The human table: degrees, millimetres and N mm, labelled.
std::string stack_fit_table(const StackFitCommand& c, const sw::StackFit& f, const std::string& settings_text) {
  const sw::StackGrid& g = c.fit.grid;
  const bool four = model().servo_count == 4, stiffness = c.fit.rod_stiffness > 0;
  std::string t = "swash stack-fit: " + std::string(sw::to_string(f.stack)) + " on " + mechanism_label() + " (" +
                  std::to_string(model().servo_count) + " servos)\n";
  t += "grid: collective +-" + fixed(g.collective_max / kDeg, 2) + " deg x " + std::to_string(g.collective_steps) +
       ", cyclic 0.." + fixed(g.cyclic_max / kDeg, 2) + " deg x " + std::to_string(g.cyclic_steps) + ", " +
       std::to_string(g.directions) + " directions: " + std::to_string(f.commands.size()) + " rows (" +
       std::to_string(f.unreachable) + " unreachable)\n\n";
  auto row = [&](const std::string& label, const std::string& a, const std::string& b) {
    std::string s = label;
    s.resize(38, ' ');
    std::string x = a;
    x.resize(18, ' ');
    t += s + x + b + "\n";
  };
  const sw::StackEvaluation &d = f.at_defaults, &b = f.at_best;
  row("", "defaults", "best");
  row("worst pitch error (deg)", fixed(d.error_max / kDeg, 4), fixed(b.error_max / kDeg, 4));
  row("RMS pitch error (deg)", fixed(d.error_rms / kDeg, 4), fixed(b.error_rms / kDeg, 4));
  row("collective from cyclic (deg)", fixed(d.collective_from_cyclic / kDeg, 4), fixed(b.collective_from_cyclic / kDeg, 4));
  row("swash drop at " + fixed(b.drop_cyclic / kDeg, 1) + " deg cyclic (mm)",
      fixed(d.drop_min * 1e3, 4) + ".." + fixed(d.drop_max * 1e3, 4), fixed(b.drop_min * 1e3, 4) + ".." + fixed(b.drop_max * 1e3, 4));
  if (four) row("binding (mm)", fixed(d.binding_max * 1e3, 4), fixed(b.binding_max * 1e3, 4));
  if (four && stiffness)
    row("binding servo torque (N mm)", fixed(d.binding_torque_max * 1e3, 2), fixed(b.binding_torque_max * 1e3, 2));
  const bool limit = sw::stack_has_cyclic_limit(f.stack);
  row("cyclic limit (deg)", limit ? fixed(d.cyclic_limit / kDeg, 2) : "none", limit ? fixed(b.cyclic_limit / kDeg, 2) : "none");
  row("rows limited / outside travel", std::to_string(d.limited) + " / " + std::to_string(d.outside_travel),
      std::to_string(b.limited) + " / " + std::to_string(b.outside_travel));
  t += "\nworkspace cyclic circle at every grid collective: " + fixed(f.workspace_cyclic / kDeg, 2) + " deg\n";
  t += "best: " + f.variant + " (" + std::to_string(f.iterations) + " iterations, " + f.stop_reason + ")\n";
  t += "wiring: stack output";
  for (int j = 0; j < f.best.servo_count; ++j)
    t += " " + std::to_string(j + 1) + "->servo " + std::to_string(f.best.servo_of_output[std::size_t(j)] + 1);
  if (c.uncertainty.on) {
    t += "\n" + uncertainty_lines(c.uncertainty.report, c.uncertainty.source, f.at_best.error_max,
                                  {&c.uncertainty.at_defaults, f.at_defaults.error_max});
    t.pop_back();
  }
  t += "\n\n" + settings_text;
  return without_final_newline(t);
}

// The settings file: a comment naming what it is, then the stack's own lines.
std::string settings_file(const sw::StackFit& f) {
  std::string s = "# swash stack-fit: best " + std::string(sw::to_string(f.stack)) + " settings for " +
                  mechanism_label() + " (" + f.variant + ")\n";
  char b[200];
  std::snprintf(b, sizeof b, "# worst pitch error %.4f deg, RMS %.4f deg over %zu grid commands (defaults: %.4f, %.4f)\n",
                f.at_best.error_max / kDeg, f.at_best.error_rms / kDeg, f.commands.size(),
                f.at_defaults.error_max / kDeg, f.at_defaults.error_rms / kDeg);
  s += b;
  s += "# wiring: stack output";
  for (int j = 0; j < f.best.servo_count; ++j)
    s += " " + std::to_string(j + 1) + "->servo " + std::to_string(f.best.servo_of_output[std::size_t(j)] + 1);
  s += "\n";
  for (const std::string& note : sw::stack_notes(f.best)) s += "# " + note + "\n";
  return s + sw::stack_settings_text(f.best);
}

void add_stack_fit(CLI::App& root, Registry& registry) {
  CLI::App* sub = nullptr;
  auto c = new_command<StackFitCommand>(root, sub, "stack-fit",
      "A flight stack's best settings for this helicopter, fitted over the command grid against the exact mixer, "
      "with the defaults' and the best settings' pitch error, swash drop and (4 servos) binding");
  add_stack_option(*sub, c->stack);
  add_stack_grid(c->options, c->fit.grid);
  add_calibration_options(c->options, c->calibration);
  c->options.number("--rod-stiffness", c->fit.rod_stiffness, "4 servos: the pushrods' axial stiffness, for the torque the binding costs", "N/m", {0, 1e12})
      .count("--max-iterations", c->fit.max_iterations, "Levenberg-Marquardt iterations per variant", 0, 10000)
      .count("--threads", c->threads, "worker threads (0: all cores)", 0, 64);
  sub->add_flag("--linear-only", c->fit.linear_only, "fit the linear law only (the stack's arcsine and geometry corrections off)");
  c->uncertainty.add(*sub, c->options);
  sub->add_flag("--table", c->table, "print a table for people (deg, mm, N mm) instead of the JSON report");
  add_out_option(*sub, c->out, "write the best settings in the stack's syntax to FILE, instead of settings_text in the report");
  sub->add_flag("--rows", c->rows, "JSON: also every grid row with the defaults' and the best settings' error");
  c->plot_option = add_plot_option(*sub, c->plot, "the blade-pitch error over the command grid, defaults beside best,");
  c->qgc_option = sub->add_option("--qgc", c->qgc,
                                  "PX4: also write the best settings as a QGroundControl parameter file (Parameters, "
                                  "Tools, Load from file) to FILE")
                      ->type_name("FILE.params");
  add_progress_options(*sub, c->progress);
  registry.push_back({sub, [c] {
    c->options.parse();
    const sw::FlightStack stack = parse_stack(c->stack);
    c->fit.on_progress = fit_progress(c->progress, "stack-fit");
    if (c->table && c->out.to_stdout() && c->out.given()) usage_error("--table and --out -: both would go to stdout");
    const bool plotting = c->plot_option->count() > 0;
    std::string plot_ext;
    if (plotting) plot_ext = plot_format(c->plot);
    if (plotting && c->out.given() && !c->out.to_stdout() && c->out.path == c->plot)
      usage_error("--plot: names the same file as --out");
    std::string why;
    if (!sw::stack_supports(stack, model(), &why)) throw Failure(exit_unreachable, why);
    c->fit.calibration = calibrations(c->calibration);
    c->fit.threads.threads = unsigned(c->threads);
    const bool qgc = c->qgc_option->count() > 0;
    if (qgc && sw::stack_qgc_text(sw::StackSetup{sw::stacks::default_params(stack)}).empty())
      usage_error("--qgc: " + std::string(sw::stacks::label(stack)) + " has no QGroundControl parameter file (PX4 has)");
    if (qgc && (c->qgc == "-" || c->qgc.empty())) usage_error("--qgc: expected a file name");
    if (qgc && ((c->out.given() && !c->out.to_stdout() && c->out.path == c->qgc) || (plotting && c->plot == c->qgc)))
      usage_error("--qgc: names the same file as --out or --plot");
    TextOut out(c->out);
    std::unique_ptr<AtomicFile> plot, qgc_file;
    if (plotting) plot = std::make_unique<AtomicFile>(c->plot, "--plot");
    if (qgc) qgc_file = std::make_unique<AtomicFile>(c->qgc, "--qgc");
    sw::StackFit f;
    c->uncertainty.prepare();
    check(sw::fit_stack(model(), stack, c->fit, f));
    if (c->uncertainty.on) {
      // The best settings held fixed: the blade pitch at their servo angles.
      c->uncertainty.options.threads = c->fit.threads;
      check(guarded([&] {
        return sw::stack_uncertainty(params(), f.best, f.commands, c->uncertainty.options, c->uncertainty.report);
      }));
      // ... and the defaults' (their own servo angles, the same draws).
      check(guarded([&] {
        return sw::stack_uncertainty(params(), f.defaults, f.commands, c->uncertainty.options,
                                     c->uncertainty.at_defaults);
      }));
    }
    const std::string text = settings_file(f);
    // The plot is drawn first: if the plotter fails, no file is written.
    if (plot) draw_flight_plot("stack-fit", stack_fit_json(*c, f, text, true), plot->temporary(), plot_ext);
    if (out.file) {
      out.file->write(text);
      out.file->commit();
    }
    if (qgc_file) {
      qgc_file->write(sw::stack_qgc_text(f.best));
      qgc_file->commit();
    }
    if (plot) plot->commit();
    if (out.to_stdout()) return without_final_newline(text);
    return c->table ? stack_fit_table(*c, f, sw::stack_settings_text(f.best)) : stack_fit_json(*c, f, text, c->rows);
  }});
}

// ------------------------------------------------------------ setup

struct SetupCommand {
  explicit SetupCommand(CLI::App& app) : options(app) {}
  sw::BenchOptions bench;
  double command_collective = 0;
  CalibrationOption calibration;
  bool table = false;
  int readings = 0;              // --readings N: the pitch-gauge readings to take (0: none)
  sw::ReadingPlan plan;
  Options options;
};

// A planned reading's servo pulses through the servos' calibration.
std::vector<double> reading_pulses(const SetupCommand& c, const sw::SuggestedReading& r, int n) {
  const sw::stacks::Calibrations cal = calibrations(c.calibration);
  std::vector<double> p;
  for (int i = 0; i < n; ++i) p.push_back(sw::stacks::angle_to_pulse(cal[std::size_t(i)], r.phi[i]));
  return p;
}

std::string setup_json(const SetupCommand& c, const sw::BenchSetup& s) {
  const int n = s.servo_count;
  Json w;
  w.object([&] {
    w.field("command", "setup").field("mechanism", mechanism_label()).field("servo_count", n);
    w.field("blades", model().rotor.blades);
    calibration_json(w, c.calibration);
    w.object("neutral", [&] {
      w.numbers("phi_ref", s.phi_ref.phi.head(n)).numbers("pulse", s.phi_ref_pulse.head(n));
      w.field("collective", s.collective_at_neutral);
    });
    w.object("adjust", [&] {
      w.field("collective", c.bench.collective);
      w.numbers("pushrod", s.pushrod.head(n)).numbers("pushrod_change", s.pushrod_change.head(n));
      w.field("link", s.link).field("link_change", s.link_change);
      if (c.bench.thread_pitch > 0) {
        w.field("thread_pitch", c.bench.thread_pitch);
        w.numbers("pushrod_turns", s.pushrod_turns.head(n)).field("link_turns", s.link_turns);
      }
    });
    w.object("pulses", [&] {
      w.object("command", [&] {
        w.field("collective", s.command.collective).field("az0", s.command.az0).field("az90", s.command.az90);
        if (c.bench.harmonic)
          w.field("cyclic_lat", c.bench.harmonic_command.lateral).field("cyclic_lon", c.bench.harmonic_command.longitudinal);
      });
      w.object("adjusted", [&] {
        w.numbers("phi", s.phi_adjusted.phi.head(n)).numbers("pulse", s.pulse_adjusted.head(n));
      });
      w.object("described", [&] {
        w.field("status", status_id(s.described_status.error));
        if (s.described_ok) w.numbers("phi", s.phi_described.phi.head(n)).numbers("pulse", s.pulse_described.head(n));
      });
    });
    if (c.readings > 0)
      w.object("readings", [&] {
        w.field("needed", c.plan.needed).field("envelope_before", c.plan.envelope.empty() ? 0.0 : c.plan.envelope[0]);
        w.array("plan", [&] {
          for (const sw::SuggestedReading& r : c.plan.readings)
            w.object([&] {
              w.numbers("phi", r.phi.phi.head(n)).numbers("pulse", reading_pulses(c, r, n));
              const sw::PitchCommand<double>& k = r.command.command;
              w.array("command", [&] { w.value(k.collective).value(k.az0).value(k.az90); });
              w.field("blade", r.blade + 1).field("theta_t", r.theta_t).field("envelope", r.envelope);
            });
        });
      });
  });
  return w.take();
}

std::string setup_table(const SetupCommand& c, const sw::BenchSetup& s) {
  const int n = s.servo_count;
  const bool turns = c.bench.thread_pitch > 0;
  std::string t = "swash setup: " + mechanism_label() + " (" + std::to_string(n) + " servos)\n";
  t += "servo calibration: " + fixed(c.calibration.calibration.centre_us, 1) + " us at 0, " +
       fixed(c.calibration.calibration.us_per_rad * kDeg, 3) + " us/deg\n\n";
  t += "at servo neutral the plate is level at its design height with the servos at phi_ref;\n"
       "change the rods by the amounts below to make phi_ref 0 (+ lengthen, - shorten)";
  if (turns) t += ", turns for a " + fixed(c.bench.thread_pitch * 1e3, 3) + " mm thread pitch";
  t += ":\n\n";
  auto line = [&](std::vector<std::string> cells) {
    const int width[] = {14, 16, 16, 16, 12};
    std::string l;
    for (std::size_t k = 0; k < cells.size(); ++k) {
      std::string x = cells[k];
      if (k + 1 < cells.size()) x.resize(std::size_t(width[k]), ' ');
      l += x;
    }
    t += l + "\n";
  };
  line({"", "phi_ref (deg)", "trim pulse (us)", "rod change (mm)", turns ? "turns" : ""});
  for (int i = 0; i < n; ++i)
    line({"servo " + std::to_string(i + 1), fixed(s.phi_ref[i] / kDeg, 4), fixed(s.phi_ref_pulse[i], 1),
          fixed(s.pushrod_change[i] * 1e3, 3), turns ? fixed(s.pushrod_turns[i], 2) : ""});
  line({"pitch links", "", "", fixed(s.link_change * 1e3, 3), turns ? fixed(s.link_turns, 2) : ""});
  t += "\ncollective at servo neutral: " + fixed(s.collective_at_neutral / kDeg, 4) + " deg now, " +
       fixed(c.bench.collective / kDeg, 4) + " deg after the changes\n\n";
  t += "pulses for collective " + fixed(s.command.collective / kDeg, 3) + " deg, az0 " + fixed(s.command.az0 / kDeg, 3) +
       " deg, az90 " + fixed(s.command.az90 / kDeg, 3) + " deg:\n\n";
  line({"", "adjusted (us)", "as described (us)"});
  for (int i = 0; i < n; ++i)
    line({"servo " + std::to_string(i + 1), fixed(s.pulse_adjusted[i], 1),
          s.described_ok ? fixed(s.pulse_described[i], 1) : std::string(status_id(s.described_status.error))});
  if (c.readings > 0 && !c.plan.envelope.empty()) {
    t += "\npitch-gauge readings to calibrate (docs/calibration.md; swash calibrate --plan writes them as CSV):\n"
         "set the pulses (as described), turn the blade to the rotor azimuth, read its pitch; the 2-sigma pitch\n"
         "uncertainty over the envelope is " + fixed(c.plan.envelope[0] / kDeg, 4) + " deg before them\n\n";
    for (std::size_t k = 0; k < c.plan.readings.size(); ++k) {
      const sw::SuggestedReading& r = c.plan.readings[k];
      std::string l = "  " + std::to_string(k + 1) + ". pulses";
      const std::vector<double> p = reading_pulses(c, r, n);
      for (int i = 0; i < n; ++i) l += std::string(i ? ", " : " ") + fixed(p[std::size_t(i)], 1);
      l += " us, blade " + std::to_string(r.blade + 1) + " at rotor azimuth " + fixed(r.theta_t / kDeg, 1) +
           " deg: 2 sigma left " + fixed(r.envelope / kDeg, 4) + " deg";
      t += l + "\n";
    }
  }
  return without_final_newline(t);
}

void add_setup(CLI::App& root, Registry& registry) {
  CLI::App* sub = nullptr;
  auto c = new_command<SetupCommand>(root, sub, "setup",
      "Bench setup: the servo angles at neutral, the pushrod and pitch-link changes that level the plate and give "
      "the collective at servo neutral, and each servo's pulse for a command");
  sw::BenchOptions& b = c->bench;
  c->options.angle("collective", b.collective, "collective theta_0 wanted at servo neutral", Angle::pitch)
      .angle("command-collective", c->command_collective, "the pulses' command: collective (default: --collective)", Angle::pitch)
      .angle("az0", b.command.az0, "the pulses' command: pitch of blade 1 at azimuth 0 (with --az90)", Angle::pitch)
      .angle("az90", b.command.az90, "the pulses' command: pitch of blade 1 at azimuth 90 deg (with --az0)", Angle::pitch)
      .angle("cyclic-lat", b.harmonic_command.lateral, "the pulses' command, harmonic: roll cyclic, > 0 right disc down", Angle::pitch)
      .angle("cyclic-lon", b.harmonic_command.longitudinal, "the pulses' command, harmonic: pitch cyclic, > 0 nose up", Angle::pitch)
      .number("--thread-pitch", b.thread_pitch, "thread pitch of the rod ends, for turns", "mm", {0, 100, true}, 1e-3);
  add_calibration_options(c->options, c->calibration);
  sub->add_flag("--table", c->table, "print a table for people (deg, mm, turns, us) instead of the JSON report");
  c->options.count("--readings", c->readings,
                   "also plan N pitch-gauge readings for swash calibrate (as calibrate --plan N), with their pulses", 0,
                   200);
  registry.push_back({sub, [c] {
    c->options.parse();
    const bool three = c->options.given("--az0") || c->options.given("--az90");
    const bool harmonic = c->options.given("--cyclic-lat") || c->options.given("--cyclic-lon");
    if (three && harmonic)
      usage_error("give a three-point command (--az0, --az90) or a harmonic one (--cyclic-lat, --cyclic-lon), not both");
    if (three && !(c->options.given("--az0") && c->options.given("--az90")))
      usage_error("a three-point command needs both --az0 and --az90");
    sw::BenchOptions o = c->bench;
    const double t0 = c->options.given("--command-collective") ? c->command_collective : o.collective;
    o.harmonic = !three;
    o.harmonic_command.collective = t0;
    o.command.collective = t0;
    o.calibration = calibrations(c->calibration);
    c->bench = o;
    sw::BenchSetup s;
    check(sw::bench_setup(params(), o, s));
    if (c->readings > 0) check(guarded([&] { return sw::plan_readings(params(), sw::CalibrationOptions{}, c->readings, c->plan); }));
    return c->table ? setup_table(*c, s) : setup_json(*c, s);
  }});
}

// ------------------------------------------------------------ correction

struct CorrectionCommand {
  explicit CorrectionCommand(CLI::App& app) : options(app) {}
  StackOption stack;
  sw::CorrectionOptions correction;
  CalibrationOption calibration;
  std::string name = "swash_correction";
  OutOption out;
  bool progress = false;
  Uncertainty uncertainty;
  Options options;
};

bool c_identifier(const std::string& s) {
  if (s.empty() || s.size() > 40 || std::isdigit(static_cast<unsigned char>(s[0]))) return false;
  for (char ch : s)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_')) return false;
  return true;
}

std::string correction_json(const CorrectionCommand& c, const sw::CorrectionMap& m, const std::string& header) {
  const int n = m.servo_count;
  Json w;
  w.object([&] {
    w.field("command", "correction").field("stack", sw::to_string(m.stack)).field("mechanism", mechanism_label());
    w.field("servo_count", n);
    calibration_json(w, c.calibration);
    w.object("envelope", [&] { w.field("collective_max", m.collective_max).field("cyclic_max", m.cyclic_max); });
    w.field("degree", m.degree).field("terms", m.exponents.size());
    w.field("bound", m.bound_max + m.float_allowance).field("target", m.target).field("meets_target", m.meets_target);
    w.object("integer_pulses", [&] {
      w.field("placement", sw::stack_correction_placement(m.stack)).field("output", m.output_quantisation);
      w.field("input_gain", m.input_gain).field("input", m.input_quantisation);
      w.field("bound_at_placement", m.bound_at_placement).field("bound_fed_integer_pulses", m.bound_fed_integer_pulses);
    });
    w.numbers("bound_per_output", m.bound.head(n)).numbers("grid_error", m.grid_error.head(n));
    w.numbers("interpolation", m.interpolation.head(n)).field("float_allowance", m.float_allowance);
    w.numbers("linear_error", m.linear_error.head(n)).field("affine_residual", m.affine_residual);
    w.object("proof_grid", [&] {
      w.field("collective_steps", c.correction.collective_steps).field("cyclic_steps", c.correction.cyclic_steps);
      w.field("directions", c.correction.directions).field("points", m.grid_points);
      w.array("steps", [&] { w.value(m.step_collective).value(m.step_cyclic).value(m.step_direction); });
    });
    w.object("cost", [&] { w.field("multiplications", m.multiplications).field("additions", m.additions); });
    if (c.uncertainty.on) uncertainty_json(w, c.uncertainty.report, c.uncertainty.source, -1);
    w.numbers("servo_of_output", wiring(m.fit.best));
    w.object("input_map", [&] {
      w.array("M", [&] {
        for (int j = 0; j < n; ++j) w.numbers(m.M.row(j));
      });
      w.numbers("x0", m.x0.head(n));
    });
    w.object("linear_fit", [&] {
      w.field("variant", m.fit.variant).field("error_max", m.fit.at_best.error_max);
      w.field("error_rms", m.fit.at_best.error_rms);
      settings_json(w, m.fit.best);
    });
    if (c.out.given()) w.field("out", c.out.path);
    else w.field("header", header);
  });
  return w.take();
}

void add_correction(CLI::App& root, Registry& registry) {
  CLI::App* sub = nullptr;
  auto c = new_command<CorrectionCommand>(root, sub, "correction",
      "A correction map for a flight stack that keeps its linear mixer: per servo output, a polynomial from the "
      "stack's linear outputs to the exact arm angle, with its proved bound, as a C header");
  add_stack_option(*sub, c->stack);
  sw::CorrectionOptions& o = c->correction;
  add_stack_grid(c->options, o.fit.grid);
  add_calibration_options(c->options, c->calibration);
  c->options.count("--proof-collective-steps", o.collective_steps, "proof grid: collective values, both ends", 2, 1000)
      .count("--proof-cyclic-steps", o.cyclic_steps, "proof grid: cyclic magnitudes, both ends", 2, 1000)
      .count("--proof-directions", o.directions, "proof grid: directions", 4, 3600)
      .number("--target-deg", o.target, "the bound the map must meet (arm angle)", "deg", {0, 90, true}, kDeg)
      .count("--max-degree", o.max_degree, "highest polynomial degree tried", 1, 12);
  c->uncertainty.add(*sub, c->options);
  sub->add_option("--name", c->name, "the C function's name (a C identifier)");
  add_out_option(*sub, c->out, "write the C header to FILE, instead of header in the report");
  add_progress_options(*sub, c->progress);
  registry.push_back({sub, [c] {
    c->options.parse();
    const sw::FlightStack stack = parse_stack(c->stack);
    c->correction.fit.on_progress = fit_progress(c->progress, "correction");
    // Then each polynomial degree tried: "swash correction: degree 3 of at most 8: bound 0.0412 deg, above the
    // target 0.05 deg" (the last: "meets the target"), docs/cli.md "Progress".
    if (c->progress)
      c->correction.on_degree = [target = c->correction.target](int degree, int most, double bound) {
        std::fprintf(stderr, "swash correction: degree %d of at most %d: bound %.4f deg, %s %s deg\n", degree, most,
                     bound / kDeg, bound <= target ? "meets the target" : "above the target",
                     help_number(target / kDeg).c_str());
      };
    if (!c_identifier(c->name)) usage_error("--name: expected a C identifier, got '" + printable(c->name) + "'");
    std::string why;
    if (!sw::stack_supports(stack, model(), &why)) throw Failure(exit_unreachable, why);
    c->correction.fit.calibration = calibrations(c->calibration);
    TextOut out(c->out);
    sw::CorrectionMap m;
    c->uncertainty.prepare();
    check(sw::fit_correction(model(), stack, c->correction, m));
    if (c->uncertainty.on) {
      // The map delivers the exact mixer's angles (within its bound): their blade pitch over its envelope.
      sw::ToleranceOptions& to = c->uncertainty.options;
      to.envelope.collective_max = m.collective_max;
      to.envelope.cyclic_max = m.cyclic_max;
      to.envelope.collective_steps = c->correction.fit.grid.collective_steps;
      to.envelope.cyclic_steps = c->correction.fit.grid.cyclic_steps;
      to.envelope.directions = c->correction.fit.grid.directions;
      check(guarded([&] { return sw::analyse_tolerances(params(), to, c->uncertainty.report); }));
    }
    if (!m.meets_target) {
      char b[200];
      std::snprintf(b, sizeof b, "no polynomial of degree <= %d meets %.4g deg (degree %d: %.4g deg); raise --max-degree or --target-deg",
                    c->correction.max_degree, c->correction.target / kDeg, m.degree,
                    (m.bound_max + m.float_allowance) / kDeg);
      throw Failure(exit_unreachable, b);
    }
    const std::string header = sw::correction_header(m, mechanism_label(), c->name);
    if (out.to_stdout()) return without_final_newline(header);
    if (out.file) {
      out.file->write(header);
      out.file->commit();
    }
    return correction_json(*c, m, header);
  }});
}

// ------------------------------------------------------------ stack-params

// A number as the stacks' text writes it (shortest round trip), for the table.
std::string plain(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v == 0 ? 0.0 : v);
  return b;
}

// Every instance's default, once if they are all the same.
std::string defaults_text(const sw::stacks::ParamInfo& x) {
  bool same = true;
  for (double d : x.defaults) same = same && d == x.defaults.front();
  if (same) return plain(x.defaults.front());
  std::string s;
  for (std::size_t i = 0; i < x.defaults.size(); ++i) s += (i ? ", " : "") + plain(x.defaults[i]);
  return s;
}

std::string stack_params_json(sw::FlightStack stack, const sw::stacks::ParamList& list) {
  Json w;
  w.object([&] {
    w.field("command", "stack-params").field("stack", sw::to_string(stack));
    w.array("parameters", [&] {
      for (const sw::stacks::ParamInfo& x : list)
        w.object([&] {
          w.field("name", x.name).field("instances", x.instances).field("kind", sw::stacks::to_string(x.kind));
          w.field("member", x.member).field("unit", x.unit).field("si", x.si);
          w.field("min", x.lo).field("max", x.hi).numbers("defaults", x.defaults).field("meaning", x.meaning);
        });
    });
  });
  return w.take();
}

// A Markdown table (what docs/flight_stacks.md shows).
std::string stack_params_table(sw::FlightStack stack, const sw::stacks::ParamList& list) {
  std::string t = "| name | kind | unit | range | default | member | meaning |\n|---|---|---|---|---|---|---|\n";
  for (const sw::stacks::ParamInfo& x : list) {
    std::string member = x.member;
    if (member.rfind("p.", 0) == 0) member = member.substr(2);
    std::string name = "`" + x.name + "`";
    if (x.instances > 1) name += " (" + std::to_string(x.instances) + ")";
    t += "| " + name + " | " + sw::stacks::to_string(x.kind) + " | " + x.unit + " | " + plain(x.lo) + ".." +
         plain(x.hi) + " | " + defaults_text(x) + " | `" + member + "` | " + x.meaning + " |\n";
  }
  (void)stack;
  return without_final_newline(t);
}

void add_stack_params(CLI::App& root, Registry& registry) {
  CLI::App* sub = root.add_subcommand(
      "stack-params",
      "A flight stack's parameter table: each parameter's name ('#' its number), kind, unit and scale, range, "
      "default and the library's member");
  auto stack = std::make_shared<StackOption>();
  auto table = std::make_shared<bool>(false);
  add_stack_option(*sub, *stack);
  sub->add_flag("--table", *table, "print a Markdown table for people instead of the JSON report");
  registry.push_back({sub, [stack, table] {
    const sw::FlightStack s = parse_stack(*stack);
    const sw::stacks::ParamList list = sw::stacks::parameter_list(s);
    return *table ? stack_params_table(s, list) : stack_params_json(s, list);
  }});
}

}  // namespace

void register_stack(CLI::App& root, Registry& registry) {
  add_stack_fit(root, registry);
  add_setup(root, registry);
  add_correction(root, registry);
  add_stack_params(root, registry);
}

}  // namespace swash
