// Reference results for test_capi.c from the C++ float core, through two
// model constructions: build_model<float> of the float description (the C
// API's path: results must be bit-identical) and Model<double>(Params).cast<float>()
// (the double construction, cast: results must agree to float rounding).
#include <cstring>

#include "swashplate.h"
#include "swashplate/core/limiter.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/rotor_kinematics.hpp"
#include "swashplate/io/templates.hpp"

using namespace swashplate;

namespace {

struct Models {
  Model<float> direct{ModelNoInit{}}, cast{ModelNoInit{}};
};

Models& models() {
  static Models m;
  return m;
}

const Model<float>& pick(int which) { return which == 0 ? models().direct : models().cast; }

void put(float (&o)[3], const Vec3<double>& v) {
  for (int j = 0; j < 3; ++j) o[j] = float(v[j]);
}

}  // namespace

extern "C" {

// Selects the mechanism of the ref_* calls and fills `out` (if given) with
// its description, as a C program would write it.
int ref_use(const char* name, swp_params* out) {
  Params p;
  if (!mechanism_template(name, p)) return 1;
  BasicParams<float> f = p.cast<float>();
  f.has_mass_data = false;
  for (int i = 0; i < kMaxServos; ++i) {
    ServoDescription<float>& s = f.servo[i];
    s.mass = s.inertia = s.rod_mass = 0, s.com.setZero();
  }
  f.plate.mass = 0, f.plate.inertia.setZero();
  build_model(f, models().direct);
  models().cast = Model<double>(p).cast<float>();
  if (out) {
    std::memset(out, 0, sizeof *out);
    out->plate_height = float(p.plate.height);
    out->guide_azimuth = float(p.plate.guide_azimuth);
    out->servo_count = p.servo_count;
    for (int i = 0; i < kMaxServos; ++i) {
      const ServoDescription<double>& s = p.servo[i];
      swp_servo& o = out->servo[i];
      put(o.pivot, s.pivot), put(o.axis, s.axis), put(o.arm, s.arm), put(o.ball, s.ball);
      o.rod = float(s.rod), o.travel_min = float(s.travel_min), o.travel_max = float(s.travel_max);
    }
    out->blades = p.rotor.blades;
    out->hub_height = float(p.rotor.hub_height);
    out->ring_yaw = int(p.rotor.ring_yaw);
    out->driver_azimuth = float(p.rotor.driver_azimuth);
    put(out->feathering_axis, p.rotor.blade.feathering_axis);
    put(out->horn, p.rotor.blade.horn);
    put(out->ring_ball, p.rotor.blade.ring_ball);
    out->link = float(p.rotor.blade.link);
  }
  return models().direct.valid ? 0 : 2;
}

int ref_mix(int which, const float cmd[3], int closure, float out[4]) {
  ServoAngles<float> phi;
  const Status<float> s = mix(pick(which), PitchCommand<float>{cmd[0], cmd[1], cmd[2]}, Closure(closure), phi);
  if (s)
    for (int i = 0; i < 4; ++i) out[i] = phi[i];
  return int(s.error);
}

int ref_limit(int which, const float cmd[3], int closure, float out[3], float servo[4], int* active, int* index) {
  LimitedCommand<float> r;
  const Status<float> s = limit_command(pick(which), PitchCommand<float>{cmd[0], cmd[1], cmd[2]}, Closure(closure), r);
  if (s) {
    out[0] = r.command.collective, out[1] = r.command.az0, out[2] = r.command.az90;
    for (int i = 0; i < 4; ++i) servo[i] = r.servo[i];
    *active = int(r.active.kind);
    *index = r.active.index;
  }
  return int(s.error);
}

int ref_feasible(int which, const float cmd[3], int closure) {
  return command_feasible(pick(which), PitchCommand<float>{cmd[0], cmd[1], cmd[2]}, Closure(closure)) ? 1 : 0;
}

int ref_blade_pitch(int which, const float pose[3], float azimuth, int closure, float out[8]) {
  BladePitch<float> b;
  const Status<float> s =
      blade_pitch(pick(which), PlatePose<float>{pose[0], pose[1], pose[2]}, azimuth, Closure(closure), b);
  if (s)
    for (int k = 0; k < 8; ++k) out[k] = b[k];
  return int(s.error);
}

}  // extern "C"
