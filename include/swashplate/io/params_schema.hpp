// The keys of a parameter file (docs/params.md): the table core/param_keys.def
// with, for each key, where it lives in Params. The reader, the writer and the
// validation messages share it, so a key added to Params needs one row in
// param_keys.def and one accessor in params_schema.cpp.
#pragma once

#include <span>
#include <string>
#include <string_view>

#include "swashplate/core/model.hpp"

namespace swashplate {

enum class ParamKind : unsigned char { number, vector, range, count, choice, tables };

struct ParamKeyInfo {
  ParamKey key;
  std::string_view table;    // "", "plate", "servo", "rotor", "rotor.blade"
  std::string_view name;     // "rod"
  ParamKind kind;
  std::string_view unit;     // SI: "m", "kg", "kg m^2", "rad", "m/s^2", "" (none)
  std::string_view meaning;
  // Part of the mass data (with gravity): a file may leave out all of these
  // (a kinematics-only description) but not some of them.
  bool mass_data;
  // The number of values (number 1, vector 3, range 2; 1 otherwise).
  int size() const noexcept { return kind == ParamKind::vector ? 3 : kind == ParamKind::range ? 2 : 1; }
  // Dotted path in the file: "gravity", "plate.height", "servo.rod", "rotor.blade.horn".
  std::string path() const;
};

// Every key, in file order.
std::span<const ParamKeyInfo> param_keys() noexcept;
const ParamKeyInfo& param_key(ParamKey k) noexcept;
// The key `name` of `table`, or nullptr.
const ParamKeyInfo* find_param_key(std::string_view table, std::string_view name) noexcept;

// The value of a number/vector/range key (element `j`), for servo `servo`
// (0-based) where the key is a servo's.
double param_value(const Params& p, ParamKey k, int servo, int j) noexcept;
void set_param_value(Params& p, ParamKey k, int servo, int j, double v) noexcept;

// A count key (rotor.blades): its value, and the whole numbers it may take.
struct CountRange {
  int lo, hi;
};
int param_count(const Params& p, ParamKey k) noexcept;
void set_param_count(Params& p, ParamKey k, int n) noexcept;
CountRange param_count_range(ParamKey k) noexcept;

// A choice key (rotor.ring_yaw): the names it may take (the enum's own
// to_string table, by value) and the index of the current one.
std::span<const char* const> param_choices(ParamKey k) noexcept;
int param_choice(const Params& p, ParamKey k) noexcept;
void set_param_choice(Params& p, ParamKey k, int index) noexcept;

// How validate() and the file's errors name a key: "servo[2].rod",
// "plate.inertia", "rotor.blade.horn"; `index` is the servo number (1-based)
// for servo keys; `component` 0..2 adds "[j]" for one element (-1: none).
std::string param_key_path(ParamKey k, int index = 0, int component = -1);

// The keys of the measured form (docs/params.md, "The measured form";
// io/measured.hpp): a [[servo]] table or [rotor.blade] that holds one of them
// is measured, and its vector keys `replaces` (pivot, axis, arm, ball, com;
// feathering_axis, horn, ring_ball) are then not written. Lengths in m and
// angles in rad like every key (a string with a unit is welcome: "31.3 mm",
// "60 deg"); azimuths counter-clockwise from the nose seen from above.
enum class MeasuredKey : unsigned char {
  axis_azimuth, axis_distance, axis_height, axis_orientation, arm_length, arm_angle, arm_com,
  ball_radius, ball_azimuth, ball_height,
  blade_azimuth, horn_length, horn_side, horn_offset, horn_height,
  ring_ball_radius, ring_ball_azimuth, ring_ball_height,
};

struct MeasuredKeyInfo {
  MeasuredKey key;
  std::string_view table;    // "servo" or "rotor.blade"
  std::string_view name;     // "axis_azimuth"
  ParamKind kind;            // number or choice
  std::string_view unit;     // "m", "rad" or "" (a choice)
  std::string_view meaning;
  ParamKey replaces;         // the vector key it helps define
  bool mass_data;            // arm_com: part of the mass data
  bool optional;             // arm_angle, ball_height, horn_height: 0 when left out
};

std::span<const MeasuredKeyInfo> measured_keys() noexcept;
const MeasuredKeyInfo& measured_key(MeasuredKey k) noexcept;
const MeasuredKeyInfo* find_measured_key(std::string_view table, std::string_view name) noexcept;
// "servo[2].axis_azimuth", "rotor.blade.horn_length".
std::string measured_key_path(MeasuredKey k, int index = 0);

}  // namespace swashplate
