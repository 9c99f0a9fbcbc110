// Options bound to fields, parsed strictly (options.hpp).
#include "options.hpp"

#include <CLI/CLI.hpp>

#include <cctype>
#include <cmath>
#include <cstdio>

#include "cli_common.hpp"
#include "swashplate/core/constants.hpp"
#include "swashplate/io/numbers.hpp"

namespace swash {

namespace sw = swashplate;
using C = sw::Constants<double>;

namespace {

// The shortest text that reads back as v ("1e-05", "0.1", "1.5707963267948966").
std::string general(double v) { return sw::format_shortest(v); }

double in_range(const std::string& flag, const std::string& token, double v, Range r) {
  if ((r.lo_open ? !(v > r.lo) : !(v >= r.lo)) || !(v <= r.hi))
    usage_error(flag + ": expected a value in " + (r.lo_open ? "(" : "[") + general(r.lo) + ", " + general(r.hi) +
                "], got '" + printable(token) + "'");
  return v;
}

// An angle as typed (`typed`, in degrees when `degrees`), checked against
// the range table; a radian value beyond the range that reads as degrees
// suggests the -deg twin.
void check_angle(const std::string& prefix, double typed, bool degrees, const std::string& name, Angle kind) {
  const std::string why = sw::range_error(kind, typed, degrees);
  if (why.empty()) return;
  usage_error(prefix + why + (sw::suggests_person_unit(kind, typed, degrees) ? " use --" + name + "-deg" : ""));
}

// "NUMBER", or the unit as a CLI11 type name ("N m" -> "NM", "rad/s" -> "RAD/S").
std::string type_name(const std::string& unit) {
  if (unit.empty()) return "NUMBER";
  std::string t;
  for (const char c : unit)
    if (c != ' ') t += char(std::toupper(static_cast<unsigned char>(c)));
  return t;
}

std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

}  // namespace

double angle_limit(Angle kind) { return sw::quantity_range(kind).limit; }

// A default in --help: 12 significant digits, -0 as 0.
std::string help_number(double v) { return sw::format_g(v + 0.0, 12); }

// One option, or a pair of angle twins: the text CLI11 captured and what
// turns it into the field.
struct Options::Item {
  std::string flag, twin;  // twin: the -deg flag of an angle, else empty
  std::string text, twin_text;
  CLI::Option *option = nullptr, *twin_option = nullptr;
  bool required = false;
  std::function<void(const std::string& flag, const std::string& text, bool twin)> apply;
  bool given() const { return option->count() > 0 || (twin_option && twin_option->count() > 0); }
};

Options::Options(CLI::App& app) : app_(app) {}
Options::~Options() = default;

Options::Item& Options::add(const std::string& flag, const std::string& twin, bool required) {
  items_.push_back(std::make_unique<Item>());
  Item& it = *items_.back();
  it.flag = flag;
  it.twin = twin;
  it.required = required;
  return it;
}

namespace {

// "MEANING (UNIT; default X; or ALTERNATIVE)" for --help.
std::string describe(const std::string& meaning, const std::string& unit, bool required, const std::string& def,
                     const std::string& alternative = "") {
  std::vector<std::string> parts;
  if (!unit.empty()) parts.push_back(unit);
  if (required) parts.push_back("required");
  else if (!def.empty()) parts.push_back("default " + def);
  if (!alternative.empty()) parts.push_back("or " + alternative);
  return parts.empty() ? meaning : meaning + " (" + join(parts, "; ") + ")";
}

std::string list_text(const std::vector<double>& v, double scale) {
  std::string s;
  for (const double x : v) s += (s.empty() ? "" : ",") + help_number(x / scale);
  return s;
}

}  // namespace

Options& Options::number(const std::string& flag, double& field, const std::string& meaning, const std::string& unit,
                         Range range, double scale, bool required) {
  Item& it = add(flag, "", required);
  it.option = app_.add_option(flag, it.text, describe(meaning, unit, required, help_number(field / scale)));
  it.option->type_name(type_name(unit));
  double* f = &field;
  it.apply = [f, range, scale](const std::string& fl, const std::string& text, bool) {
    *f = in_range(fl, text, parse_number(fl, text), range) * scale;
  };
  return *this;
}

namespace {
// A speed typed in SI checked against the range table (range_error): the
// usage error "PREFIX1500 rad/s is beyond +-10000 rpm (...), the range of a
// rotor speed; did you mean rpm? 1500 rpm is 157.079632679 rad/s" (the
// question only when the value read in rpm is within the range).
void check_speed(const std::string& prefix, double v, sw::Quantity kind) {
  const std::string why = sw::range_error(kind, v, false);
  if (why.empty()) return;
  const sw::QuantityRange& q = sw::quantity_range(kind);
  usage_error(prefix + why +
              (sw::suggests_person_unit(kind, v, false)
                   ? " " + help_number(v) + " " + std::string(q.person_unit) + " is " +
                         help_number(v * q.person_unit_si) + " " + std::string(q.unit)
                   : ""));
}
}  // namespace

Options& Options::speed(const std::string& flag, double& field, const std::string& meaning, sw::Quantity kind) {
  const sw::QuantityRange& r = sw::quantity_range(kind);
  Item& it = add(flag, "", false);
  it.option = app_.add_option(flag, it.text, describe(meaning, std::string(r.unit), false, help_number(field)));
  it.option->type_name(type_name(std::string(r.unit)));
  double* f = &field;
  it.apply = [f, kind](const std::string& fl, const std::string& text, bool) {
    const double v = parse_number(fl, text);
    check_speed(fl + ": ", v, kind);
    *f = v;
  };
  return *this;
}

Options& Options::count(const std::string& flag, int& field, const std::string& meaning, int lo, int hi) {
  Item& it = add(flag, "", false);
  it.option = app_.add_option(flag, it.text, describe(meaning, "", false, std::to_string(field)));
  it.option->type_name("N");
  int* f = &field;
  it.apply = [f, lo, hi](const std::string& fl, const std::string& text, bool) {
    const double v = parse_number(fl, text);
    if (v != std::floor(v)) usage_error(fl + ": expected a whole number, got '" + printable(text) + "'");
    if (v < lo || v > hi)
      usage_error(fl + ": expected a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got '" +
                  printable(text) + "'");
    *f = int(v);
  };
  return *this;
}

Options& Options::angle(const std::string& name, double& field, const std::string& meaning, Angle kind,
                        bool required) {
  const std::string flag = "--" + name, twin = flag + "-deg";
  Item& it = add(flag, twin, required);
  const std::string def = required ? "" : help_number(field);
  it.option = app_.add_option(flag, it.text, describe(meaning, "rad", required, def, twin))->type_name("RAD");
  it.twin_option = app_.add_option(twin, it.twin_text,
                                   describe(meaning, "deg", required, required ? "" : help_number(field * C::rad_to_deg),
                                            flag))
                       ->type_name("DEG");
  double* f = &field;
  it.apply = [f, name, kind](const std::string& fl, const std::string& text, bool deg) {
    const double typed = parse_number(fl, text);
    check_angle(fl + ": ", typed, deg, name, kind);
    *f = typed * (deg ? C::deg : 1.0);
  };
  return *this;
}

Options& Options::angles(const std::string& name, std::vector<double>& field, const std::string& meaning,
                         AngleKinds kind_of, bool required) {
  const std::string flag = "--" + name, twin = flag + "-deg";
  Item& it = add(flag, twin, required);
  // An empty field takes its count at parse time (sized to the mechanism):
  // then `meaning` says how many.
  const std::string n = field.empty() ? std::string() : std::to_string(field.size()) + ", ";
  it.option = app_.add_option(flag, it.text,
                              describe(meaning + ", " + n + "comma-separated", "rad", required,
                                       required ? "" : list_text(field, 1.0), twin))
                  ->type_name("A1,A2,...");
  it.twin_option = app_.add_option(twin, it.twin_text,
                                   describe(meaning + ", " + n + "comma-separated", "deg", required,
                                            required ? "" : list_text(field, C::deg), flag))
                       ->type_name("D1,D2,...");
  std::vector<double>* f = &field;
  it.apply = [f, name, kind_of](const std::string& fl, const std::string& text, bool deg) {
    std::vector<double> v = parse_list(fl, text, f->size());
    for (std::size_t i = 0; i < v.size(); ++i) {
      const double typed = v[i];
      v[i] *= deg ? C::deg : 1.0;
      check_angle(fl + ": item " + std::to_string(i + 1) + " of " + std::to_string(v.size()) + ": ", typed, deg,
                  name, kind_of(i, v.size()));
    }
    *f = std::move(v);
  };
  return *this;
}

Options& Options::list(const std::string& flag, std::vector<double>& field, const std::string& meaning,
                       const std::string& unit, bool required, ItemKinds kinds) {
  Item& it = add(flag, "", required);
  it.option = app_.add_option(flag, it.text,
                              describe(meaning + ", " + (field.empty() ? std::string() : std::to_string(field.size()) + " ") +
                                           "comma-separated",
                                       unit,
                                       required, required ? "" : list_text(field, 1.0)))
                  ->type_name(type_name(unit) + ",...");
  std::vector<double>* f = &field;
  it.apply = [f, kinds](const std::string& fl, const std::string& text, bool) {
    std::vector<double> v = parse_list(fl, text, f->size());
    for (std::size_t i = 0; kinds && i < v.size(); ++i)
      if (const std::optional<Angle> k = kinds(i, v.size()))
        check_speed(fl + ": item " + std::to_string(i + 1) + " of " + std::to_string(v.size()) + ": ", v[i], *k);
    *f = std::move(v);
  };
  return *this;
}

Options& Options::choice(const std::string& flag, std::string& field, std::vector<std::string> choices,
                         const std::string& meaning) {
  Item& it = add(flag, "", false);
  it.option = app_.add_option(flag, it.text, describe(meaning + ": " + join(choices, ", "), "", false, field));
  it.option->type_name(join(choices, "|"));
  std::string* f = &field;
  it.apply = [f, choices](const std::string& fl, const std::string& text, bool) {
    for (const std::string& c : choices)
      if (text == c) {
        *f = c;
        return;
      }
    usage_error(fl + ": unknown value '" + printable(text) + "' (expected " + join(choices, " or ") + ")");
  };
  return *this;
}

Options& Options::closure(const std::string& flag, sw::Closure& field, const std::string& meaning) {
  Item& it = add(flag, "", false);
  it.option = app_.add_option(flag, it.text,
                              describe(meaning + ": exact (the 3-D closure) or paper (the paper's planar one, only "
                                                 "for its rotor)",
                                       "", false, sw::to_string(field)));
  it.option->type_name("exact|paper");
  sw::Closure* f = &field;
  it.apply = [f](const std::string& fl, const std::string& text, bool) {
    if (!sw::from_string(text, *f))
      usage_error(fl + ": unknown closure '" + printable(text) + "' (expected " + sw::kClosureNames[0] + " or " +
                  sw::kClosureNames[1] + ")");
  };
  return *this;
}

std::vector<CLI::Option*> Options::cli(const std::string& flag) const {
  for (const auto& it : items_)
    if (it->flag == flag) return it->twin_option ? std::vector{it->option, it->twin_option} : std::vector{it->option};
  throw std::logic_error("no option " + flag);
}

bool Options::given(const std::string& flag) const {
  for (const auto& it : items_)
    if (it->flag == flag) return it->given();
  throw std::logic_error("no option " + flag);
}

void Options::parse() {
  for (const auto& it : items_) {
    const bool rad = it->option->count() > 0, deg = it->twin_option && it->twin_option->count() > 0;
    if (rad && deg) usage_error(it->flag + " and " + it->twin + ": give one of them");
    if (rad) it->apply(it->flag, it->text, false);
    else if (deg) it->apply(it->twin, it->twin_text, true);
    else if (it->required)
      usage_error(it->flag + (it->twin.empty() ? "" : " (or " + it->twin + ")") + " is required");
  }
}

}  // namespace swash
