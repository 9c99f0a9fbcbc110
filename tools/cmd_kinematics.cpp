// Kinematics subcommands: ik (pitch command -> pose -> servos), servo (pose ->
// servos), fk (servos -> pose -> blade pitch, or every assembly mode).
#include <CLI/CLI.hpp>

#include <memory>
#include <vector>

#include "commands.hpp"
#include "options.hpp"
#include "output.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/plate_kinematics.hpp"
#include "swashplate/core/rotor_kinematics.hpp"
#include "swashplate/core/tilt.hpp"

namespace swash {

namespace sw = swashplate;

namespace {

constexpr sw::Variant kDefaultVariant = sw::Variant::exact;

// The servo angles of a list option (its length is the model's servo count).
sw::ServoAngles<double> servo_angles_of(const std::vector<double>& v) {
  sw::ServoAngles<double> phi;
  for (std::size_t i = 0; i < v.size(); ++i) phi[int(i)] = v[i];
  return phi;
}

Angle servo_kind(std::size_t, std::size_t) { return Angle::servo; }

// "h", "alpha", "beta", then the tilt angles of the pose.
void pose_and_tilt(Json& w, const sw::PlatePose<double>& x) {
  const sw::TiltAngles<double> tilt = sw::tilt_angles(x);
  w.field("h", x.h).field("alpha", x.alpha).field("beta", x.beta);
  w.field("sigma_z", tilt.sigma_z).field("sigma_x", tilt.sigma_x);
}

struct Ik {
  explicit Ik(CLI::App& app) : options(app) {}
  sw::PitchCommand<double> command;
  sw::Variant variant = kDefaultVariant;
  Options options;
};

void add_ik(CLI::App& root, Registry& registry) {
  CLI::App* sub = root.add_subcommand(
      "ik", "Mixer: pitch command (theta_0, theta_az0, theta_az90) -> plate pose -> servo angles");
  auto c = std::make_shared<Ik>(*sub);
  c->options.angle("collective", c->command.collective, "collective pitch theta_0", Angle::pitch, true)
      .angle("az0", c->command.az0, "pitch of blade 1 at azimuth 0", Angle::pitch, true)
      .angle("az90", c->command.az90, "pitch of blade 1 at azimuth 90 deg", Angle::pitch, true)
      .variant("--model", c->variant, "rotating-submodule closure");
  registry.push_back({sub, [c] {
    c->options.parse();
    sw::ServoAngles<double> phi;
    sw::PlatePose<double> x;
    check(sw::mix(model(), c->command, c->variant, phi, &x));
    Json w;
    w.object([&] {
      w.field("model", model_name(c->variant));
      pose_and_tilt(w, x);
      w.numbers("phi", phi.phi);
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
  CLI::App* sub = root.add_subcommand("servo", "NR-SM inverse kinematics: plate pose (h, alpha, beta) -> servo angles");
  auto c = std::make_shared<Servo>(*sub);
  c->options.number("--h", c->pose.h, "plate centre height above the reference", "m", {}, 1.0, true)
      .angle("alpha", c->pose.alpha, "plate rotation about Z0, R_NR = Rz(alpha) Rx(beta)", Angle::tilt, true)
      .angle("beta", c->pose.beta, "plate rotation about Rz(alpha) X0", Angle::tilt, true);
  registry.push_back({sub, [c] {
    c->options.parse();
    sw::ServoAngles<double> phi;
    check(sw::servo_angles(model(), c->pose, phi));
    Json w;
    w.object([&] { w.numbers("phi", phi.phi); });
    return w.take();
  }});
}

struct Fk {
  explicit Fk(CLI::App& app) : options(app) {}
  std::vector<double> phi = std::vector<double>(3);
  double azimuth = 0;
  sw::Variant variant = kDefaultVariant;
  bool all = false;
  Options options;
};

std::string fk_all(const sw::ServoAngles<double>& phi) {
  sw::AssemblyModes<double> modes;
  check(sw::assembly_modes(model(), phi, modes));
  if (modes.count == 0)
    throw Failure(exit_unreachable, "no assembly mode: the lower rods cannot all reach at these servo angles");
  Json w;
  w.object([&] {
    w.array("solutions", [&] {
      for (int k = 0; k < modes.count; ++k) {
        const sw::PlatePose<double>& x = modes.mode[k];
        w.object([&] { w.field("h", x.h).field("alpha", x.alpha).field("beta", x.beta); });
      }
    });
  });
  return w.take();
}

void add_fk(CLI::App& root, Registry& registry) {
  CLI::App* sub = root.add_subcommand(
      "fk", "Direct kinematics: servo angles -> plate pose (working assembly mode) -> blade pitch");
  auto c = std::make_shared<Fk>(*sub);
  c->options.angles("phi", c->phi, "servo angles phi_1,phi_2,phi_3", servo_kind, true)
      .angle("azimuth", c->azimuth, "rotor azimuth theta_t for the blade pitch", Angle::azimuth)
      .variant("--model", c->variant, "rotating-submodule closure");
  // --all answers a different question (every plate pose, no blades), so the
  // blade options make no sense with it: refuse them rather than ignore them.
  CLI::Option* all =
      sub->add_flag("--all", c->all, "list every real assembly mode {h, alpha, beta}, the working mode first");
  for (const char* blade_option : {"--azimuth", "--model"})
    for (CLI::Option* o : c->options.cli(blade_option)) all->excludes(o);
  registry.push_back({sub, [c] {
    c->options.parse();
    const sw::ServoAngles<double> phi = servo_angles_of(c->phi);
    if (c->all) return fk_all(phi);
    sw::PlatePose<double> x;
    check(sw::direct_kinematics(model(), phi, x));
    sw::BladePitch<double> pitch;
    check(sw::blade_pitch(model(), x, c->azimuth, c->variant, pitch));
    Json w;
    w.object([&] {
      pose_and_tilt(w, x);
      w.array("theta_b", [&] { w.value(pitch.b1).value(pitch.b2); });
    });
    return w.take();
  }});
}

}  // namespace

void register_kinematics(CLI::App& root, Registry& registry) {
  add_ik(root, registry);
  add_servo(root, registry);
  add_fk(root, registry);
}

}  // namespace swash
