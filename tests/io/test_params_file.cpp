// Parameter files in the general format (docs/params.md): exact round
// trips of Table 1, every template and random general descriptions, unit
// strings, kinematic-only files, plausibility warnings, and every kind of
// error with its file, line, column, key and reason.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "support/random_mechanism.hpp"
#include "support/test_util.hpp"
#include "swashplate/core/constants.hpp"
#include "swashplate/io/params_file.hpp"
#include "swashplate/io/params_schema.hpp"
#include "swashplate/io/templates.hpp"
#include "swashplate/io/validate.hpp"

namespace swashplate {
namespace {

// Params is plain data: 122 doubles, the servo and blade counts, the ring
// yaw, the rotation and the mass-data flag (1016 bytes with padding). If this
// fails, a field was added: give it a row in core/param_keys.def and
// params_schema.cpp, and add it to fields() below (a choice like ring_yaw and
// rotation: to the round-trip checks).
static_assert(sizeof(Params) == 1016);

// Every number of a description, written out by hand (independent of the
// schema the reader and writer share).
std::vector<double> fields(const Params& p) {
  std::vector<double> v;
  auto add3 = [&](const Vec3<double>& x) { v.insert(v.end(), {x[0], x[1], x[2]}); };
  v.push_back(p.gravity);
  v.insert(v.end(), {p.plate.height, p.plate.guide_azimuth, p.plate.mass});
  add3(p.plate.inertia);
  for (const ServoDescription<double>& s : p.servo) {
    add3(s.pivot), add3(s.axis), add3(s.arm), add3(s.ball);
    v.insert(v.end(), {s.rod, s.travel_min, s.travel_max, s.mass});
    add3(s.com);
    v.insert(v.end(), {s.inertia, s.rod_mass});
  }
  const RotorDescription<double>& r = p.rotor;
  v.insert(v.end(), {r.hub_height, r.driver_azimuth, r.ring_mass});
  add3(r.ring_inertia);
  const BladeDescription<double>& b = r.blade;
  add3(b.feathering_axis), add3(b.horn), add3(b.ring_ball);
  v.insert(v.end(), {b.link, b.link_mass, b.grip_mass});
  add3(b.grip_com), add3(b.grip_inertia);
  v.push_back(b.blade_mass);
  add3(b.blade_com), add3(b.blade_inertia);
  return v;
}

// Bit-for-bit equality of every field (signed zeros and all), the counts and flags.
::testing::AssertionResult same_bits(const Params& a, const Params& b) {
  if (a.servo_count != b.servo_count) return ::testing::AssertionFailure() << "servo_count differs";
  if (a.rotor.blades != b.rotor.blades) return ::testing::AssertionFailure() << "blades differ";
  if (a.rotor.ring_yaw != b.rotor.ring_yaw) return ::testing::AssertionFailure() << "ring_yaw differs";
  if (a.has_mass_data != b.has_mass_data) return ::testing::AssertionFailure() << "has_mass_data differs";
  const std::vector<double> x = fields(a), y = fields(b);
  for (std::size_t i = 0; i < x.size(); ++i) {
    // Servos beyond the count are not part of the description.
    const bool unused_servo = i >= 7 + 21 * std::size_t(a.servo_count) && i < 7 + 21 * 4;
    if (unused_servo) continue;
    std::uint64_t u, w;
    std::memcpy(&u, &x[i], 8);
    std::memcpy(&w, &y[i], 8);
    if (u != w) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "number #%zu differs: %.17g (%a) vs %.17g (%a)", i, x[i], x[i], y[i], y[i]);
      return ::testing::AssertionFailure() << buf;
    }
  }
  return ::testing::AssertionSuccess();
}

std::string default_text() { return params_to_toml(Params{}); }

// The text with the line `key = ...` of the `occurrence`-th (1-based) table
// `table` replaced by `line` (or deleted when `line` is empty); "[[servo]]"
// tables are named "servo". `at` receives the 1-based line number.
std::string edit(const std::string& text, const std::string& table, int occurrence, const std::string& key,
                 const std::string& line, int* at = nullptr) {
  std::istringstream in(text);
  std::string out, l, current;
  int seen = table.empty() ? 1 : 0, n = 0;
  bool done = false;
  while (std::getline(in, l)) {
    ++n;
    if (!l.empty() && l[0] == '[') {
      const bool array = l.rfind("[[", 0) == 0;
      current = l.substr(array ? 2 : 1, l.find(']') - (array ? 2 : 1));
      if (current == table) ++seen;
    }
    if (!done && current == table && seen == occurrence && l.rfind(key + " =", 0) == 0) {
      done = true;
      if (at) *at = n;
      if (!line.empty()) out += line + "\n";
      continue;
    }
    out += l + "\n";
  }
  EXPECT_TRUE(done) << "no key " << key << " in [" << table << "] #" << occurrence;
  return out;
}
std::string edit(const std::string& text, const std::string& table, const std::string& key, const std::string& line,
                 int* at = nullptr) {
  return edit(text, table, 1, key, line, at);
}

// 1-based line of the first line starting with `s` (after `from`).
int line_of(const std::string& text, const std::string& s, int from = 0) {
  std::istringstream in(text);
  std::string l;
  for (int n = 1; std::getline(in, l); ++n)
    if (n > from && l.rfind(s, 0) == 0) return n;
  ADD_FAILURE() << "no line starting with " << s;
  return -1;
}

// The 1-based line of the `k`-th [[servo]] header.
int servo_header(const std::string& text, int k) {
  int at = 0;
  for (int i = 0; i < k; ++i) at = line_of(text, "[[servo]]", at);
  return at;
}

struct Parsed {
  bool ok;
  Params p;
  std::vector<ParamsFileError> errors, warnings;
};

Parsed parse(const std::string& text) {
  Parsed r{false, Params{}, {}, {}};
  r.ok = parse_params(text, "test.toml", r.p, r.errors, &r.warnings);
  return r;
}

std::string all(const std::vector<ParamsFileError>& e) {
  std::string s;
  for (const auto& x : e) s += "  " + x.what() + "\n";
  return s;
}

// The single error of a text that should fail exactly once.
ParamsFileError only_error(const std::string& text) {
  const Parsed r = parse(text);
  EXPECT_FALSE(r.ok);
  for (const auto& e : r.errors) EXPECT_EQ(e.file, "test.toml");
  if (r.errors.size() != 1) ADD_FAILURE() << "expected one error, got " << r.errors.size() << ":\n" << all(r.errors);
  return r.errors.empty() ? ParamsFileError{} : r.errors.front();
}

// Whether a key line (not a comment) of the text mentions `word`.
bool key_mentions(const std::string& text, const std::string& word) {
  std::istringstream in(text);
  std::string l;
  while (std::getline(in, l))
    if (!l.empty() && l[0] != '#' && l.substr(0, l.find('#')).find(word) != std::string::npos) return true;
  return false;
}

#define EXPECT_CONTAINS(s, sub) EXPECT_NE(std::string(s).find(sub), std::string::npos) << (s)

// ------------------------------------------------------------------ schema

TEST(ParamsSchema, CoversEveryFieldOfParamsOnce) {
  // Give every schema slot (every key, element and servo) a distinct value;
  // the description must then hold exactly these values in its hand-listed
  // fields: none missed, none written twice.
  Params p{ParamsNoInit{}};
  std::memset(static_cast<void*>(&p), 0, sizeof p);
  p.servo_count = 4;
  int slot = 0;
  for (const ParamKeyInfo& k : param_keys()) {
    if (k.kind == ParamKind::count || k.kind == ParamKind::choice || k.kind == ParamKind::tables) continue;
    const int servos = k.table == "servo" ? kMaxServos : 1;
    for (int s = 0; s < servos; ++s)
      for (int j = 0; j < k.size(); ++j) {
        set_param_value(p, k.key, s, j, 1000.0 + slot++);
        EXPECT_EQ(param_value(p, k.key, s, j), 1000.0 + slot - 1) << k.path();
      }
  }
  const std::vector<double> v = fields(p);
  EXPECT_EQ(slot, int(v.size()));
  const std::set<double> seen(v.begin(), v.end());
  EXPECT_EQ(seen.size(), v.size());
  EXPECT_EQ(*seen.begin(), 1000.0);
}

TEST(ParamsSchema, KeysPathsAndNames) {
  ASSERT_NE(find_param_key("servo", "rod"), nullptr);
  EXPECT_EQ(find_param_key("servo", "rod")->unit, "m");
  EXPECT_EQ(find_param_key("plate", "inertia")->size(), 3);
  EXPECT_EQ(find_param_key("servo", "travel")->size(), 2);
  EXPECT_EQ(find_param_key("", "gravity")->path(), "gravity");
  EXPECT_EQ(find_param_key("rotor.blade", "horn")->path(), "rotor.blade.horn");
  EXPECT_TRUE(find_param_key("rotor.blade", "grip_mass")->mass_data);
  EXPECT_FALSE(find_param_key("rotor.blade", "link")->mass_data);
  EXPECT_EQ(find_param_key("servo", "Rod"), nullptr);
  EXPECT_EQ(find_param_key("plate", "rod"), nullptr);
  EXPECT_EQ(param_key_path(ParamKey::servo_rod, 2), "servo[2].rod");
  EXPECT_EQ(param_key_path(ParamKey::plate_inertia, 0, 1), "plate.inertia[1]");
  EXPECT_EQ(param_key_path(ParamKey::servo_tables), "servo");
  // param_key() is indexed by the enumerator.
  for (const ParamKeyInfo& k : param_keys()) EXPECT_EQ(&param_key(k.key), &k);
}

// ------------------------------------------------------------------ round trips

TEST(ParamsFile, DefaultRoundTripsBitForBit) {
  for (bool comments : {true, false}) {
    Params out{ParamsNoInit{}};
    std::memset(static_cast<void*>(&out), 0xff, sizeof out);  // every field must be overwritten
    ParamsFileError err;
    ASSERT_TRUE(parse_params(params_to_toml(Params{}, comments), "default", out, err)) << err.what();
    EXPECT_TRUE(same_bits(out, Params{}));
  }
}

TEST(ParamsFile, EveryTemplateRoundTripsBitForBit) {
  for (const MechanismTemplate& t : mechanism_templates()) {
    const Params p = t.build();
    for (bool comments : {true, false}) {
      Params out;
      ParamsFileError err;
      ASSERT_TRUE(parse_params(params_to_toml(p, comments, t.summary), std::string(t.name), out, err))
          << t.name << ": " << err.what();
      EXPECT_TRUE(same_bits(out, p)) << t.name;
    }
    Params q;
    ASSERT_TRUE(mechanism_template(t.name, q));
    EXPECT_TRUE(same_bits(q, p)) << t.name;
  }
  Params q;
  EXPECT_FALSE(mechanism_template("h5-72", q));
  EXPECT_EQ(find_mechanism_template("h5-72"), nullptr);
}

TEST(ParamsFile, RandomDescriptionsRoundTripBitForBit) {
  // 500 random general descriptions (support/random_mechanism.hpp: 3 or 4
  // servos, both ring yaws, 1-8 blades), every other one kinematic only, with
  // awkward values: signed zeros, the next double up, subnormal-free extremes
  // of the decimal form.
  test::Sweep s(20240611);
  int kinematic = 0;
  for (int i = 0; i < 500; ++i) {
    Params p = test::random_mechanism(s);
    if (i % 7 == 0) p.rotor.blade.grip_com[0] = -0.0;
    if (i % 11 == 0) p.rotor.blade.blade_com[2] = std::nextafter(p.rotor.blade.blade_com[2], 1.0);
    if (i % 13 == 0) p.gravity = 0;
    if (i % 17 == 0) p.servo[0].com[1] = 1.2345678901234567e-7;
    if (i % 2 == 1) {
      // The reader sets the absent mass data to gravity 9.81 and zeros.
      p.has_mass_data = false;
      p.gravity = 9.81;
      for (ServoDescription<double>& sv : p.servo) sv.mass = sv.inertia = sv.rod_mass = 0, sv.com.setZero();
      p.plate.mass = 0, p.plate.inertia.setZero();
      p.rotor.ring_mass = 0, p.rotor.ring_inertia.setZero();
      BladeDescription<double>& b = p.rotor.blade;
      b.link_mass = b.grip_mass = b.blade_mass = 0;
      b.grip_com.setZero(), b.grip_inertia.setZero(), b.blade_com.setZero(), b.blade_inertia.setZero();
      ++kinematic;
    }
    ASSERT_TRUE(validate(p).empty()) << s.note(i);
    Params out;
    ParamsFileError err;
    const std::string text = params_to_toml(p, i % 3 == 0);
    ASSERT_TRUE(parse_params(text, "random", out, err)) << err.what() << " " << s.note(i);
    ASSERT_TRUE(same_bits(out, p)) << s.note(i);
    if (!p.has_mass_data) {
      EXPECT_FALSE(key_mentions(text, "mass")) << s.note(i);
    }
  }
  EXPECT_EQ(kinematic, 250);
}

TEST(ParamsFile, WrittenToDiskAndReadBack) {
  test::Sweep s(77);
  const Params p = test::random_mechanism(s);
  const std::string path = ::testing::TempDir() + "swashplate_params_roundtrip.toml";
  {
    std::ofstream f(path, std::ios::binary);
    f << params_to_toml(p, true, "a header\nof two lines");
  }
  Params out;
  std::vector<ParamsFileError> errors, warnings;
  ASSERT_TRUE(read_params_file(path, out, errors, &warnings)) << all(errors);
  EXPECT_TRUE(same_bits(out, p));
  EXPECT_TRUE(warnings.empty()) << all(warnings);
  std::remove(path.c_str());
}

TEST(ParamsFile, TemplateDocumentsEveryKeyWithItsUnit) {
  const std::string t = default_text();
  for (const ParamKeyInfo& k : param_keys()) {
    if (k.kind == ParamKind::tables) continue;
    ASSERT_GT(line_of(t, std::string(k.name) + " = "), 0) << k.path();
  }
  EXPECT_CONTAINS(t, "gravity = 9.81  # m/s^2: gravitational acceleration, along -Y0");
  EXPECT_CONTAINS(t, "rod = 0.06 ");
  EXPECT_CONTAINS(t, "# m: l_i: pushrod length |B_i - C_i|");
  EXPECT_CONTAINS(t, "inertia = [1.3403e-05, 2.6591e-05, 1.3403e-05]  # kg m^2");
  EXPECT_CONTAINS(t, "travel = [-1.0471975511965976, 1.0471975511965976]");
  EXPECT_CONTAINS(t, "ring_yaw = \"relative\"");
  EXPECT_CONTAINS(t, "SI units");
  EXPECT_CONTAINS(t, "# Servo 2, its ball at azimuth -120 deg.");
  // Three [[servo]] tables, [plate], [rotor], [rotor.blade].
  int servos = 0;
  for (std::size_t at = t.find("[[servo]]"); at != std::string::npos; at = t.find("[[servo]]", at + 1)) ++servos;
  EXPECT_EQ(servos, 3);
  EXPECT_CONTAINS(t, "\n[plate]\n");
  EXPECT_CONTAINS(t, "\n[rotor]\n");
  EXPECT_CONTAINS(t, "\n[rotor.blade]\n");
  // Top-level keys must precede the first table, or TOML puts them in it.
  EXPECT_LT(line_of(t, "gravity ="), line_of(t, "["));
  // Zero is written as a float, so that -0.0 keeps its sign.
  EXPECT_CONTAINS(t, "rod_mass = 0.0");
  // A header is written as comment lines first.
  EXPECT_EQ(params_to_toml(Params{}, true, "line one\nline two").rfind("# line one\n# line two\n", 0), 0u);
}

// docs/params.md shows the template between two marker lines (its prose is
// free around them):
//   <!-- params_to_toml(Params{}) begin -->
//   ```toml
//   ...params_to_toml(Params{}) exactly...
//   ```
//   <!-- params_to_toml(Params{}) end -->
TEST(ParamsFileDocs, DocumentationShowsTheCurrentTemplate) {
  std::ifstream f(std::string(SWASHPLATE_SOURCE_DIR) + "/docs/params.md", std::ios::binary);
  ASSERT_TRUE(f.good());
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string doc = ss.str();
  const std::string begin = "<!-- params_to_toml(Params{}) begin -->\n", end = "<!-- params_to_toml(Params{}) end -->";
  const std::size_t a = doc.find(begin), b = doc.find(end);
  ASSERT_NE(a, std::string::npos) << "docs/params.md: no line '" << begin.substr(0, begin.size() - 1)
                                  << "' before the template block";
  ASSERT_NE(b, std::string::npos) << "docs/params.md: no line '" << end << "' after the template block";
  EXPECT_EQ(doc.substr(a + begin.size(), b - a - begin.size()), "```toml\n" + default_text() + "```\n")
      << "docs/params.md: paste params_to_toml(Params{}) between the markers, in a ```toml fence";
}

// ------------------------------------------------------------------ other forms

TEST(ParamsFile, CommentsLayoutIntegersAndInlineTablesAreAccepted) {
  // The same Table 1 mechanism written by hand in other valid TOML forms:
  // inline tables, dotted keys, integers, comments inside arrays, trailing
  // commas, +signs, and the [[servo]] tables as an inline array of tables.
  const Params d{};
  auto num = [](double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return std::string(buf);
  };
  auto vec = [&](const Vec3<double>& v) { return "[" + num(v[0]) + ", " + num(v[1]) + ", " + num(v[2]) + "]"; };
  std::string t = "# hand-written\n\n   gravity = 9.81 # trailing comment\n";
  t += "plate = { height = 0.06, guide_azimuth = 0, mass = 58.53e-3, inertia = [ 13.403e-6, # xx\n 26.591e-6, "
       "13.403e-6, ] }\n";
  t += "servo = [\n";
  for (int i = 0; i < 3; ++i) {
    const ServoDescription<double>& s = d.servo[i];
    t += "  { pivot = " + vec(s.pivot) + ", axis = [0, 0, -1], arm = [-0.025, 0, 0], ball = " + vec(s.ball) +
         ", rod = 0.06, travel = [-1.0471975511965976, +1.0471975511965976], mass = " + num(s.mass) +
         ", com = " + vec(s.com) + ", inertia = " + num(s.inertia) + ", rod_mass = 0 },\n";
  }
  t += "]\n[rotor]\nblades = 2\nhub_height = 60e-3\nring_yaw = 'relative'\ndriver_azimuth = 0\n";
  t += "ring_mass = 52.32e-3\nring_inertia = [9.462e-6, 19.117e-6, 9.793e-6]\n";
  t += "blade.feathering_axis = [0, 0, 1]\nblade.horn = [0.03, 0, 0]\nblade.ring_ball = [30e-3, 0, 0]\n";
  t += "blade.link = 0.06\nblade.link_mass = 0\nblade.grip_mass = 85.56e-3\nblade.grip_com = [1.68e-3, 0, 54.74e-3]\n";
  t += "blade.grip_inertia = [23.282e-6, 26.780e-6, 6.316e-6]\nblade.blade_mass = 0 # an integer\n";
  t += "blade.blade_com = [0, 0, 0]\nblade.blade_inertia = [793.943e-6, 794.929e-6, 1.048e-6]\n";
  const Parsed r = parse(t);
  ASSERT_TRUE(r.ok) << all(r.errors);
  // Integers read as +0.0: compare the values, and the bits where the text has the same decimal.
  const std::vector<double> a = fields(r.p), b = fields(d);
  for (std::size_t i = 0; i < 7 + 21 * 3; ++i) EXPECT_EQ(a[i], b[i]) << "number #" << i;
  for (std::size_t i = 7 + 21 * 4; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << "number #" << i;
  EXPECT_EQ(r.p.servo_count, 3);
  EXPECT_TRUE(r.p.has_mass_data);
}

TEST(ParamsFile, IntegersAreNumbers) {
  const Parsed r = parse(edit(default_text(), "", "gravity", "gravity = 10"));
  ASSERT_TRUE(r.ok) << all(r.errors);
  EXPECT_EQ(r.p.gravity, 10.0);
}

TEST(ParamsFile, UnitStringsReadToTheSameSIValues) {
  // A value may be a string with a unit: "55.2 mm", ["-60 deg", "60 deg"],
  // "58.5 g", "13403 g mm^2", ... read as the number times the unit's factor
  // (to 1 ulp of the SI literal).
  std::string t = default_text();
  t = edit(t, "servo", 2, "rod", "rod = \"60 mm\"");
  t = edit(t, "servo", 1, "travel", "travel = [\"-60 deg\", \"60 deg\"]");
  t = edit(t, "servo", 3, "pivot", "pivot = [\"2.75 mm\", \"0 m\", \"-3.853813046840752 cm\"]");
  t = edit(t, "servo", 1, "mass", "mass = \"1.776 g\"");
  t = edit(t, "servo", 2, "inertia", "inertia = \"88.64583333333335 g mm^2\"");
  t = edit(t, "plate", "mass", "mass = \"58.53 g\"");
  t = edit(t, "plate", "inertia", "inertia = [\"134.03 g cm^2\", \"26.591 kg mm^2\", \"1.3403e-05 kg m^2\"]");
  t = edit(t, "plate", "guide_azimuth", "guide_azimuth = \"0 rad\"");
  t = edit(t, "", "gravity", "gravity = \"9.81 m/s^2\"");
  t = edit(t, "rotor.blade", "link", "link = \"0.06 m\"");
  const Parsed r = parse(t);
  ASSERT_TRUE(r.ok) << all(r.errors);
  auto ulp = [](double a, double b) { return std::abs(a - b) <= std::abs(b) * 2.3e-16; };
  const Params d{};
  EXPECT_TRUE(ulp(r.p.servo[1].rod, 0.06)) << r.p.servo[1].rod;
  EXPECT_TRUE(ulp(r.p.servo[0].travel_min, -1.0471975511965976));
  EXPECT_TRUE(ulp(r.p.servo[0].travel_max, 1.0471975511965976));
  EXPECT_TRUE(ulp(r.p.servo[2].pivot[0], 2.75e-3));
  EXPECT_EQ(r.p.servo[2].pivot[1], 0.0);
  EXPECT_TRUE(ulp(r.p.servo[2].pivot[2], d.servo[2].pivot[2]));
  EXPECT_TRUE(ulp(r.p.servo[0].mass, 1.776e-3));
  EXPECT_TRUE(ulp(r.p.servo[1].inertia, d.servo[1].inertia));
  EXPECT_TRUE(ulp(r.p.plate.mass, 58.53e-3));
  EXPECT_TRUE(ulp(r.p.plate.inertia[0], 13.403e-6));
  EXPECT_TRUE(ulp(r.p.plate.inertia[1], 26.591e-6));
  EXPECT_EQ(r.p.plate.inertia[2], 1.3403e-05);
  EXPECT_EQ(r.p.gravity, 9.81);
  EXPECT_EQ(r.p.rotor.blade.link, 0.06);
  // A unit where the key has none, or a number with no unit, is an error (below).
}

TEST(ParamsFile, KinematicOnlyFilesAreAccepted) {
  // Every mass key (and gravity) left out: the description is kinematic
  // only, has_mass_data false, and written back without them.
  std::string t = default_text();
  for (const ParamKeyInfo& k : param_keys()) {
    if (!k.mass_data) continue;
    const int n = k.table == "servo" ? 3 : 1;
    for (int s = 1; s <= n; ++s) t = edit(t, std::string(k.table), s, std::string(k.name), "");
  }
  const Parsed r = parse(t);
  ASSERT_TRUE(r.ok) << all(r.errors);
  EXPECT_FALSE(r.p.has_mass_data);
  EXPECT_EQ(r.p.plate.mass, 0.0);
  EXPECT_EQ(r.p.gravity, 9.81);
  EXPECT_TRUE(Model<double>(r.p).valid);
  const std::string back = params_to_toml(r.p);
  EXPECT_FALSE(key_mentions(back, "mass"));
  EXPECT_FALSE(key_mentions(back, "gravity"));
  const Parsed again = parse(back);
  ASSERT_TRUE(again.ok) << all(again.errors);
  EXPECT_TRUE(same_bits(again.p, r.p));
}

TEST(ParamsFile, PlausibilityWarnsOfUnitMistakes) {
  // Possible but almost certainly a unit slip: no error, a warning on the key.
  auto warnings = [](const std::string& text) {
    const Parsed r = parse(text);
    EXPECT_TRUE(r.ok) << all(r.errors);
    return r.warnings;
  };
  auto names = [](const std::vector<ParamsFileError>& w, const std::string& key, const std::string& sub) {
    for (const auto& e : w)
      if (e.key == key && e.message.find(sub) != std::string::npos) return true;
    return false;
  };
  EXPECT_TRUE(warnings(default_text()).empty());
  // Masses in grams typed as kilograms.
  const auto m = warnings(edit(default_text(), "plate", "mass", "mass = 58.53"));
  EXPECT_TRUE(names(m, "plate.mass", "heavier than 10 kg")) << all(m);
  // An arm's CoM far beyond its arm: millimetres typed as metres.
  const auto c = warnings(edit(default_text(), "servo", 2, "com", "com = [-11.73, 0.0, 0.0]"));
  EXPECT_TRUE(names(c, "servo[2].com", "centre of mass is 11.73 m from its pivot on a 25 mm arm")) << all(c);
  // Every length in millimetres typed as metres: the mechanism is the same
  // shape (it still builds), every length warns.
  Params big;
  big.plate.height *= 1000;
  for (int i = 0; i < 3; ++i) {
    ServoDescription<double>& s = big.servo[i];
    s.pivot *= 1000, s.arm *= 1000, s.ball *= 1000, s.rod *= 1000, s.com *= 1000;
  }
  big.rotor.hub_height *= 1000;
  big.rotor.blade.horn *= 1000, big.rotor.blade.ring_ball *= 1000, big.rotor.blade.link *= 1000;
  big.rotor.blade.grip_com *= 1000;
  const auto l = warnings(params_to_toml(big));
  EXPECT_TRUE(names(l, "plate.height", "longer than 1 m")) << all(l);
  EXPECT_TRUE(names(l, "servo[3].rod", "longer than 1 m")) << all(l);
  EXPECT_TRUE(names(l, "rotor.blade.link", "longer than 1 m")) << all(l);
  // The same from plausibility() directly.
  EXPECT_FALSE(plausibility(big).empty());
  EXPECT_TRUE(plausibility(Params{}).empty());
  for (const MechanismTemplate& t : mechanism_templates()) EXPECT_TRUE(plausibility(t.build()).empty()) << t.name;
}

// ------------------------------------------------------------------ errors, one kind each

TEST(ParamsFileErrors, WhatFormat) {
  EXPECT_EQ((ParamsFileError{"a.toml", 3, 7, "servo[2].rod", "must be positive"}).what(),
            "a.toml:3:7: servo[2].rod: must be positive");
  EXPECT_EQ((ParamsFileError{"a.toml", 0, 0, "gravity", "missing"}).what(), "a.toml: gravity: missing");
  EXPECT_EQ((ParamsFileError{"a.toml", 2, 1, "", "TOML syntax error: x"}).what(), "a.toml:2:1: TOML syntax error: x");
}

TEST(ParamsFileErrors, TomlSyntaxErrorHasItsPosition) {
  int at = 0;
  const std::string t = edit(default_text(), "plate", "height", "height = = 0.06", &at);
  const auto e = only_error(t);
  EXPECT_EQ(e.line, at);
  EXPECT_EQ(e.column, 10);
  EXPECT_EQ(e.key, "");
  EXPECT_CONTAINS(e.message, "TOML syntax error");
  EXPECT_CONTAINS(e.what(), "test.toml:" + std::to_string(at) + ":10: TOML syntax error");
}

TEST(ParamsFileErrors, DuplicateKeyIsASyntaxError) {
  int at = 0;
  const std::string t = edit(default_text(), "servo", 2, "rod", "rod = 0.06\nrod = 0.06", &at);
  const auto e = only_error(t);
  EXPECT_EQ(e.line, at + 1);
  EXPECT_CONTAINS(e.message, "TOML syntax error");
}

TEST(ParamsFileErrors, InvalidUtf8IsASyntaxError) {
  const std::string t = default_text() + "# \xff\xfe\n";
  const auto e = only_error(t);
  EXPECT_EQ(e.line, line_of(t, "# \xff"));
  EXPECT_EQ(e.column, 3);
  EXPECT_EQ(e.message, "TOML syntax error: invalid UTF-8 (byte 0xFF)");
  // Overlong form, surrogate, truncated sequence.
  for (const char* bad : {"# \xc0\xaf\n", "# \xed\xa0\x80\n", "# \xe2\x80"})
    EXPECT_CONTAINS(only_error(default_text() + bad).message, "invalid UTF-8");
}

TEST(ParamsFile, NonAsciiCommentsAndByteOrderMarkAreAccepted) {
  const std::string t = "\xef\xbb\xbf# Caf\xc3\xa9 \xe2\x80\x94 I in kg\xc2\xb7m\xc2\xb2 \xf0\x9f\x9a\x81\n" +
                        edit(default_text(), "plate", "height", "height = 0.06 # \xc2\xb1 0.1 mm");
  const Parsed r = parse(t);
  ASSERT_TRUE(r.ok) << all(r.errors);
  EXPECT_TRUE(same_bits(r.p, Params{}));
}

TEST(ParamsFileErrors, NonAsciiOutsideCommentsNamesTheCharacter) {
  // A no-break space pasted between a key and '='.
  int at = 0;
  const auto e = only_error(edit(default_text(), "plate", "height", "height\xc2\xa0= 0.06", &at));
  EXPECT_EQ(e.line, at);
  EXPECT_EQ(e.column, 7);
  EXPECT_EQ(e.message,
            "TOML syntax error: character U+00A0 is not allowed here (non-ASCII characters belong in comments and "
            "strings)");
}

TEST(ParamsFileErrors, TomlPlusPlusUnicodeBugsAreNotReached) {
  // Inputs that make toml++ 3.3.0 execute __builtin_unreachable()
  // (marzer/tomlplusplus#295 and #190); the reader never shows the parser a
  // non-ASCII byte. Under UBSan (scripts/fuzz) these used to abort.
  EXPECT_CONTAINS(only_error("\xcc\xaa").message, "character U+032A is not allowed here");
  const Parsed r = parse("s = \"\"\"\\\n\xc2\xa7\"\"\"\n");
  EXPECT_FALSE(r.ok);
  ASSERT_FALSE(r.errors.empty());
  EXPECT_EQ(r.errors.front().message, "unknown key 's' at the top level (expected one of: gravity, plate, servo, rotor)");
}

TEST(ParamsFileErrors, UnknownKeySuggestsTheClosest) {
  int at = 0;
  // A typo: the missing key is explained by it, so it is the only error.
  const auto e = only_error(edit(default_text(), "servo", 2, "rod", "rodd = 0.06", &at));
  EXPECT_EQ(e.line, at);
  EXPECT_EQ(e.column, 1);
  EXPECT_EQ(e.key, "servo[2].rodd");
  EXPECT_EQ(e.message, "unknown key 'rodd' in [[servo]] 2; did you mean 'rod'?");
  // A case slip, in another table.
  const auto f = only_error(edit(default_text(), "rotor.blade", "ring_ball", "Ring_Ball = [0.03, 0.0, 0.0]"));
  EXPECT_EQ(f.key, "rotor.blade.Ring_Ball");
  EXPECT_CONTAINS(f.message, "did you mean 'ring_ball'?");
  // A dropped character at the top level.
  const auto g = only_error(edit(default_text(), "", "gravity", "gravty = 9.81"));
  EXPECT_EQ(g.message, "unknown key 'gravty' at the top level; did you mean 'gravity'?");
}

TEST(ParamsFileErrors, UnknownKeyFarFromAnyListsTheKnownOnes) {
  int at = 0;
  const std::string t = edit(default_text(), "plate", "mass", "mass = 0.05853\ncolour = 3", &at);
  const auto e = only_error(t);
  EXPECT_EQ(e.line, at + 1);
  EXPECT_EQ(e.key, "plate.colour");
  EXPECT_EQ(e.message, "unknown key 'colour' in [plate] (expected one of: height, guide_azimuth, mass, inertia)");
}

TEST(ParamsFileErrors, KeyOfAnotherTable) {
  // A key written in the wrong table is named with the table it belongs to.
  const auto e = only_error(edit(default_text(), "plate", "mass", "mass = 0.05853\nlink = 0.06"));
  EXPECT_EQ(e.key, "plate.link");
  EXPECT_CONTAINS(e.message, "'link' belongs in [rotor.blade]");
  const auto f = only_error(edit(default_text(), "rotor", "blades", "blades = 2\npivot = [0.0, 0.0, 0.0]"));
  EXPECT_CONTAINS(f.message, "'pivot' belongs in each [[servo]]");
}

TEST(ParamsFileErrors, QuotedKeyWithADotIsNotAPath) {
  // "plate.height" is one key of the root table; reading it as plate.height
  // would let it silently override [plate] height.
  const std::string t = "\"plate.height\" = 0.07\n" + default_text();
  const auto e = only_error(t);
  EXPECT_EQ(e.line, 1);
  EXPECT_EQ(e.key, "\"plate.height\"");
  EXPECT_CONTAINS(e.message, "a quoted key with a dot is a single key");
}

TEST(ParamsFileErrors, TopLevelKeyAfterATableHeader) {
  // A classic TOML slip: `gravity` written at the end lands in [rotor.blade].
  std::string t = edit(default_text(), "", "gravity", "");
  t += "gravity = 9.81\n";
  const auto e = only_error(t);
  EXPECT_EQ(e.key, "rotor.blade.gravity");
  EXPECT_CONTAINS(e.message, "it is a top-level key: write it before the first [table]");
}

TEST(ParamsFileErrors, UnknownTableSuggestsTheClosest) {
  std::string t = default_text();
  const std::size_t at = t.find("[plate]");
  t.replace(at, 7, "[plates]");
  const auto e = only_error(t);
  EXPECT_EQ(e.line, line_of(t, "[plates]"));
  EXPECT_EQ(e.key, "plates");
  EXPECT_EQ(e.message, "unknown table 'plates' at the top level; did you mean 'plate'?");
}

TEST(ParamsFileErrors, MissingKeyNamesItAndItsTable) {
  const std::string t = edit(default_text(), "servo", 3, "ball", "");
  const auto e = only_error(t);
  EXPECT_EQ(e.key, "servo[3].ball");
  EXPECT_EQ(e.line, servo_header(t, 3));
  EXPECT_EQ(e.message, "missing key 'ball' in [[servo]] 3: B_i^p: the plate's ball, in the plate frame from O', in m");
  const std::string u = edit(default_text(), "rotor.blade", "link", "");
  const auto f = only_error(u);
  EXPECT_EQ(f.key, "rotor.blade.link");
  EXPECT_EQ(f.line, line_of(u, "[rotor.blade]"));
  EXPECT_EQ(f.message, "missing key 'link' in [rotor.blade]: l_R: pitch link length |E_k - D_k|, in m");
  const auto g = only_error(edit(default_text(), "rotor", "ring_yaw", ""));
  EXPECT_EQ(g.key, "rotor.ring_yaw");
}

TEST(ParamsFileErrors, MissingTableIsOneError) {
  std::string t = default_text();
  const std::size_t a = t.find("[rotor.blade]");
  t.erase(a);
  const auto e = only_error(t);
  EXPECT_EQ(e.key, "rotor.blade");
  EXPECT_EQ(e.line, 0);
  EXPECT_CONTAINS(e.message, "missing table [rotor.blade] (keys: feathering_axis, horn, ring_ball, link");
}

TEST(ParamsFileErrors, PartialMassDataNamesEveryMissingKey) {
  // The mass data is all or nothing: one mass key left out is an error on it
  // (with the reason); one mass key alone in a kinematic file makes every
  // other missing.
  const auto e = only_error(edit(default_text(), "rotor.blade", "grip_com", ""));
  EXPECT_EQ(e.key, "rotor.blade.grip_com");
  EXPECT_CONTAINS(e.message, "the mass data is all or nothing");
  std::string t = default_text();
  for (const ParamKeyInfo& k : param_keys()) {
    if (!k.mass_data) continue;
    const int n = k.table == "servo" ? 3 : 1;
    for (int s = 1; s <= n; ++s)
      if (k.key != ParamKey::plate_mass) t = edit(t, std::string(k.table), s, std::string(k.name), "");
  }
  const Parsed r = parse(t);
  EXPECT_FALSE(r.ok);
  int mass_keys = 0;
  for (const ParamKeyInfo& k : param_keys()) mass_keys += k.mass_data ? (k.table == "servo" ? 3 : 1) : 0;
  EXPECT_EQ(int(r.errors.size()), mass_keys - 1) << all(r.errors);
  for (const auto& x : r.errors) EXPECT_CONTAINS(x.message, "the mass data is all or nothing");
}

TEST(ParamsFileErrors, WrongCountOfServoTables) {
  // Two or five [[servo]] tables; servo written as something else.
  std::string two = default_text();
  const std::size_t s3 = two.find("# Servo 3"), rotor = two.find("# The rotating ring");
  two.erase(s3, rotor - s3);
  const auto e = only_error(two);
  EXPECT_EQ(e.key, "servo");
  EXPECT_EQ(e.line, servo_header(two, 1));
  EXPECT_EQ(e.message, "there must be 3 or 4 [[servo]] tables, got 2");
  std::string five = default_text();
  const std::string s1 = five.substr(five.find("[[servo]]"), five.find("# Servo 2") - five.find("[[servo]]"));
  five.insert(five.find("# The rotating ring"), s1 + s1);
  EXPECT_EQ(only_error(five).message, "there must be 3 or 4 [[servo]] tables, got 5");
  // A fourth table is a fourth servo (here a copy of servo 1: redundant, but a mechanism).
  std::string four = default_text();
  four.insert(four.find("# The rotating ring"), s1);
  const Parsed r = parse(four);
  ASSERT_TRUE(r.ok) << all(r.errors);
  EXPECT_EQ(r.p.servo_count, 4);
  EXPECT_EQ(r.p.servo[3].pivot, r.p.servo[0].pivot);
  const std::string none = "gravity = 9.81\n" + default_text().substr(default_text().find("# The rotating ring")) +
                           "[plate]\nheight = 0.06\nguide_azimuth = 0.0\nmass = 0.05853\ninertia = [1e-5, 2e-5, 1e-5]\n";
  const Parsed n = parse(none);
  EXPECT_FALSE(n.ok);
  bool named = false;
  for (const auto& x : n.errors) named |= x.key == "servo" && x.message.find("missing the [[servo]] tables") == 0;
  EXPECT_TRUE(named) << all(n.errors);
  std::string scalar = edit(default_text(), "", "gravity", "gravity = 9.81\nservo = 3");
  scalar = scalar.substr(0, scalar.find("# Servo 1")) + scalar.substr(scalar.find("# The rotating ring"));
  const auto f = only_error(scalar);
  EXPECT_EQ(f.key, "servo");
  EXPECT_EQ(f.message, "must be an array of tables: write one [[servo]] header per servo, got an integer");
}

TEST(ParamsFileErrors, BladesMustBeOneToEight) {
  for (const char* bad : {"0", "9", "-2"}) {
    int at = 0;
    const auto e = only_error(edit(default_text(), "rotor", "blades", std::string("blades = ") + bad, &at));
    EXPECT_EQ(e.line, at);
    EXPECT_EQ(e.column, 10);
    EXPECT_EQ(e.key, "rotor.blades");
    EXPECT_EQ(e.message, std::string("blades must be 1 to 8, got ") + bad);
  }
  EXPECT_EQ(only_error(edit(default_text(), "rotor", "blades", "blades = 2.5")).message,
            "must be a whole number, got a number");
  EXPECT_EQ(only_error(edit(default_text(), "rotor", "blades", "blades = \"2\"")).message,
            "must be a whole number, got a string");
  for (int nb = 1; nb <= 8; ++nb) {
    const Parsed r = parse(edit(default_text(), "rotor", "blades", "blades = " + std::to_string(nb)));
    ASSERT_TRUE(r.ok) << nb << all(r.errors);
    EXPECT_EQ(r.p.rotor.blades, nb);
  }
}

TEST(ParamsFileErrors, UnknownRingYaw) {
  int at = 0;
  const auto e = only_error(edit(default_text(), "rotor", "ring_yaw", "ring_yaw = \"fixed\"", &at));
  EXPECT_EQ(e.line, at);
  EXPECT_EQ(e.key, "rotor.ring_yaw");
  EXPECT_EQ(e.message, "must be \"relative\" or \"driver\", got \"fixed\"");
  EXPECT_EQ(only_error(edit(default_text(), "rotor", "ring_yaw", "ring_yaw = 1")).message,
            "must be \"relative\" or \"driver\", got an integer");
  const Parsed r = parse(edit(default_text(), "rotor", "ring_yaw", "ring_yaw = \"driver\""));
  ASSERT_TRUE(r.ok) << all(r.errors);
  EXPECT_EQ(r.p.rotor.ring_yaw, RingYaw::driver);
}

TEST(ParamsFileErrors, WrongTypes) {
  int at = 0;
  const auto e = only_error(edit(default_text(), "servo", 1, "rod", "rod = true", &at));
  EXPECT_EQ(e.line, at);
  EXPECT_EQ(e.column, 7);  // the value
  EXPECT_EQ(e.key, "servo[1].rod");
  EXPECT_EQ(e.message, "must be a number (m), got a boolean");
  EXPECT_EQ(only_error(edit(default_text(), "", "gravity", "gravity = [9.81]")).message,
            "must be a number (m/s^2), got an array");
  EXPECT_EQ(only_error(edit(default_text(), "plate", "height", "height = 1979-05-27")).message,
            "must be a number (m), got a date");
  EXPECT_EQ(only_error(edit(default_text(), "plate", "height", "height = { a = 1 }")).message,
            "must be a number (m), got a table");
  // A string that is no number with a unit; a unit-less key given a string.
  EXPECT_EQ(only_error(edit(default_text(), "servo", 1, "rod", "rod = \"0.06\"")).message,
            "'0.06' is not a number with a unit (e.g. \"55.2 cm\")");
  EXPECT_EQ(only_error(edit(default_text(), "servo", 1, "axis", "axis = [\"0\", 0.0, -1.0]")).message,
            "[0]: must be a number, got a string");
  // Vectors and ranges need their count of numbers.
  EXPECT_EQ(only_error(edit(default_text(), "rotor", "ring_inertia", "ring_inertia = [1e-5, 2e-5]")).message,
            "must be an array of 3 numbers (kg m^2), got an array of 2");
  EXPECT_EQ(only_error(edit(default_text(), "servo", 2, "travel", "travel = -1.0")).message,
            "must be an array of 2 numbers (rad), got a number");
  // An element of the wrong type is located on the element itself.
  const auto f = only_error(edit(default_text(), "rotor", "ring_inertia", "ring_inertia = [1e-5, 2e-5, true]", &at));
  EXPECT_EQ(f.line, at);
  EXPECT_EQ(f.column, 29);
  EXPECT_EQ(f.message, "[2]: must be a number (kg m^2), got a boolean");
  // A value where a table belongs (at the top level, before the first table).
  std::string t = default_text();
  t = "rotor = 3\n" + t.substr(0, t.find("# The rotating ring"));
  const auto g = only_error(t);
  EXPECT_EQ(g.key, "rotor");
  EXPECT_EQ(g.message, "must be a table (write [rotor]), got an integer");
}

TEST(ParamsFileErrors, UnitStringsWithAnUnknownUnit) {
  int at = 0;
  const auto e = only_error(edit(default_text(), "servo", 2, "rod", "rod = \"2.36 inch\"", &at));
  EXPECT_EQ(e.line, at);
  EXPECT_EQ(e.column, 7);
  EXPECT_EQ(e.key, "servo[2].rod");
  EXPECT_EQ(e.message, "unknown unit 'inch' (expected one of: m, cm, mm)");
  EXPECT_EQ(only_error(edit(default_text(), "servo", 1, "travel", "travel = [\"-60 grad\", \"60 deg\"]")).message,
            "[0]: unknown unit 'grad' (expected one of: rad, deg)");
  EXPECT_EQ(only_error(edit(default_text(), "plate", "mass", "mass = \"58.53 lb\"")).message,
            "unknown unit 'lb' (expected one of: kg, g)");
  // A length's unit on an angle.
  EXPECT_EQ(only_error(edit(default_text(), "plate", "guide_azimuth", "guide_azimuth = \"10 mm\"")).message,
            "unknown unit 'mm' (expected one of: rad, deg)");
}

TEST(ParamsFileErrors, NonFiniteValues) {
  int at = 0;
  const auto e = only_error(edit(default_text(), "rotor.blade", "link_mass", "link_mass = nan", &at));
  EXPECT_EQ(e.line, at);
  EXPECT_EQ(e.column, 13);
  EXPECT_EQ(e.key, "rotor.blade.link_mass");
  EXPECT_EQ(e.message, "must be a finite number, got nan");
  EXPECT_EQ(only_error(edit(default_text(), "plate", "height", "height = -inf")).message,
            "must be a finite number, got -inf");
  EXPECT_EQ(only_error(edit(default_text(), "plate", "inertia", "inertia = [1e-5, +inf, 1e-5]")).message,
            "[1]: must be a finite number, got inf");
  EXPECT_EQ(only_error(edit(default_text(), "servo", 1, "rod", "rod = \"nan mm\"")).message,
            "'nan mm' is not a number with a unit (e.g. \"55.2 cm\")");
  // Overflowing decimals are a TOML error (toml++ rejects them), not an infinity.
  const auto big = only_error(edit(default_text(), "plate", "height", "height = 1e999"));
  EXPECT_TRUE(big.message.find("TOML syntax error") != std::string::npos ||
              big.message.find("finite") != std::string::npos)
      << big.what();
}

TEST(ParamsFileErrors, ImpossibleDescriptionsAreNamedAtTheirKey) {
  // build_model's findings, placed on the key (the element for a vector).
  int at = 0;
  const auto e = only_error(edit(default_text(), "servo", 2, "rod", "rod = 0.2", &at));
  EXPECT_EQ(e.line, at);
  EXPECT_EQ(e.column, 1);
  EXPECT_EQ(e.key, "servo[2].rod");
  EXPECT_EQ(e.message, "servo 2: the pushrod is too long by 110 mm to reach at the design pose");
  const auto f = only_error(edit(default_text(), "rotor.blade", "grip_inertia",
                                 "grip_inertia = [2.3282e-05, 2.678e-05, 6.316e-05]", &at));
  EXPECT_EQ(f.line, at);
  EXPECT_EQ(f.column, 40);  // the third element
  EXPECT_EQ(f.key, "rotor.blade.grip_inertia[2]");
  EXPECT_CONTAINS(f.message, "breaks the triangle inequality");
  const auto g = only_error(edit(default_text(), "servo", 3, "axis", "axis = [0.0, 0.0, -2.0]"));
  EXPECT_EQ(g.key, "servo[3].axis");
  EXPECT_EQ(g.message,
            "servo 3: axis must be a unit vector: its length 2 differs from 1 by 1, beyond the tolerance 1e-06 within "
            "which it is normalised (or write the servo in the measured form: axis_orientation)");
  const auto h = only_error(edit(default_text(), "servo", 1, "travel", "travel = [0.1, 1.0]"));
  EXPECT_EQ(h.key, "servo[1].travel");
  EXPECT_CONTAINS(h.message, "servo 1: travel must contain the reference angle phi_ref = ");
  EXPECT_CONTAINS(h.message, " strictly inside");
  const auto k = only_error(edit(default_text(), "servo", 2, "mass", "mass = -1e-3"));
  EXPECT_EQ(k.key, "servo[2].mass");
  EXPECT_CONTAINS(k.message, "must not be negative");
  const auto l = only_error(edit(default_text(), "rotor.blade", "link", "link = 0.02"));
  EXPECT_EQ(l.key, "rotor.blade.link");
  EXPECT_CONTAINS(l.message, "the pitch link is too short by");
}

TEST(ParamsFileErrors, EveryErrorIsReportedInFileOrder) {
  std::string t = default_text();
  t = edit(t, "plate", "height", "height = \"x\"");
  t = edit(t, "servo", 2, "rod", "rodd = 0.06");
  t = edit(t, "servo", 3, "rod_mass", "rod_mass = inf");
  t = edit(t, "rotor", "blades", "");
  t = edit(t, "rotor.blade", "link", "link = true");
  const Parsed r = parse(t);
  ASSERT_FALSE(r.ok);
  ASSERT_EQ(r.errors.size(), 5u) << all(r.errors);
  EXPECT_EQ(r.errors[0].key, "plate.height");
  EXPECT_EQ(r.errors[1].key, "servo[2].rodd");
  EXPECT_EQ(r.errors[2].key, "servo[3].rod_mass");
  EXPECT_EQ(r.errors[3].key, "rotor.blades");  // at its table's header
  EXPECT_EQ(r.errors[4].key, "rotor.blade.link");
  for (std::size_t i = 1; i < r.errors.size(); ++i) EXPECT_LE(r.errors[i - 1].line, r.errors[i].line);
  // The single-error API reports the first, and leaves `out` unchanged.
  Params p;
  p.gravity = 1.5;
  ParamsFileError first;
  EXPECT_FALSE(parse_params(t, "test.toml", p, first));
  EXPECT_EQ(first.key, "plate.height");
  EXPECT_EQ(p.gravity, 1.5);
}

TEST(ParamsFileErrors, UnreadableFiles) {
  Params p;
  ParamsFileError e;
  EXPECT_FALSE(read_params_file("/nonexistent/swashplate.toml", p, e));
  EXPECT_EQ(e.file, "/nonexistent/swashplate.toml");
  EXPECT_EQ(e.line, 0);
  EXPECT_CONTAINS(e.message, "cannot open");
  // A device that never ends is refused, not read into memory.
  EXPECT_FALSE(read_params_file("/dev/zero", p, e));
  EXPECT_CONTAINS(e.message, "not a regular file");
  // A directory.
  EXPECT_FALSE(read_params_file("/", p, e));
  EXPECT_CONTAINS(e.message, "cannot");
}

}  // namespace
}  // namespace swashplate
