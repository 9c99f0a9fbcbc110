// Reference results for test_capi.c from the C++ float core, through two
// independent model constructions: build_kinematic_model<float> (the C API's
// path: results must be bit-identical) and Model<double>(Params).cast<float>()
// (validate() + cast: results must agree to float rounding).
#include <cstring>

#include "swashplate/core/kinematic_model.hpp"
#include "swashplate/core/limiter.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/rotor_kinematics.hpp"

using namespace swashplate;

namespace {
const Model<float>& core_model() {
  static Model<float> m = [] {
    Model<float> k{ModelNoInit{}};
    build_kinematic_model(KinematicParams<float>{}, k);
    return k;
  }();
  return m;
}
const Model<float>& params_model() {
  static const Model<float> m = Model<double>(Params::table1()).cast<float>();
  return m;
}
const Model<float>& pick(int which) { return which == 0 ? core_model() : params_model(); }
}  // namespace

extern "C" {

int ref_mix(int which, const float cmd[3], int variant, float out[3]) {
  ServoAngles<float> phi;
  const Status<float> s = mix(pick(which), PitchCommand<float>{cmd[0], cmd[1], cmd[2]}, Variant(variant), phi);
  if (s)
    for (int i = 0; i < 3; ++i) out[i] = phi[i];
  return int(s.error);
}

int ref_limit(int which, const float cmd[3], int variant, float out[3], float servo[3], int* active, int* index) {
  LimitedCommand<float> r;
  const Status<float> s = limit_command(pick(which), PitchCommand<float>{cmd[0], cmd[1], cmd[2]}, Variant(variant), r);
  if (s) {
    out[0] = r.command.collective, out[1] = r.command.az0, out[2] = r.command.az90;
    for (int i = 0; i < 3; ++i) servo[i] = r.servo[i];
    *active = int(r.active.kind);
    *index = r.active.index;
  }
  return int(s.error);
}

int ref_feasible(int which, const float cmd[3], int variant) {
  return command_feasible(pick(which), PitchCommand<float>{cmd[0], cmd[1], cmd[2]}, Variant(variant)) ? 1 : 0;
}

int ref_blade_pitch(int which, const float pose[3], float azimuth, int variant, float out[2]) {
  BladePitch<float> b;
  const Status<float> s = blade_pitch(pick(which), PlatePose<float>{pose[0], pose[1], pose[2]}, azimuth, Variant(variant), b);
  if (s) out[0] = b.b1, out[1] = b.b2;
  return int(s.error);
}

}  // extern "C"
