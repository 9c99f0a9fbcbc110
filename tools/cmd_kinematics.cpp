// Kinematics subcommands: ik (pitch command -> pose -> servos), servo (pose ->
// servos), fk (servos -> pose -> blade pitch, or every assembly mode).
#include <CLI/CLI.hpp>

#include <memory>

#include "commands.hpp"
#include "json.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/plate_kinematics.hpp"
#include "swashplate/core/rotor_kinematics.hpp"
#include "swashplate/core/tilt.hpp"

namespace swash {

namespace sw = swashplate;

namespace {

json::Array servo_json(const sw::ServoAngles<double>& s) { return {s[0], s[1], s[2]}; }

// Options are captured as text and parsed strictly in run(), so that every
// malformed value gets the same message format (cli_common.hpp).
struct IkOptions {
  std::string collective, az0, az90, model;
};

void add_ik(CLI::App& root, Registry& registry) {
  auto o = std::make_shared<IkOptions>();
  CLI::App* sub = root.add_subcommand(
      "ik", "Mixer: pitch command (theta_0, theta_az0, theta_az90) -> plate pose -> servo angles");
  sub->add_option("--collective", o->collective, "collective pitch theta_0 (rad)")->required()->type_name("RAD");
  sub->add_option("--az0", o->az0, "pitch of blade 1 at azimuth 0 (rad)")->required()->type_name("RAD");
  sub->add_option("--az90", o->az90, "pitch of blade 1 at azimuth 90 deg (rad)")->required()->type_name("RAD");
  add_model_option(*sub, o->model);
  registry.push_back({sub, [o] {
    sw::PitchCommand<double> cmd;
    cmd.collective = parse_number("--collective", o->collective);
    cmd.az0 = parse_number("--az0", o->az0);
    cmd.az90 = parse_number("--az90", o->az90);
    const sw::Variant v = parse_model(o->model);

    sw::ServoAngles<double> phi;
    sw::PlatePose<double> x;
    check(sw::mix(model(), cmd, v, phi, &x));
    const sw::TiltAngles<double> tilt = sw::tilt_angles(x);
    return json::Object()
        .add("model", model_name(v))
        .add("h", x.h)
        .add("alpha", x.alpha)
        .add("beta", x.beta)
        .add("sigma_z", tilt.sigma_z)
        .add("sigma_x", tilt.sigma_x)
        .add("phi", servo_json(phi))
        .str();
  }});
}

struct ServoOptions {
  std::string h, alpha, beta;
};

void add_servo(CLI::App& root, Registry& registry) {
  auto o = std::make_shared<ServoOptions>();
  CLI::App* sub = root.add_subcommand("servo", "NR-SM inverse kinematics: plate pose (h, alpha, beta) -> servo angles");
  sub->add_option("--h", o->h, "plate centre height above the reference (m)")->required()->type_name("M");
  sub->add_option("--alpha", o->alpha, "plate rotation about Z0 (rad), R_NR = Rz(alpha) Rx(beta)")
      ->required()
      ->type_name("RAD");
  sub->add_option("--beta", o->beta, "plate rotation about Rz(alpha) X0 (rad)")->required()->type_name("RAD");
  registry.push_back({sub, [o] {
    sw::PlatePose<double> x;
    x.h = parse_number("--h", o->h);
    x.alpha = parse_number("--alpha", o->alpha);
    x.beta = parse_number("--beta", o->beta);
    sw::ServoAngles<double> phi;
    check(sw::servo_angles(model(), x, phi));
    return json::Object().add("phi", servo_json(phi)).str();
  }});
}

struct FkOptions {
  std::string phi, azimuth = "0", model;
  bool all = false;
};

std::string fk_all(const sw::ServoAngles<double>& phi) {
  sw::AssemblyModes<double> modes;
  check(sw::assembly_modes(model(), phi, modes));
  if (modes.count == 0)
    throw Failure(exit_unreachable, "no assembly mode: the lower rods cannot all reach at these servo angles");
  json::Array solutions;
  for (int k = 0; k < modes.count; ++k) {
    const sw::PlatePose<double>& x = modes.mode[k];
    solutions.add_raw(json::Object().add("h", x.h).add("alpha", x.alpha).add("beta", x.beta).str());
  }
  return json::Object().add("solutions", solutions).str();
}

void add_fk(CLI::App& root, Registry& registry) {
  auto o = std::make_shared<FkOptions>();
  CLI::App* sub = root.add_subcommand(
      "fk", "Direct kinematics: servo angles -> plate pose (working assembly mode) -> blade pitch");
  sub->add_option("--phi", o->phi, "servo angles phi_1,phi_2,phi_3 (rad)")->required()->type_name("P1,P2,P3");
  CLI::Option* az = sub->add_option("--azimuth", o->azimuth, "rotor azimuth theta_t for the blade pitch (rad)")
                        ->type_name("RAD")
                        ->capture_default_str();
  add_model_option(*sub, o->model);
  CLI::Option* model_opt = sub->get_option("--model");
  // --all answers a different question (every plate pose, no blades), so the
  // blade options make no sense with it: refuse them rather than ignore them.
  sub->add_flag("--all", o->all, "list every real assembly mode {h, alpha, beta}, the working mode first")
      ->excludes(az)
      ->excludes(model_opt);
  registry.push_back({sub, [o] {
    const auto p = parse_array<3>("--phi", o->phi);
    sw::ServoAngles<double> phi;
    phi.phi = {p[0], p[1], p[2]};
    if (o->all) return fk_all(phi);
    const double azimuth = parse_number("--azimuth", o->azimuth);
    const sw::Variant v = parse_model(o->model);

    sw::PlatePose<double> x;
    check(sw::direct_kinematics(model(), phi, x));
    sw::BladePitch<double> pitch;
    check(sw::blade_pitch(model(), x, azimuth, v, pitch));
    const sw::TiltAngles<double> tilt = sw::tilt_angles(x);
    return json::Object()
        .add("h", x.h)
        .add("alpha", x.alpha)
        .add("beta", x.beta)
        .add("sigma_z", tilt.sigma_z)
        .add("sigma_x", tilt.sigma_x)
        .add("theta_b", json::Array{pitch.b1, pitch.b2})
        .str();
  }});
}

}  // namespace

void register_kinematics(CLI::App& root, Registry& registry) {
  add_ik(root, registry);
  add_servo(root, registry);
  add_fk(root, registry);
}

}  // namespace swash
