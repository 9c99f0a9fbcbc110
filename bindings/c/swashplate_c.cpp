// The C API (swashplate.h) over the float core. Freestanding: no heap, no
// exceptions, no I/O, no double arithmetic: the model is built in float by
// the core's one construction, build_model<float>.
#include "swashplate.h"

#include <cstdint>
#include <new>

#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/limiter.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/model.hpp"
#include "swashplate/core/plate_kinematics.hpp"
#include "swashplate/core/rotor_kinematics.hpp"

namespace {

using swashplate::Error;
using swashplate::Model;
using swashplate::Status;
using swashplate::Closure;

// The C codes are the table's (core/errors.def): a code missing from
// swashplate.h fails to compile here, a wrong value or count fails the assert.
#define SWASHPLATE_ERROR(id, C_ID, value, exit_class, name, meaning) \
  static_assert(SWP_##C_ID == int(Error::id), "swashplate.h: SWP_" #C_ID " differs from core/errors.def");
#include "swashplate/core/errors.def"
#undef SWASHPLATE_ERROR
static_assert(SWP_STATUS_COUNT == swashplate::kErrorCount, "swashplate.h: SWP_STATUS_COUNT differs from core/errors.def");
static_assert(SWP_CLOSURE_EXACT == int(swashplate::Closure::exact) && SWP_CLOSURE_PAPER == int(swashplate::Closure::paper));
static_assert(SWP_RING_RELATIVE == int(swashplate::RingYaw::relative) && SWP_RING_DRIVER == int(swashplate::RingYaw::driver));
static_assert(SWP_ROTATION_CCW == int(swashplate::Rotation::ccw) && SWP_ROTATION_CW == int(swashplate::Rotation::cw));
static_assert(SWP_MAX_SERVOS == swashplate::kMaxServos && SWP_MAX_BLADES == swashplate::kMaxBlades);
static_assert(SWP_LIMIT_NONE == int(swashplate::Constraint::none));
static_assert(SWP_LIMIT_SERVO_MIN == int(swashplate::Constraint::servo_min));
static_assert(SWP_LIMIT_SERVO_MAX == int(swashplate::Constraint::servo_max));
static_assert(SWP_LIMIT_LOWER_ROD == int(swashplate::Constraint::lower_rod));
static_assert(SWP_LIMIT_UPPER_ROD == int(swashplate::Constraint::upper_rod));
static_assert(SWP_LIMIT_OTHER == int(swashplate::Constraint::other));

// What lives in swp_model::storage.
struct Impl {
  std::uint32_t magic;
  Model<float> model;
  Impl() noexcept : magic(0), model(swashplate::ModelNoInit{}) {}
};
constexpr std::uint32_t kMagic = 0x31505753u;  // "SWP1"
// The storage is an array of floats (C99 cannot ask for more alignment), so
// the Impl sits at the first address inside it aligned for Impl.
static_assert(sizeof(Impl) + alignof(Impl) <= sizeof(swp_model), "enlarge SWP_MODEL_WORDS");

void* aligned_storage(const swp_model* m) noexcept {
  const std::uintptr_t a = reinterpret_cast<std::uintptr_t>(m->storage);
  const std::uintptr_t al = alignof(Impl);
  return reinterpret_cast<void*>((a + al - 1) / al * al);
}

const Model<float>* model_of(const swp_model* m) noexcept {
  if (!m) return nullptr;
  const Impl* impl = std::launder(reinterpret_cast<const Impl*>(aligned_storage(m)));
  return impl->magic == kMagic ? &impl->model : nullptr;
}

int code(const Status<float>& s) noexcept { return int(s.error); }

bool closure_of(int v, Closure& out) noexcept {
  if (v != SWP_CLOSURE_EXACT && v != SWP_CLOSURE_PAPER) return false;
  out = Closure(v);
  return true;
}

swashplate::Vec3<float> vec(const float (&v)[3]) noexcept { return {v[0], v[1], v[2]}; }

void put_servos(const Model<float>& m, const swashplate::ServoAngles<float>& phi, float* out) noexcept {
  for (int i = 0; i < SWP_MAX_SERVOS; ++i) out[i] = i < m.servo_count ? phi[i] : 0.0f;
}

swashplate::PitchCommand<float> command_of(const swp_command& c) noexcept { return {c.collective, c.az0, c.az90}; }

}  // namespace

extern "C" {

void swp_default_params(swp_params* p) {
  if (!p) return;
  const swashplate::BasicParams<float> d = swashplate::table1_params<float>();
  auto put = [](float (&o)[3], const swashplate::Vec3<float>& v) { o[0] = v[0], o[1] = v[1], o[2] = v[2]; };
  p->plate_height = d.plate.height;
  p->guide_azimuth = d.plate.guide_azimuth;
  p->servo_count = d.servo_count;
  for (int i = 0; i < SWP_MAX_SERVOS; ++i) {
    const swashplate::ServoDescription<float>& s = d.servo[i];
    swp_servo& o = p->servo[i];
    put(o.pivot, s.pivot), put(o.axis, s.axis), put(o.arm, s.arm), put(o.ball, s.ball);
    o.rod = s.rod, o.travel_min = s.travel_min, o.travel_max = s.travel_max;
  }
  p->blades = d.rotor.blades;
  p->hub_height = d.rotor.hub_height;
  p->ring_yaw = int(d.rotor.ring_yaw);
  p->driver_azimuth = d.rotor.driver_azimuth;
  put(p->feathering_axis, d.rotor.blade.feathering_axis);
  put(p->horn, d.rotor.blade.horn);
  put(p->ring_ball, d.rotor.blade.ring_ball);
  p->link = d.rotor.blade.link;
  p->rotation = int(d.rotor.rotation);
}

int swp_init(swp_model* m, const swp_params* p) {
  if (!m) return SWP_E_INVALID_ARGUMENT;
  swp_params def;
  if (!p) {
    swp_default_params(&def);
    p = &def;
  }
  // A kinematic description: no mass data (the C API has no dynamics).
  swashplate::BasicParams<float> d{swashplate::ParamsNoInit{}};
  d.gravity = 9.81f;
  d.plate = {p->plate_height, p->guide_azimuth, 0.0f, swashplate::Vec3<float>::Zero()};
  d.servo_count = p->servo_count;
  for (int i = 0; i < SWP_MAX_SERVOS; ++i) {
    const swp_servo& s = p->servo[i];
    d.servo[i] = swashplate::ServoDescription<float>{};
    d.servo[i].pivot = vec(s.pivot), d.servo[i].axis = vec(s.axis), d.servo[i].arm = vec(s.arm);
    d.servo[i].ball = vec(s.ball);
    d.servo[i].rod = s.rod, d.servo[i].travel_min = s.travel_min, d.servo[i].travel_max = s.travel_max;
  }
  d.rotor = swashplate::RotorDescription<float>{};
  d.rotor.blades = p->blades;
  d.rotor.hub_height = p->hub_height;
  d.rotor.ring_yaw = swashplate::RingYaw(p->ring_yaw < 0 ? 255 : p->ring_yaw > 255 ? 255 : p->ring_yaw);
  d.rotor.driver_azimuth = p->driver_azimuth;
  d.rotor.blade.feathering_axis = vec(p->feathering_axis);
  d.rotor.blade.horn = vec(p->horn);
  d.rotor.blade.ring_ball = vec(p->ring_ball);
  d.rotor.blade.link = p->link;
  d.rotor.rotation = swashplate::Rotation(p->rotation < 0 ? 255 : p->rotation > 255 ? 255 : p->rotation);
  d.has_mass_data = false;
  Impl* impl = ::new (aligned_storage(m)) Impl;
  const int rc = code(swashplate::build_model(d, impl->model));
  impl->magic = kMagic;  // also when invalid: calls then report SWP_E_INVALID_MODEL through the model
  return rc;
}

int swp_servo_count(const swp_model* m) {
  const Model<float>* model = model_of(m);
  return model && model->valid ? model->servo_count : 0;
}

int swp_blade_count(const swp_model* m) {
  const Model<float>* model = model_of(m);
  return model && model->valid ? model->rotor.blades : 0;
}

int swp_mix(const swp_model* m, const swp_command* cmd, int closure, float servo[SWP_MAX_SERVOS]) {
  const Model<float>* model = model_of(m);
  if (!model) return SWP_E_INVALID_MODEL;
  Closure v;
  if (!cmd || !servo || !closure_of(closure, v)) return SWP_E_INVALID_ARGUMENT;
  swashplate::ServoAngles<float> phi;
  const Status<float> s = swashplate::mix(*model, command_of(*cmd), v, phi);
  if (s) put_servos(*model, phi, servo);
  return code(s);
}

int swp_mix_harmonic(const swp_model* m, const swp_harmonic* cmd, int closure, float servo[SWP_MAX_SERVOS]) {
  const Model<float>* model = model_of(m);
  if (!model) return SWP_E_INVALID_MODEL;
  Closure v;
  if (!cmd || !servo || !closure_of(closure, v)) return SWP_E_INVALID_ARGUMENT;
  swashplate::ServoAngles<float> phi;
  const Status<float> s =
      swashplate::mix(*model, swashplate::HarmonicCommand<float>{cmd->collective, cmd->lateral, cmd->longitudinal}, v, phi);
  if (s) put_servos(*model, phi, servo);
  return code(s);
}

int swp_servo_angles(const swp_model* m, const swp_pose* pose, float servo[SWP_MAX_SERVOS]) {
  const Model<float>* model = model_of(m);
  if (!model) return SWP_E_INVALID_MODEL;
  if (!pose || !servo) return SWP_E_INVALID_ARGUMENT;
  swashplate::ServoAngles<float> phi;
  const Status<float> s = swashplate::servo_angles(*model, swashplate::PlatePose<float>{pose->h, pose->alpha, pose->beta}, phi);
  if (s) put_servos(*model, phi, servo);
  return code(s);
}

int swp_plate_pose(const swp_model* m, const swp_command* cmd, int closure, swp_pose* pose) {
  const Model<float>* model = model_of(m);
  if (!model) return SWP_E_INVALID_MODEL;
  Closure v;
  if (!cmd || !pose || !closure_of(closure, v)) return SWP_E_INVALID_ARGUMENT;
  swashplate::PlatePose<float> x;
  const Status<float> s = swashplate::plate_pose(*model, command_of(*cmd), v, x);
  if (s) *pose = swp_pose{x.h, x.alpha, x.beta};
  return code(s);
}

int swp_limit(const swp_model* m, const swp_command* in, int closure, swp_command* out,
              float servo[SWP_MAX_SERVOS], swp_limit_info* info) {
  const Model<float>* model = model_of(m);
  if (!model) return SWP_E_INVALID_MODEL;
  Closure v;
  if (!in || !out || !servo || !closure_of(closure, v)) return SWP_E_INVALID_ARGUMENT;
  swashplate::LimitedCommand<float> r;
  const Status<float> s = swashplate::limit_command(*model, command_of(*in), v, r);
  if (!s) return code(s);
  *out = swp_command{r.command.collective, r.command.az0, r.command.az90};
  put_servos(*model, r.servo, servo);
  if (info) {
    info->limited = r.limited ? 1 : 0;
    info->collective_clamped = r.collective_clamped ? 1 : 0;
    info->active = int(r.active.kind);
    info->index = r.active.index;
    info->collective_scale = r.collective_scale;
    info->cyclic_scale = r.cyclic_scale;
  }
  return SWP_OK;
}

int swp_blade_pitch(const swp_model* m, const swp_pose* pose, float azimuth, int closure,
                    float pitch[SWP_MAX_BLADES]) {
  const Model<float>* model = model_of(m);
  if (!model) return SWP_E_INVALID_MODEL;
  Closure v;
  if (!pose || !pitch || !closure_of(closure, v)) return SWP_E_INVALID_ARGUMENT;
  swashplate::BladePitch<float> b;
  const Status<float> s =
      swashplate::blade_pitch(*model, swashplate::PlatePose<float>{pose->h, pose->alpha, pose->beta}, azimuth, v, b);
  if (s)
    for (int k = 0; k < SWP_MAX_BLADES; ++k) pitch[k] = k < model->rotor.blades ? b[k] : 0.0f;
  return code(s);
}

int swp_track_pose(const swp_model* m, const float servo[SWP_MAX_SERVOS], int max_iterations, swp_pose* pose,
                   float* binding) {
  const Model<float>* model = model_of(m);
  if (!model) return SWP_E_INVALID_MODEL;
  if (!servo || !pose) return SWP_E_INVALID_ARGUMENT;
  swashplate::ServoAngles<float> phi;
  for (int i = 0; i < model->servo_count; ++i) phi[i] = servo[i];
  const swashplate::PlatePose<float> seed{pose->h, pose->alpha, pose->beta};
  swashplate::PlatePose<float> x;
  const Status<float> s = swashplate::track_pose(*model, phi, seed, x, max_iterations > 0 ? max_iterations : 10);
  if (s) {
    *pose = swp_pose{x.h, x.alpha, x.beta};
    if (binding) *binding = model->servo_count == 4 ? swashplate::binding(*model, x, phi) : 0.0f;
  }
  return code(s);
}

const char* swp_status_string(int status) {
  if (status < 0 || status >= SWP_STATUS_COUNT) return "unknown status";
  return swashplate::to_string(Error(status));
}

}  // extern "C"
