// tolerance and calibrate (docs/calibration.md, docs/cli.md "tolerance,
// calibrate"): how far the blade pitch the exact mixer delivers can be off
// because the description was measured, and the description estimated from
// pitch-gauge readings. Each is one library call (analysis/tolerance.hpp,
// analysis/calibration.hpp) on params(); JSON on stdout in SI units and
// radians, or a table for people (degrees, mm) with --format table.
// tolerance --plot FILE draws the contributions and the envelope's map with
// python3 -m swashplate.flight_plots; calibrate --out CAL.toml writes the
// calibrated description (io/params_file.hpp's writer) atomically.
#include <CLI/CLI.hpp>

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
#include "swashplate/analysis/calibration.hpp"
#include "swashplate/analysis/stack_fit.hpp"
#include "swashplate/analysis/tolerance.hpp"
#include "swashplate/core/constants.hpp"
#include "swashplate/io/params_file.hpp"
#include "swashplate/io/measured.hpp"
#include "swashplate/io/numbers.hpp"
#include "swashplate/io/read_file.hpp"

namespace swash {

namespace sw = swashplate;
using swashplate::kDeg;

namespace {

std::string pad(std::string s, std::size_t w) {
  if (s.size() < w) s.resize(w, ' ');
  return s + " ";
}

// A quantity's value for people: mm or deg, and the unit's label.
double human(const sw::MeasuredQuantity& q, double v) { return q.kind == sw::QuantityKind::length ? v * 1e3 : v / kDeg; }
const char* human_unit(const sw::MeasuredQuantity& q) { return q.kind == sw::QuantityKind::length ? "mm" : "deg"; }

// The options both commands share: --tol KEY=VALUE..., --spline-teeth, the envelope.
struct ToleranceArgs {
  std::vector<std::string> tol;
  sw::ToleranceDefaults defaults;
  sw::ToleranceEnvelope envelope;
  std::string format = "json";
};

void add_tolerance_args(CLI::App& sub, Options& o, ToleranceArgs& a) {
  sub.add_option("--tol", a.tol,
                 "a tolerance (half-width) by key, key name or kind: servo[2].rod=0.05mm, rod=0.05mm, length=0.2mm, "
                 "angle=1deg, neutral=0.5tooth (units m, mm, um, rad, deg, tooth; none: SI)")
      ->type_name("KEY=VALUE");
  o.count("--spline-teeth", a.defaults.spline_teeth, "teeth of the servo output spline (a neutral's tooth is 360/N deg)",
          4, 1000);
  o.number("--collective-max-deg", a.envelope.collective_max, "envelope collective +-MAX", "deg", {0, 90}, kDeg)
      .count("--collective-steps", a.envelope.collective_steps, "envelope collective values, both ends", 1, 1000)
      .number("--cyclic-max-deg", a.envelope.cyclic_max, "envelope cyclic magnitude 0..MAX", "deg", {0, 90}, kDeg)
      .count("--cyclic-steps", a.envelope.cyclic_steps, "envelope cyclic magnitudes, both ends", 1, 1000)
      .count("--directions", a.envelope.directions, "envelope cyclic directions, every 360/N deg", 1, 3600)
      .count("--azimuths", a.envelope.azimuths, "rotor azimuths per command, every 360/N deg", 1, 3600);
  o.choice("--format", a.format, {"json", "table"}, "json for machines, table for people (deg, mm)");
}

// One override: KEY's VALUE parsed with the unit of the quantities KEY names;
// `where` starts the message ("--tol servo[1].rod" or "FILE:LINE: tolerance.servo[1].rod").
sw::ToleranceOverride override_of(const std::vector<sw::MeasuredQuantity>& q, const sw::ToleranceDefaults& d,
                                  const std::string& key, const std::string& val, const std::string& where) {
  for (const sw::MeasuredQuantity& x : q) {
    if (key != x.key && key != x.name && key != sw::to_string(x.kind)) continue;
    try {
      return {key, sw::parse_tolerance_value(val, x.kind, d)};
    } catch (const std::invalid_argument& e) {
      usage_error(where + ": " + e.what());
    }
  }
  // No such quantity: the library names the keys this description has.
  try {
    sw::tolerances_for(q, d, {{key, 0}});
  } catch (const std::invalid_argument& e) {
    usage_error(where + ": " + e.what());
  }
  return {key, 0};
}

// The parameter file's [tolerance] table (none without --params); a file
// that cannot be read or a malformed table is a usage error.
std::vector<sw::ToleranceEntry> file_tolerance_entries() {
  std::vector<sw::ToleranceEntry> entries;
  if (params_file().empty()) return entries;
  std::string text, err;
  if (!sw::read_regular_file(params_file(), sw::kMaxParamsFileSize, text, err))
    usage_error(printable(params_file()) + ": " + err);
  sw::ParamsFileError perr;
  if (!sw::read_tolerance_table(text, params_file(), entries, perr)) usage_error(perr.what());
  return entries;
}

// The overrides: the file's [tolerance] entries, then --tol KEY=VALUE (later ones win).
std::vector<sw::ToleranceOverride> overrides(const ToleranceArgs& a, const std::vector<sw::ToleranceEntry>& entries) {
  const std::vector<sw::MeasuredQuantity> q = sw::measured_quantities(params());
  std::vector<sw::ToleranceOverride> out;
  for (const sw::ToleranceEntry& e : entries)
    out.push_back(override_of(q, a.defaults, e.key, e.value,
                              printable(params_file()) + ":" + std::to_string(e.line) + ": tolerance." + e.key));
  for (const std::string& t : a.tol) {
    const std::size_t eq = t.find('=');
    if (eq == std::string::npos || eq == 0)
      usage_error("--tol: expected KEY=VALUE (e.g. servo[1].rod=0.05mm), got '" + printable(t) + "'");
    const std::string key = t.substr(0, eq);
    out.push_back(override_of(q, a.defaults, key, t.substr(eq + 1), "--tol " + printable(key)));
  }
  return out;
}

void command_json(Json& w, const sw::PitchCommand<double>& c) {
  w.array([&] { w.value(c.collective).value(c.az0).value(c.az90); });
}

// ------------------------------------------------------------ tolerance

struct ToleranceCommand {
  explicit ToleranceCommand(CLI::App& app) : options(app) {}
  ToleranceArgs args;
  sw::ToleranceOptions opt;
  int seed = 1;
  int threads = 0;
  int plan_max = 60;
  std::string plot;
  CLI::Option* plot_option = nullptr;
  Options options;
};

std::string tolerance_json(const ToleranceCommand& c, const sw::ToleranceReport& r, const sw::ReadingPlan& plan) {
  Json w;
  const int ns = params().servo_count;
  auto point = [&](int p) {
    const sw::EnvelopePoint& pt = r.points[std::size_t(p)];
    w.object([&] {
      w.key("command");
      command_json(w, r.commands[std::size_t(pt.command)].command);
      w.field("theta_t", pt.theta_t);
    });
  };
  w.object([&] {
    w.field("command", "tolerance").field("mechanism", mechanism_label());
    w.field("servo_count", ns).field("blades", params().rotor.blades);
    const sw::ToleranceEnvelope& e = c.opt.envelope;
    w.object("envelope", [&] {
      w.field("collective_max", e.collective_max).field("collective_steps", e.collective_steps);
      w.field("cyclic_max", e.cyclic_max).field("cyclic_steps", e.cyclic_steps).field("directions", e.directions);
      w.field("azimuths", e.azimuths).field("commands", long(r.commands.size())).field("unreachable", r.unreachable);
      w.field("points", long(r.points.size()));
    });
    w.object("defaults", [&] {
      w.field("length", c.opt.defaults.length).field("angle", c.opt.defaults.angle);
      w.field("neutral", c.opt.defaults.neutral_teeth * c.opt.defaults.tooth());
      w.field("spline_teeth", c.opt.defaults.spline_teeth).field("distribution", "uniform");
    });
    w.field("target", r.target);
    w.array("quantities", [&] {
      for (const sw::QuantitySensitivity& q : r.quantities)
        w.object([&] {
          w.field("key", q.quantity.key).field("kind", sw::to_string(q.quantity.kind)).field("unit", q.quantity.unit);
          w.field("nominal", q.quantity.nominal).field("tolerance", q.tolerance);
          w.field("pitch_sensitivity", q.pitch_signed);
          w.key("worst_at");
          point(q.pitch_point);
          w.numbers("servo_sensitivity", q.servo);
          w.array("servo_worst_command", [&] {
            for (int s = 0; s < ns; ++s) command_json(w, r.commands[std::size_t(q.servo_command[std::size_t(s)])].command);
          });
          w.field("contribution", q.contribution).field("worst_case", q.worst_case).field("share", q.share);
          w.field("required", q.required).field("alone", q.alone);
        });
    });
    w.array("ranking", [&] {
      for (int i : r.ranking) w.value(r.quantities[std::size_t(i)].quantity.key);
    });
    w.field("dominant", r.dominant).field("to_improve", r.to_improve);
    w.object("uncertainty", [&] {
      w.field("worst_case", r.worst_case);
      w.key("worst_case_at");
      point(r.worst_case_point);
      w.field("rss", r.rss).field("rss_2sigma", 2 * r.rss);
      w.key("rss_at");
      point(r.rss_point);
      w.object("monte_carlo", [&] {
        w.field("samples", r.samples).field("seed", c.seed).field("failed", r.failed);
        w.field("sigma", r.mc_sigma).field("max_abs", r.mc_max);
        if (r.mc_point >= 0) {
          w.key("sigma_at");
          point(r.mc_point);
          w.field("sigma_at_rss_point", r.points[std::size_t(r.rss_point)].mc_sigma);
        }
      });
      w.numbers("servo_rss", r.servo_rss);
    });
    w.object("readings_needed", [&] {
      w.field("target", r.target).field("gauge", "zeroed exactly");
      w.key("count");
      if (plan.needed >= 0) w.value(plan.needed);
      else w.null();
      w.field("planned", long(plan.readings.size()));
      w.numbers("envelope", plan.envelope);
    });
    // The map: per command, the worst over the rotor azimuths.
    w.array("map", [&] {
      const std::size_t na = std::size_t(c.opt.envelope.azimuths);
      for (std::size_t k = 0; k < r.commands.size(); ++k) {
        double rss = 0, wc = 0, mc = 0;
        for (std::size_t j = 0; j < na; ++j) {
          const sw::EnvelopePoint& pt = r.points[k * na + j];
          rss = std::max(rss, pt.rss);
          wc = std::max(wc, pt.worst_case);
          mc = std::max(mc, pt.mc_sigma);
        }
        const sw::EnvelopeCommand& ec = r.commands[k];
        w.object([&] {
          w.field("collective", ec.collective).field("cyclic", ec.magnitude).field("direction", ec.direction);
          w.field("rss", rss).field("worst_case", wc).field("mc_sigma", mc);
        });
      }
    });
  });
  return w.take();
}

std::string tolerance_table(const ToleranceCommand& c, const sw::ToleranceReport& r, const sw::ReadingPlan& plan) {
  std::string t = "swash tolerance: " + mechanism_label() + " (" + std::to_string(params().servo_count) + " servos, " +
                  std::to_string(r.commands.size()) + " commands x " + std::to_string(c.opt.envelope.azimuths) +
                  " rotor azimuths)\n";
  t += "tolerances: lengths +-" + fixed(c.opt.defaults.length * 1e3, 3) + " mm, angles +-" +
       fixed(c.opt.defaults.angle / kDeg, 2) + " deg, neutrals +-" + fixed(c.opt.defaults.neutral_teeth, 2) +
       " tooth of " + std::to_string(c.opt.defaults.spline_teeth) + "T (" +
       fixed(c.opt.defaults.neutral_teeth * c.opt.defaults.tooth() / kDeg, 2) +
       " deg), uniform; overridden with --tol\n\n";
  t += "blade-pitch uncertainty of the exact mixer over the envelope (deg):\n";
  t += "  worst case (first order)   " + fixed(r.worst_case / kDeg, 4) + "\n";
  t += "  2 sigma, RSS               " + fixed(2 * r.rss / kDeg, 4) + "\n";
  if (r.samples > 0)
    t += "  2 sigma, Monte Carlo       " + fixed(2 * r.mc_sigma / kDeg, 4) + "  (" + std::to_string(r.samples) +
         " draws, seed " + std::to_string(c.seed) + ", largest error " + fixed(r.mc_max / kDeg, 4) + ")\n";
  t += "  servo angles, 1 sigma      ";
  for (double s : r.servo_rss) t += fixed(s / kDeg, 4) + " ";
  t.pop_back();
  t += "\n\n";
  t += pad("rank", 5) + pad("quantity", 31) + pad("tolerance", 12) + pad("d pitch / d q", 16) + pad("2 sigma (deg)", 14) +
       pad("share", 7) + "for " + fixed(r.target / kDeg, 3) + " deg\n";
  const std::size_t shown = std::min<std::size_t>(r.ranking.size(), std::max<std::size_t>(10, std::size_t(r.to_improve)));
  for (std::size_t k = 0; k < shown; ++k) {
    const sw::QuantitySensitivity& q = r.quantities[std::size_t(r.ranking[k])];
    const bool len = q.quantity.kind == sw::QuantityKind::length;
    t += pad(std::to_string(k + 1), 5) + pad(q.quantity.key, 31) +
         pad(fixed(human(q.quantity, q.tolerance), len ? 3 : 2) + " " + human_unit(q.quantity), 12) +
         pad(fixed(len ? q.pitch_signed / kDeg * 1e-3 : q.pitch_signed, 4) + (len ? " deg/mm" : " deg/deg"), 16) +
         pad(fixed(q.contribution / kDeg, 4), 14) + pad(fixed(100 * q.share, 1) + "%", 7) +
         (q.required < q.tolerance ? fixed(human(q.quantity, q.required), len ? 4 : 3) + " " + human_unit(q.quantity)
                                   : std::string("as is")) +
         "\n";
  }
  if (shown < r.ranking.size()) t += "(" + std::to_string(r.ranking.size() - shown) + " more in the JSON)\n";
  t += "\n" + std::to_string(r.dominant) + " quantities explain 90% of the variance; ";
  if (plan.needed > 0)
    t += std::to_string(plan.needed) + " pitch-gauge readings (swash calibrate, a gauge zeroed exactly) bring the 2 sigma below " +
         fixed(r.target / kDeg, 3) + " deg";
  else if (plan.needed == 0)
    t += "the 2 sigma is already below " + fixed(r.target / kDeg, 3) + " deg";
  else
    t += std::to_string(plan.readings.size()) + " planned readings (a gauge zeroed exactly) leave " +
         fixed((plan.envelope.empty() ? 0 : plan.envelope.back()) / kDeg, 4) + " deg (2 sigma)";
  return t;
}

void add_tolerance(CLI::App& root, Registry& registry) {
  CLI::App* sub = nullptr;
  auto c = new_command<ToleranceCommand>(root, sub, "tolerance",
      "How far the exact mixer's blade pitch can be off because the description was measured: each measured "
      "quantity's sensitivity, the worst-case, RSS and Monte-Carlo pitch uncertainty, and what to measure better");
  add_tolerance_args(*sub, c->options, c->args);
  c->options.number("--target-deg", c->opt.target, "the 2-sigma pitch accuracy wanted", "deg", {0, 90, true}, kDeg)
      .count("--samples", c->opt.samples, "Monte-Carlo draws (0: none)", 0, 1000000)
      .count("--seed", c->seed, "Monte-Carlo seed", 0, 2147483647)
      .count("--max-readings", c->plan_max, "readings to plan at most for the target", 0, 1000)
      .count("--threads", c->threads, "worker threads (0: all cores)", 0, 64);
  c->plot_option = add_plot_option(*sub, c->plot, "the contributions and the envelope's map");
  registry.push_back({sub, [c] {
    c->options.parse();
    const bool plotting = c->plot_option->count() > 0;
    std::string ext;
    if (plotting) ext = plot_format(c->plot);
    c->opt.defaults = c->args.defaults;
    c->opt.envelope = c->args.envelope;
    c->opt.overrides = overrides(c->args, file_tolerance_entries());
    c->opt.seed = std::uint64_t(c->seed);
    c->opt.threads.threads = unsigned(c->threads);
    std::unique_ptr<AtomicFile> plot;
    if (plotting) plot = std::make_unique<AtomicFile>(c->plot, "--plot");
    sw::ToleranceReport r;
    check(guarded([&] { return sw::analyse_tolerances(params(), c->opt, r); }));
    sw::CalibrationOptions co;
    co.defaults = c->opt.defaults;
    co.overrides = c->opt.overrides;
    co.envelope = c->opt.envelope;
    co.target = c->opt.target;
    co.gauge_offset = false;  // the plan's best case: a gauge zeroed exactly
    sw::ReadingPlan plan;
    check(guarded([&] { return sw::plan_readings(params(), co, c->plan_max, plan); }));
    const std::string json = tolerance_json(*c, r, plan);
    if (plot) {
      draw_flight_plot("tolerance", json, plot->temporary(), ext);
      plot->commit();
    }
    return c->args.format == "table" ? tolerance_table(*c, r, plan) : json;
  }});
}

// ------------------------------------------------------------ calibrate

// The readings file: CSV with a header; columns phi1..phiN (rad) or
// phi1_deg..phiN_deg, or with a stack (`stack`) the stack's inputs in its own
// units (stack_input_columns), pitch (rad) or pitch_deg, optional blade
// (1-based) and theta_t (rad) or theta_t_deg. Blank lines and lines starting
// with '#' are skipped. A stack's inputs become servo angles by its law, as
// the firmware computes them (stack_input_angles: ArduPilot's integer
// pulses, the wiring, the servos' calibration).
struct ReadingSource {
  int servos = 3, blades = 2;
  const sw::StackSetup* stack = nullptr;
  long limited = 0;  // readings where one of the stack's limits acted
};

// The columns naming a stack's inputs (roll, pitch, collective or thrust;
// "_in" keeps them apart from the gauge's pitch).
std::array<std::string, 3> stack_input_columns(sw::FlightStack s) {
  return {"roll_in", "pitch_in", s == sw::FlightStack::px4 ? "thrust_in" : "collective_in"};
}

// The units of those columns, for people.
std::string stack_input_units(sw::FlightStack s) {
  switch (s) {
    case sw::FlightStack::ardupilot: return "roll and pitch in [-1, 1], collective in [0, 1]";
    case sw::FlightStack::px4: return "roll and pitch in [-1, 1], thrust in [0, 1]";
    case sw::FlightStack::rotorflight: return "SR, SP and SC, 1.0 = 1000 mixer units";
  }
  return {};
}

class ReadingsFile {
 public:
  ReadingsFile(const std::string& path, ReadingSource& src)
      : path_(path), src_(src), col_phi_(std::size_t(src.servos), -1), scale_phi_(std::size_t(src.servos), 1.0) {}

  std::vector<sw::PitchReading> read() {
    std::string text, err;
    if (!sw::read_regular_file(path_, std::size_t(1) << 24, text, err))
      usage_error("--readings: " + printable(path_) + ": " + err);
    std::vector<sw::PitchReading> out;
    std::size_t pos = 0;
    while (pos <= text.size()) {
      const std::size_t nl = text.find('\n', pos);
      std::string line = text.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos);
      pos = nl == std::string::npos ? text.size() + 1 : nl + 1;
      ++line_no_;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      const std::size_t first = line.find_first_not_of(" \t");
      if (first == std::string::npos || line[first] == '#') continue;
      const std::vector<std::string> f = cells(line);
      if (!header_) header(f);
      else out.push_back(row(f));
    }
    if (!header_) usage_error("--readings: " + printable(path_) + " has no header line");
    if (out.empty()) usage_error("--readings: " + printable(path_) + " has no readings");
    return out;
  }

 private:
  [[noreturn]] void fail(const std::string& m) const {
    usage_error(printable(path_) + ":" + std::to_string(line_no_) + ": " + m);
  }

  // The comma-separated cells of a line, blanks around each trimmed.
  static std::vector<std::string> cells(const std::string& line) {
    std::vector<std::string> f;
    std::size_t s = 0;
    for (;;) {
      const std::size_t c = line.find(',', s);
      std::string cell = line.substr(s, c == std::string::npos ? std::string::npos : c - s);
      const std::size_t a = cell.find_first_not_of(" \t"), b = cell.find_last_not_of(" \t");
      f.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
      if (c == std::string::npos) return f;
      s = c + 1;
    }
  }

  // The servo columns: phiN / phiN_deg, or a stack's inputs.
  bool servo_column(const std::string& h, std::size_t k) {
    if (src_.stack) {
      const std::array<std::string, 3> names = stack_input_columns(src_.stack->stack());
      for (std::size_t i = 0; i < 3; ++i)
        if (h == names[i]) {
          if (col_in_[i] >= 0) fail("column " + h + " given twice");
          col_in_[i] = int(k);
          return true;
        }
      if (h.starts_with("phi"))
        fail("column " + printable(h) + ": with --stack the readings give the stack's inputs " + names[0] + ", " +
             names[1] + " and " + names[2] + ", not servo angles");
      return false;
    }
    for (int i = 0; i < src_.servos; ++i) {
      const std::string n = "phi" + std::to_string(i + 1);
      if (h == n || h == n + "_deg") {
        if (col_phi_[std::size_t(i)] >= 0) fail("column " + n + " given twice");
        col_phi_[std::size_t(i)] = int(k);
        scale_phi_[std::size_t(i)] = h == n ? 1.0 : kDeg;
        return true;
      }
    }
    return false;
  }

  std::string expected_columns() const {
    std::string servo = "phi1..phi" + std::to_string(src_.servos) + " or phi1_deg..";
    if (src_.stack) {
      const std::array<std::string, 3> names = stack_input_columns(src_.stack->stack());
      servo = names[0] + ", " + names[1] + ", " + names[2];
    }
    return servo + ", pitch or pitch_deg, blade, theta_t or theta_t_deg";
  }

  void header(const std::vector<std::string>& f) {
    header_ = true;
    columns_ = f.size();
    for (std::size_t k = 0; k < f.size(); ++k) {
      const std::string& h = f[k];
      bool known = servo_column(h, k);
      if (h == "pitch" || h == "pitch_deg") {
        if (col_pitch_ >= 0) fail("column pitch given twice");
        col_pitch_ = int(k), scale_pitch_ = h == "pitch" ? 1.0 : kDeg, known = true;
      }
      if (h == "theta_t" || h == "theta_t_deg") {
        if (col_tt_ >= 0) fail("column theta_t given twice");
        col_tt_ = int(k), scale_tt_ = h == "theta_t" ? 1.0 : kDeg, known = true;
      }
      if (h == "blade") col_blade_ = int(k), known = true;
      if (!known) fail("unknown column '" + printable(h) + "' (expected " + expected_columns() + ")");
    }
    if (src_.stack) {
      const std::array<std::string, 3> names = stack_input_columns(src_.stack->stack());
      for (std::size_t i = 0; i < 3; ++i)
        if (col_in_[i] < 0)
          fail("no column " + names[i] + ": with --stack " + std::string(sw::to_string(src_.stack->stack())) +
               " each reading gives the stack's inputs " + names[0] + ", " + names[1] + " and " + names[2] + " (" +
               stack_input_units(src_.stack->stack()) + ")");
    } else {
      for (int i = 0; i < src_.servos; ++i)
        if (col_phi_[std::size_t(i)] < 0)
          fail("no column phi" + std::to_string(i + 1) + " (or phi" + std::to_string(i + 1) +
               "_deg): this mechanism has " + std::to_string(src_.servos) + " servos");
    }
    if (col_pitch_ < 0) fail("no column pitch (or pitch_deg)");
  }

  double num(const std::vector<std::string>& f, int k, const char* what) const {
    double v;
    if (!sw::parse_number(f[std::size_t(k)], v) || !std::isfinite(v))
      fail(std::string(what) + ": expected a number, got '" + printable(f[std::size_t(k)]) + "'");
    return v;
  }

  // The servo angles of a row: its phi columns, or the stack's law on its inputs.
  void servo_angles(const std::vector<std::string>& f, sw::PitchReading& r) {
    if (!src_.stack) {
      for (int i = 0; i < src_.servos; ++i) {
        r.phi[i] = num(f, col_phi_[std::size_t(i)], "phi") * scale_phi_[std::size_t(i)];
        if (std::fabs(r.phi[i]) > sw::kPi) fail("a servo angle beyond +-180 deg (degrees in a rad column? use phiN_deg)");
      }
      return;
    }
    const std::array<std::string, 3> names = stack_input_columns(src_.stack->stack());
    const sw::StackInputs in{num(f, col_in_[0], names[0].c_str()), num(f, col_in_[1], names[1].c_str()),
                             num(f, col_in_[2], names[2].c_str())};
    bool limited = false;
    sw::stack_input_angles(*src_.stack, in, r.phi, &limited);
    if (limited) ++src_.limited;
    for (int i = 0; i < src_.servos; ++i)
      if (!std::isfinite(r.phi[i]) || std::fabs(r.phi[i]) > sw::kPi)
        fail("the stack's law turns these inputs into servo " + std::to_string(i + 1) +
             " angle beyond +-180 deg (check --us-per-rad and --center-us)");
  }

  sw::PitchReading row(const std::vector<std::string>& f) {
    if (f.size() != columns_) fail(std::to_string(f.size()) + " fields, the header has " + std::to_string(columns_));
    sw::PitchReading r;
    servo_angles(f, r);
    r.pitch = num(f, col_pitch_, "pitch") * scale_pitch_;
    if (std::fabs(r.pitch) > sw::kPi / 2) fail("a pitch beyond +-90 deg (degrees in a rad column? use pitch_deg)");
    if (col_tt_ >= 0) r.theta_t = num(f, col_tt_, "theta_t") * scale_tt_;
    if (col_blade_ >= 0) {
      const double b = num(f, col_blade_, "blade");
      if (b != std::floor(b) || b < 1 || b > src_.blades)
        fail("blade: expected a whole number in [1, " + std::to_string(src_.blades) + "], got '" +
             printable(f[std::size_t(col_blade_)]) + "'");
      r.blade = int(b) - 1;
    }
    return r;
  }

  const std::string& path_;
  ReadingSource& src_;
  std::vector<int> col_phi_;
  std::vector<double> scale_phi_;
  std::array<int, 3> col_in_{-1, -1, -1};
  int col_pitch_ = -1, col_blade_ = -1, col_tt_ = -1;
  double scale_pitch_ = 1, scale_tt_ = 1;
  std::size_t columns_ = 0;
  bool header_ = false;
  int line_no_ = 0;
};

struct CalibrateCommand {
  explicit CalibrateCommand(CLI::App& app) : options(app) {}
  ToleranceArgs args;
  sw::CalibrationOptions opt;
  std::string readings;
  std::vector<std::string> fit;
  double servo_step = 0;
  bool no_gauge = false;
  int plan = 0, bench = -1;
  CLI::Option* readings_option = nullptr;
  // --stack S [--settings FILE]: readings given as the stack's inputs.
  StackOption stack;
  std::string settings;
  CalibrationOption calibration;
  CLI::Option* settings_option = nullptr;
  sw::StackSetup setup;
  std::string setup_source;
  ReadingSource source;
  std::vector<sw::PitchReading> read;  // the readings as read (servo angles)
  OutOption out;
  Options options;
};

// The stack the readings' inputs go through: the settings of --settings FILE
// on the stack's defaults for this helicopter (their wiring unless the file
// has stack-fit's wiring comment), or stack-fit's best settings without it;
// the servos' calibration of --us-per-rad and --center-us.
void reading_stack(CalibrateCommand& c) {
  const sw::FlightStack stack = parse_stack(c.stack);
  std::string why;
  if (!sw::stack_supports(stack, model(), &why)) throw Failure(exit_unreachable, why);
  sw::StackFitOptions fo;
  fo.calibration = calibrations(c.calibration);
  sw::StackFit f;
  check(guarded([&] { return sw::fit_stack(model(), stack, fo, f); }));
  if (c.settings_option->count() == 0) {
    c.setup = f.best;
    c.setup_source = "stack-fit's best settings (" + f.variant + ")";
    return;
  }
  c.setup = read_stack_settings("--settings", c.settings, f.defaults, params().servo_count);
  c.setup_source = c.settings;
}

void stack_json(Json& w, const CalibrateCommand& c) {
  w.object("stack", [&] {
    w.field("name", sw::to_string(c.setup.stack())).field("settings", c.setup_source);
    std::vector<double> wiring;
    for (int j = 0; j < c.setup.servo_count; ++j) wiring.push_back(c.setup.servo_of_output[std::size_t(j)] + 1);
    w.numbers("servo_of_output", wiring);
    calibration_json(w, c.calibration);
    w.field("limited", c.source.limited);
  });
}

// A planned or suggested reading; through a stack, also its `inputs`.
void suggestion_json(Json& w, const sw::SuggestedReading& s, int servos, const sw::StackInputs* in = nullptr) {
  w.object([&] {
    if (in) w.array("inputs", [&] { w.value(in->roll).value(in->pitch).value(in->collective); });
    w.key("command");
    command_json(w, s.command.command);
    w.field("collective", s.command.collective).field("cyclic", s.command.magnitude);
    w.field("direction", s.command.direction);
    std::vector<double> phi;
    for (int i = 0; i < servos; ++i) phi.push_back(s.phi[i]);
    w.numbers("phi", phi);
    w.field("blade", s.blade + 1).field("theta_t", s.theta_t).field("sd", s.sd).field("envelope_after", s.envelope);
  });
}

std::string suggestion_text(const sw::SuggestedReading& s, int servos) {
  std::string t = "servos";
  for (int i = 0; i < servos; ++i) t += (i ? ", " : " ") + fixed(s.phi[i] / kDeg, 3);
  t += " deg (collective " + fixed(s.command.collective / kDeg, 2) + " deg, cyclic " +
       fixed(s.command.magnitude / kDeg, 2) + " deg toward " + fixed(s.command.direction / kDeg, 1) +
       " deg), blade " + std::to_string(s.blade + 1) + " at rotor azimuth " + fixed(s.theta_t / kDeg, 1) +
       " deg: 2 sigma left " + fixed(s.envelope / kDeg, 4) + " deg";
  return t;
}

// A reading's stack inputs for people: "roll_in R, pitch_in P, collective_in C: ".
std::string inputs_text(const sw::StackSetup& stack, const sw::StackInputs& in) {
  const std::array<std::string, 3> n = stack_input_columns(stack.stack());
  auto input = [](double v) { return fixed(std::fabs(v) < 5e-5 ? 0.0 : v, 4); };  // no "-0.0000"
  return n[0] + " " + input(in.roll) + ", " + n[1] + " " + input(in.pitch) + ", " + n[2] + " " + input(in.collective) +
         ": ";
}

// An unknown of the fit by its index: an estimate's key, or the gauge offset after them.
std::string unknown_key(const sw::CalibrationResult& r, int i) {
  return std::size_t(i) < r.estimates.size() ? r.estimates[std::size_t(i)].quantity.key : "gauge_offset";
}

std::string calibrate_json(const CalibrateCommand& c, const sw::CalibrationResult& r) {
  Json w;
  const int ns = params().servo_count;
  w.object([&] {
    w.field("command", "calibrate").field("mechanism", mechanism_label()).field("readings_file", c.readings);
    if (c.source.stack) stack_json(w, c);
    w.field("servo_count", ns).field("readings", long(r.readings.size())).field("outliers", r.outliers);
    w.field("noise", c.opt.noise).field("servo_noise", c.opt.servo_noise);
    w.object("solver", [&] {
      w.field("name", "ceres").field("iterations", r.iterations).field("termination", r.termination);
    });
    w.array("estimates", [&] {
      for (const sw::CalibrationEstimate& e : r.estimates)
        w.object([&] {
          w.field("key", e.quantity.key).field("unit", e.quantity.unit).field("nominal", e.quantity.nominal);
          w.field("tolerance", e.tolerance).field("prior_sd", e.prior_sd);
          w.field("delta", e.delta).field("value", e.quantity.nominal + e.delta).field("sd", e.sd);
          w.field("determined", e.determined);
        });
    });
    w.object("gauge_offset", [&] {
      w.field("fitted", r.gauge_fitted).field("value", r.gauge_offset).field("sd", r.gauge_sd);
    });
    w.array("correlation", [&] {
      const std::size_t n = r.estimates.size();
      for (std::size_t a = 0; a < n; ++a)
        w.array([&] {
          for (std::size_t b = 0; b < n; ++b) w.value(r.correlation[a * n + b]);
        });
    });
    w.object("identifiability", [&] {
      w.field("rank", r.rank).field("unknowns", r.unknowns).field("condition", r.condition);
      w.numbers("singular_values", r.singular_values);
      w.array("indistinguishable", [&] {
        for (const std::vector<int>& g : r.indistinguishable)
          w.array([&] {
            for (int i : g) w.value(unknown_key(r, i));
          });
      });
      w.array("undetermined", [&] {
        for (int i : r.undetermined) w.value(r.estimates[std::size_t(i)].quantity.key);
      });
    });
    w.field("rms", r.rms).field("chi2", r.chi2);
    w.array("residuals", [&] {
      for (std::size_t j = 0; j < r.readings.size(); ++j) {
        const sw::ReadingFit& f = r.readings[j];
        w.object([&] {
          w.field("reading", long(j + 1)).field("nominal", f.nominal).field("predicted", f.predicted);
          w.field("residual", f.residual).field("sigma", f.sigma).field("z", f.z).field("outlier", f.outlier);
          if (c.source.stack) {
            // The servo angles the stack's law gave the reading's inputs.
            std::vector<double> phi;
            for (int i = 0; i < ns; ++i) phi.push_back(c.read[j].phi[i]);
            w.numbers("phi", phi);
          }
        });
      }
    });
    w.object("uncertainty", [&] {
      w.field("before", r.envelope_prior).field("after", r.envelope_posterior);
    });
    w.array("suggestions", [&] {
      for (const sw::SuggestedReading& s : r.suggestions) {
        // Through a stack: the inputs its interpretation gives the suggested command.
        const sw::StackInputs in = c.source.stack ? sw::stack_inputs(*c.source.stack, s.command.command) : sw::StackInputs{};
        suggestion_json(w, s, ns, c.source.stack ? &in : nullptr);
      }
    });
    if (c.out.given()) w.field("out", c.out.path);
  });
  return w.take();
}

std::string calibrate_table(const CalibrateCommand& c, const sw::CalibrationResult& r) {
  const int ns = params().servo_count;
  long used = long(r.readings.size()) - r.outliers;
  std::string t = "swash calibrate: " + mechanism_label() + " from " + std::to_string(r.readings.size()) +
                  " readings of " + c.readings + " (" + std::to_string(r.outliers) + " flagged as outliers, " +
                  std::to_string(used) + " fitted; Ceres, " + std::to_string(r.iterations) + " iterations, " +
                  r.termination + ")\n";
  t += "residual RMS " + fixed(r.rms / kDeg, 4) + " deg (gauge noise " + fixed(c.opt.noise / kDeg, 3) + " deg); " +
       std::to_string(r.rank) + " of " + std::to_string(r.unknowns) +
       " directions determined better than the tolerances\n";
  if (r.gauge_fitted)
    t += "gauge zero offset " + fixed(r.gauge_offset / kDeg, 4) + " +- " + fixed(r.gauge_sd / kDeg, 4) + " deg\n";
  t += "blade-pitch uncertainty over the envelope (2 sigma): " + fixed(r.envelope_prior / kDeg, 4) + " deg before, " +
       fixed(r.envelope_posterior / kDeg, 4) + " deg after\n\n";
  t += pad("quantity", 31) + pad("nominal", 12) + pad("estimate", 12) + pad("change", 12) + pad("sd", 10) + "tolerance\n";
  for (const sw::CalibrationEstimate& e : r.estimates) {
    if (!e.determined) continue;
    const sw::MeasuredQuantity& q = e.quantity;
    const int d = q.kind == sw::QuantityKind::length ? 3 : 3;
    t += pad(q.key, 31) + pad(fixed(human(q, q.nominal), d), 12) + pad(fixed(human(q, q.nominal + e.delta), d), 12) +
         pad(fixed(human(q, e.delta), 4), 12) + pad(fixed(human(q, e.sd), 4), 10) + fixed(human(q, e.tolerance), 3) +
         " " + human_unit(q) + "\n";
  }
  if (!r.undetermined.empty()) {
    t += "not determined by these readings (still within their tolerances):";
    for (int i : r.undetermined) t += " " + r.estimates[std::size_t(i)].quantity.key;
    t += "\n";
  }
  for (const std::vector<int>& g : r.indistinguishable) {
    t += "cannot be told apart (only their combination is determined):";
    for (int i : g) t += " " + unknown_key(r, i);
    t += "\n";
  }
  for (std::size_t j = 0; j < r.readings.size(); ++j)
    if (r.readings[j].outlier)
      t += "reading " + std::to_string(j + 1) + " flagged, not fitted: " + fixed(r.readings[j].residual / kDeg, 3) +
           " deg from the prediction (" + fixed(r.readings[j].z, 1) + " sigma)\n";
  if (!r.suggestions.empty()) {
    t += "\nnext readings that would help most:\n";
    for (std::size_t k = 0; k < r.suggestions.size(); ++k)
      t += "  " + std::to_string(k + 1) + ". " +
           (c.source.stack ? inputs_text(*c.source.stack, sw::stack_inputs(*c.source.stack, r.suggestions[k].command.command))
                           : std::string()) +
           suggestion_text(r.suggestions[k], ns) + "\n";
  }
  if (c.out.given()) t += "\ncalibrated description written to " + c.out.path + "\n";
  t.pop_back();
  return t;
}

// calibrate --plan N --out R.csv [--bench SEED]: the readings to take, as
// the CSV calibrate reads (pitch_deg empty, or a synthetic bench's).
std::string plan_readings_file(const CalibrateCommand& c) {
  const int ns = params().servo_count;
  AtomicFile file(c.out.path, "--out");
  sw::ReadingPlan plan;
  check(guarded([&] { return sw::plan_readings(params(), c.opt, c.plan, plan); }));
  // Through a stack: each planned command as the stack's inputs (its
  // interpretation of a pitch command), and the servo angles its law gives them.
  const sw::StackSetup* stack = c.source.stack;
  std::vector<sw::StackInputs> inputs;
  if (stack)
    for (sw::SuggestedReading& s : plan.readings) {
      inputs.push_back(sw::stack_inputs(*stack, s.command.command));
      sw::stack_input_angles(*stack, inputs.back(), s.phi);
    }
  sw::SyntheticBench bench;
  const bool with_bench = c.bench >= 0;
  if (with_bench)
    check(guarded([&] {
      return sw::synthetic_bench(params(), plan.readings, c.opt, c.servo_step, std::uint64_t(c.bench), bench);
    }));
  std::string csv = "# readings for swash calibrate on " + mechanism_label() +
                    (stack ? ": give the flight controller these inputs (" + c.setup_source + ")"
                           : std::string(": set the servo angles")) +
                    ", turn blade `blade` to rotor azimuth theta_t_deg, read the gauge into pitch_deg\n";
  if (with_bench) csv += "# synthetic bench, seed " + std::to_string(c.bench) + ": pitch_deg simulated\n";
  if (stack)
    for (const std::string& n : stack_input_columns(stack->stack())) csv += n + ",";
  else
    for (int i = 0; i < ns; ++i) csv += "phi" + std::to_string(i + 1) + "_deg,";
  csv += "blade,theta_t_deg,pitch_deg\n";
  for (std::size_t k = 0; k < plan.readings.size(); ++k) {
    const sw::SuggestedReading& s = plan.readings[k];
    const sw::ServoAngles<double>& phi = with_bench ? bench.readings[k].phi : s.phi;
    if (stack)  // exactly: the law reads them back to the same pulses
      csv += format_number(inputs[k].roll) + "," + format_number(inputs[k].pitch) + "," +
             format_number(inputs[k].collective) + ",";
    else  // 1e-4 deg: far below the gauge's noise and any servo's step.
      for (int i = 0; i < ns; ++i) csv += fixed(phi[i] / kDeg, 4) + ",";
    csv += std::to_string(s.blade + 1) + "," + fixed(s.theta_t / kDeg, 4) + ",";
    if (with_bench) csv += fixed(bench.readings[k].pitch / kDeg, 4);
    csv += "\n";
  }
  file.write(csv);
  Json w;
  w.object([&] {
    w.field("command", "calibrate").field("mechanism", mechanism_label()).field("plan", long(plan.readings.size()));
    if (stack) stack_json(w, c);
    w.field("target", c.opt.target);
    w.key("needed");
    if (plan.needed >= 0) w.value(plan.needed);
    else w.null();
    w.numbers("envelope", plan.envelope);
    w.array("readings", [&] {
      for (std::size_t k = 0; k < plan.readings.size(); ++k)
        suggestion_json(w, plan.readings[k], ns, stack ? &inputs[k] : nullptr);
    });
    if (with_bench)
      w.object("bench", [&] {
        w.field("seed", c.bench).field("gauge_offset", bench.gauge_offset).field("servo_step", c.servo_step);
        const std::vector<sw::MeasuredQuantity> q = sw::measured_quantities(params());
        w.array("truth", [&] {
          for (std::size_t i = 0; i < q.size(); ++i)
            w.object([&] { w.field("key", q[i].key).field("delta", bench.delta[i]); });
        });
      });
    w.field("out", c.out.path);
  });
  file.commit();
  if (c.args.format == "json") return w.take();
  std::string t = "swash calibrate --plan: " + std::to_string(plan.readings.size()) + " readings on " +
                  mechanism_label() + " written to " + c.out.path + "\n";
  t += "2-sigma blade-pitch uncertainty over the envelope: " + fixed(plan.envelope.front() / kDeg, 4) +
       " deg before the readings";
  if (plan.needed >= 0) t += ", below " + fixed(c.opt.target / kDeg, 3) + " deg after " + std::to_string(plan.needed);
  else t += ", " + fixed(plan.envelope.back() / kDeg, 4) + " deg after all of them";
  t += "\n";
  for (std::size_t k = 0; k < plan.readings.size(); ++k) {
    t += "  " + std::to_string(k + 1) + ". ";
    if (stack) t += inputs_text(*stack, inputs[k]);
    t += suggestion_text(plan.readings[k], ns) + "\n";
  }
  t.pop_back();
  return t;
}

void add_calibrate(CLI::App& root, Registry& registry) {
  CLI::App* sub = nullptr;
  auto c = new_command<CalibrateCommand>(root, sub, "calibrate",
      "Estimate the measured quantities, the servo neutrals and the gauge's zero from pitch-gauge readings (Ceres, "
      "the tolerances as priors), with their uncertainty, the outliers and the next readings to take");
  c->readings_option = sub->add_option("--readings", c->readings,
                                       "CSV: phi1..phiN (rad) or phi1_deg.. (with --stack: the stack's inputs), pitch "
                                       "(rad) or pitch_deg, optional blade (1-based) and theta_t or theta_t_deg")
                           ->type_name("FILE.csv");
  add_stack_option(*sub, c->stack, false);
  c->settings_option =
      sub->add_option("--settings", c->settings,
                      "with --stack: the stack's settings file (as stack-fit --out writes it; default: stack-fit's "
                      "best settings)")
          ->type_name("FILE");
  add_calibration_options(c->options, c->calibration);
  add_out_option(*sub, c->out,
                 "the calibrated description (TOML); with --plan, the readings to take (CSV, pitch_deg to fill in)",
                 false);
  add_tolerance_args(*sub, c->options, c->args);
  sub->add_option("--fit", c->fit, "estimate only these quantities (keys, key names or kinds; default: all)")
      ->type_name("KEY");
  sub->add_flag("--no-gauge-offset", c->no_gauge, "do not estimate the gauge's zero offset (a gauge zeroed on the hub)");
  c->options.number("--noise-deg", c->opt.noise, "the gauge's standard deviation", "deg", {0, 90, true}, kDeg)
      .number("--servo-step-deg", c->servo_step, "the servos' angle step (quantisation; 0: none)", "deg", {0, 90}, kDeg)
      .number("--gauge-prior-deg", c->opt.gauge_offset_prior, "standard deviation of the gauge's zero before the readings (zeroed on the hub's flat)",
              "deg", {0, 90, true}, kDeg)
      .number("--outlier-sigma", c->opt.outlier_sigma, "a reading this many sigma off every geometry is an outlier", "",
              {0, 1e6, true})
      .count("--suggestions", c->opt.suggestions, "next readings to suggest", 0, 100)
      .count("--max-iterations", c->opt.max_iterations, "Levenberg-Marquardt iterations", 1, 100000)
      .number("--target-deg", c->opt.target, "with --plan: plan until the 2-sigma pitch uncertainty is below this",
              "deg", {0, 90, true}, kDeg)
      .count("--plan", c->plan, "instead of calibrating: plan N readings at most (until --target-deg) into --out", 1,
             1000)
      .count("--bench", c->bench, "with --plan: fill the pitch in from a synthetic bench of this seed (a helicopter "
             "drawn within the tolerances, the gauge's noise)", 0, 2147483647);
  registry.push_back({sub, [c] {
    c->options.parse();
    const bool planning = c->options.given("--plan");
    if (!c->out.given())
      usage_error(std::string("--out: required (") +
                  (planning ? "the readings file to write)" : "the calibrated description's file)"));
    if (c->out.to_stdout()) usage_error("--out: a file name, not '-' (the report goes to stdout)");
    if (planning && c->readings_option->count() > 0) usage_error("--plan and --readings: plan readings, or fit them");
    if (!planning && c->readings_option->count() == 0) usage_error("--readings FILE.csv is required (or --plan N)");
    if (c->options.given("--bench") && !planning) usage_error("--bench: only with --plan");
    const bool stack = !c->stack.name.empty();
    if (c->settings_option->count() > 0 && !stack) usage_error("--settings: only with --stack");
    if (!stack && (c->options.given("--us-per-rad") || c->options.given("--center-us")))
      usage_error("--us-per-rad and --center-us: only with --stack");
    c->opt.defaults = c->args.defaults;
    c->opt.envelope = c->args.envelope;
    c->opt.overrides = overrides(c->args, file_tolerance_entries());
    c->opt.fit = c->fit;
    c->opt.gauge_offset = !c->no_gauge;
    c->opt.servo_noise = c->servo_step / std::sqrt(12.0);
    c->source.servos = params().servo_count;
    c->source.blades = params().rotor.blades;
    if (stack) {
      reading_stack(*c);
      c->source.stack = &c->setup;
    }
    if (planning) return plan_readings_file(*c);
    c->read = ReadingsFile(c->readings, c->source).read();
    const std::vector<sw::PitchReading>& readings = c->read;
    AtomicFile file(c->out.path, "--out");
    sw::CalibrationResult r;
    const sw::Status<double> s = guarded([&] { return sw::calibrate(params(), readings, c->opt, r); });
    if (!s.ok() && s.index > 0 && (s.error == sw::Error::not_converged || s.error == sw::Error::mode_lost ||
                                   s.error == sw::Error::plate_singular))
      throw Failure(exit_unreachable, "reading " + std::to_string(s.index) + " of " + printable(c->readings) +
                                          ": the servo angles do not assemble the mechanism");
    check(s);
    char head[300];
    std::snprintf(head, sizeof head,
                  "calibrated by swash calibrate from %zu readings of %s (%ld flagged as outliers)\n"
                  "residual RMS %.4f deg; gauge zero offset %.4f deg; pitch uncertainty (2 sigma) %.4f deg",
                  r.readings.size(), c->readings.c_str(), r.outliers, r.rms / kDeg, r.gauge_offset / kDeg,
                  r.envelope_posterior / kDeg);
    // The uncertainty that remains, as the next tolerance analysis should see it.
    std::string table =
        "\n# What calibration left: each estimated quantity's tolerance is sqrt(3) x its standard deviation\n"
        "# (the uniform half-width of that sd; the estimates' correlations are left out), the others'\n"
        "# as they were. swash tolerance --params this file reports the pitch uncertainty that remains.\n"
        "[tolerance]\n";
    {
      const std::vector<sw::MeasuredQuantity> q = sw::measured_quantities(params());
      const std::vector<double> tol = sw::tolerances_for(q, c->opt.defaults, c->opt.overrides);
      for (std::size_t i = 0; i < q.size(); ++i) {
        double t = tol[i];
        for (const sw::CalibrationEstimate& e : r.estimates)
          if (e.quantity.key == q[i].key) t = std::sqrt(3.0) * e.sd;
        table += "\"" + q[i].key + "\" = " + format_number(t) + "\n";
      }
    }
    // In the measured form, whose keys the [tolerance] table names (the vector form where it has none).
    sw::MeasuredParams measured;
    sw::MeasuredError merr;
    file.write((sw::measure(r.calibrated, measured, merr) ? sw::measured_to_toml(measured, true, head)
                                                           : sw::params_to_toml(r.calibrated, true, head)) +
               table);
    file.commit();
    return c->args.format == "table" ? calibrate_table(*c, r) : calibrate_json(*c, r);
  }});
}

}  // namespace

// ------------------------------------------------------------ the remaining uncertainty, for other commands

std::vector<sw::ToleranceOverride> file_tolerance_overrides(const sw::ToleranceDefaults& d, bool& found) {
  const std::vector<sw::ToleranceEntry> entries = file_tolerance_entries();
  found = !entries.empty();
  if (!found) return {};
  ToleranceArgs a;
  a.defaults = d;
  return overrides(a, entries);
}

namespace {

double two_sigma(const sw::ToleranceReport& r) { return 2 * std::max(r.rss, r.mc_sigma); }

}  // namespace

namespace {

// The members of an uncertainty report (uncertainty_json), without its source.
void uncertainty_members(Json& w, const sw::ToleranceReport& r, double error_max) {
  w.field("points", r.points.size()).field("unreachable", r.unreachable);
  w.field("worst_case", r.worst_case).field("rss_2sigma", 2 * r.rss);
  w.field("samples", r.samples).field("failed", r.failed).field("mc_2sigma", 2 * r.mc_sigma);
  if (error_max >= 0) w.field("error_max", error_max).field("bound", error_max + two_sigma(r));
  std::vector<double> servo;
  for (double v : r.servo_rss) servo.push_back(2 * v);
  w.numbers("exact_mixer_servo_2sigma", servo);
  w.array("dominant", [&] {
    for (std::size_t k = 0; k < r.ranking.size() && k < 3; ++k) {
      const sw::QuantitySensitivity& q = r.quantities[std::size_t(r.ranking[k])];
      w.object([&] { w.field("key", q.quantity.key).field("contribution", q.contribution).field("share", q.share); });
    }
  });
}

// The lines of one report after its heading (uncertainty_lines).
std::string uncertainty_body(const sw::ToleranceReport& r, double error_max) {
  std::string t = "  2 sigma RSS " + fixed(2 * r.rss / kDeg, 4) + " deg, Monte Carlo " + fixed(2 * r.mc_sigma / kDeg, 4) +
                  " deg (" + std::to_string(r.samples) + " draws), worst case " + fixed(r.worst_case / kDeg, 4) + " deg\n";
  if (error_max >= 0)
    t += "  worst pitch error " + fixed(error_max / kDeg, 4) + " deg + 2 sigma = " +
         fixed((error_max + two_sigma(r)) / kDeg, 4) + " deg\n";
  t += "  the exact mixer's servo angles, 2 sigma:";
  for (double v : r.servo_rss) t += " " + fixed(2 * v / kDeg, 4);
  t += " deg\n";
  t += "  dominated by";
  for (std::size_t k = 0; k < r.ranking.size() && k < 3; ++k) {
    const sw::QuantitySensitivity& q = r.quantities[std::size_t(r.ranking[k])];
    t += std::string(k ? "," : "") + " " + q.quantity.key + " " + fixed(q.contribution / kDeg, 4) + " deg";
  }
  return t + "\n";
}

}  // namespace

void uncertainty_json(Json& w, const sw::ToleranceReport& r, const std::string& source, double error_max,
                      OtherUncertainty defaults) {
  w.object("uncertainty", [&] {
    w.field("tolerances", source);
    uncertainty_members(w, r, error_max);
    if (defaults.report) w.object("defaults", [&] { uncertainty_members(w, *defaults.report, defaults.error_max); });
  });
}

std::string uncertainty_lines(const sw::ToleranceReport& r, const std::string& source, double error_max,
                              OtherUncertainty defaults) {
  std::string t = "remaining uncertainty (" + source + "), blade pitch over " + std::to_string(r.points.size()) +
                  " points:\n";
  if (!defaults.report) return t + uncertainty_body(r, error_max);
  return t + " best settings:\n" + uncertainty_body(r, error_max) + " defaults:\n" +
         uncertainty_body(*defaults.report, defaults.error_max);
}

void register_tolerance(CLI::App& root, Registry& registry) {
  add_tolerance(root, registry);
  add_calibrate(root, registry);
}

}  // namespace swash
