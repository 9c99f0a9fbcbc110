// The C API (swashplate.h) over the float core. Freestanding: no heap, no
// exceptions, no I/O, no double arithmetic, nothing from params.cpp.
#include "swashplate.h"

#include <cstdint>
#include <new>

#include "swashplate/core/kinematic_model.hpp"
#include "swashplate/core/limiter.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/rotor_kinematics.hpp"

namespace {

using swashplate::Error;
using swashplate::Model;
using swashplate::Status;
using swashplate::Variant;

// The C codes are the table's (core/errors.def): a code missing from
// swashplate.h fails to compile here, a wrong value or count fails the assert.
#define SWASHPLATE_ERROR(id, C_ID, value, exit_class, name, meaning) \
  static_assert(SWP_##C_ID == int(Error::id), "swashplate.h: SWP_" #C_ID " differs from core/errors.def");
#include "swashplate/core/errors.def"
#undef SWASHPLATE_ERROR
static_assert(SWP_STATUS_COUNT == swashplate::kErrorCount, "swashplate.h: SWP_STATUS_COUNT differs from core/errors.def");
static_assert(SWP_VARIANT_EXACT == int(Variant::exact) && SWP_VARIANT_PAPER == int(Variant::paper));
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
static_assert(sizeof(Impl) <= sizeof(swp_model), "enlarge SWP_MODEL_WORDS");
static_assert(alignof(Impl) <= alignof(swp_model), "swp_model storage is under-aligned");

const Model<float>* model_of(const swp_model* m) noexcept {
  if (!m) return nullptr;
  const Impl* impl = std::launder(reinterpret_cast<const Impl*>(m->storage));
  return impl->magic == kMagic ? &impl->model : nullptr;
}

int code(const Status<float>& s) noexcept { return int(s.error); }

bool variant_of(int v, Variant& out) noexcept {
  if (v != SWP_VARIANT_EXACT && v != SWP_VARIANT_PAPER) return false;
  out = Variant(v);
  return true;
}

swashplate::PitchCommand<float> command_of(const swp_command& c) noexcept { return {c.collective, c.az0, c.az90}; }

}  // namespace

extern "C" {

void swp_default_params(swp_params* p) {
  if (!p) return;
  const swashplate::KinematicParams<float> d;
  p->L = d.L, p->r = d.r, p->H = d.H, p->l_BC = d.l_BC;
  p->H_R = d.H_R, p->L_R = d.L_R, p->r_R = d.r_R, p->l_ED = d.l_ED;
  for (int i = 0; i < 3; ++i) p->servo_min[i] = d.servo_min[i], p->servo_max[i] = d.servo_max[i];
}

int swp_init(swp_model* m, const swp_params* p) {
  if (!m) return SWP_E_INVALID_ARGUMENT;
  swp_params d;
  if (!p) {
    swp_default_params(&d);
    p = &d;
  }
  swashplate::KinematicParams<float> k;
  k.L = p->L, k.r = p->r, k.H = p->H, k.l_BC = p->l_BC;
  k.H_R = p->H_R, k.L_R = p->L_R, k.r_R = p->r_R, k.l_ED = p->l_ED;
  for (int i = 0; i < 3; ++i) k.servo_min[i] = p->servo_min[i], k.servo_max[i] = p->servo_max[i];
  Impl* impl = ::new (static_cast<void*>(m->storage)) Impl;
  const int rc = code(swashplate::build_kinematic_model(k, impl->model));
  impl->magic = kMagic;  // also when invalid: calls then report SWP_E_INVALID_MODEL through the model
  return rc;
}

int swp_mix(const swp_model* m, const swp_command* cmd, int variant, float servo[3]) {
  const Model<float>* model = model_of(m);
  if (!model) return SWP_E_INVALID_MODEL;
  Variant v;
  if (!cmd || !servo || !variant_of(variant, v)) return SWP_E_INVALID_ARGUMENT;
  swashplate::ServoAngles<float> phi;
  const Status<float> s = swashplate::mix(*model, command_of(*cmd), v, phi);
  if (s)
    for (int i = 0; i < 3; ++i) servo[i] = phi[i];
  return code(s);
}

int swp_plate_pose(const swp_model* m, const swp_command* cmd, int variant, swp_pose* pose) {
  const Model<float>* model = model_of(m);
  if (!model) return SWP_E_INVALID_MODEL;
  Variant v;
  if (!cmd || !pose || !variant_of(variant, v)) return SWP_E_INVALID_ARGUMENT;
  swashplate::PlatePose<float> x;
  const Status<float> s = swashplate::plate_pose(*model, command_of(*cmd), v, x);
  if (s) *pose = swp_pose{x.h, x.alpha, x.beta};
  return code(s);
}

int swp_limit(const swp_model* m, const swp_command* in, int variant, swp_command* out, float servo[3],
              swp_limit_info* info) {
  const Model<float>* model = model_of(m);
  if (!model) return SWP_E_INVALID_MODEL;
  Variant v;
  if (!in || !out || !servo || !variant_of(variant, v)) return SWP_E_INVALID_ARGUMENT;
  swashplate::LimitedCommand<float> r;
  const Status<float> s = swashplate::limit_command(*model, command_of(*in), v, r);
  if (!s) return code(s);
  *out = swp_command{r.command.collective, r.command.az0, r.command.az90};
  for (int i = 0; i < 3; ++i) servo[i] = r.servo[i];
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

int swp_blade_pitch(const swp_model* m, const swp_pose* pose, float azimuth, int variant, float pitch[2]) {
  const Model<float>* model = model_of(m);
  if (!model) return SWP_E_INVALID_MODEL;
  Variant v;
  if (!pose || !pitch || !variant_of(variant, v)) return SWP_E_INVALID_ARGUMENT;
  swashplate::BladePitch<float> b;
  const Status<float> s =
      swashplate::blade_pitch(*model, swashplate::PlatePose<float>{pose->h, pose->alpha, pose->beta}, azimuth, v, b);
  if (s) pitch[0] = b.b1, pitch[1] = b.b2;
  return code(s);
}

int swp_track_pose(const swp_model* m, const float servo[3], int max_iterations, swp_pose* pose) {
  const Model<float>* model = model_of(m);
  if (!model) return SWP_E_INVALID_MODEL;
  if (!servo || !pose) return SWP_E_INVALID_ARGUMENT;
  swashplate::ServoAngles<float> phi;
  phi.phi = swashplate::Vec3<float>(servo[0], servo[1], servo[2]);
  const swashplate::PlatePose<float> seed{pose->h, pose->alpha, pose->beta};
  swashplate::PlatePose<float> x;
  const Status<float> s = swashplate::track_pose(*model, phi, seed, x, max_iterations > 0 ? max_iterations : 10);
  if (s) *pose = swp_pose{x.h, x.alpha, x.beta};
  return code(s);
}

const char* swp_status_string(int status) {
  if (status < 0 || status >= SWP_STATUS_COUNT) return "unknown status";
  return swashplate::to_string(Error(status));
}

}  // extern "C"
