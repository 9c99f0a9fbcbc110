// The operations the Cortex-M4F bench measures, shared by the host generator
// (generate_data.cpp, which runs them on the host's float core to write the
// expected results) and the M4 program (m4bench.cpp, which checks against
// them and counts instructions). Both sides run exactly this code, on the
// same inputs: those of bench/ops.hpp (256 commands, poses, servo angles,
// azimuths, consecutive samples of the paper's motion with the previous
// sample's pose as the tracking seed), carried as plain float arrays.
//
// Every entry point of the C API (bindings/c/swashplate.h) that runs in a
// control loop, plus three C++ core functions the C API does not offer:
//   mix_exact, mix_paper   swp_mix, both variants (command -> servo angles)
//   plate_pose             swp_plate_pose, exact (command -> plate pose)
//   limit                  swp_limit, exact (the commands of the ring are
//                          reachable: one mixer evaluation plus the checks)
//   blade_pitch(_paper)    swp_blade_pitch (plate pose, azimuth -> blade pitches)
//   track_pose             swp_track_pose from the previous sample's pose, at
//                          most 20 Newton steps (bench/ops.hpp's track_op)
//   servo_angles           swashplate::servo_angles, the NR-SM inverse kinematics
//   inverse_dynamics(_paper) swashplate::inverse_dynamics<float>, seeded with
//                          the previous pose (bench/ops.hpp)
//   inverse_torques        swashplate::inverse_torques<float>: the same torques
//                          without the split by part (the firmware's call)
//   linear_mix(_asin)      swashplate::linear_mix, the flight stacks' linear law
//                          linearized at neutral (baseline of bench/README.md)
//   mix_harmonic           swp_mix_harmonic, exact, with the ring's commands' content
//   NAME_h3_120, NAME_h4_90  mix_exact, mix_harmonic, track_pose,
//                          inverse_dynamics and inverse_torques on those
//                          templates (TemplateContext)
//   loop                   no call: the cost of the measuring loop itself
// The C++ functions use Model<float>() (the default Params, as bench/ops.hpp);
// the C API its own model from swp_init(m, NULL) (built in float).
#pragma once

#include <cstdint>

#include "swashplate.h"
#include "swashplate/core/dynamics.hpp"
#include "swashplate/core/linear_mixer.hpp"
#include "swashplate/core/plate_kinematics.hpp"

namespace m4bench {

// The ring of bench/ops.hpp (kRing there; generate_data.cpp checks they agree).
constexpr int kRing = 256;

// The inputs as plain arrays (the same bits on the host and the M4: written
// as hexadecimal float literals by the generator).
struct Inputs {
  float cmd[kRing][3];        // collective, az0, az90 (rad)
  float pose[kRing][3];       // h (m), alpha, beta (rad)
  float phi[kRing][3];        // servo angles of `pose` (rad)
  float azimuth[kRing];       // rotor azimuth (rad)
  float q[kRing][4];          // the state: phi_1..3 and the azimuth, with rates and accelerations
  float qd[kRing][4];
  float qdd[kRing][4];
  float loads[kRing][2];      // blade moments (N m)
  float prev_pose[kRing][3];  // pose of the sample 1 ms earlier (tracking seed)
  float prev_phi[kRing][3];   // its servo angles
};

// One call's observable result: its status and up to six outputs.
constexpr int kMaxOutputs = 6;
struct Outcome {
  int status;
  int count;  // outputs used
  float v[kMaxOutputs];
};

// The models and the inputs in the types the calls take, built once.
struct Context {
  swp_model c_model;                     // swp_init(&c_model, NULL)
  swashplate::Model<float> model;        // Model<float>(Params{})
  swashplate::LinearMixer<float> linear;  // linearize(model, exact) at neutral
  int init_status;                       // swp_init, linearize: 0 when both succeeded
  swp_command c_cmd[kRing];
  swp_pose c_pose[kRing], c_prev_pose[kRing];
  float c_phi[kRing][SWP_MAX_SERVOS];
  float azimuth[kRing];
  swashplate::PitchCommand<float> cmd[kRing];
  swashplate::PlatePose<float> pose[kRing];
  swashplate::TrackingSeed<float> seed[kRing];
  swashplate::MechanismState<float> state[kRing];
  swashplate::BladeMoments<float> loads[kRing];

  explicit Context(const Inputs& in) {
    init_status = swp_init(&c_model, nullptr);
    const swashplate::Status<float> s = swashplate::linearize(model, swashplate::Closure::exact, linear);
    if (init_status == 0) init_status = int(s.error);
    for (int k = 0; k < kRing; ++k) {
      c_cmd[k] = swp_command{in.cmd[k][0], in.cmd[k][1], in.cmd[k][2]};
      c_pose[k] = swp_pose{in.pose[k][0], in.pose[k][1], in.pose[k][2]};
      c_prev_pose[k] = swp_pose{in.prev_pose[k][0], in.prev_pose[k][1], in.prev_pose[k][2]};
      for (int i = 0; i < SWP_MAX_SERVOS; ++i) c_phi[k][i] = i < 3 ? in.phi[k][i] : 0.0f;
      azimuth[k] = in.azimuth[k];
      cmd[k] = {in.cmd[k][0], in.cmd[k][1], in.cmd[k][2]};
      pose[k] = {in.pose[k][0], in.pose[k][1], in.pose[k][2]};
      seed[k].pose = {in.prev_pose[k][0], in.prev_pose[k][1], in.prev_pose[k][2]};
      seed[k].guess = seed[k].pose;
      for (int i = 0; i < 3; ++i) {
        seed[k].phi[i] = in.prev_phi[k][i];
        state[k].phi[i] = in.q[k][i];
        state[k].phi_dot[i] = in.qd[k][i];
        state[k].phi_ddot[i] = in.qdd[k][i];
      }
      state[k].azimuth = in.q[k][3];
      state[k].azimuth_rate = in.qd[k][3];
      state[k].azimuth_accel = in.qdd[k][3];
      loads[k][0] = in.loads[k][0];
      loads[k][1] = in.loads[k][1];
    }
  }
};

// The heads people fly besides Table 1 (io/templates.cpp): h3-120 (driver
// ring) and h4-90 (four servos, four blades). Their inputs are those of
// bench/ops.hpp's Inputs(template, false), written by the generator with
// the templates' descriptions (template_params: the Params, for the C++
// core and, through to_c_params, for swp_init).
constexpr int kTemplates = 2;
inline const char* const kTemplateNames[kTemplates] = {"h3-120", "h4-90"};
struct TemplateInputs {
  float cmd[kRing][3];        // collective, az0, az90 (rad)
  float phi[kRing][4];        // servo angles of the pose (rad)
  float prev_pose[kRing][3];  // the tracking seed
  float prev_phi[kRing][4];
  float q[kRing][5];          // phi_1..4 and the azimuth, with rates and accelerations
  float qd[kRing][5];
  float qdd[kRing][5];
  float loads[kRing][4];      // blade moments (N m)
};
extern const TemplateInputs kTemplateInputs[kTemplates];
void template_params(int t, swashplate::Params& p);

// The kinematic description of p for swp_init (floats).
inline void to_c_params(const swashplate::Params& p, swp_params& c) {
  auto v3 = [](float* o, const swashplate::Vec3<double>& v) {
    for (int i = 0; i < 3; ++i) o[i] = float(v[i]);
  };
  c.plate_height = float(p.plate.height);
  c.guide_azimuth = float(p.plate.guide_azimuth);
  c.servo_count = p.servo_count;
  for (int i = 0; i < SWP_MAX_SERVOS; ++i) {
    const swashplate::ServoDescription<double>& d = p.servo[i];
    v3(c.servo[i].pivot, d.pivot);
    v3(c.servo[i].axis, d.axis);
    v3(c.servo[i].arm, d.arm);
    v3(c.servo[i].ball, d.ball);
    c.servo[i].rod = float(d.rod);
    c.servo[i].travel_min = float(d.travel_min);
    c.servo[i].travel_max = float(d.travel_max);
  }
  c.blades = p.rotor.blades;
  c.hub_height = float(p.rotor.hub_height);
  c.ring_yaw = int(p.rotor.ring_yaw);
  c.rotation = int(p.rotor.rotation);
  c.driver_azimuth = float(p.rotor.driver_azimuth);
  v3(c.feathering_axis, p.rotor.blade.feathering_axis);
  v3(c.horn, p.rotor.blade.horn);
  v3(c.ring_ball, p.rotor.blade.ring_ball);
  c.link = float(p.rotor.blade.link);
}

struct TemplateContext {
  swp_model c_model;
  swashplate::Model<float> model;
  int init_status = 0;
  int servos = 3;
  swp_command c_cmd[kRing];
  swp_harmonic c_harmonic[kRing];
  swp_pose c_prev_pose[kRing];
  float c_phi[kRing][SWP_MAX_SERVOS];
  swashplate::TrackingSeed<float> seed[kRing];
  swashplate::MechanismState<float> state[kRing];
  swashplate::BladeMoments<float> loads[kRing];

  TemplateContext(const TemplateInputs& in, const swashplate::Params& p) : model(p) {
    swp_params cp;
    to_c_params(p, cp);
    init_status = swp_init(&c_model, &cp);
    if (!model.valid && init_status == 0) init_status = -1;
    servos = model.servo_count;
    for (int k = 0; k < kRing; ++k) {
      c_cmd[k] = swp_command{in.cmd[k][0], in.cmd[k][1], in.cmd[k][2]};
      c_harmonic[k] = swp_harmonic{in.cmd[k][0], in.cmd[k][1] - in.cmd[k][0], in.cmd[k][2] - in.cmd[k][0]};
      c_prev_pose[k] = swp_pose{in.prev_pose[k][0], in.prev_pose[k][1], in.prev_pose[k][2]};
      seed[k].pose = {in.prev_pose[k][0], in.prev_pose[k][1], in.prev_pose[k][2]};
      seed[k].guess = seed[k].pose;
      for (int i = 0; i < 4; ++i) {
        c_phi[k][i] = in.phi[k][i];
        seed[k].phi[i] = in.prev_phi[k][i];
        state[k].phi[i] = in.q[k][i];
        state[k].phi_dot[i] = in.qd[k][i];
        state[k].phi_ddot[i] = in.qdd[k][i];
        loads[k][i] = in.loads[k][i];
      }
      state[k].azimuth = in.q[k][4];
      state[k].azimuth_rate = in.qd[k][4];
      state[k].azimuth_accel = in.qdd[k][4];
    }
  }
};
// Set by the generator and the M4 program before any template operation runs.
inline const TemplateContext* g_templates[kTemplates] = {nullptr, nullptr};

#define M4BENCH_INLINE inline __attribute__((always_inline))

// Each operation: one call on input k; returns a value that depends on the
// result (so the measuring loop cannot drop the call) and, when kCheck,
// writes the whole outcome.
template <bool kCheck>
M4BENCH_INLINE void put(Outcome& o, int status, const float* v, int n) {
  if constexpr (kCheck) {
    o.status = status;
    o.count = n;
    for (int i = 0; i < kMaxOutputs; ++i) o.v[i] = i < n ? v[i] : 0.0f;
  }
}

template <bool kCheck, int kVariant>
M4BENCH_INLINE float op_mix(const Context& c, int k, Outcome& o) {
  float servo[SWP_MAX_SERVOS] = {0.0f, 0.0f, 0.0f, 0.0f};
  const int s = swp_mix(&c.c_model, &c.c_cmd[k], kVariant, servo);
  put<kCheck>(o, s, servo, 3);
  return servo[1];
}

template <bool kCheck>
M4BENCH_INLINE float op_plate_pose(const Context& c, int k, Outcome& o) {
  swp_pose x = {0.0f, 0.0f, 0.0f};
  const int s = swp_plate_pose(&c.c_model, &c.c_cmd[k], SWP_CLOSURE_EXACT, &x);
  const float v[3] = {x.h, x.alpha, x.beta};
  put<kCheck>(o, s, v, 3);
  return x.alpha;
}

template <bool kCheck>
M4BENCH_INLINE float op_limit(const Context& c, int k, Outcome& o) {
  swp_command out = {0.0f, 0.0f, 0.0f};
  float servo[SWP_MAX_SERVOS] = {0.0f, 0.0f, 0.0f, 0.0f};
  swp_limit_info info;
  const int s = swp_limit(&c.c_model, &c.c_cmd[k], SWP_CLOSURE_EXACT, &out, servo, &info);
  const float v[6] = {out.collective, out.az0, out.az90, servo[0], servo[1], servo[2]};
  put<kCheck>(o, s, v, 6);
  return servo[1];
}

template <bool kCheck, int kVariant>
M4BENCH_INLINE float op_blade_pitch(const Context& c, int k, Outcome& o) {
  float pitch[SWP_MAX_BLADES] = {};
  const int s = swp_blade_pitch(&c.c_model, &c.c_pose[k], c.azimuth[k], kVariant, pitch);
  put<kCheck>(o, s, pitch, 2);
  return pitch[0];
}

template <bool kCheck>
M4BENCH_INLINE float op_track_pose(const Context& c, int k, Outcome& o) {
  swp_pose x = c.c_prev_pose[k];
  const int s = swp_track_pose(&c.c_model, c.c_phi[k], 20, &x, nullptr);
  const float v[3] = {x.h, x.alpha, x.beta};
  put<kCheck>(o, s, v, 3);
  return x.h;
}

template <bool kCheck>
M4BENCH_INLINE float op_servo_angles(const Context& c, int k, Outcome& o) {
  swashplate::ServoAngles<float> out;
  const swashplate::Status<float> s = swashplate::servo_angles(c.model, c.pose[k], out);
  put<kCheck>(o, int(s.error), out.phi.data(), 3);
  return out.phi[0];
}

template <bool kCheck, swashplate::Closure kVariant>
M4BENCH_INLINE float op_inverse_dynamics(const Context& c, int k, Outcome& o) {
  swashplate::InverseDynamics<float> r;
  const swashplate::Status<float> s =
      swashplate::inverse_dynamics(c.model, c.state[k], c.loads[k], kVariant, r, &c.seed[k]);
  const float v[4] = {r.total.tau[0], r.total.tau[1], r.total.tau[2], r.total.tau_t};
  put<kCheck>(o, int(s.error), v, 4);
  return r.total.tau[0];
}

template <bool kCheck>
M4BENCH_INLINE float op_inverse_torques(const Context& c, int k, Outcome& o) {
  swashplate::Torques<float> r;
  const swashplate::Status<float> s =
      swashplate::inverse_torques(c.model, c.state[k], c.loads[k], swashplate::Closure::exact, r, &c.seed[k]);
  const float v[4] = {r.tau[0], r.tau[1], r.tau[2], r.tau_t};
  put<kCheck>(o, int(s.error), v, 4);
  return r.tau[0];
}

template <bool kCheck, swashplate::ArmCorrection kArm>
M4BENCH_INLINE float op_linear_mix(const Context& c, int k, Outcome& o) {
  swashplate::ServoAngles<float> out;
  const swashplate::Status<float> s = swashplate::linear_mix(c.linear, c.cmd[k], kArm, out);
  put<kCheck>(o, int(s.error), out.phi.data(), 3);
  return out.phi[1];
}

template <bool kCheck>
M4BENCH_INLINE float op_mix_harmonic(const Context& c, int k, Outcome& o) {
  float servo[SWP_MAX_SERVOS] = {0.0f, 0.0f, 0.0f, 0.0f};
  const swp_harmonic h{c.c_cmd[k].collective, c.c_cmd[k].az0 - c.c_cmd[k].collective,
                       c.c_cmd[k].az90 - c.c_cmd[k].collective};
  const int s = swp_mix_harmonic(&c.c_model, &h, SWP_CLOSURE_EXACT, servo);
  put<kCheck>(o, s, servo, 3);
  return servo[1];
}

// The operations on template t.
template <bool kCheck, int kT>
M4BENCH_INLINE float op_t_mix_exact(const Context&, int k, Outcome& o) {
  const TemplateContext& c = *g_templates[kT];
  float servo[SWP_MAX_SERVOS] = {0.0f, 0.0f, 0.0f, 0.0f};
  const int s = swp_mix(&c.c_model, &c.c_cmd[k], SWP_CLOSURE_EXACT, servo);
  put<kCheck>(o, s, servo, c.servos);
  return servo[1];
}
template <bool kCheck, int kT>
M4BENCH_INLINE float op_t_mix_harmonic(const Context&, int k, Outcome& o) {
  const TemplateContext& c = *g_templates[kT];
  float servo[SWP_MAX_SERVOS] = {0.0f, 0.0f, 0.0f, 0.0f};
  const int s = swp_mix_harmonic(&c.c_model, &c.c_harmonic[k], SWP_CLOSURE_EXACT, servo);
  put<kCheck>(o, s, servo, c.servos);
  return servo[1];
}
template <bool kCheck, int kT>
M4BENCH_INLINE float op_t_track_pose(const Context&, int k, Outcome& o) {
  const TemplateContext& c = *g_templates[kT];
  swp_pose x = c.c_prev_pose[k];
  const int s = swp_track_pose(&c.c_model, c.c_phi[k], 20, &x, nullptr);
  const float v[3] = {x.h, x.alpha, x.beta};
  put<kCheck>(o, s, v, 3);
  return x.h;
}
template <bool kCheck, int kT>
M4BENCH_INLINE float op_t_inverse_dynamics(const Context&, int k, Outcome& o) {
  const TemplateContext& c = *g_templates[kT];
  swashplate::InverseDynamics<float> r;
  const swashplate::Status<float> s =
      swashplate::inverse_dynamics(c.model, c.state[k], c.loads[k], swashplate::Closure::exact, r, &c.seed[k]);
  const float v[5] = {r.total.tau[0], r.total.tau[1], r.total.tau[2], r.total.tau[3], r.total.tau_t};
  put<kCheck>(o, int(s.error), v, 5);
  return r.total.tau[0];
}

template <bool kCheck, int kT>
M4BENCH_INLINE float op_t_inverse_torques(const Context&, int k, Outcome& o) {
  const TemplateContext& c = *g_templates[kT];
  swashplate::Torques<float> r;
  const swashplate::Status<float> s =
      swashplate::inverse_torques(c.model, c.state[k], c.loads[k], swashplate::Closure::exact, r, &c.seed[k]);
  const float v[5] = {r.tau[0], r.tau[1], r.tau[2], r.tau[3], r.tau_t};
  put<kCheck>(o, int(s.error), v, 5);
  return r.tau[0];
}

template <bool kCheck>
M4BENCH_INLINE float op_loop(const Context&, int k, Outcome& o) {
  const float v[1] = {float(k)};
  put<kCheck>(o, 0, v, 1);
  return float(k);
}

// The operations by name (namespace op: these names are also the core's).
namespace op {
template <bool C> M4BENCH_INLINE float mix_exact(const Context& c, int k, Outcome& o) { return op_mix<C, SWP_CLOSURE_EXACT>(c, k, o); }
template <bool C> M4BENCH_INLINE float mix_paper(const Context& c, int k, Outcome& o) { return op_mix<C, SWP_CLOSURE_PAPER>(c, k, o); }
template <bool C> M4BENCH_INLINE float plate_pose(const Context& c, int k, Outcome& o) { return op_plate_pose<C>(c, k, o); }
template <bool C> M4BENCH_INLINE float limit(const Context& c, int k, Outcome& o) { return op_limit<C>(c, k, o); }
template <bool C> M4BENCH_INLINE float blade_pitch(const Context& c, int k, Outcome& o) { return op_blade_pitch<C, SWP_CLOSURE_EXACT>(c, k, o); }
template <bool C> M4BENCH_INLINE float blade_pitch_paper(const Context& c, int k, Outcome& o) { return op_blade_pitch<C, SWP_CLOSURE_PAPER>(c, k, o); }
template <bool C> M4BENCH_INLINE float track_pose(const Context& c, int k, Outcome& o) { return op_track_pose<C>(c, k, o); }
template <bool C> M4BENCH_INLINE float servo_angles(const Context& c, int k, Outcome& o) { return op_servo_angles<C>(c, k, o); }
template <bool C> M4BENCH_INLINE float inverse_dynamics(const Context& c, int k, Outcome& o) {
  return op_inverse_dynamics<C, swashplate::Closure::exact>(c, k, o);
}
template <bool C> M4BENCH_INLINE float inverse_dynamics_paper(const Context& c, int k, Outcome& o) {
  return op_inverse_dynamics<C, swashplate::Closure::paper>(c, k, o);
}
template <bool C> M4BENCH_INLINE float inverse_torques(const Context& c, int k, Outcome& o) {
  return op_inverse_torques<C>(c, k, o);
}
template <bool C> M4BENCH_INLINE float linear_mix(const Context& c, int k, Outcome& o) {
  return op_linear_mix<C, swashplate::ArmCorrection::none>(c, k, o);
}
template <bool C> M4BENCH_INLINE float linear_mix_asin(const Context& c, int k, Outcome& o) {
  return op_linear_mix<C, swashplate::ArmCorrection::asin>(c, k, o);
}
template <bool C> M4BENCH_INLINE float mix_harmonic(const Context& c, int k, Outcome& o) { return op_mix_harmonic<C>(c, k, o); }
#define M4BENCH_TEMPLATE_OPS(suffix, t)                                                                  \
  template <bool C> M4BENCH_INLINE float mix_exact_##suffix(const Context& c, int k, Outcome& o) {      \
    return op_t_mix_exact<C, t>(c, k, o);                                                                \
  }                                                                                                      \
  template <bool C> M4BENCH_INLINE float mix_harmonic_##suffix(const Context& c, int k, Outcome& o) {   \
    return op_t_mix_harmonic<C, t>(c, k, o);                                                             \
  }                                                                                                      \
  template <bool C> M4BENCH_INLINE float track_pose_##suffix(const Context& c, int k, Outcome& o) {     \
    return op_t_track_pose<C, t>(c, k, o);                                                               \
  }                                                                                                      \
  template <bool C> M4BENCH_INLINE float inverse_dynamics_##suffix(const Context& c, int k, Outcome& o) { \
    return op_t_inverse_dynamics<C, t>(c, k, o);                                                         \
  }                                                                                                      \
  template <bool C> M4BENCH_INLINE float inverse_torques_##suffix(const Context& c, int k, Outcome& o) { \
    return op_t_inverse_torques<C, t>(c, k, o);                                                          \
  }
M4BENCH_TEMPLATE_OPS(h3_120, 0)
M4BENCH_TEMPLATE_OPS(h4_90, 1)
#undef M4BENCH_TEMPLATE_OPS
template <bool C> M4BENCH_INLINE float loop(const Context& c, int k, Outcome& o) { return op_loop<C>(c, k, o); }
}  // namespace op

// The table, in output order: X(name) for each operation of namespace op.
#define M4BENCH_OPERATIONS(X) \
  X(mix_exact)                \
  X(mix_paper)                \
  X(plate_pose)               \
  X(limit)                    \
  X(blade_pitch)              \
  X(blade_pitch_paper)        \
  X(track_pose)               \
  X(servo_angles)             \
  X(inverse_dynamics)         \
  X(inverse_dynamics_paper)   \
  X(inverse_torques)          \
  X(linear_mix)               \
  X(linear_mix_asin)          \
  X(mix_harmonic)             \
  X(mix_exact_h3_120)         \
  X(mix_harmonic_h3_120)      \
  X(track_pose_h3_120)        \
  X(inverse_dynamics_h3_120)  \
  X(inverse_torques_h3_120)   \
  X(mix_exact_h4_90)          \
  X(mix_harmonic_h4_90)       \
  X(track_pose_h4_90)         \
  X(inverse_dynamics_h4_90)   \
  X(inverse_torques_h4_90)    \
  X(loop)

#define M4BENCH_COUNT_ONE(name) +1
constexpr int kOperationCount = 0 M4BENCH_OPERATIONS(M4BENCH_COUNT_ONE);
#undef M4BENCH_COUNT_ONE

// What the generator writes (m4bench_data.cpp in the build directory) and
// the M4 program reads: the inputs and, per operation in table order and
// per input, the host float core's outcome.
extern const Inputs kInputs;
extern const Outcome kExpected[kOperationCount][kRing];

}  // namespace m4bench
