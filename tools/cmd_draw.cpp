// draw, animate, export: the mechanism seen and handed to other simulators
// (docs/drawing.md; docs/cli.md, "swash draw", "swash animate", "swash export").
//   swash draw    [--command T0,TAZ0,TAZ90 | --phi P1,..,PN | --pose H,A,B] [--azimuth T] [--closure C]
//                 [--view iso,top] [--dpi N] [--ignore-travel] --out FILE.png|FILE.svg
//   swash animate [--scenario paper ... | --commands FILE.csv] [--closure C] [--fps N] [--view V] [--progress]
//                 --out FILE.gif
//   swash export  --format mjcf [--timestep S] [--out FILE.xml]
// The state and the motion are solved here, by the library (exit 3 when the
// mechanism cannot take them, with the library's message); the picture is
// drawn by python3 -m swashplate.drawing (python_module.hpp), which computes
// every point with swashplate.mechanism_points; the MJCF text is written by
// swashplate::write_mjcf (io/mjcf.hpp). Every output file is written
// atomically (AtomicFile): a failed run leaves the named file as it was.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "options.hpp"
#include "output.hpp"
#include "python_module.hpp"
#include "swashplate/analysis/simulation.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/mechanism_points.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/plate_kinematics.hpp"
#include "swashplate/io/mjcf.hpp"

namespace swash {

namespace sw = swashplate;

namespace {

// The most frames one GIF holds (swashplate.drawing.MAX_FRAMES).
constexpr long kMaxFrames = 3000;

bool ends_with(const std::string& s, std::string_view ext) {
  if (s.size() <= ext.size()) return false;
  for (std::size_t i = 0; i < ext.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(s[s.size() - ext.size() + i])) != ext[i]) return false;
  return true;
}

// --out FILE for a picture: given, not '-', of one of the extensions.
std::string picture_format(const OutOption& out, const std::vector<std::string>& extensions) {
  std::string list;
  for (const std::string& e : extensions) list += (list.empty() ? "" : " or ") + ("." + e);
  if (!out.given()) usage_error("--out FILE is required: the " + list + " file to write");
  if (out.path.empty()) usage_error("--out: empty file name");
  if (out.path == "-") usage_error("--out: a picture cannot go to stdout ('-'); name a " + list + " file");
  for (const std::string& e : extensions)
    if (ends_with(out.path, "." + e)) return e;
  usage_error("--out: expected a file name ending in " + list + ", got '" + printable(out.path) + "'");
}

// --view iso,top: the list, checked.
std::string views_of(const std::string& text) {
  if (text.empty()) usage_error("--view: empty list (expected iso, front, side or top, comma-separated)");
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    const std::string v = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (v != "iso" && v != "front" && v != "side" && v != "top")
      usage_error("--view: unknown view '" + printable(v) + "' (expected iso, front, side or top, comma-separated)");
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return text;
}

// The mechanism's options for python3 -m swashplate.drawing: its file or
// template (main() has read and checked them), and how the title names it.
std::vector<std::string> mechanism_args() {
  if (!params_file().empty()) return {"--params", params_file(), "--mechanism", "mechanism " + params_file()};
  if (!template_name().empty()) return {"--template", template_name()};
  return {};
}

std::string numbers_arg(const double* v, int n) {
  std::string s;
  for (int i = 0; i < n; ++i) s += (i ? "," : "") + format_number(v[i]);
  return s;
}

// The drawing module's failure as swash's: exit 2 for what the environment
// or the input lacks, 3 for the mechanism, 1 for a bug.
[[noreturn]] void python_failed(const char* command, const PythonResult& p, const std::string& err) {
  const std::string why = last_line(err);
  if (p.status == 2 || missing_python_module(p.err))
    usage_error(std::string("cannot draw: ") + (why.empty() ? "python3 exit status 2" : why));
  if (p.status == 3) throw Failure(exit_unreachable, why);
  throw Failure(exit_internal, std::string("python3 -m swashplate.drawing ") + command + " failed (exit status " +
                                   std::to_string(p.status) + "): " + why);
}

// ------------------------------------------------------------------ draw

struct Draw {
  explicit Draw(CLI::App& app) : options(app) {}
  std::vector<double> command = std::vector<double>(3, 0.0), phi, pose = std::vector<double>(3, 0.0);
  double azimuth = 0, dpi = 100;
  sw::Closure closure = sw::Closure::exact;
  std::string view = "iso";
  bool ignore_travel = false, dimensions = false;
  OutOption out;
  Options options;
};

Angle pitch_kind(std::size_t, std::size_t) { return Angle::pitch; }
Angle servo_kind(std::size_t, std::size_t) { return Angle::servo; }

void add_draw(CLI::App& root, Registry& registry) {
  CLI::App* sub = root.add_subcommand(
      "draw", "Draw the mechanism in 3-D at one state (a pitch command, servo angles or a plate pose; default the "
              "design pose), true to scale, every part named: PNG or SVG, by python3 -m swashplate.drawing");
  auto c = std::make_shared<Draw>(*sub);
  c->options.angles("command", c->command, "three-point pitch command theta_0,theta_az0,theta_az90 (the exact mixer)",
                    pitch_kind)
      .angles("phi", c->phi, "servo angles phi_1,...,phi_n (direct kinematics, the working assembly mode)", servo_kind)
      .list("--pose", c->pose, "plate pose h,alpha,beta (m, rad, rad; docs/model.md, eq. 2.2)", "m,rad,rad")
      .angle("azimuth", c->azimuth, "rotor azimuth theta_t", Angle::azimuth)
      .closure("--closure", c->closure, "closure of the rotating side")
      .number("--dpi", c->dpi, "resolution of a PNG in dots per inch, each view 7.5 in wide",
              "1/in", {20, 400});
  sub->add_option("--view", c->view, "views on the sheet, comma-separated: iso, front (from the nose), side (from the "
                                     "right), top (default iso)")
      ->type_name("iso,front,side,top");
  sub->add_flag("--ignore-travel", c->ignore_travel, "draw servo angles outside the servos' travel too");
  sub->add_flag("--dimensions", c->dimensions,
                "draw the design pose with every quantity of the measured form labelled where it is measured "
                "(docs/measuring.md; views iso and top); not with a state or --view");
  add_out_option(*sub, c->out, "the picture, FILE.png or FILE.svg (written atomically); a JSON summary goes to stdout",
                 false);
  registry.push_back({sub, [c, sub] {
    const sw::Model<double>& m = model();
    const int n = m.servo_count, nb = m.rotor.blades;
    c->phi.assign(std::size_t(n), 0.0);
    c->options.parse();
    const int given = int(c->options.given("--command")) + int(c->options.given("--phi")) +
                      int(c->options.given("--pose"));
    if (given > 1) usage_error("give one state: --command, --phi or --pose, not several");
    if (c->dimensions && (given > 0 || c->options.given("--azimuth") || sub->get_option("--view")->count() > 0))
      usage_error("--dimensions draws the design pose in the iso and top views: no --command, --phi, --pose, "
                  "--azimuth or --view");
    const std::string views = c->dimensions ? std::string("iso,top") : views_of(c->view);
    const std::string format = picture_format(c->out, {"png", "svg"});
    check_closure(c->closure);
    sw::ServoAngles<double> phi = m.phi_ref;
    sw::PlatePose<double> x;
    const char* hint = "--ignore-travel draws it anyway";
    if (c->options.given("--command")) {
      check(sw::mix(m, sw::PitchCommand<double>{c->command[0], c->command[1], c->command[2]}, c->closure, phi, &x));
    } else if (c->options.given("--phi")) {
      for (int i = 0; i < n; ++i) phi[i] = c->phi[std::size_t(i)];
      if (!c->ignore_travel) check_travel(phi, hint);
      check(sw::direct_kinematics(m, phi, x));
    } else if (c->options.given("--pose")) {
      if (std::abs(c->pose[1]) > angle_limit(Angle::tilt) || std::abs(c->pose[2]) > angle_limit(Angle::tilt))
        usage_error("--pose: alpha and beta are radians within +-pi/2, got '" + format_number(c->pose[1]) + "," +
                    format_number(c->pose[2]) + "'");
      x = {c->pose[0], c->pose[1], c->pose[2]};
      check(sw::servo_angles(m, x, phi));
    }
    if (!c->options.given("--phi") && !c->ignore_travel) check_travel(phi, hint);
    // The whole state, the blades included, before anything is drawn.
    sw::MechanismPoints<double> pts;
    check(sw::mechanism_points(m, x, phi, c->azimuth, c->closure, pts));

    AtomicFile file(c->out.path);
    std::vector<std::string> args{"draw", file.temporary(), "--format", format, "--view", views,
                                  // "--flag=VALUE": a value may start with '-'
                                  "--pose=" + numbers_arg(x.vec().data(), 3), "--phi=" + numbers_arg(phi.phi.data(), n),
                                  "--azimuth=" + format_number(c->azimuth), "--closure", sw::to_string(c->closure),
                                  "--dpi=" + format_number(c->dpi)};
    if (c->dimensions) args.push_back("--dimensions");
    for (const std::string& a : mechanism_args()) args.push_back(a);
    const PythonResult p = run_python_module("draw", "drawing", args);
    if (p.status != 0) python_failed("draw", p, p.err);
    file.commit();
    Json w;
    w.object([&] {
      w.field("out", c->out.path).field("format", format);
      w.array("views", [&] {
        std::size_t start = 0;
        for (;;) {
          const std::size_t comma = views.find(',', start);
          w.value(views.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
          if (comma == std::string::npos) break;
          start = comma + 1;
        }
      });
      w.field("closure", sw::to_string(c->closure));
      w.field("h", x.h).field("alpha", x.alpha).field("beta", x.beta);
      w.numbers("phi", phi.phi.head(n));
      w.field("azimuth", c->azimuth);
      w.array("theta_b", [&] {
        for (int k = 0; k < nb; ++k) w.value(pts.blade[k].pitch);
      });
      if (n == 4) w.field("binding", sw::binding(m, x, phi));
    });
    return w.take();
  }});
}

// ------------------------------------------------------------------ animate

struct Animate {
  explicit Animate(CLI::App& app) : options(app) {}
  sw::Scenario scenario = sw::Scenario::paper();
  std::string scenario_name = "paper", commands_file, view = "iso";
  sw::Closure closure = sw::Closure::exact;
  double fps = 20;
  bool progress = false;
  OutOption out;
  Options options;
};

// A number of a flat JSON object python printed ({"frames": 41, "fps": 20.0, ...}), or NaN.
double json_number(const std::string& text, const std::string& key) {
  const std::size_t at = text.find("\"" + key + "\":");
  if (at == std::string::npos) return std::nan("");
  return std::strtod(text.c_str() + at + key.size() + 3, nullptr);
}

void add_animate(CLI::App& root, Registry& registry) {
  CLI::App* sub = root.add_subcommand(
      "animate", "Animate a motion (default the paper's example, or a command history with --commands) as a GIF: the "
                 "mechanism in 3-D beside the blade pitches and servo torques, by python3 -m swashplate.drawing");
  auto c = std::make_shared<Animate>(*sub);
  add_scenario_options(c->options, c->scenario, c->scenario_name);
  CLI::Option* commands =
      sub->add_option("--commands", c->commands_file,
                      "a command history instead of the scenario (the CSV of swash simulate --commands)")
          ->type_name("FILE");
  for (const char* o : {"--t-end", "--dt", "--scenario"})
    for (CLI::Option* x : sub->get_options([o](const CLI::Option* opt) { return opt->check_lname(o + 2); }))
      commands->excludes(x);
  c->options.closure("--closure", c->closure, "closure of the rotating side")
      .number("--fps", c->fps,
              "frames per second of the GIF, at most 50 (a GIF's delay is whole centiseconds): the motion's samples "
              "are decimated to it",
              "1/s", {0, 50, true});
  sub->add_option("--view", c->view, "views beside the traces, comma-separated: iso, front, side, top (default iso)")
      ->type_name("iso,front,side,top");
  add_out_option(*sub, c->out, "the animation, FILE.gif (written atomically); a JSON summary goes to stdout",
                 false);
  add_progress_options(*sub, c->progress);
  registry.push_back({sub, [c, commands] {
    c->options.parse();
    const std::string views = views_of(c->view);
    picture_format(c->out, {"gif"});
    check_closure(c->closure);
    const sw::Model<double>& m = model();
    const int n = m.servo_count, nb = m.rotor.blades;
    sw::Scenario& sc = c->scenario;
    if (const char* why = sc.check(); why[0] != '\0') usage_error(std::string("scenario: ") + why);
    const bool history = commands->count() > 0;
    sw::CommandHistory h;
    if (history) h = read_commands(c->commands_file, sc);
    const long samples = history ? long(h.t.size()) : sc.samples();
    const double span = history ? h.t.back() - h.t.front() : sc.t_end - sc.t_begin;
    const long frames = std::min(samples, long(std::floor(span * c->fps + 1e-9)) + 1);
    if (frames > kMaxFrames)
      usage_error("--fps: " + std::to_string(frames) + " frames over " + help_number(span) + " s, more than " +
                  std::to_string(kMaxFrames) + " (every frame is held in memory): lower --fps or shorten the motion");

    // The motion, sample by sample, as the JSON the drawing module reads.
    Json w;
    std::vector<double> t, az, pose, phi, theta, tau;
    Progress progress(c->progress, "animate", samples, "samples");
    run_motion(sc, history ? &h : nullptr, c->commands_file, c->closure, [&](const sw::SampleResult<double>& r) {
      const sw::DependentMotion<double>& d = r.dynamics.motion;
      t.push_back(r.t);
      az.push_back(r.state.azimuth);
      for (int j = 0; j < 3; ++j) pose.push_back(d.pose.vec()[j]);
      for (int i = 0; i < n; ++i) phi.push_back(r.state.phi[i]), tau.push_back(r.dynamics.total.tau[i]);
      for (int k = 0; k < nb; ++k) theta.push_back(d.pitch[k]);
      progress.step();
      return true;
    });
    auto rows = [&](const char* key, const std::vector<double>& v, int width) {
      w.array(key, [&] {
        for (std::size_t r = 0; r * std::size_t(width) < v.size(); ++r) {
          w.begin_array();
          for (int j = 0; j < width; ++j) w.value(v[r * std::size_t(width) + std::size_t(j)]);
          w.end_array();
        }
      });
    };
    w.object([&] {
      w.field("closure", sw::to_string(c->closure));
      w.numbers("t", t);
      w.numbers("azimuth", az);
      rows("pose", pose, 3);
      rows("phi", phi, n);
      rows("theta_b", theta, nb);
      rows("tau", tau, n);
    });

    AtomicFile file(c->out.path);
    std::vector<std::string> args{"animate", "-", file.temporary(), "--fps=" + format_number(c->fps), "--view", views,
                                  "--progress"};
    for (const std::string& a : mechanism_args()) args.push_back(a);
    // The drawing module reports "progress K N" after each frame: passed on
    // as swash's progress lines, the rest of its stderr kept for a failure.
    std::string pending, err;
    std::unique_ptr<Progress> frame_progress;
    long frames_done = 0;
    auto on_stderr = [&](std::string_view chunk) {
      pending.append(chunk);
      for (std::size_t nl; (nl = pending.find('\n')) != std::string::npos; pending.erase(0, nl + 1)) {
        const std::string line = pending.substr(0, nl);
        long k = 0, total = 0;
        if (std::sscanf(line.c_str(), "progress %ld %ld", &k, &total) == 2 && total > 0) {
          if (!frame_progress) frame_progress = std::make_unique<Progress>(c->progress, "animate", total, "frames");
          for (; frames_done < k; ++frames_done) frame_progress->step();
        } else {
          err += line + "\n";
        }
      }
    };
    const PythonResult p = run_python_module("animate", "drawing", args, w.take(), on_stderr);
    if (p.status != 0) python_failed("animate", p, err + pending);
    file.commit();
    Json s;
    s.object([&] {
      s.field("out", c->out.path).field("closure", sw::to_string(c->closure)).field("samples", samples);
      s.field("frames", json_number(p.out, "frames")).field("fps", json_number(p.out, "fps"));
      s.field("duration", json_number(p.out, "duration"));
    });
    return s.take();
  }});
}

// ------------------------------------------------------------------ export

struct Export {
  explicit Export(CLI::App& app) : options(app) {}
  std::string format = "mjcf";
  sw::MjcfOptions mjcf;
  OutOption out;
  Options options;
};

void add_export(CLI::App& root, Registry& registry) {
  CLI::App* sub = root.add_subcommand(
      "export",
      "The mechanism as a model for another simulator: MuJoCo's MJCF XML at the design state (docs/drawing.md)");
  auto c = std::make_shared<Export>(*sub);
  c->options.choice("--format", c->format, {"mjcf"}, "the model's format")
      .number("--timestep", c->mjcf.timestep,
              "the model's time step, at most 5e-5 s (beyond it MuJoCo's Euler step goes unstable on the light "
              "rods); the equality constraints' time constant is twice it (docs/drawing.md gives the residual each "
              "leaves)",
              "s", {0, 5e-5, true});
  add_out_option(*sub, c->out, "write the model to FILE (atomically) and a JSON summary to stdout");
  registry.push_back({sub, [c] {
    c->options.parse();
    c->mjcf.constraint_time = 2 * c->mjcf.timestep;
    std::string xml;
    DataOut data(c->out);
    check(sw::write_mjcf(params(), c->mjcf, xml));
    data.write(xml);
    if (!data.to_file()) return data.finish();
    data.finish();
    Json w;
    w.object([&] {
      w.field("out", c->out.path).field("format", c->format);
      w.field("servos", model().servo_count).field("blades", model().rotor.blades);
      w.field("timestep", c->mjcf.timestep);
    });
    return w.take();
  }});
}

}  // namespace

void register_draw(CLI::App& root, Registry& registry) {
  add_draw(root, registry);
  add_animate(root, registry);
  add_export(root, registry);
}

}  // namespace swash
