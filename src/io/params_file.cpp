// Parameter files in TOML: reader with positioned errors, commented writer
// (params_file.hpp, docs/params.md).
//
// toml++ is compiled into this one translation unit (header-only mode, no
// exceptions; see CMakeLists.txt), so nothing of it shows in the public
// headers or in the exported link interface.
#include "swashplate/io/params_file.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <map>
#include <set>

#include <toml++/toml.h>

#include "swashplate/core/constants.hpp"
#include "swashplate/io/measured.hpp"
#include "swashplate/io/params_schema.hpp"
#include "swashplate/io/numbers.hpp"
#include "swashplate/io/ranges.hpp"
#include "swashplate/io/validate.hpp"
#include "swashplate/io/read_file.hpp"

namespace swashplate {
namespace {

struct Pos {
  int line = 0, column = 0;
};

Pos pos_of(const toml::source_region& s) {
  return {static_cast<int>(s.begin.line), static_cast<int>(s.begin.column)};
}

// format_shortest made a TOML float: "0" would read back as an integer and
// lose the sign of -0; any NaN is written "nan".
std::string format_number(double v) {
  if (std::isnan(v)) return "nan";
  std::string s = format_shortest(v);
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return s;
}

const char* type_name(toml::node_type t) {
  switch (t) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    case toml::node_type::none: break;
  }
  return "nothing";
}

// Edit distance with adjacent transpositions (optimal string alignment),
// ASCII case folded: "rdo" is one step from "rod", "l_bc" zero from "l_BC"
// (which the caller breaks ties with).
int edit_distance(std::string_view a, std::string_view b) {
  auto fold = [](char c) { return (c >= 'A' && c <= 'Z') ? char(c - 'A' + 'a') : c; };
  std::vector<int> before(b.size() + 1), prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = int(j);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = int(i);
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const int sub = prev[j - 1] + (fold(a[i - 1]) == fold(b[j - 1]) ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
      if (i > 1 && j > 1 && fold(a[i - 1]) == fold(b[j - 2]) && fold(a[i - 2]) == fold(b[j - 1]))
        cur[j] = std::min(cur[j], before[j - 2] + 1);
    }
    std::swap(before, prev);
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string join(std::string_view table, std::string_view key) {
  if (table.empty()) return std::string(key);
  std::string s(table);
  s += '.';
  s += key;
  return s;
}

// The tables of the file and the keys each holds.
std::vector<std::string> children(std::string_view table) {
  std::vector<std::string> out;
  for (const ParamKeyInfo& k : param_keys())
    if (k.table == table && k.kind != ParamKind::tables) out.emplace_back(k.name);
  for (const MeasuredKeyInfo& k : measured_keys())
    if (k.table == table) out.emplace_back(k.name);
  if (table.empty()) out.insert(out.end(), {"plate", "servo", "rotor"});
  if (table == "rotor") out.emplace_back("blade");
  return out;
}

std::string table_label(std::string_view table, int servo) {
  if (table.empty()) return "at the top level";
  if (table == "servo") return "in [[servo]] " + std::to_string(servo);
  return "in [" + std::string(table) + "]";
}

// The units a value may carry, as factors to SI, by the key's SI unit.
struct Unit {
  std::string_view name;
  double factor;
};
constexpr Unit kLength[] = {{"m", 1.0}, {"cm", 1e-2}, {"mm", 1e-3}};
constexpr Unit kAngle[] = {{"rad", 1.0}, {"deg", kDeg}};
constexpr Unit kMass[] = {{"kg", 1.0}, {"g", 1e-3}};
constexpr Unit kInertia[] = {{"kg m^2", 1.0}, {"g mm^2", 1e-9}, {"g cm^2", 1e-7}, {"kg mm^2", 1e-6}};
constexpr Unit kAcceleration[] = {{"m/s^2", 1.0}};

std::span<const Unit> units_of(std::string_view si) {
  if (si == "m") return kLength;
  if (si == "rad") return kAngle;
  if (si == "kg") return kMass;
  if (si == "kg m^2") return kInertia;
  if (si == "m/s^2") return kAcceleration;
  return {};
}

std::string unit_list(std::span<const Unit> u) {
  std::string s;
  for (const Unit& x : u) s += (s.empty() ? "" : ", ") + std::string(x.name);
  return s;
}

class Reader {
 public:
  Reader(const std::string& name, Params& work, std::vector<ParamsFileError>& errors)
      : name_(name), work_(work), errors_(errors) {}

  void read(const toml::table& root) {
    table_pos_[""] = pos_of(root.source());
    walk("", root, 0);
    resolve_forms();
    first_missing_ = errors_.size();
    check_missing();
  }

  // errors[first_missing()..] are the missing keys and tables: placed at
  // their table's header, they come after what is wrong with the keys
  // present in the same table (a misspelt key before the "missing key" it
  // causes), and before the next table's.
  std::size_t first_missing() const { return first_missing_; }
  // The lines of the file's table headers ([plate], [[servo]], ...), sorted.
  std::vector<int> header_lines() const {
    std::vector<int> h;
    for (const auto& [name, p] : table_pos_) h.push_back(p.line);
    for (const auto& [servo, p] : servo_table_pos_) h.push_back(p.line);
    std::sort(h.begin(), h.end());
    return h;
  }

  // The measured servos and blade turned into vectors (io/measured.hpp), and
  // near-unit axes of the vector form normalised, once every key is read
  // and well typed.
  void finish(std::vector<ParamsFileError>& warnings) {
    const int n = std::clamp(work_.servo_count, 0, kMaxServos);
    for (int i = 0; i < n; ++i) {
      if (!measured_servo_[i]) {
        unit_axis(ParamKey::servo_axis, i + 1, work_.servo[i].axis, warnings);
        continue;
      }
      MeasuredServo& m = mservo_[i];
      const ServoDescription<double>& d = work_.servo[i];
      m.rod = d.rod, m.travel_min = d.travel_min, m.travel_max = d.travel_max;
      m.mass = d.mass, m.inertia = d.inertia, m.rod_mass = d.rod_mass;
      if (!work_.has_mass_data) m.arm_com = 0;
      MeasuredError e;
      if (!expand_servo(m, work_.plate.height, work_.servo[i], e, i + 1))
        add(measured_pos(MeasuredKey::axis_orientation, i + 1), e.key, e.message);
    }
    if (measured_blade_)
      expand_blade(mblade_, work_.rotor.rotation, work_.rotor.blade);
    else
      unit_axis(ParamKey::blade_feathering_axis, 0, work_.rotor.blade.feathering_axis, warnings);
  }

  // Whether vector key k of servo `servo` (or of the blade) comes from the
  // measured form.
  bool measured(ParamKey k, int servo) const {
    const bool blade = k == ParamKey::blade_feathering_axis || k == ParamKey::blade_horn ||
                       k == ParamKey::blade_ring_ball;
    const bool servo_geometry = k == ParamKey::servo_pivot || k == ParamKey::servo_axis ||
                                k == ParamKey::servo_arm || k == ParamKey::servo_ball || k == ParamKey::servo_com;
    if (blade) return measured_blade_;
    return servo_geometry && servo >= 1 && servo <= kMaxServos && measured_servo_[servo - 1];
  }
  // The measured key that defines vector key k (the first of them).
  static MeasuredKey measured_source(ParamKey k) {
    switch (k) {
      case ParamKey::servo_pivot: return MeasuredKey::axis_distance;
      case ParamKey::servo_axis: return MeasuredKey::axis_orientation;
      case ParamKey::servo_arm: return MeasuredKey::arm_length;
      case ParamKey::servo_com: return MeasuredKey::arm_com;
      case ParamKey::blade_feathering_axis: return MeasuredKey::blade_azimuth;
      case ParamKey::blade_horn: return MeasuredKey::horn_length;
      case ParamKey::blade_ring_ball: return MeasuredKey::ring_ball_radius;
      default: return MeasuredKey::ball_radius;
    }
  }
  Pos measured_pos(MeasuredKey k, int servo) const {
    const auto it = mpos_.find({int(k), servo});
    if (it != mpos_.end()) return it->second;
    const std::string table(measured_key(k).table);
    if (table == "servo") {
      const auto t = servo_table_pos_.find(servo);
      return t != servo_table_pos_.end() ? t->second : Pos{};
    }
    const auto t = table_pos_.find(table);
    return t != table_pos_.end() ? t->second : Pos{};
  }

  // Where each key was read, for validate()'s messages.
  Pos key_pos(ParamKey k, int servo, int component) const {
    if (measured(k, servo)) return measured_pos(measured_source(k), servo);
    const auto it = pos_.find({int(k), servo, component});
    if (it != pos_.end()) return it->second;
    const auto it2 = pos_.find({int(k), servo, -1});
    return it2 != pos_.end() ? it2->second : Pos{};
  }

 private:
  using Where = std::array<int, 3>;  // key, servo (1-based or 0), component (-1 for the key)

  void add(Pos p, std::string key, std::string msg) {
    errors_.push_back({name_, p.line, p.column, std::move(key), std::move(msg)});
  }

  void walk(std::string_view path, const toml::table& t, int servo) {
    for (auto&& [k, v] : t) {
      const std::string_view key = k.str();
      const Pos kp = pos_of(k.source());
      if (key.find('.') != std::string_view::npos) {
        add(kp, join(path, "\"" + std::string(key) + "\""),
            "unknown key '" + std::string(key) + "' " + table_label(path, servo) +
                " (a quoted key with a dot is a single key, not a path: write the table and the key apart)");
        continue;
      }
      const std::string child = join(path, key);
      if (path.empty() && key == "servo") {
        read_servos(v, kp);
        continue;
      }
      // The measured quantities' tolerances (read_tolerance_table), not the mechanism's.
      if (path.empty() && key == "tolerance") {
        if (!v.is_table()) add(pos_of(v.source()), "tolerance", "must be a table (write [tolerance])");
        continue;
      }
      if ((path.empty() && (key == "plate" || key == "rotor")) || (path == "rotor" && key == "blade")) {
        if (const toml::table* sub = v.as_table()) {
          table_pos_[child] = pos_of(sub->source());
          walk(child, *sub, 0);
        } else {
          add(pos_of(v.source()), child, "must be a table (write [" + child + "]), got " + type_name(v.type()));
          bad_tables_.insert(child);
        }
        continue;
      }
      if (const ParamKeyInfo* info = find_param_key(path, key)) {
        read_key(*info, v, kp, servo);
        continue;
      }
      if (const MeasuredKeyInfo* info = find_measured_key(path, key)) {
        read_measured(*info, v, kp, servo);
        continue;
      }
      unknown(path, key, v.is_table(), kp, servo);
    }
  }

  void read_servos(const toml::node& v, Pos kp) {
    const toml::array* a = v.as_array();
    if (!a || !a->is_array_of_tables()) {
      add(pos_of(v.source()), "servo",
          "must be an array of tables: write one [[servo]] header per servo, got " + std::string(type_name(v.type())));
      bad_tables_.insert("servo");
      return;
    }
    servo_pos_ = kp;
    const int n = int(a->size());
    if (n < 3 || n > kMaxServos) {
      add(kp, "servo", "there must be 3 or 4 [[servo]] tables, got " + std::to_string(n));
      bad_tables_.insert("servo");
    }
    work_.servo_count = n;
    for (int i = 0; i < n && i < kMaxServos; ++i) {
      const toml::table* t = (*a)[std::size_t(i)].as_table();
      servo_table_pos_[i + 1] = pos_of(t->source());
      walk("servo", *t, i + 1);
    }
  }

  // A number of the file, optionally with a unit ("55.2 mm"): integers are
  // accepted (TOML writes 0, not 0.0, for zero), infinities and NaN are not.
  bool number(const toml::node& v, const std::string& key, std::string_view what, std::string_view unit,
              double& out) {
    if (const auto* i = v.as_integer()) {
      out = double(i->get());
      return true;
    }
    if (const auto* f = v.as_floating_point()) {
      out = f->get();
      if (std::isfinite(out)) return true;
      add(pos_of(v.source()), key, std::string(what) + "must be a finite number, got " + format_number(out));
      return false;
    }
    const std::span<const Unit> units = units_of(unit);
    if (const auto* s = v.as_string(); s && !units.empty()) {
      const std::string_view text = s->get();
      const std::size_t sp = text.find(' ');
      double x = 0;
      NumberError why = NumberError::malformed;
      if (sp != std::string_view::npos && !parse_number(text.substr(0, sp), x, why) &&
          why == NumberError::out_of_range) {
        // "1e400 mm": a number, but not one a double holds.
        add(pos_of(v.source()), key,
            std::string(what) + "'" + std::string(text) + "': the number is " + to_string(why));
        return false;
      }
      if (sp != std::string_view::npos && why == NumberError::none) {  // else: not a number with a unit
        std::string_view u = text.substr(sp + 1);
        while (!u.empty() && u.front() == ' ') u.remove_prefix(1);
        for (const Unit& cand : units)
          if (u == cand.name) {
            out = x * cand.factor;
            return true;
          }
        add(pos_of(v.source()), key,
            std::string(what) + "unknown unit '" + std::string(u) + "' (expected one of: " + unit_list(units) + ")");
        return false;
      }
      add(pos_of(v.source()), key,
          std::string(what) + "'" + std::string(text) + "' is not a number with a unit (e.g. \"55.2 " +
              std::string(units.size() > 1 ? units[1].name : units[0].name) + "\")");
      return false;
    }
    add(pos_of(v.source()), key,
        std::string(what) + "must be a number" + (unit.empty() ? std::string() : " (" + std::string(unit) + ")") +
            ", got " + type_name(v.type()));
    return false;
  }

  // An angle key's value against the range table (io/ranges.def): false,
  // with the error, for a value no angle of its kind has ("180" for an
  // azimuth: degrees written as radians).
  bool in_range(const ParamKeyInfo& k, const toml::node& v, const std::string& key, std::string_view what, double x) {
    const QuantityRange* r = quantity_of(k.key);
    if (r == nullptr || within_limit(r->quantity, x)) return true;
    // "200 deg": say it in the unit written.
    const toml::value<std::string>* text = v.as_string();
    const bool with_unit = text != nullptr && std::string_view(text->get()).ends_with(r->person_unit);
    const double typed = with_unit ? x / r->person_unit_si : x;
    add(pos_of(v.source()), key,
        std::string(what) + range_error(r->quantity, typed, with_unit) +
            (suggests_person_unit(r->quantity, typed, with_unit)
                 ? " write \"" + range_number(typed) + " " + std::string(r->person_unit) + "\""
                 : ""));
    return false;
  }

  void read_key(const ParamKeyInfo& k, const toml::node& v, Pos kp, int servo) {
    const std::string key = param_key_path(k.key, servo);
    seen_.insert({int(k.key), servo});
    pos_[{int(k.key), servo, -1}] = kp;
    const int si = servo > 0 ? servo - 1 : 0;
    switch (k.kind) {
      case ParamKind::number: {
        double x;
        if (number(v, key, "", k.unit, x) && in_range(k, v, key, "", x)) set_param_value(work_, k.key, si, 0, x);
        return;
      }
      case ParamKind::vector:
      case ParamKind::range: {
        const int n = k.size();
        const toml::array* a = v.as_array();
        if (!a || int(a->size()) != n) {
          add(pos_of(v.source()), key,
              "must be an array of " + std::to_string(n) + " numbers" +
                  (k.unit.empty() ? std::string() : " (" + std::string(k.unit) + ")") + ", got " +
                  (a ? "an array of " + std::to_string(a->size()) : std::string(type_name(v.type()))));
          return;
        }
        for (int j = 0; j < n; ++j) {
          const toml::node& e = (*a)[std::size_t(j)];
          pos_[{int(k.key), servo, j}] = pos_of(e.source());
          double x;
          const std::string what = "[" + std::to_string(j) + "]: ";
          if (number(e, key, what, k.unit, x) && in_range(k, e, key, what, x)) set_param_value(work_, k.key, si, j, x);
        }
        return;
      }
      case ParamKind::count: {
        const auto* i = v.as_integer();
        if (!i) {
          add(pos_of(v.source()), key, "must be a whole number, got " + std::string(type_name(v.type())));
          return;
        }
        const long long n = i->get();
        const CountRange r = param_count_range(k.key);
        if (n < r.lo || n > r.hi) {
          add(pos_of(v.source()), key,
              std::string(k.name) + " must be " + std::to_string(r.lo) + " to " + std::to_string(r.hi) + ", got " +
                  std::to_string(n));
          return;
        }
        set_param_count(work_, k.key, int(n));
        return;
      }
      case ParamKind::choice: {
        const auto* s = v.as_string();
        const std::span<const char* const> names = param_choices(k.key);
        for (std::size_t c = 0; s && c < names.size(); ++c)
          if (s->get() == names[c]) return set_param_choice(work_, k.key, int(c));
        std::string expected;
        for (std::size_t c = 0; c < names.size(); ++c)
          expected += (c == 0 ? "\"" : c + 1 == names.size() ? " or \"" : ", \"") + std::string(names[c]) + "\"";
        add(pos_of(v.source()), key,
            "must be " + expected + ", got " +
                (s ? "\"" + std::string(s->get()) + "\"" : std::string(type_name(v.type()))));
        return;
      }
      case ParamKind::tables:
        return;
    }
  }

  // A key of the measured form (io/measured.hpp).
  void read_measured(const MeasuredKeyInfo& k, const toml::node& v, Pos kp, int servo) {
    const std::string key = measured_key_path(k.key, servo);
    mseen_.insert({int(k.key), servo});
    mpos_[{int(k.key), servo}] = kp;
    MeasuredServo& m = mservo_[std::clamp(servo - 1, 0, kMaxServos - 1)];
    MeasuredBlade& b = mblade_;
    if (k.key == MeasuredKey::axis_orientation) {
      const auto* s = v.as_string();
      if (s && s->get() == "tangential") {
        m.orientation = AxisOrientation::tangential;
        return;
      }
      if (s && s->get() == "radial") {
        m.orientation = AxisOrientation::radial;
        return;
      }
      const std::string what = "must be \"tangential\", \"radial\" or an angle (rad, or e.g. \"30 deg\"): ";
      if (s && s->get().find(' ') == std::string::npos) {
        add(pos_of(v.source()), key, what + "got \"" + std::string(s->get()) + "\"");
        return;
      }
      double x;
      if (number(v, key, what, "rad", x)) {
        m.orientation = AxisOrientation::angle;
        m.axis_angle = x;
      }
      return;
    }
    if (k.key == MeasuredKey::horn_side) {
      const auto* s = v.as_string();
      if (s && (s->get() == "leading" || s->get() == "trailing")) {
        b.horn_side = s->get() == "trailing" ? HornSide::trailing : HornSide::leading;
      } else {
        add(pos_of(v.source()), key,
            std::string("must be \"leading\" or \"trailing\", got ") +
                (s ? "\"" + std::string(s->get()) + "\"" : std::string(type_name(v.type()))));
      }
      return;
    }
    double x;
    if (!number(v, key, "", k.unit, x)) return;
    switch (k.key) {
      case MeasuredKey::axis_azimuth: m.axis_azimuth = x; break;
      case MeasuredKey::axis_distance: m.axis_distance = x; break;
      case MeasuredKey::axis_height: m.axis_height = x; break;
      case MeasuredKey::arm_length: m.arm_length = x; break;
      case MeasuredKey::arm_angle: m.arm_angle = x; break;
      case MeasuredKey::arm_com: m.arm_com = x; break;
      case MeasuredKey::ball_radius: m.ball_radius = x; break;
      case MeasuredKey::ball_azimuth: m.ball_azimuth = x; break;
      case MeasuredKey::ball_height: m.ball_height = x; break;
      case MeasuredKey::blade_azimuth: b.azimuth = x; break;
      case MeasuredKey::horn_length: b.horn_length = x; break;
      case MeasuredKey::horn_offset: b.horn_offset = x; break;
      case MeasuredKey::horn_height: b.horn_height = x; break;
      case MeasuredKey::ring_ball_radius: b.ring_ball_radius = x; break;
      case MeasuredKey::ring_ball_azimuth: b.ring_ball_azimuth = x; break;
      case MeasuredKey::ring_ball_height: b.ring_ball_height = x; break;
      default: break;
    }
  }

  // Which servos, and whether the blade, are in the measured form; a table
  // holds one form.
  void resolve_forms() {
    for (const auto& [key, servo] : mseen_) {
      const MeasuredKeyInfo& mk = measured_key(MeasuredKey(key));
      if (mk.table == "servo" && servo >= 1 && servo <= kMaxServos) measured_servo_[servo - 1] = true;
      if (mk.table == "rotor.blade") measured_blade_ = true;
    }
    static constexpr ParamKey servo_keys[] = {ParamKey::servo_pivot, ParamKey::servo_axis, ParamKey::servo_arm,
                                              ParamKey::servo_ball, ParamKey::servo_com};
    static constexpr ParamKey blade_keys[] = {ParamKey::blade_feathering_axis, ParamKey::blade_horn,
                                              ParamKey::blade_ring_ball};
    for (const auto& [key, servo] : mseen_) {
      const MeasuredKeyInfo& mk = measured_key(MeasuredKey(key));
      const bool per_servo = mk.table == "servo";
      const std::span<const ParamKey> keys =
          per_servo ? std::span<const ParamKey>(servo_keys) : std::span<const ParamKey>(blade_keys);
      for (ParamKey vk : keys) {
        const auto it = pos_.find({int(vk), per_servo ? servo : 0, -1});
        if (it == pos_.end() || !reported_mix_.insert({int(vk), per_servo ? servo : 0}).second) continue;
        add(it->second, param_key_path(vk, per_servo ? servo : 0),
            "a table holds one form: '" + std::string(param_key(vk).name) + "' is the vector form's and '" +
                std::string(mk.name) + "' (line " + std::to_string(mpos_[{key, servo}].line) +
                ") the measured form's; write this " + (per_servo ? "servo" : "blade") + " in one of them");
      }
    }
  }

  // A vector-form axis (or feathering axis) within 1e-6 of unit length is
  // normalised with a warning that gives the deviation; beyond, an error that
  // gives the deviation and the tolerance. Within 1e-12 (the rounding of a
  // typed decimal) it is left as written.
  void unit_axis(ParamKey k, int servo, Vec3<double>& a, std::vector<ParamsFileError>& warnings) {
    if (!a.allFinite()) return;
    const double n = a.norm(), dev = n - 1.0;
    if (std::abs(dev) <= 1e-12) return;
    const std::string key = param_key_path(k, servo);
    const Pos p = key_pos(k, servo, -1);
    char buf[200];
    if (std::abs(dev) <= kUnitNormaliseTolerance) {
      a /= n;
      std::snprintf(buf, sizeof buf, "its length %.17g differs from 1 by %.3g: normalised (tolerance %g)", n, dev,
                    kUnitNormaliseTolerance);
      warnings.push_back({name_, p.line, p.column, key, buf});
      return;
    }
    std::snprintf(buf, sizeof buf,
                  " must be a unit vector: its length %.9g differs from 1 by %.3g, beyond the tolerance %g within "
                  "which it is normalised",
                  n, dev, kUnitNormaliseTolerance);
    std::string msg = (servo > 0 ? "servo " + std::to_string(servo) + ": " : std::string()) +
                      std::string(param_key(k).name) + buf;
    msg += k == ParamKey::servo_axis ? " (or write the servo in the measured form: axis_orientation)"
                                     : " (or write the blade in the measured form: azimuth)";
    add(p, key, msg);
  }

  void unknown(std::string_view table, std::string_view name, bool is_table, Pos p, int servo) {
    const std::string path = table == "servo" ? "servo[" + std::to_string(servo) + "]." + std::string(name)
                                              : join(table, name);
    std::string msg = std::string(is_table ? "unknown table '" : "unknown key '") + std::string(name) + "' " +
                      table_label(table, servo);
    const std::vector<std::string> sib = children(table);
    std::string best;
    int best_d = 1 << 30;
    for (const std::string& c : sib) {
      const int d = edit_distance(name, c) * 2 + (c == name ? 0 : 1);
      if (d < best_d) best_d = d, best = c;
    }
    const int limit = std::max<int>(1, int(std::min(name.size(), best.size())) / 3);
    if (!best.empty() && best_d / 2 <= limit) {
      msg += "; did you mean '" + best + "'?";
      if (const ParamKeyInfo* k = find_param_key(table, best)) suggested_.insert({int(k->key), servo});
      if (const MeasuredKeyInfo* k = find_measured_key(table, best)) msuggested_.insert({int(k->key), servo});
      if (is_table) suggested_tables_.insert(join(table, best));
    } else {
      // A key of another table: often a key written after the wrong header.
      const ParamKeyInfo* other = nullptr;
      int matches = 0;
      for (const ParamKeyInfo& k : param_keys())
        if (k.name == name && k.kind != ParamKind::tables) other = &k, ++matches;
      std::string list;
      for (const std::string& c : sib) list += (list.empty() ? "" : ", ") + c;
      if (matches == 1 && other->table != table) {
        // Its "missing key" would repeat this error.
        if (other->table != "servo") suggested_.insert({int(other->key), 0});
        msg += other->table.empty() ? "; it is a top-level key: write it before the first [table]"
                                    : "; '" + std::string(other->name) + "' belongs " +
                                          (other->table == "servo" ? std::string("in each [[servo]]")
                                                                   : "in [" + std::string(other->table) + "]");
      } else {
        msg += " (expected one of: " + list + ")";
      }
    }
    add(p, path, msg);
  }

  void check_missing() {
    // The mass data: all or none.
    bool any_mass = false;
    for (const auto& s : seen_)
      if (param_key(ParamKey(s.first)).mass_data) any_mass = true;
    for (const auto& s : mseen_)
      if (measured_key(MeasuredKey(s.first)).mass_data) any_mass = true;
    work_.has_mass_data = any_mass;
    if (!any_mass) clear_mass_data();
    std::set<std::string> reported_tables;
    const int n = std::clamp(work_.servo_count, 0, kMaxServos);
    for (const ParamKeyInfo& k : param_keys()) {
      if (k.kind == ParamKind::tables) {
        if (bad_tables_.count("servo") == 0 && servo_pos_.line == 0)
          add({}, "servo", "missing the [[servo]] tables: 3 or 4 of them, servo 1 first");
        continue;
      }
      if (k.mass_data && !any_mass) continue;
      // Optional: a rotor without `rotation` turns counter-clockwise.
      if (k.key == ParamKey::rotor_rotation) continue;
      const bool per_servo = k.table == "servo";
      for (int s = per_servo ? 1 : 0; s <= (per_servo ? n : 0); ++s) {
        if (seen_.count({int(k.key), s}) || suggested_.count({int(k.key), s})) continue;
        if (measured(k.key, s)) continue;  // the measured keys define it
        const std::string table(k.table);
        if (bad_tables_.count(table) || (table == "rotor.blade" && bad_tables_.count("rotor"))) continue;
        const bool table_present = per_servo ? servo_table_pos_.count(s) > 0 : table_pos_.count(table) > 0;
        if (!table_present) {
          // A misspelt header already named this table ("did you mean").
          if (suggested_tables_.count(table)) continue;
          if (reported_tables.insert(table).second) {
            std::string keys;
            for (const std::string& c : children(k.table)) keys += (keys.empty() ? "" : ", ") + c;
            add({}, table, "missing table [" + table + "] (keys: " + keys + ")");
          }
          continue;
        }
        const Pos p = per_servo ? servo_table_pos_[s] : (table.empty() ? Pos{} : table_pos_[table]);
        std::string msg = "missing key '" + std::string(k.name) + "' " + table_label(k.table, s) + ": " +
                          std::string(k.meaning) + (k.unit.empty() ? "" : ", in " + std::string(k.unit));
        if (k.mass_data) msg += " (the mass data is all or nothing: leave every mass key out for a kinematic-only file)";
        add(p, param_key_path(k.key, s), msg);
      }
    }
    // The measured tables' own keys.
    for (const MeasuredKeyInfo& k : measured_keys()) {
      if (k.optional || (k.mass_data && !any_mass)) continue;
      const bool per_servo = k.table == "servo";
      for (int s = per_servo ? 1 : 0; s <= (per_servo ? n : 0); ++s) {
        if (per_servo ? !(s >= 1 && measured_servo_[s - 1]) : !measured_blade_) continue;
        if (mseen_.count({int(k.key), s}) || msuggested_.count({int(k.key), s})) continue;
        const Pos p = per_servo ? servo_table_pos_[s] : table_pos_[std::string(k.table)];
        add(p, measured_key_path(k.key, s),
            "missing key '" + std::string(k.name) + "' " + table_label(k.table, s) + " (the measured form): " +
                std::string(k.meaning) + (k.unit.empty() ? "" : ", in " + std::string(k.unit)) +
                (k.mass_data ? " (part of the mass data, all or nothing)" : ""));
      }
    }
  }

  void clear_mass_data() {
    work_.gravity = 9.81;
    Params z{ParamsNoInit{}};
    for (int i = 0; i < kMaxServos; ++i) {
      ServoDescription<double>& s = work_.servo[i];
      s.mass = 0, s.com.setZero(), s.inertia = 0, s.rod_mass = 0;
    }
    work_.plate.mass = 0, work_.plate.inertia.setZero();
    RotorDescription<double>& r = work_.rotor;
    r.ring_mass = 0, r.ring_inertia.setZero();
    BladeDescription<double>& b = r.blade;
    b.link_mass = b.grip_mass = b.blade_mass = 0;
    b.grip_com.setZero(), b.grip_inertia.setZero(), b.blade_com.setZero(), b.blade_inertia.setZero();
    (void)z;
  }

  const std::string& name_;
  Params& work_;
  std::vector<ParamsFileError>& errors_;
  std::set<std::pair<int, int>> seen_, suggested_;
  // The measured form: its values, where each key was read, which tables use it.
  MeasuredServo mservo_[kMaxServos]{};
  MeasuredBlade mblade_{};
  std::set<std::pair<int, int>> mseen_, msuggested_, reported_mix_;
  std::map<std::pair<int, int>, Pos> mpos_;
  bool measured_servo_[kMaxServos] = {};
  bool measured_blade_ = false;
  std::set<std::string> bad_tables_, suggested_tables_;
  std::map<std::string, Pos, std::less<>> table_pos_;
  std::map<int, Pos> servo_table_pos_;
  Pos servo_pos_;
  std::map<Where, Pos> pos_;
  std::size_t first_missing_ = 0;
};

// File order by table: the tables in file order (by the header that opens
// each, `headers` sorted), within a table first what is wrong with its keys
// in file order, then its missing keys (e[first_missing..], placed at the
// header); errors without a position last.
void sort_errors(std::vector<ParamsFileError>& e, std::size_t first_missing, const std::vector<int>& headers) {
  struct Keyed {
    long table, missing, line, column;
    ParamsFileError error;
  };
  std::vector<Keyed> k;
  for (std::size_t i = 0; i < e.size(); ++i) {
    const long line = e[i].line ? e[i].line : 1L << 40;
    const auto h = std::upper_bound(headers.begin(), headers.end(), int(std::min(line, 1L << 30)));
    const long table = e[i].line == 0 ? 1L << 40 : h == headers.begin() ? 0 : long(*(h - 1));
    k.push_back({table, i >= first_missing ? 1 : 0, line, e[i].column, std::move(e[i])});
  }
  std::stable_sort(k.begin(), k.end(), [](const Keyed& a, const Keyed& b) {
    if (a.table != b.table) return a.table < b.table;
    if (a.missing != b.missing) return a.missing < b.missing;
    return a.line != b.line ? a.line < b.line : a.column < b.column;
  });
  for (std::size_t i = 0; i < e.size(); ++i) e[i] = std::move(k[i].error);
}

// toml++ 3.3.0 (Debian's) reaches __builtin_unreachable() on some non-ASCII
// input, e.g. "\xcc\xaa" or a non-ASCII character after a line-ending
// backslash in a multi-line string (marzer/tomlplusplus#295, #190; found here
// by fuzz_params_file under UBSan): undefined behaviour. TOML allows
// non-ASCII characters only in comments and strings, and no value of our
// schema is a string, so the parser is only ever shown ASCII: after checking
// the UTF-8 here, every non-ASCII code point becomes one '?'. That keeps the
// document valid exactly where it was (both are legal only inside comments
// and strings) and keeps toml++'s columns, which count code points.
struct AsciiText {
  std::string text;
  struct Replaced {
    int line, column;
    char32_t code_point;
  };
  std::vector<Replaced> replaced;
};

// False (with the position and reason) on malformed UTF-8.
bool to_ascii(std::string_view in, AsciiText& out, Pos& bad, std::string& why) {
  if (in.substr(0, 3) == "\xEF\xBB\xBF") in.remove_prefix(3);  // a byte-order mark, as toml++ allows
  out.text.clear();
  out.text.reserve(in.size());
  int line = 1, column = 1;
  for (std::size_t i = 0; i < in.size();) {
    const unsigned char c = static_cast<unsigned char>(in[i]);
    if (c < 0x80) {
      out.text += char(c);
      ++i;
      if (c == '\n') ++line, column = 1;
      else ++column;
      continue;
    }
    // Length and minimum of the sequence (rejects overlong forms).
    int n;
    char32_t cp, min;
    if (c >= 0xC2 && c <= 0xDF) n = 2, cp = c & 0x1F, min = 0x80;
    else if (c >= 0xE0 && c <= 0xEF) n = 3, cp = c & 0x0F, min = 0x800;
    else if (c >= 0xF0 && c <= 0xF4) n = 4, cp = c & 0x07, min = 0x10000;
    else n = 0, cp = 0, min = 0;
    bool ok = n > 0 && i + std::size_t(n) <= in.size();
    for (int k = 1; ok && k < n; ++k) {
      const unsigned char d = static_cast<unsigned char>(in[i + std::size_t(k)]);
      ok = (d & 0xC0) == 0x80;
      cp = (cp << 6) | (d & 0x3F);
    }
    ok = ok && cp >= min && cp <= 0x10FFFF && !(cp >= 0xD800 && cp <= 0xDFFF);
    if (!ok) {
      bad = {line, column};
      char buf[64];
      std::snprintf(buf, sizeof buf, "invalid UTF-8 (byte 0x%02X)", unsigned(c));
      why = buf;
      return false;
    }
    out.replaced.push_back({line, column, cp});
    out.text += '?';
    i += std::size_t(n);
    ++column;
  }
  return true;
}

std::string code_point_name(char32_t cp) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "U+%04X", unsigned(cp));
  return buf;
}

bool parse_impl(std::string_view original, const std::string& name, Params& out,
                std::vector<ParamsFileError>& errors, std::vector<ParamsFileError>* warnings) {
  errors.clear();
  if (warnings) warnings->clear();
  AsciiText ascii;
  {
    Pos bad;
    std::string why;
    if (!to_ascii(original, ascii, bad, why)) {
      errors.push_back({name, bad.line, bad.column, "", "TOML syntax error: " + why});
      return false;
    }
  }
  toml::parse_result res = toml::parse(ascii.text, std::string_view(name));
  if (!res) {
    const toml::parse_error& e = res.error();
    const Pos p = pos_of(e.source());
    std::string msg = "TOML syntax error: " + std::string(e.description());
    for (const AsciiText::Replaced& r : ascii.replaced)
      if (r.line == p.line && r.column == p.column)
        msg = "TOML syntax error: character " + code_point_name(r.code_point) +
              " is not allowed here (non-ASCII characters belong in comments and strings)";
    errors.push_back({name, p.line, p.column, "", msg});
    return false;
  }
  // Unset keys stay out of the result: the work copy starts empty.
  Params work{ParamsNoInit{}};
  work.servo_count = 0;
  work.rotor.blades = 0;
  Reader r(name, work, errors);
  r.read(res.table());
  std::vector<ParamsFileError> found;  // the reader's warnings
  if (errors.empty()) r.finish(found);
  // validate() only sees a complete, well-typed description: its messages
  // about a half-read file would only confuse.
  if (errors.empty()) {
    ParamIssues issues;
    Model<double> m{ModelNoInit{}};
    build_model(work, m, &issues);
    for (int k = 0; k < issues.count; ++k) {
      const ParamIssue& is = issues.issue[k];
      ParamMessage msg = describe_issue(is);
      const Pos p = r.key_pos(is.key, is.index, is.component);
      if (r.measured(is.key, is.index))
        msg.message += " (in the vector form of the measured keys, which `swash params --expand FILE` prints)";
      errors.push_back({name, p.line, p.column, msg.key, msg.message});
    }
    if (warnings && issues.count == 0) {
      *warnings = found;
      for (const ParamMessage& w : plausibility(work)) warnings->push_back({name, 0, 0, w.key, w.message});
    }
  }
  sort_errors(errors, r.first_missing(), r.header_lines());
  if (!errors.empty()) return false;
  out = work;
  return true;
}

// The public entry points promise not to throw: the only exceptions left in
// a no-exceptions toml++ are allocation failures.
template <class F>
bool guarded(const std::string& name, std::vector<ParamsFileError>& errors, F&& f) {
  try {
    return f();
  } catch (const std::exception& e) {
    errors.assign(1, {name, 0, 0, "", std::string("internal error: ") + e.what()});
  } catch (...) {
    errors.assign(1, {name, 0, 0, "", "internal error"});
  }
  return false;
}

bool first_error(bool ok, std::vector<ParamsFileError>& all, ParamsFileError& err) {
  if (!ok) err = all.empty() ? ParamsFileError{"", 0, 0, "", "unknown error"} : all.front();
  return ok;
}

bool read_file(const std::string& path, std::string& text, std::vector<ParamsFileError>& errors) {
  std::string why;
  if (read_regular_file(path, kMaxParamsFileSize, text, why)) return true;
  errors.assign(1, {path, 0, 0, "", why});
  return false;
}

// ---------------------------------------------------------------- writer

std::string value_text(const Params& p, const ParamKeyInfo& k, int servo) {
  switch (k.kind) {
    case ParamKind::number: return format_number(param_value(p, k.key, servo, 0));
    case ParamKind::vector:
    case ParamKind::range: {
      std::string s = "[";
      for (int j = 0; j < k.size(); ++j) s += (j ? ", " : "") + format_number(param_value(p, k.key, servo, j));
      return s + "]";
    }
    case ParamKind::count: return std::to_string(param_count(p, k.key));
    case ParamKind::choice: return "\"" + std::string(param_choices(k.key)[std::size_t(param_choice(p, k.key))]) + "\"";
    case ParamKind::tables: break;
  }
  return "";
}

void write_table(std::string& s, std::string_view table, const Params& p, int servo, bool comments) {
  std::vector<std::pair<std::string, const ParamKeyInfo*>> lines;
  std::size_t width = 0;
  for (const ParamKeyInfo& k : param_keys()) {
    if (k.table != table || k.kind == ParamKind::tables) continue;
    if (k.mass_data && !p.has_mass_data) continue;
    std::string l = std::string(k.name) + " = " + value_text(p, k, servo);
    width = std::max(width, l.size());
    lines.emplace_back(std::move(l), &k);
  }
  for (auto& [l, k] : lines) {
    s += l;
    if (comments) {
      s.append(width - l.size() + 2, ' ');
      s += "# ";
      if (!k->unit.empty()) s.append(k->unit).append(": ");
      s += k->meaning;
    }
    s += '\n';
  }
}

// A length in mm or an angle in degrees, as a string with its unit, in the
// shortest form that reads back (value x factor, as the reader computes it)
// as exactly v; the SI number where no such decimal exists.
std::string human_number(double v, std::string_view si) {
  const char* unit = si == "m" ? "mm" : si == "rad" ? "deg" : nullptr;
  const double factor = si == "m" ? 1e-3 : kDeg;
  if (!unit || !std::isfinite(v)) return format_number(v);
  if (v == 0) return std::string("\"0 ") + unit + "\"";
  auto reads_back = [&](const char* text) {
    double x = 0;
    return parse_number(text, x) && x * factor == v;
  };
  char buf[64];
  // Fixed point with the fewest decimals ("88.61 deg"), then the shortest %g.
  if (std::abs(v / factor) < 1e6)
    for (int decimals = 0; decimals <= 12; ++decimals) {
      std::snprintf(buf, sizeof buf, "%.*f", decimals, v / factor);
      if (reads_back(buf)) return "\"" + std::string(buf) + " " + unit + "\"";
    }
  for (int prec = 1; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*g", prec, v / factor);
    if (reads_back(buf)) return "\"" + std::string(buf) + " " + unit + "\"";
  }
  return format_number(v);
}

struct Line {
  std::string text;
  std::string_view unit, meaning;
};

void emit(std::string& s, const std::vector<Line>& lines, bool comments) {
  std::size_t width = 0;
  for (const Line& l : lines) width = std::max(width, l.text.size());
  for (const Line& l : lines) {
    s += l.text;
    if (comments) {
      s.append(width - l.text.size() + 2, ' ');
      s += "# ";
      if (!l.unit.empty()) s.append(l.unit).append(": ");
      s += l.meaning;
    }
    s += '\n';
  }
}

// The vector keys a measured table replaces.
bool replaced_by_measured(ParamKey k) {
  switch (k) {
    case ParamKey::servo_pivot:
    case ParamKey::servo_axis:
    case ParamKey::servo_arm:
    case ParamKey::servo_ball:
    case ParamKey::servo_com:
    case ParamKey::blade_feathering_axis:
    case ParamKey::blade_horn:
    case ParamKey::blade_ring_ball:
      return true;
    default:
      return false;
  }
}

// A key of a measured table or one of the vector keys it keeps, in person's
// units (mm, deg) where the key is a length or an angle.
std::string measured_value(const MeasuredParams& m, const MeasuredKeyInfo& k, int servo) {
  const MeasuredServo& v = m.servo[servo];
  const MeasuredBlade& b = m.blade;
  double x = 0;
  switch (k.key) {
    case MeasuredKey::axis_orientation:
      if (v.orientation == AxisOrientation::tangential) return "\"tangential\"";
      if (v.orientation == AxisOrientation::radial) return "\"radial\"";
      return human_number(v.axis_angle, "rad");
    case MeasuredKey::horn_side: return b.horn_side == HornSide::trailing ? "\"trailing\"" : "\"leading\"";
    case MeasuredKey::axis_azimuth: x = v.axis_azimuth; break;
    case MeasuredKey::axis_distance: x = v.axis_distance; break;
    case MeasuredKey::axis_height: x = v.axis_height; break;
    case MeasuredKey::arm_length: x = v.arm_length; break;
    case MeasuredKey::arm_angle: x = v.arm_angle; break;
    case MeasuredKey::arm_com: x = v.arm_com; break;
    case MeasuredKey::ball_radius: x = v.ball_radius; break;
    case MeasuredKey::ball_azimuth: x = v.ball_azimuth; break;
    case MeasuredKey::ball_height: x = v.ball_height; break;
    case MeasuredKey::blade_azimuth: x = b.azimuth; break;
    case MeasuredKey::horn_length: x = b.horn_length; break;
    case MeasuredKey::horn_offset: x = b.horn_offset; break;
    case MeasuredKey::horn_height: x = b.horn_height; break;
    case MeasuredKey::ring_ball_radius: x = b.ring_ball_radius; break;
    case MeasuredKey::ring_ball_azimuth: x = b.ring_ball_azimuth; break;
    case MeasuredKey::ring_ball_height: x = b.ring_ball_height; break;
  }
  return human_number(x, k.unit);
}

std::string kept_value(const Params& p, const ParamKeyInfo& k, int servo) {
  if (k.kind == ParamKind::number) return human_number(param_value(p, k.key, servo, 0), k.unit);
  if (k.kind == ParamKind::range)
    return "[" + human_number(param_value(p, k.key, servo, 0), k.unit) + ", " +
           human_number(param_value(p, k.key, servo, 1), k.unit) + "]";
  return value_text(p, k, servo);
}

// One table of the measured form: its measured keys first, then the vector
// keys it keeps (arm_com after the arm's mass).
void write_measured_table(std::string& s, std::string_view table, const MeasuredParams& m, int servo,
                          bool comments) {
  // A measured servo carries its rod, travel and mass data itself.
  Params p = m.base;
  if (table == "servo") {
    const MeasuredServo& v = m.servo[servo];
    ServoDescription<double>& d = p.servo[servo];
    d.rod = v.rod, d.travel_min = v.travel_min, d.travel_max = v.travel_max;
    d.mass = v.mass, d.inertia = v.inertia, d.rod_mass = v.rod_mass;
  }
  std::vector<Line> lines;
  auto measured_line = [&](const MeasuredKeyInfo& k) {
    lines.push_back({std::string(k.name) + " = " + measured_value(m, k, servo), {}, k.meaning});
  };
  for (const MeasuredKeyInfo& k : measured_keys())
    if (k.table == table && !k.mass_data) measured_line(k);
  for (const ParamKeyInfo& k : param_keys()) {
    if (k.table != table || k.kind == ParamKind::tables || replaced_by_measured(k.key)) continue;
    if (k.mass_data && !p.has_mass_data) continue;
    const bool si = !(k.unit == "m" || k.unit == "rad") || k.kind == ParamKind::vector;
    lines.push_back({std::string(k.name) + " = " + kept_value(p, k, servo), si ? k.unit : std::string_view{},
                     k.meaning});
    if (k.key == ParamKey::servo_mass)
      for (const MeasuredKeyInfo& mk : measured_keys())
        if (mk.table == table && mk.mass_data) measured_line(mk);
  }
  emit(s, lines, comments);
}

std::string comment_lines(std::string_view text) {
  std::string s;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = text.find('\n', start);
    const std::string_view line = text.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start);
    s += line.empty() ? "#\n" : "# " + std::string(line) + "\n";
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return s;
}

}  // namespace

std::string ParamsFileError::what() const {
  std::string s = file;
  if (line > 0) s.append(":").append(std::to_string(line)).append(":").append(std::to_string(column));
  s += ": ";
  if (!key.empty()) s.append(key).append(": ");
  s += message;
  return s;
}

bool parse_params(std::string_view text, const std::string& name, Params& out, std::vector<ParamsFileError>& errors,
                  std::vector<ParamsFileError>* warnings) {
  return guarded(name, errors, [&] { return parse_impl(text, name, out, errors, warnings); });
}

bool parse_params(std::string_view text, const std::string& name, Params& out, ParamsFileError& err) {
  std::vector<ParamsFileError> all;
  return first_error(parse_params(text, name, out, all), all, err);
}

bool read_params_file(const std::string& path, Params& out, std::vector<ParamsFileError>& errors,
                      std::vector<ParamsFileError>* warnings) {
  return guarded(path, errors, [&] {
    std::string text;
    return read_file(path, text, errors) && parse_impl(text, path, out, errors, warnings);
  });
}

bool read_params_file(const std::string& path, Params& out, ParamsFileError& err) {
  std::vector<ParamsFileError> all;
  return first_error(read_params_file(path, out, all), all, err);
}

std::string measured_to_toml(const MeasuredParams& m, bool with_comments, std::string_view header) {
  const Params& p = m.base;
  std::string s;
  if (with_comments) {
    if (!header.empty()) s += comment_lines(header) + "#\n";
    s += comment_lines(
        "A swashplate mechanism in the measured form (docs/params.md, docs/measuring.md):\n"
        "lengths in mm and angles in degrees as strings with their unit (a bare number\n"
        "is SI: m, rad, kg, kg m^2). Every azimuth is counter-clockwise from the nose\n"
        "seen from above (90 deg is the left side, -90 deg the right). Heights: the\n"
        "servos' above the servo platform (the origin), the balls' above the plate's\n"
        "centre. `swash params --expand FILE` prints the vector form it stands for.");
    s += '\n';
  }
  write_table(s, "", p, 0, with_comments);
  s += '\n';
  if (with_comments) s += "# The non-rotating plate; the guide keeps it from turning about the shaft.\n";
  s += "[plate]\n";
  {
    std::vector<Line> lines;
    for (const ParamKeyInfo& k : param_keys()) {
      if (k.table != "plate" || (k.mass_data && !p.has_mass_data)) continue;
      const bool si = !(k.unit == "m" || k.unit == "rad") || k.kind == ParamKind::vector;
      lines.push_back({std::string(k.name) + " = " + kept_value(p, k, 0), si ? k.unit : std::string_view{},
                       k.meaning});
    }
    emit(s, lines, with_comments);
  }
  for (int i = 0; i < p.servo_count && i < kMaxServos; ++i) {
    s += '\n';
    if (with_comments) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "# Servo %d, at azimuth %.4g deg (its ball's).\n", i + 1,
                    m.servo[i].ball_azimuth / kDeg + 0.0);
      s += buf;
    }
    s += "[[servo]]\n";
    write_measured_table(s, "servo", m, i, with_comments);
  }
  s += '\n';
  if (with_comments) s += "# The rotating ring and the hub.\n";
  s += "[rotor]\n";
  {
    std::vector<Line> lines;
    for (const ParamKeyInfo& k : param_keys()) {
      if (k.table != "rotor" || (k.mass_data && !p.has_mass_data)) continue;
      const bool si = !(k.unit == "m" || k.unit == "rad") || k.kind == ParamKind::vector;
      lines.push_back({std::string(k.name) + " = " + kept_value(p, k, 0), si ? k.unit : std::string_view{},
                       k.meaning});
    }
    emit(s, lines, with_comments);
  }
  s += '\n';
  if (with_comments) s += "# Blade 1 at theta_t = 0, zero pitch; the others are it turned about the shaft.\n";
  s += "[rotor.blade]\n";
  write_measured_table(s, "rotor.blade", m, 0, with_comments);
  return s;
}

std::string params_to_toml(const Params& p, bool with_comments, std::string_view header) {
  std::string s;
  if (with_comments) {
    if (!header.empty()) s += comment_lines(header) + "#\n";
    s += comment_lines(
        "A swashplate mechanism (docs/params.md, docs/model.md section 2). SI units:\n"
        "m, kg, kg m^2, rad, m/s^2; a value may also be a string with a unit, e.g.\n"
        "rod = \"55.2 mm\" or travel = [\"-60 deg\", \"60 deg\"]. Frame {0}: origin on the\n"
        "shaft at the servo platform, X0 to the nose, Y0 up the shaft, Z0 to the right;\n"
        "azimuths counter-clockwise from the nose seen from above. The mass data\n"
        "(gravity and every mass, centre-of-mass and inertia key) may be left out\n"
        "as a whole for a kinematic-only description.");
    s += '\n';
  }
  write_table(s, "", p, 0, with_comments);
  s += '\n';
  if (with_comments) s += "# The non-rotating plate; the guide keeps it from turning about the shaft.\n";
  s += "[plate]\n";
  write_table(s, "plate", p, 0, with_comments);
  for (int i = 0; i < p.servo_count && i < kMaxServos; ++i) {
    s += '\n';
    if (with_comments) {
      const Vec3<double>& b = p.servo[i].ball;
      char buf[96];
      std::snprintf(buf, sizeof buf, "# Servo %d, its ball at azimuth %.4g deg.\n", i + 1,
                    std::atan2(-b[2], b[0]) / kDeg + 0.0);
      s += buf;
    }
    s += "[[servo]]\n";
    write_table(s, "servo", p, i, with_comments);
  }
  s += '\n';
  if (with_comments) s += "# The rotating ring and the hub.\n";
  s += "[rotor]\n";
  write_table(s, "rotor", p, 0, with_comments);
  s += '\n';
  if (with_comments) s += "# Blade 1 at theta_t = 0, theta_b = 0; the others are it turned about +Y0.\n";
  s += "[rotor.blade]\n";
  write_table(s, "rotor.blade", p, 0, with_comments);
  return s;
}

// ---------------------------------------------------------------- tolerance table

namespace {

void flatten_tolerances(const std::string& prefix, const toml::table& t, const std::string& name,
                        std::vector<ToleranceEntry>& out, std::vector<ParamsFileError>& errors) {
  for (auto&& [k, v] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    const Pos p = pos_of(v.source());
    if (const toml::table* sub = v.as_table()) {
      flatten_tolerances(key, *sub, name, out, errors);
    } else if (const auto* str = v.as_string()) {
      out.push_back({key, std::string(str->get()), p.line});
    } else if (const auto* f = v.as_floating_point()) {
      out.push_back({key, format_number(f->get()), p.line});
    } else if (const auto* i = v.as_integer()) {
      out.push_back({key, std::to_string(i->get()), p.line});
    } else {
      errors.push_back({name, p.line, p.column, "tolerance." + key,
                        "a tolerance is a number (SI) or a string with its unit, e.g. \"0.05 mm\""});
    }
  }
}

}  // namespace

bool read_tolerance_table(std::string_view text, const std::string& name, std::vector<ToleranceEntry>& out,
                          ParamsFileError& err) {
  out.clear();
  std::vector<ParamsFileError> errors;
  const bool ok = guarded(name, errors, [&] {
    AsciiText ascii;
    Pos bad;
    std::string why;
    if (!to_ascii(text, ascii, bad, why)) {
      errors.push_back({name, bad.line, bad.column, "", "TOML syntax error: " + why});
      return false;
    }
    toml::parse_result res = toml::parse(ascii.text, std::string_view(name));
    if (!res) {
      const Pos p = pos_of(res.error().source());
      errors.push_back({name, p.line, p.column, "", "TOML syntax error: " + std::string(res.error().description())});
      return false;
    }
    if (const toml::node* t = res.table().get("tolerance")) {
      if (const toml::table* tt = t->as_table()) flatten_tolerances("", *tt, name, out, errors);
    }
    return errors.empty();
  });
  return first_error(ok, errors, err);
}

}  // namespace swashplate
