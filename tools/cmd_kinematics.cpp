// Kinematics subcommands: ik (pitch command -> pose -> servos), servo (pose ->
// servos), fk (servos -> pose -> blade pitch, or every assembly mode).
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "options.hpp"
#include "output.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/plate_kinematics.hpp"
#include "swashplate/core/rotor_kinematics.hpp"
#include "swashplate/core/tilt.hpp"
#include "swashplate/io/describe.hpp"

namespace swash {

namespace sw = swashplate;

namespace {

// The servo angles of a list option (its length is the model's servo count).
sw::ServoAngles<double> servo_angles_of(const std::vector<double>& v) {
  sw::ServoAngles<double> phi;
  for (std::size_t i = 0; i < v.size(); ++i) phi[int(i)] = v[i];
  return phi;
}

Angle servo_kind(std::size_t, std::size_t) { return Angle::servo; }

// "h", "alpha", "beta", then the tilt angles of the pose.
void pose_and_tilt(Json& w, const sw::PlatePose<double>& x) {
  const sw::TiltAngles<double> tilt = sw::tilt_angles(model(), x);
  w.field("h", x.h).field("alpha", x.alpha).field("beta", x.beta);
  w.field("sigma_z", tilt.sigma_z).field("sigma_x", tilt.sigma_x);
}

// For people (--table): the pose and tilts in mm and degrees, labelled; then
// the servo angles or the blade pitches in degrees. Rows "name value unit".
std::string pose_table(const sw::PlatePose<double>& x) {
  const sw::TiltAngles<double> tilt = sw::tilt_angles(model(), x);
  const double deg = 1 / sw::kDeg;
  char buf[160];
  std::string s;
  auto row = [&](const char* name, double v, const char* unit, const char* note) {
    std::snprintf(buf, sizeof buf, "%-10s %12.4f %-4s %s\n", name, v + 0.0, unit, note);
    s += buf;
  };
  row("h", x.h * 1e3, "mm", "plate centre above the design pose");
  row("alpha", x.alpha * deg, "deg", "about the guide's normal axis (docs/model.md eq. 2.2)");
  row("beta", x.beta * deg, "deg", "about the guide's radial axis");
  row("sigma_z", tilt.sigma_z * deg, "deg", "slope toward the nose (> 0 nose high)");
  row("sigma_x", tilt.sigma_x * deg, "deg", "slope toward the left (> 0 left high)");
  return s;
}

std::string angle_rows(const char* name, const double* v, int n, const char* note) {
  char buf[160];
  std::string s;
  for (int i = 0; i < n; ++i) {
    const std::string label = std::string(name) + " " + std::to_string(i + 1);
    std::snprintf(buf, sizeof buf, "%-10s %12.4f %-4s %s\n", label.c_str(), v[i] / sw::kDeg + 0.0, "deg", note);
    s += buf;
  }
  return s;
}

struct Ik {
  explicit Ik(CLI::App& app) : options(app) {}
  bool table = false;
  sw::PitchCommand<double> command;
  sw::HarmonicCommand<double> harmonic;
  sw::Closure closure = sw::Closure::exact;
  Options options;
};

void add_ik(CLI::App& root, Registry& registry) {
  CLI::App* sub = root.add_subcommand(
      "ik", "Mixer: pitch command -> plate pose -> servo angles; the command is three-point (--az0, --az90) or "
            "harmonic (--cyclic-lat, --cyclic-lon)");
  auto c = std::make_shared<Ik>(*sub);
  c->options.angle("collective", c->command.collective, "collective pitch theta_0", Angle::pitch, true)
      .angle("az0", c->command.az0, "pitch of blade 1 at rotor azimuth 0 (three-point command)", Angle::pitch)
      .angle("az90", c->command.az90, "pitch of blade 1 at rotor azimuth 90 deg (three-point command)", Angle::pitch)
      .angle("cyclic-lat", c->harmonic.lateral,
             "harmonic command: roll cyclic, > 0 right disc down (docs/model.md eq. 4.6)", Angle::pitch)
      .angle("cyclic-lon", c->harmonic.longitudinal,
             "harmonic command: pitch cyclic, > 0 nose up (docs/model.md eq. 4.6)", Angle::pitch)
      .closure("--closure", c->closure, "closure of the rotating side");
  sub->add_flag("--table", c->table, "print a table for people (mm, degrees) instead of JSON");
  registry.push_back({sub, [c] {
    c->options.parse();
    const bool three = c->options.given("--az0") || c->options.given("--az90");
    const bool harmonic = c->options.given("--cyclic-lat") || c->options.given("--cyclic-lon");
    if (three && harmonic) usage_error("give a three-point command (--az0, --az90) or a harmonic one (--cyclic-lat, "
                                       "--cyclic-lon), not both");
    if (three && !(c->options.given("--az0") && c->options.given("--az90")))
      usage_error("a three-point command needs both --az0 and --az90");
    check_closure(c->closure);
    const sw::Model<double>& m = model();
    sw::ServoAngles<double> phi;
    sw::PlatePose<double> x;
    if (three) {
      check(sw::mix(m, c->command, c->closure, phi, &x));
    } else {
      c->harmonic.collective = c->command.collective;
      check(sw::mix(m, c->harmonic, c->closure, phi, &x));
    }
    if (c->table) {
      std::string t = "Mixer on " + mechanism_label() + ", closure " + sw::to_string(c->closure) + ", " +
                      (three ? "three-point" : "harmonic") + " command:\n" + pose_table(x) +
                      angle_rows("phi", phi.phi.data(), m.servo_count, "servo angle (> 0 right-handed about its axis)");
      t.pop_back();  // main() adds the final newline
      return t;
    }
    Json w;
    w.object([&] {
      w.field("closure", sw::to_string(c->closure)).field("command", three ? "three-point" : "harmonic");
      pose_and_tilt(w, x);
      w.numbers("phi", phi.phi.head(m.servo_count));
    });
    return w.take();
  }});
}

struct Servo {
  explicit Servo(CLI::App& app) : options(app) {}
  sw::PlatePose<double> pose;
  Options options;
};

void add_servo(CLI::App& root, Registry& registry) {
  CLI::App* sub = root.add_subcommand("servo", "Plate inverse kinematics: plate pose (h, alpha, beta) -> servo angles");
  auto c = std::make_shared<Servo>(*sub);
  c->options.number("--h", c->pose.h, "plate centre height above the design pose", "m", {}, 1.0, true)
      .angle("alpha", c->pose.alpha, "plate rotation about the guide's normal axis (docs/model.md, eq. 2.2)",
             Angle::tilt, true)
      .angle("beta", c->pose.beta, "plate rotation about the guide's radial axis", Angle::tilt, true);
  registry.push_back({sub, [c] {
    c->options.parse();
    sw::ServoAngles<double> phi;
    check(sw::servo_angles(model(), c->pose, phi));
    Json w;
    w.object([&] { w.numbers("phi", phi.phi.head(model().servo_count)); });
    return w.take();
  }});
}

struct Fk {
  explicit Fk(CLI::App& app) : options(app) {}
  std::vector<double> phi;  // sized to the servo count at parse time
  double azimuth = 0;
  sw::Closure closure = sw::Closure::exact;
  bool all = false, ignore_travel = false, table = false;
  Options options;
};

std::string fk_all(const sw::ServoAngles<double>& phi) {
  sw::AssemblyModes<double> modes;
  check(sw::assembly_modes(model(), phi, modes));
  if (modes.count == 0)
    throw Failure(exit_unreachable, "no assembly mode: the pushrods cannot all reach at these servo angles");
  Json w;
  w.object([&] {
    w.field("working_first", modes.working_first);
    w.array("solutions", [&] {
      for (int k = 0; k < modes.count; ++k) {
        const sw::PlatePose<double>& x = modes.mode[k];
        w.object([&] { w.field("h", x.h).field("alpha", x.alpha).field("beta", x.beta); });
      }
    });
  });
  return w.take();
}

// direct_kinematics failed to continue the working mode (mode_lost) or to
// converge at all: say how many assembly modes exist there, so that the user
// knows whether the plate can assemble, only not in the working mode.
[[noreturn]] void mode_lost(const sw::ServoAngles<double>& phi, const sw::Status<double>& s) {
  std::string msg = sw::describe(s);
  sw::AssemblyModes<double> modes;
  if (model().servo_count == 3 && sw::assembly_modes(model(), phi, modes).ok() && modes.count > 0)
    msg += "; " + std::to_string(modes.count) + (s.error == sw::Error::mode_lost ? " other" : "") +
           " assembly mode" + (modes.count == 1 ? " exists" : "s exist") + " here (swash fk --all lists them)";
  throw Failure(exit_code(s.error), msg);
}

void add_fk(CLI::App& root, Registry& registry) {
  CLI::App* sub = root.add_subcommand(
      "fk", "Direct kinematics: servo angles -> plate pose (working assembly mode) -> blade pitch");
  auto c = std::make_shared<Fk>(*sub);
  c->options.angles("phi", c->phi, "servo angles phi_1,...,phi_n, one per servo", servo_kind, true)
      .angle("azimuth", c->azimuth, "rotor azimuth theta_t for the blade pitch", Angle::azimuth)
      .closure("--closure", c->closure, "closure of the rotating side");
  sub->add_flag("--ignore-travel", c->ignore_travel, "compute the pose even for angles outside the servos' travel");
  // --all answers a different question (every plate pose, no blades), so the
  // blade options make no sense with it: refuse them rather than ignore them.
  CLI::Option* all =
      sub->add_flag("--all", c->all, "list every real assembly mode {h, alpha, beta}, the working mode first (3 servos)");
  for (const char* blade_option : {"--azimuth", "--closure"})
    for (CLI::Option* o : c->options.cli(blade_option)) all->excludes(o);
  all->excludes(sub->add_flag("--table", c->table, "print a table for people (mm, degrees) instead of JSON"));
  registry.push_back({sub, [c] {
    const sw::Model<double>& m = model();
    c->phi.assign(std::size_t(m.servo_count), 0.0);
    c->options.parse();
    const sw::ServoAngles<double> phi = servo_angles_of(c->phi);
    if (!c->ignore_travel) check_travel(phi, "--ignore-travel computes the pose anyway");
    if (c->all) {
      if (m.servo_count != 3)
        usage_error("--all: the assembly modes are those of a 3-servo plate; this mechanism has " +
                    std::to_string(m.servo_count) + " servos");
      return fk_all(phi);
    }
    check_closure(c->closure);
    sw::PlatePose<double> x;
    if (const sw::Status<double> s = sw::direct_kinematics(m, phi, x); !s.ok()) {
      if (s.error == sw::Error::mode_lost || s.error == sw::Error::not_converged) mode_lost(phi, s);
      check(s);
    }
    sw::BladePitch<double> pitch;
    check(sw::blade_pitch(m, x, c->azimuth, c->closure, pitch));
    if (c->table) {
      char head[160];
      std::snprintf(head, sizeof head, "Direct kinematics on %s, rotor azimuth theta_t = %.2f deg, closure %s:\n",
                    mechanism_label().c_str(), c->azimuth / sw::kDeg + 0.0, sw::to_string(c->closure));
      std::string t = head + pose_table(x) +
                      angle_rows("theta_b", pitch.theta.data(), m.rotor.blades, "blade pitch (> 0 leading edge up)");
      if (m.servo_count == 4) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "%-10s %12.4f %-4s %s\n", "binding", sw::binding(m, x, phi) * 1e3, "mm",
                      "largest rod-length mismatch (4 servos)");
        t += buf;
      }
      t.pop_back();
      return t;
    }
    Json w;
    w.object([&] {
      pose_and_tilt(w, x);
      w.numbers("theta_b", pitch.theta.head(m.rotor.blades));
      if (m.servo_count == 4) w.field("binding", sw::binding(m, x, phi));
    });
    return w.take();
  }});
}

}  // namespace

void check_travel(const sw::ServoAngles<double>& phi, const std::string& hint) {
  const sw::Model<double>& m = model();
  // The servo furthest beyond its travel, as the mixer names it (sw::check_travel).
  const sw::Status<double> st = sw::check_travel(m, phi);
  if (st) return;
  const int i = int(st.index) - 1;
  const sw::ServoModel<double>& s = m.servo[i];
  throw Failure(exit_unreachable,
                "servo " + std::to_string(i + 1) + ": phi = " + format_number(phi[i]) + " rad (" +
                    help_number(phi[i] / sw::kDeg) + " deg) is beyond its travel [" + format_number(s.travel_min) +
                    ", " + format_number(s.travel_max) + "] rad by " + format_number(double(st.amount)) + " rad; " + hint);
}

void register_kinematics(CLI::App& root, Registry& registry) {
  add_ik(root, registry);
  add_servo(root, registry);
  add_fk(root, registry);
}

}  // namespace swash
