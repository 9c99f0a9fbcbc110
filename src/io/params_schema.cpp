// The key table of parameter files (params_schema.hpp), from core/param_keys.def.
#include "swashplate/io/params_schema.hpp"

namespace swashplate {

namespace {

constexpr bool is_mass_key(ParamKey k) {
  switch (k) {
    case ParamKey::gravity:
    case ParamKey::plate_mass:
    case ParamKey::plate_inertia:
    case ParamKey::servo_mass:
    case ParamKey::servo_com:
    case ParamKey::servo_inertia:
    case ParamKey::servo_rod_mass:
    case ParamKey::rotor_ring_mass:
    case ParamKey::rotor_ring_inertia:
    case ParamKey::blade_link_mass:
    case ParamKey::blade_grip_mass:
    case ParamKey::blade_grip_com:
    case ParamKey::blade_grip_inertia:
    case ParamKey::blade_blade_mass:
    case ParamKey::blade_blade_com:
    case ParamKey::blade_blade_inertia:
      return true;
    default:
      return false;
  }
}

constexpr ParamKeyInfo kKeys[] = {
#define SWASHPLATE_PARAM_KEY(id, table, name, kind, unit, meaning) \
  {ParamKey::id, table, name, ParamKind::kind, unit, meaning, is_mass_key(ParamKey::id)},
#include "swashplate/core/param_keys.def"
#undef SWASHPLATE_PARAM_KEY
};

// A reference to the double behind a number/vector/range key.
double* slot(Params& p, ParamKey k, int servo, int j) noexcept {
  ServoDescription<double>& s = p.servo[servo < 0 ? 0 : (servo < kMaxServos ? servo : kMaxServos - 1)];
  RotorDescription<double>& r = p.rotor;
  BladeDescription<double>& b = r.blade;
  switch (k) {
    case ParamKey::gravity: return &p.gravity;
    case ParamKey::plate_height: return &p.plate.height;
    case ParamKey::plate_guide_azimuth: return &p.plate.guide_azimuth;
    case ParamKey::plate_mass: return &p.plate.mass;
    case ParamKey::plate_inertia: return &p.plate.inertia[j];
    case ParamKey::servo_pivot: return &s.pivot[j];
    case ParamKey::servo_axis: return &s.axis[j];
    case ParamKey::servo_arm: return &s.arm[j];
    case ParamKey::servo_ball: return &s.ball[j];
    case ParamKey::servo_rod: return &s.rod;
    case ParamKey::servo_travel: return j == 0 ? &s.travel_min : &s.travel_max;
    case ParamKey::servo_mass: return &s.mass;
    case ParamKey::servo_com: return &s.com[j];
    case ParamKey::servo_inertia: return &s.inertia;
    case ParamKey::servo_rod_mass: return &s.rod_mass;
    case ParamKey::rotor_hub_height: return &r.hub_height;
    case ParamKey::rotor_driver_azimuth: return &r.driver_azimuth;
    case ParamKey::rotor_ring_mass: return &r.ring_mass;
    case ParamKey::rotor_ring_inertia: return &r.ring_inertia[j];
    case ParamKey::blade_feathering_axis: return &b.feathering_axis[j];
    case ParamKey::blade_horn: return &b.horn[j];
    case ParamKey::blade_ring_ball: return &b.ring_ball[j];
    case ParamKey::blade_link: return &b.link;
    case ParamKey::blade_link_mass: return &b.link_mass;
    case ParamKey::blade_grip_mass: return &b.grip_mass;
    case ParamKey::blade_grip_com: return &b.grip_com[j];
    case ParamKey::blade_grip_inertia: return &b.grip_inertia[j];
    case ParamKey::blade_blade_mass: return &b.blade_mass;
    case ParamKey::blade_blade_com: return &b.blade_com[j];
    case ParamKey::blade_blade_inertia: return &b.blade_inertia[j];
    case ParamKey::servo_tables:
    case ParamKey::rotor_blades:
    case ParamKey::rotor_ring_yaw:
      break;
  }
  return nullptr;
}

}  // namespace

std::string ParamKeyInfo::path() const {
  if (table.empty()) return std::string(name);
  return std::string(table) + "." + std::string(name);
}

std::span<const ParamKeyInfo> param_keys() noexcept { return kKeys; }

const ParamKeyInfo& param_key(ParamKey k) noexcept { return kKeys[int(k)]; }

const ParamKeyInfo* find_param_key(std::string_view table, std::string_view name) noexcept {
  for (const ParamKeyInfo& k : kKeys)
    if (k.table == table && k.name == name) return &k;
  return nullptr;
}

double param_value(const Params& p, ParamKey k, int servo, int j) noexcept {
  const double* v = slot(const_cast<Params&>(p), k, servo, j);
  return v ? *v : 0.0;
}

void set_param_value(Params& p, ParamKey k, int servo, int j, double v) noexcept {
  if (double* s = slot(p, k, servo, j)) *s = v;
}

int param_count(const Params& p, ParamKey k) noexcept { return k == ParamKey::rotor_blades ? p.rotor.blades : 0; }

void set_param_count(Params& p, ParamKey k, int n) noexcept {
  if (k == ParamKey::rotor_blades) p.rotor.blades = n;
}

CountRange param_count_range(ParamKey k) noexcept {
  return k == ParamKey::rotor_blades ? CountRange{1, kMaxBlades} : CountRange{0, 0};
}

std::span<const char* const> param_choices(ParamKey k) noexcept {
  if (k == ParamKey::rotor_ring_yaw) return kRingYawNames;
  return {};
}

int param_choice(const Params& p, ParamKey k) noexcept {
  return k == ParamKey::rotor_ring_yaw ? int(p.rotor.ring_yaw) : 0;
}

void set_param_choice(Params& p, ParamKey k, int index) noexcept {
  if (k == ParamKey::rotor_ring_yaw) p.rotor.ring_yaw = RingYaw(index);
}

std::string param_key_path(ParamKey k, int index, int component) {
  const ParamKeyInfo& i = param_key(k);
  std::string s;
  if (i.table == "servo") {
    s = "servo";
    if (index > 0) s += "[" + std::to_string(index) + "]";
    s += "." + std::string(i.name);
  } else if (k == ParamKey::servo_tables) {
    s = "servo";
  } else {
    s = i.path();
  }
  if (component >= 0) s += "[" + std::to_string(component) + "]";
  return s;
}

}  // namespace swashplate
