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
    case ParamKey::rotor_rotation:
      break;
  }
  return nullptr;
}


constexpr MeasuredKeyInfo kMeasured[] = {
    {MeasuredKey::axis_azimuth, "servo", "axis_azimuth", ParamKind::number, "rad",
     "azimuth of the output axis where the arm turns on it (the arm's hub), counter-clockwise from the nose seen "
     "from above",
     ParamKey::servo_pivot, false, false},
    {MeasuredKey::axis_distance, "servo", "axis_distance", ParamKind::number, "m",
     "distance of the arm's hub on the output axis from the main shaft's axis", ParamKey::servo_pivot, false, false},
    {MeasuredKey::axis_height, "servo", "axis_height", ParamKind::number, "m",
     "height of the arm's hub on the output axis above the origin (the servo platform)", ParamKey::servo_pivot, false,
     false},
    {MeasuredKey::axis_orientation, "servo", "axis_orientation", ParamKind::choice, "",
     "the output axis, horizontal: \"tangential\" or \"radial\" to the servo's azimuth (its ball's), or its angle "
     "from that radial, counter-clockwise seen from above",
     ParamKey::servo_axis, false, false},
    {MeasuredKey::arm_length, "servo", "arm_length", ParamKind::number, "m",
     "from the output axis to the centre of the arm's ball", ParamKey::servo_arm, false, false},
    {MeasuredKey::arm_angle, "servo", "arm_angle", ParamKind::number, "rad",
     "the arm's angle above level at neutral (phi = 0), the arm pointing toward the plate's ball (default 0)",
     ParamKey::servo_arm, false, true},
    {MeasuredKey::arm_com, "servo", "arm_com", ParamKind::number, "m",
     "the arm's centre of mass, from the output axis along the arm", ParamKey::servo_com, true, false},
    {MeasuredKey::ball_radius, "servo", "ball_radius", ParamKind::number, "m",
     "distance of the plate's ball centre from the shaft's axis", ParamKey::servo_ball, false, false},
    {MeasuredKey::ball_azimuth, "servo", "ball_azimuth", ParamKind::number, "rad",
     "azimuth of the plate's ball (the servo's azimuth), counter-clockwise from the nose seen from above",
     ParamKey::servo_ball, false, false},
    {MeasuredKey::ball_height, "servo", "ball_height", ParamKind::number, "m",
     "height of the plate's ball centre above the plate's centre O' (default 0)", ParamKey::servo_ball, false, true},
    {MeasuredKey::blade_azimuth, "rotor.blade", "azimuth", ParamKind::number, "rad",
     "azimuth of blade 1 at theta_t = 0, counter-clockwise from the nose seen from above",
     ParamKey::blade_feathering_axis, false, false},
    {MeasuredKey::horn_length, "rotor.blade", "horn_length", ParamKind::number, "m",
     "from the feathering axis across the blade to the horn's ball centre", ParamKey::blade_horn, false, false},
    {MeasuredKey::horn_side, "rotor.blade", "horn_side", ParamKind::choice, "",
     "which edge the horn's ball is on: \"leading\" or \"trailing\"", ParamKey::blade_horn, false, false},
    {MeasuredKey::horn_offset, "rotor.blade", "horn_offset", ParamKind::number, "m",
     "from the hub centre Q out along the grip to the horn's ball centre", ParamKey::blade_horn, false, false},
    {MeasuredKey::horn_height, "rotor.blade", "horn_height", ParamKind::number, "m",
     "height of the horn's ball centre above the feathering axis at zero pitch (default 0)", ParamKey::blade_horn,
     false, true},
    {MeasuredKey::ring_ball_radius, "rotor.blade", "ring_ball_radius", ParamKind::number, "m",
     "distance of blade 1's ball on the ring from the shaft's axis", ParamKey::blade_ring_ball, false, false},
    {MeasuredKey::ring_ball_azimuth, "rotor.blade", "ring_ball_azimuth", ParamKind::number, "rad",
     "azimuth of blade 1's ball on the ring at theta_t = 0, counter-clockwise from the nose seen from above",
     ParamKey::blade_ring_ball, false, false},
    {MeasuredKey::ring_ball_height, "rotor.blade", "ring_ball_height", ParamKind::number, "m",
     "height of blade 1's ball on the ring above the plate's centre O'", ParamKey::blade_ring_ball, false, false},
};

}  // namespace

std::span<const MeasuredKeyInfo> measured_keys() noexcept { return kMeasured; }
const MeasuredKeyInfo& measured_key(MeasuredKey k) noexcept { return kMeasured[int(k)]; }
const MeasuredKeyInfo* find_measured_key(std::string_view table, std::string_view name) noexcept {
  for (const MeasuredKeyInfo& k : kMeasured)
    if (k.table == table && k.name == name) return &k;
  return nullptr;
}
std::string measured_key_path(MeasuredKey k, int index) {
  const MeasuredKeyInfo& i = measured_key(k);
  if (i.table == "servo")
    return "servo" + (index > 0 ? "[" + std::to_string(index) + "]" : std::string()) + "." + std::string(i.name);
  return std::string(i.table) + "." + std::string(i.name);
}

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
  if (k == ParamKey::rotor_rotation) return kRotationNames;
  return {};
}

int param_choice(const Params& p, ParamKey k) noexcept {
  if (k == ParamKey::rotor_ring_yaw) return int(p.rotor.ring_yaw);
  if (k == ParamKey::rotor_rotation) return int(p.rotor.rotation);
  return 0;
}

void set_param_choice(Params& p, ParamKey k, int index) noexcept {
  if (k == ParamKey::rotor_ring_yaw) p.rotor.ring_yaw = RingYaw(index);
  if (k == ParamKey::rotor_rotation) p.rotor.rotation = Rotation(index);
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
