// Flight-controller subcommands (issue 8, docs/flight.md): compare-mixers,
// workspace, pitch-curve and servo-loads. Each is one library call on
// model(); the output is JSON (default) or CSV, in SI units and radians, to
// stdout or atomically to --out FILE, and --plot FILE.png|.svg draws it with
// python3 -m swashplate.flight_plots from the same JSON.
//
// Grid ranges and commands are given in degrees (--*-deg) because people
// choose them; everything printed is in radians, metres and N m.
#include <CLI/CLI.hpp>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "atomic_file.hpp"
#include "commands.hpp"
#include "json.hpp"
#include "swashplate/core/constants.hpp"
#include "swashplate/io/describe.hpp"
#include "python_module.hpp"
#include "swashplate/core/limiter.hpp"
#include "swashplate/analysis/mixer_comparison.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/pitch_curve.hpp"
#include "swashplate/analysis/servo_sizing.hpp"
#include "swashplate/analysis/cyclic_workspace.hpp"

namespace swash {

namespace sw = swashplate;
using swashplate::kDeg;
using swashplate::kPi;

namespace {


// ------------------------------------------------------------ parsing

std::string general(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// A number in [lo, hi] (or (lo, hi] when lo_open).
double number_in(const std::string& what, const std::string& token, double lo, double hi, bool lo_open = false) {
  const double v = parse_number(what, token);
  if ((lo_open ? !(v > lo) : !(v >= lo)) || !(v <= hi))
    usage_error(what + ": expected a value in " + (lo_open ? "(" : "[") + general(lo) + ", " + general(hi) + "], got '" +
                printable(token) + "'");
  return v;
}

// A whole number in [lo, hi], written as a strict number ("24", "1e3").
int count_in(const std::string& what, const std::string& token, int lo, int hi) {
  const double v = parse_number(what, token);
  if (v != std::floor(v)) usage_error(what + ": expected a whole number, got '" + printable(token) + "'");
  if (v < lo || v > hi)
    usage_error(what + ": expected a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got '" +
                printable(token) + "'");
  return int(v);
}

const char* boolean(bool b) { return b ? "true" : "false"; }

// The status for machine output: "ok", or the code's id (core/errors.def).
const char* status_id(sw::Error e) { return e == sw::Error::none ? "ok" : sw::error_id(e); }

json::Array cmd3(const sw::PitchCommand<double>& c) { return {c.collective, c.az0, c.az90}; }
json::Array pose3(const sw::PlatePose<double>& x) { return {x.h, x.alpha, x.beta}; }
json::Array vec3(const sw::Vec3<double>& v) { return {v[0], v[1], v[2]}; }

json::Object constraint_json(const sw::ActiveConstraint& a) {
  return json::Object().add("constraint", sw::to_string(a.kind)).add("index", double(a.index));
}

// The servo travel of the model, [[min, max] x 3] (rad).
json::Array travel_json() {
  const sw::Model<double>& m = model();
  json::Array a;
  for (int i = 0; i < 3; ++i) a.add_raw(json::Array{m.servo_min[i], m.servo_max[i]}.str());
  return a;
}

// CSV lines built field by field, numbers as %.17g.
class Csv {
 public:
  explicit Csv(std::string header) : text_(std::move(header)) { text_ += '\n'; }
  Csv& num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v + 0.0);  // + 0.0: print -0 as 0
    return field(buf);
  }
  Csv& field(std::string_view s) {
    if (!first_) text_ += ',';
    text_ += s;
    first_ = false;
    return *this;
  }
  Csv& flag(bool b) { return field(boolean(b)); }
  void end() {
    text_ += '\n';
    first_ = true;
  }
  std::string& text() { return text_; }

 private:
  std::string text_;
  bool first_ = true;
};

// ------------------------------------------------------------ output

struct Output {
  std::string format = "json", out, plot;
  CLI::Option *out_option = nullptr, *plot_option = nullptr;  // to tell --out '' from no --out
};

void add_output_options(CLI::App* sub, Output& o, const std::string& plot_what) {
  sub->add_option("--format", o.format, "output format: json (default) or csv")->type_name("json|csv");
  o.out_option = sub->add_option("--out", o.out, "write the output to FILE (atomically) and a JSON summary to stdout")
                     ->type_name("FILE");
  o.plot_option =
      sub->add_option("--plot", o.plot, "also draw " + plot_what + " into FILE (.png or .svg; needs python3-matplotlib)")
          ->type_name("FILE.png|FILE.svg");
}

// The plot file's format from its name.
std::string plot_format(const std::string& path) {
  auto ends = [&](std::string_view ext) {
    if (path.size() <= ext.size()) return false;
    for (std::size_t i = 0; i < ext.size(); ++i)
      if (std::tolower(static_cast<unsigned char>(path[path.size() - ext.size() + i])) != ext[i]) return false;
    return true;
  };
  if (ends(".png")) return "png";
  if (ends(".svg")) return "svg";
  usage_error("--plot: expected a file name ending in .png or .svg, got '" + printable(path) + "'");
}

// What a command hands to emit(): its JSON (compact), its CSV, the JSON the
// plot is drawn from, and the short summary printed with --out.
struct Result {
  std::function<std::string()> json, csv, plot_json;
  std::function<json::Object()> summary;
};

// Checks the output options before the computation starts (so that a typo
// costs no time) and keeps the files it will write.
class Emitter {
 public:
  Emitter(const Output& o, const char* kind) : o_(o), kind_(kind) {
    if (o.out_option->count() > 0 && o.out.empty()) usage_error("--out: empty file name");
    if (o.plot_option->count() > 0 && o.plot.empty()) usage_error("--plot: empty file name");
    if (o.format != "json" && o.format != "csv")
      usage_error("--format: unknown format '" + printable(o.format) + "' (expected json or csv)");
    if (!o.plot.empty()) plot_ext_ = plot_format(o.plot);
    if (!o.out.empty() && o.out == o.plot) usage_error("--plot: names the same file as --out");
    if (!o.out.empty()) out_ = std::make_unique<AtomicFile>(o.out, "--out");
    if (!o.plot.empty()) plot_ = std::make_unique<AtomicFile>(o.plot, "--plot");
  }
  bool plotting() const { return plot_ != nullptr; }

  std::string finish(const Result& r) {
    std::string text = o_.format == "csv" ? r.csv() : r.json();
    if (plot_) draw(r.plot_json());
    if (out_) {
      if (o_.format == "json") text += '\n';
      out_->write(text);
      if (plot_) plot_->commit();
      out_->commit();
      json::Object s;
      s.add("command", kind_).add("out", o_.out).add("format", o_.format);
      if (!o_.plot.empty()) s.add("plot", o_.plot);
      return s.add("summary", r.summary()).str();
    }
    if (plot_) plot_->commit();
    if (!text.empty() && text.back() == '\n') text.pop_back();  // main() adds the final newline
    return text;
  }

 private:
  void draw(const std::string& json_text) {
    const PythonResult p = run_python_module("--plot", "flight_plots",
                                             {kind_, "-", plot_->temporary(), "--format", plot_ext_}, json_text);
    if (p.status == 0) return;
    const std::string why = last_line(p.err);
    if (p.status == 2 || missing_python_module(p.err))
      usage_error("--plot: cannot draw the plot: " + (why.empty() ? "python3 exit status 2" : why));
    throw Failure(exit_internal, "--plot: the plotter failed (python3 exit status " + std::to_string(p.status) +
                                     "): " + why);
  }

  Output o_;
  std::string kind_, plot_ext_;
  std::unique_ptr<AtomicFile> out_, plot_;
};

// ------------------------------------------------------------ compare-mixers

struct CompareFlags {
  std::string collective_max = "12", collective_steps = "9", cyclic_max = "10", cyclic_steps = "11",
              directions = "24", model;
  bool rows = false;
  Output output;
};

constexpr const char* kLaws[4] = {"exact", "linear", "linear_arm", "linear_arm_horn"};

const sw::LawResult& law_of(const sw::MixerComparisonRow& r, int k) {
  return k == 0 ? r.exact : k == 1 ? r.linear : k == 2 ? r.linear_arm : r.linear_arm_horn;
}
const sw::LawSummary& summary_of(const sw::MixerComparison& c, int k) {
  return k == 0 ? c.exact : k == 1 ? c.linear : k == 2 ? c.linear_arm : c.linear_arm_horn;
}

json::Array mat_rows(const sw::Mat3<double>& k) {
  json::Array a;
  for (int i = 0; i < 3; ++i) a.add_raw(json::Array{k(i, 0), k(i, 1), k(i, 2)}.str());
  return a;
}

json::Object law_summary_json(const sw::MixerComparison& c, const sw::LawSummary& s) {
  json::Object o;
  o.add("error_max", s.error_max).add("worst_row", double(s.row));
  if (s.row >= 0) {
    const sw::MixerComparisonRow& w = c.rows[std::size_t(s.row)];
    o.add("worst_command", cmd3(w.command)).add("worst_cyclic", w.cyclic).add("worst_direction", w.direction);
  } else {
    o.add_raw("worst_command", "null").add_raw("worst_cyclic", "null").add_raw("worst_direction", "null");
  }
  return o.add("rows", double(s.rows))
      .add("outside_travel", double(s.outside_travel))
      .add("collective_from_cyclic", s.collective_from_cyclic)
      .add("cyclic_from_collective", s.cyclic_from_collective);
}

json::Object law_row_json(const sw::LawResult& r) {
  return json::Object()
      .add("status", status_id(r.status.error))
      .add_raw("within_travel", boolean(r.within_travel))
      .add("phi", vec3(r.phi.phi))
      .add("pose", pose3(r.pose))
      .add("delivered", cmd3(r.delivered))
      .add("error", cmd3(r.error))
      .add("error_max", r.error_max);
}

std::string compare_json(const sw::MixerComparison& c, sw::Variant v, bool rows) {
  const sw::CompareOptions& g = c.options;
  json::Object grid;
  grid.add("collective_max", g.collective_max)
      .add("collective_steps", double(g.collective_steps))
      .add("cyclic_max", g.cyclic_max)
      .add("cyclic_steps", double(g.cyclic_steps))
      .add("directions", double(g.directions));
  json::Object summary;
  for (int k = 0; k < 4; ++k) summary.add(kLaws[k], law_summary_json(c, summary_of(c, k)));
  json::Array drop;
  for (const sw::PlateDrop& d : c.plate_drop)
    drop.add_raw(json::Object()
                     .add("cyclic", d.cyclic)
                     .add("h_exact", d.h_exact)
                     .add("h_linear", json::Array{d.h_linear_min, d.h_linear_max})
                     .add("h_arm", json::Array{d.h_arm_min, d.h_arm_max})
                     .add("h_arm_horn", json::Array{d.h_arm_horn_min, d.h_arm_horn_max})
                     .add("samples", double(d.samples))
                     .str());
  json::Object o;
  o.add("command", "compare-mixers")
      .add("model", model_name(v))
      .add("grid", grid)
      .add("servo_travel", travel_json())
      .add("coefficients", json::Object()
                               .add("paper", mat_rows(c.law.k))
                               .add("flight", mat_rows(c.law.flight_coefficients())))
      .add("summary", summary)
      .add("plate_drop", drop);
  if (!rows) return o.str();
  // The rows are most of the text: append them without copying each object twice.
  std::string text = o.str();
  text.pop_back();
  text += ",\"rows\":[";
  for (std::size_t n = 0; n < c.rows.size(); ++n) {
    const sw::MixerComparisonRow& r = c.rows[n];
    json::Object row;
    row.add("collective", r.command.collective)
        .add("az0", r.command.az0)
        .add("az90", r.command.az90)
        .add("cyclic", r.cyclic)
        .add("direction", r.direction)
        .add_raw("reachable", boolean(r.reachable));
    for (int k = 0; k < 4; ++k) row.add(kLaws[k], law_row_json(law_of(r, k)));
    if (n) text += ',';
    text += row.str();
  }
  return text + "]}";
}

std::string compare_csv(const sw::MixerComparison& c) {
  Csv csv(
      "collective,az0,az90,cyclic,direction,reachable,law,status,within_travel,phi1,phi2,phi3,h,alpha,beta,"
      "delivered_collective,delivered_az0,delivered_az90,error_collective,error_az0,error_az90,error_max");
  for (const sw::MixerComparisonRow& r : c.rows)
    for (int k = 0; k < 4; ++k) {
      const sw::LawResult& l = law_of(r, k);
      csv.num(r.command.collective).num(r.command.az0).num(r.command.az90).num(r.cyclic).num(r.direction);
      csv.flag(r.reachable).field(kLaws[k]).field(status_id(l.status.error)).flag(l.within_travel);
      for (int i = 0; i < 3; ++i) csv.num(l.phi[i]);
      csv.num(l.pose.h).num(l.pose.alpha).num(l.pose.beta);
      csv.num(l.delivered.collective).num(l.delivered.az0).num(l.delivered.az90);
      csv.num(l.error.collective).num(l.error.az0).num(l.error.az90).num(l.error_max);
      csv.end();
    }
  return std::move(csv.text());
}

void add_compare_mixers(CLI::App& root, Registry& registry) {
  auto o = std::make_shared<CompareFlags>();
  CLI::App* sub = root.add_subcommand(
      "compare-mixers",
      "Linear mixing (with and without the arm corrections) against the exact mixer over the command grid: "
      "blade-pitch error, plate drop, collective-cyclic coupling");
  sub->add_option("--collective-max-deg", o->collective_max, "collective grid +-MAX (deg; default 12)")->type_name("DEG");
  sub->add_option("--collective-steps", o->collective_steps, "collective values, both ends (default 9)")->type_name("N");
  sub->add_option("--cyclic-max-deg", o->cyclic_max, "cyclic magnitude grid 0..MAX (deg; default 10)")->type_name("DEG");
  sub->add_option("--cyclic-steps", o->cyclic_steps, "cyclic magnitudes, both ends (default 11)")->type_name("N");
  sub->add_option("--directions", o->directions, "cyclic directions, every 360/N deg (default 24)")->type_name("N");
  sub->add_flag("--rows", o->rows, "JSON: also every grid row with each law's servo angles, pose and error");
  add_model_option(*sub, o->model);
  add_output_options(sub, o->output, "the error maps, the plate drop and the coupling");
  registry.push_back({sub, [o] {
    sw::CompareOptions opt;
    opt.collective_max = number_in("--collective-max-deg", o->collective_max, 0, 90) * kDeg;
    opt.collective_steps = count_in("--collective-steps", o->collective_steps, 1, 10000);
    opt.cyclic_max = number_in("--cyclic-max-deg", o->cyclic_max, 0, 90) * kDeg;
    opt.cyclic_steps = count_in("--cyclic-steps", o->cyclic_steps, 1, 10000);
    opt.directions = count_in("--directions", o->directions, 1, 10000);
    const double rows = double(opt.collective_steps) * opt.cyclic_steps * opt.directions;
    if (rows > 1e6)
      usage_error("--collective-steps x --cyclic-steps x --directions: " + general(rows) +
                  " grid rows, more than 1e6");
    opt.variant = parse_model(o->model);
    Emitter emit(o->output, "compare-mixers");

    auto c = std::make_shared<sw::MixerComparison>();
    check(sw::compare_mixers(model(), opt, *c));
    const bool with_rows = o->rows;
    return emit.finish({
        [c, opt, with_rows] { return compare_json(*c, opt.variant, with_rows); },
        [c] { return compare_csv(*c); },
        [c, opt] { return compare_json(*c, opt.variant, true); },
        [c] {
          json::Object s;
          s.add("rows", double(c->rows.size()));
          for (int k = 0; k < 4; ++k) s.add(std::string(kLaws[k]) + "_error_max", summary_of(*c, k).error_max);
          return s;
        },
    });
  }});
}

// ------------------------------------------------------------ workspace

struct WorkspaceFlags {
  std::string collective_max = "12", collective_steps = "9", directions = "72", search_max = "90",
              scan_step = "0.25", tolerance = "1e-10", model;
  Output output;
};

json::Object limit_json(const sw::CyclicLimit& r, bool with_collective) {
  json::Object o;
  if (with_collective) o.add("collective", r.collective);
  o.add("direction", r.direction);
  if (with_collective) o.add_raw("collective_feasible", boolean(r.collective_feasible));
  return o.add("max_cyclic", r.max_cyclic)
      .add_raw("unbounded", boolean(r.unbounded))
      .add("constraint", sw::to_string(r.active.kind))
      .add("index", double(r.active.index));
}

json::Object extreme_json(const sw::DirectionExtreme& e) {
  return json::Object()
      .add("max_cyclic", e.max_cyclic)
      .add("direction", e.direction)
      .add("constraint", sw::to_string(e.active.kind))
      .add("index", double(e.active.index));
}

std::string workspace_json(const sw::CyclicWorkspace& w, sw::Variant v) {
  const sw::WorkspaceOptions& g = w.options;
  json::Array zero, rows;
  for (const sw::CyclicLimit& r : w.zero) zero.add_raw(limit_json(r, false).str());
  for (const sw::CyclicLimit& r : w.rows) rows.add_raw(limit_json(r, true).str());
  return json::Object()
      .add("command", "workspace")
      .add("model", model_name(v))
      .add("grid", json::Object()
                       .add("collective_max", g.collective_max)
                       .add("collective_steps", double(g.collective_steps))
                       .add("directions", double(g.directions))
                       .add("search_max", g.search_max)
                       .add("scan_step", g.scan_step)
                       .add("tolerance", g.tolerance))
      .add("servo_travel", travel_json())
      .add("collective_range", json::Object()
                                   .add("min", w.collective.min)
                                   .add("max", w.collective.max)
                                   .add("at_min", constraint_json(w.collective.at_min))
                                   .add("at_max", constraint_json(w.collective.at_max)))
      .add("zero_collective", json::Object()
                                  .add("min", extreme_json(w.zero_min))
                                  .add("max", extreme_json(w.zero_max))
                                  .add("rows", zero))
      .add("rows", rows)
      .str();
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
  return std::move(csv.text());
}

void add_workspace(CLI::App& root, Registry& registry) {
  auto o = std::make_shared<WorkspaceFlags>();
  CLI::App* sub = root.add_subcommand(
      "workspace",
      "The true cyclic limit: for each collective and direction the largest cyclic the servo travel and the rods allow");
  sub->add_option("--collective-max-deg", o->collective_max, "collective grid +-MAX (deg; default 12)")->type_name("DEG");
  sub->add_option("--collective-steps", o->collective_steps, "collective values, both ends (default 9)")->type_name("N");
  sub->add_option("--directions", o->directions, "cyclic directions, every 360/N deg (default 72)")->type_name("N");
  sub->add_option("--search-max-deg", o->search_max, "largest cyclic magnitude tried (deg; default 90)")->type_name("DEG");
  sub->add_option("--scan-step-deg", o->scan_step, "coarse scan step before the bisection (deg; default 0.25)")
      ->type_name("DEG");
  sub->add_option("--tolerance", o->tolerance, "bisection width (rad of cyclic magnitude; default 1e-10)")
      ->type_name("RAD");
  add_model_option(*sub, o->model);
  add_output_options(sub, o->output, "a polar plot of the cyclic limit, one curve per collective");
  registry.push_back({sub, [o] {
    sw::WorkspaceOptions opt;
    opt.collective_max = number_in("--collective-max-deg", o->collective_max, 0, 90) * kDeg;
    opt.collective_steps = count_in("--collective-steps", o->collective_steps, 1, 1000);
    opt.directions = count_in("--directions", o->directions, 1, 100000);
    const double search_deg = number_in("--search-max-deg", o->search_max, 0, 180, true);
    const double step_deg = number_in("--scan-step-deg", o->scan_step, 0, 180, true);
    opt.search_max = search_deg * kDeg;
    opt.scan_step = step_deg * kDeg;
    // Below ~1e-14 rad the bisection could no longer shrink its bracket in double.
    opt.tolerance = number_in("--tolerance", o->tolerance, 1e-14, 1);
    if (search_deg / step_deg > 1e6)
      usage_error("--scan-step-deg: " + general(search_deg / step_deg) +
                  " scan steps up to --search-max-deg, more than 1e6");
    if (double(opt.collective_steps + 1) * opt.directions > 1e6)
      usage_error("--collective-steps x --directions: more than 1e6 rays");
    opt.variant = parse_model(o->model);
    Emitter emit(o->output, "workspace");

    auto w = std::make_shared<sw::CyclicWorkspace>();
    check(sw::cyclic_workspace(model(), opt, *w));
    const sw::Variant v = opt.variant;
    auto text = std::make_shared<std::string>(workspace_json(*w, v));
    return emit.finish({
        [text] { return *text; },
        [w] { return workspace_csv(*w); },
        [text] { return *text; },
        [w] {
          return json::Object()
              .add("collective_range", json::Array{w->collective.min, w->collective.max})
              .add("zero_collective", json::Array{w->zero_min.max_cyclic, w->zero_max.max_cyclic})
              .add("rows", double(w->rows.size() + w->zero.size()));
        },
    });
  }});
}

// ------------------------------------------------------------ pitch-curve

struct PitchFlags {
  std::string collective, az0, az90, cyclic, direction;                     // rad
  std::string collective_deg, az0_deg, az90_deg, cyclic_deg, direction_deg;  // deg
  std::string samples = "72", mixer = "exact", closure = "exact";
  Output output;
};

sw::Variant parse_variant(const std::string& what, const std::string& token) {
  if (token == "exact") return sw::Variant::exact;
  if (token == "paper") return sw::Variant::paper;
  usage_error(what + ": unknown variant '" + printable(token) + "' (expected exact or paper)");
}

// One angle given in radians or in degrees (not both); `given` tells whether it was.
double angle(const std::string& name, const std::string& rad, const std::string& deg, bool& given) {
  given = !rad.empty() || !deg.empty();
  if (!rad.empty() && !deg.empty()) usage_error("--" + name + " and --" + name + "-deg: give one of them");
  if (!rad.empty()) return number_in("--" + name, rad, -10, 10);
  if (!deg.empty()) return number_in("--" + name + "-deg", deg, -3600, 3600) * kDeg;
  return 0;
}

double wrap(double a) {
  while (a > kPi) a -= 2 * kPi;
  while (a <= -kPi) a += 2 * kPi;
  return a;
}

void add_pitch_curve(CLI::App& root, Registry& registry) {
  auto o = std::make_shared<PitchFlags>();
  CLI::App* sub = root.add_subcommand(
      "pitch-curve",
      "Blade pitch over one revolution for a command, and the collective and cyclic the mechanism delivers");
  auto pair = [&](const std::string& name, std::string& rad, std::string& deg, const std::string& meaning) {
    sub->add_option("--" + name, rad, meaning + " (rad)")->type_name("RAD");
    sub->add_option("--" + name + "-deg", deg, meaning + " (deg)")->type_name("DEG");
  };
  pair("collective", o->collective, o->collective_deg, "collective theta_0 (default 0)");
  pair("az0", o->az0, o->az0_deg, "pitch of blade 1 at azimuth 0 (with --az90)");
  pair("az90", o->az90, o->az90_deg, "pitch of blade 1 at azimuth 90 deg (with --az0)");
  pair("cyclic", o->cyclic, o->cyclic_deg, "or: cyclic magnitude |c| (instead of --az0/--az90; default 0)");
  pair("direction", o->direction, o->direction_deg, "direction of the cyclic, the azimuth of the pitch peak (default 0)");
  sub->add_option("--samples", o->samples, "azimuths over the revolution, every 360/N deg (default 72)")->type_name("N");
  sub->add_option("--mixer", o->mixer, "closure the mixer solves for the pose: exact (default) or paper")
      ->type_name("exact|paper");
  sub->add_option("--closure", o->closure, "closure that gives the blade pitch: exact (default) or paper")
      ->type_name("exact|paper");
  add_output_options(sub, o->output, "theta_b1 and theta_b2 against the azimuth");
  registry.push_back({sub, [o] {
    bool has_coll, has_az0, has_az90, has_cyc, has_dir;  // has_coll: the collective defaults to 0
    const double t0 = angle("collective", o->collective, o->collective_deg, has_coll);
    const double az0 = angle("az0", o->az0, o->az0_deg, has_az0);
    const double az90 = angle("az90", o->az90, o->az90_deg, has_az90);
    const double a = angle("cyclic", o->cyclic, o->cyclic_deg, has_cyc);
    const double psi = angle("direction", o->direction, o->direction_deg, has_dir);
    (void)has_coll;
    if ((has_az0 || has_az90) && (has_cyc || has_dir))
      usage_error("give the command as --az0/--az90 or as --cyclic/--direction, not both");
    if (has_az0 != has_az90) usage_error(has_az0 ? "--az0 needs --az90" : "--az90 needs --az0");
    if (has_cyc && a < 0) usage_error("--cyclic: expected a magnitude >= 0 (turn --direction instead)");
    const int n = count_in("--samples", o->samples, 4, 100000);
    const sw::Variant mixer = parse_variant("--mixer", o->mixer), closure = parse_variant("--closure", o->closure);
    Emitter emit(o->output, "pitch-curve");

    const sw::PitchCommand<double> cmd =
        has_az0 ? sw::PitchCommand<double>{t0, az0, az90}
                : sw::PitchCommand<double>{t0, t0 + a * std::cos(psi), t0 + a * std::sin(psi)};
    const double c0 = cmd.az0 - cmd.collective, c90 = cmd.az90 - cmd.collective;
    const double amp = std::hypot(c0, c90), phase = std::atan2(c90, c0);

    std::vector<double> b1(static_cast<std::size_t>(n)), b2(static_cast<std::size_t>(n));
    sw::PitchHarmonics<double> h;
    check(sw::pitch_curve(model(), cmd, n, b1.data(), b2.data(), h, mixer, closure));
    sw::PlatePose<double> pose;
    check(sw::plate_pose(model(), cmd, mixer, pose));
    // The servos: a command the rods cannot assemble fails like `swash ik`
    // (exit 3); one beyond the servo travel is drawn, and says so.
    sw::ServoAngles<double> phi;
    sw::ActiveConstraint why;
    const bool feasible = sw::command_feasible<double>(model(), cmd, mixer, &phi, &why);
    if (!feasible && why.kind != sw::Constraint::servo_min && why.kind != sw::Constraint::servo_max) {
      sw::ServoAngles<double> unused;
      check(sw::mix(model(), cmd, mixer, unused));
      throw Failure(exit_unreachable, std::string("the command is not feasible: ") + sw::to_string(why.kind) + " " +
                                          std::to_string(int(why.index)));
    }

    json::Array amplitudes;
    for (int k = 0; k <= h.harmonics; ++k) amplitudes.add(h.amplitude[k]);
    json::Object servos;
    servos.add("phi", vec3(phi.phi))
        .add_raw("within_travel", boolean(feasible))
        .add("constraint", sw::to_string(why.kind))
        .add("index", double(why.index));
    json::Object jo;
    jo.add("command", "pitch-curve")
        .add("mixer", model_name(mixer))
        .add("closure", model_name(closure))
        .add("input", json::Object()
                          .add("collective", cmd.collective)
                          .add("az0", cmd.az0)
                          .add("az90", cmd.az90)
                          .add("cyclic", amp)
                          .add("direction", phase))
        .add("pose", pose3(pose))
        .add("servos", servos)
        .add("harmonics", json::Object()
                              .add("samples", double(h.samples))
                              .add("harmonics", double(h.harmonics))
                              .add("collective", h.collective)
                              .add("cyclic_cos", h.cyclic_cos)
                              .add("cyclic_sin", h.cyclic_sin)
                              .add("cyclic_amplitude", h.cyclic_amplitude)
                              .add("cyclic_phase", h.cyclic_phase)
                              .add("amplitude", amplitudes)
                              .add("higher_rms", h.higher_rms)
                              .add("min", h.min)
                              .add("max", h.max))
        .add("error", json::Object()
                          .add("collective", h.collective - cmd.collective)
                          .add("cyclic_cos", h.cyclic_cos - c0)
                          .add("cyclic_sin", h.cyclic_sin - c90)
                          .add("cyclic_amplitude", h.cyclic_amplitude - amp)
                          // The phase of no cyclic is no phase: 0 then.
                          .add("cyclic_phase", amp > 0 && h.cyclic_amplitude > 0 ? wrap(h.cyclic_phase - phase) : 0.0));
    std::string text = jo.str();
    text.pop_back();
    text += ",\"samples\":[";
    Csv csv("azimuth,theta_b1,theta_b2");
    for (int k = 0; k < n; ++k) {
      const double az = 2 * kPi * double(k) / double(n);
      if (k) text += ',';
      text += json::Object().add("azimuth", az).add("theta_b1", b1[std::size_t(k)]).add("theta_b2", b2[std::size_t(k)]).str();
      csv.num(az).num(b1[std::size_t(k)]).num(b2[std::size_t(k)]);
      csv.end();
    }
    text += "]}";
    auto js = std::make_shared<std::string>(std::move(text));
    auto cs = std::make_shared<std::string>(std::move(csv.text()));
    return emit.finish({
        [js] { return *js; },
        [cs] { return *cs; },
        [js] { return *js; },
        [h, n] {
          return json::Object()
              .add("samples", double(n))
              .add("collective", h.collective)
              .add("cyclic_amplitude", h.cyclic_amplitude)
              .add("cyclic_phase", h.cyclic_phase);
        },
    });
  }});
}

// ------------------------------------------------------------ servo-loads

struct LoadsFlags {
  std::string collective_max = "12", collective_steps = "5", cyclic_max = "10", cyclic_steps = "3", directions = "8",
              rpm_min = "1000", rpm_max = "2000", rpm_steps = "3", azimuths = "24", blade_moment = "0.6",
              moment_steps = "3", servo_rate = "0", servo_accel = "0", threads = "2", model;
  bool breakdown = false;
  Output output;
};

constexpr int kMomentLevels = 5;  // the breakdown's blade-moment amplitudes 0, M/4, ..., M

struct Breakdown {
  std::vector<double> rpm, moment;
  std::vector<sw::Vec3<double>> by_rpm, by_moment;  // signed worst torque per servo
};

sw::Vec3<double> worst(const sw::ServoSizing& s) {
  return {s.servo[0].torque, s.servo[1].torque, s.servo[2].torque};
}

// The worst torques with one rotor speed at a time and with the blade-moment
// amplitude scaled down: what the worst case is made of.
Breakdown breakdown(const sw::SizingGrid& g) {
  Breakdown b;
  for (int r = 0; r < g.rpm_steps; ++r) {
    sw::SizingGrid one = g;
    one.rpm_min = one.rpm_max = g.rpm_steps == 1 ? g.rpm_min : g.rpm_min + (g.rpm_max - g.rpm_min) * r / (g.rpm_steps - 1);
    one.rpm_steps = 1;
    sw::ServoSizing s;
    check(sw::size_servos(model(), one, s));
    b.rpm.push_back(one.rpm_min);
    b.by_rpm.push_back(worst(s));
  }
  for (int k = 0; k < kMomentLevels; ++k) {
    sw::SizingGrid one = g;
    one.blade_moment_max = g.blade_moment_max * k / (kMomentLevels - 1);
    if (one.blade_moment_max == 0) one.moment_steps = 1;
    sw::ServoSizing s;
    check(sw::size_servos(model(), one, s));
    b.moment.push_back(one.blade_moment_max);
    b.by_moment.push_back(worst(s));
  }
  return b;
}

json::Object state_json(const sw::SizingState& s) {
  return json::Object()
      .add("command", cmd3(s.command))
      .add("cyclic", s.cyclic)
      .add("direction", s.direction)
      .add("rpm", s.rpm)
      .add("azimuth", s.azimuth)
      .add("loads", json::Array{s.loads.b1, s.loads.b2})
      .add("phi", vec3(s.phi.phi))
      .add("servo_rate", vec3(s.servo_rate))
      .add("servo_accel", vec3(s.servo_accel));
}

std::string loads_json(const sw::ServoSizing& r, const Breakdown* b) {
  const sw::SizingGrid& g = r.grid;
  json::Array servos;
  for (int i = 0; i < 3; ++i) {
    const sw::ServoWorst& w = r.servo[i];
    servos.add_raw(json::Object()
                       .add("servo", double(i + 1))
                       .add_raw("found", boolean(w.found))
                       .add("torque", w.torque)
                       .add("torque_kgcm", w.torque_kgcm)
                       .add("state", state_json(w.state))
                       .str());
  }
  json::Object o;
  o.add("command", "servo-loads")
      .add("model", model_name(g.variant))
      .add("grid", json::Object()
                       .add("collective_max", g.collective_max)
                       .add("collective_steps", double(g.collective_steps))
                       .add("cyclic_max", g.cyclic_max)
                       .add("cyclic_steps", double(g.cyclic_steps))
                       .add("directions", double(g.directions))
                       .add("rpm_min", g.rpm_min)
                       .add("rpm_max", g.rpm_max)
                       .add("rpm_steps", double(g.rpm_steps))
                       .add("azimuths", double(g.azimuths))
                       .add("blade_moment_max", g.blade_moment_max)
                       .add("moment_steps", double(g.moment_steps))
                       .add("servo_rate_max", g.servo_rate_max)
                       .add("servo_accel_max", g.servo_accel_max)
                       .add("threads", double(g.threads)))
      .add("counts", json::Object()
                         .add("commands", double(r.commands))
                         .add("unreachable_commands", double(r.unreachable_commands))
                         .add("states", double(r.states))
                         .add("failed", double(r.failed)))
      .add_raw("first_failure", r.failed > 0 ? json::quoted(swashplate::describe(r.first_failure)) : std::string("null"))
      .add("servos", servos);
  if (b) {
    json::Array by_rpm, by_moment;
    for (std::size_t k = 0; k < b->rpm.size(); ++k)
      by_rpm.add_raw(json::Object().add("rpm", b->rpm[k]).add("torque", vec3(b->by_rpm[k])).str());
    for (std::size_t k = 0; k < b->moment.size(); ++k)
      by_moment.add_raw(
          json::Object().add("blade_moment_max", b->moment[k]).add("torque", vec3(b->by_moment[k])).str());
    o.add("by_rpm", by_rpm).add("by_moment", by_moment);
  }
  return o.str();
}

std::string loads_csv(const sw::ServoSizing& r) {
  Csv csv(
      "servo,found,torque,torque_kgcm,collective,az0,az90,cyclic,direction,rpm,azimuth,M_b1,M_b2,phi1,phi2,phi3,"
      "rate1,rate2,rate3,accel1,accel2,accel3");
  for (int i = 0; i < 3; ++i) {
    const sw::ServoWorst& w = r.servo[i];
    const sw::SizingState& s = w.state;
    csv.num(i + 1).flag(w.found).num(w.torque).num(w.torque_kgcm);
    csv.num(s.command.collective).num(s.command.az0).num(s.command.az90).num(s.cyclic).num(s.direction);
    csv.num(s.rpm).num(s.azimuth).num(s.loads.b1).num(s.loads.b2);
    for (int k = 0; k < 3; ++k) csv.num(s.phi[k]);
    for (int k = 0; k < 3; ++k) csv.num(s.servo_rate[k]);
    for (int k = 0; k < 3; ++k) csv.num(s.servo_accel[k]);
    csv.end();
  }
  return std::move(csv.text());
}

void add_servo_loads(CLI::App& root, Registry& registry) {
  auto o = std::make_shared<LoadsFlags>();
  CLI::App* sub = root.add_subcommand(
      "servo-loads",
      "Servo sizing: the worst torque of each servo over a grid of steady states (commands, rotor speeds, "
      "azimuths, blade moments), with the state where it occurs");
  sub->add_option("--collective-max-deg", o->collective_max, "collective grid +-MAX (deg; default 12)")->type_name("DEG");
  sub->add_option("--collective-steps", o->collective_steps, "collective values, both ends (default 5)")->type_name("N");
  sub->add_option("--cyclic-max-deg", o->cyclic_max, "cyclic magnitude grid 0..MAX (deg; default 10)")->type_name("DEG");
  sub->add_option("--cyclic-steps", o->cyclic_steps, "cyclic magnitudes, both ends (default 3)")->type_name("N");
  sub->add_option("--directions", o->directions, "cyclic directions, every 360/N deg (default 8)")->type_name("N");
  sub->add_option("--rpm-min", o->rpm_min, "lowest rotor speed (rpm; default 1000)")->type_name("RPM");
  sub->add_option("--rpm-max", o->rpm_max, "highest rotor speed (rpm; default 2000)")->type_name("RPM");
  sub->add_option("--rpm-steps", o->rpm_steps, "rotor speeds, both ends (default 3)")->type_name("N");
  sub->add_option("--azimuths", o->azimuths, "rotor azimuths, every 360/N deg (default 24)")->type_name("N");
  sub->add_option("--blade-moment", o->blade_moment, "blade pitching moments M_b1, M_b2 each in [-M, M] (N m; default 0.6)")
      ->type_name("NM");
  sub->add_option("--moment-steps", o->moment_steps, "values of each blade moment, both ends (default 3)")->type_name("N");
  sub->add_option("--servo-rate", o->servo_rate, "also every servo-rate pattern in {-V, 0, V}^3 (rad/s; default 0)")
      ->type_name("RAD/S");
  sub->add_option("--servo-accel", o->servo_accel, "worst servo acceleration in the box |phi_ddot| <= A (rad/s^2; default 0)")
      ->type_name("RAD/S2");
  sub->add_option("--threads", o->threads, "worker threads (default 2)")->type_name("N");
  sub->add_flag("--breakdown", o->breakdown,
                "JSON: also the worst torques per rotor speed (by_rpm) and for 5 blade-moment amplitudes 0..M "
                "(by_moment); implied by --plot");
  add_model_option(*sub, o->model);
  add_output_options(sub, o->output, "the worst torque of each servo (N mm and kg cm) and its breakdown");
  registry.push_back({sub, [o] {
    sw::SizingGrid g;
    g.collective_max = number_in("--collective-max-deg", o->collective_max, 0, 90) * kDeg;
    g.collective_steps = count_in("--collective-steps", o->collective_steps, 1, 10000);
    g.cyclic_max = number_in("--cyclic-max-deg", o->cyclic_max, 0, 90) * kDeg;
    g.cyclic_steps = count_in("--cyclic-steps", o->cyclic_steps, 1, 10000);
    g.directions = count_in("--directions", o->directions, 1, 10000);
    g.rpm_min = number_in("--rpm-min", o->rpm_min, 0, 1e5);
    g.rpm_max = number_in("--rpm-max", o->rpm_max, 0, 1e5);
    if (g.rpm_max < g.rpm_min) usage_error("--rpm-max: " + general(g.rpm_max) + " is below --rpm-min " + general(g.rpm_min));
    g.rpm_steps = count_in("--rpm-steps", o->rpm_steps, 1, 10000);
    g.azimuths = count_in("--azimuths", o->azimuths, 1, 100000);
    g.blade_moment_max = number_in("--blade-moment", o->blade_moment, 0, 1e4);
    g.moment_steps = count_in("--moment-steps", o->moment_steps, 1, 1000);
    g.servo_rate_max = number_in("--servo-rate", o->servo_rate, 0, 1e4);
    g.servo_accel_max = number_in("--servo-accel", o->servo_accel, 0, 1e7);
    g.threads = count_in("--threads", o->threads, 1, 64);
    g.variant = parse_model(o->model);
    // The run's size before it starts (the library would take hours without complaint).
    const double commands = double(g.collective_steps) * (1 + double(g.cyclic_steps - 1) * g.directions);
    const double states = commands * g.rpm_steps * g.azimuths * g.moment_steps * g.moment_steps *
                          (g.servo_rate_max > 0 ? 27 : 1) * (g.servo_accel_max > 0 ? 4 : 1);
    if (states > 1e8)
      usage_error("the grid has " + general(states) + " states, more than 1e8: reduce the steps");
    Emitter emit(o->output, "servo-loads");

    auto r = std::make_shared<sw::ServoSizing>();
    check(sw::size_servos(model(), g, *r));
    std::shared_ptr<Breakdown> b;
    if (o->breakdown || emit.plotting()) b = std::make_shared<Breakdown>(breakdown(g));
    const bool show = o->breakdown;
    return emit.finish({
        [r, b, show] { return loads_json(*r, show ? b.get() : nullptr); },
        [r] { return loads_csv(*r); },
        [r, b] { return loads_json(*r, b.get()); },
        [r] {
          json::Object s;
          s.add("states", double(r->states)).add("failed", double(r->failed));
          s.add("torque", json::Array{r->servo[0].torque, r->servo[1].torque, r->servo[2].torque});
          return s;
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
