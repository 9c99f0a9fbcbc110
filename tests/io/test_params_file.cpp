// Parameter files: exact round trips, and every kind of error with its file,
// line, column, key and reason.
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

#include "support/test_util.hpp"
#include "swashplate/io/params_file.hpp"
#include "swashplate/io/params_schema.hpp"

namespace swashplate {
namespace {

// Params is plain doubles: 8 lengths, 3 x 3 rocker values, plate and ring
// (1 + 3 each), grip (3 + 3), blade (2 + 3), 2 rod masses, 3 x 2 servo
// limits and gravity. If this fails, a field was added: give it a row in
// params_schema.cpp and update the count.
constexpr int kParamDoubles = 45;
static_assert(sizeof(Params) == kParamDoubles * sizeof(double));

std::vector<std::uint64_t> bits(const Params& p) {
  std::vector<std::uint64_t> b(kParamDoubles);
  std::memcpy(b.data(), &p, sizeof p);
  return b;
}

// Bit-for-bit equality over the whole struct (independent of the schema).
::testing::AssertionResult same_bits(const Params& a, const Params& b) {
  const auto x = bits(a), y = bits(b);
  for (int i = 0; i < kParamDoubles; ++i)
    if (x[i] != y[i]) {
      double u, v;
      std::memcpy(&u, &x[i], 8);
      std::memcpy(&v, &y[i], 8);
      char buf[160];
      std::snprintf(buf, sizeof buf, "double #%d differs: %.17g (%a) vs %.17g (%a)", i, u, u, v, v);
      return ::testing::AssertionFailure() << buf;
    }
  return ::testing::AssertionSuccess();
}

std::string default_text() { return params_to_toml(Params::table1()); }

// The text with the line `key = ...` of [table] replaced (or deleted when
// `line` is empty); `at` receives its 1-based line number.
std::string edit(const std::string& text, const std::string& table, const std::string& key,
                 const std::string& line, int* at = nullptr) {
  std::istringstream in(text);
  std::string out, l;
  std::string current;
  bool done = false;
  int n = 0;
  while (std::getline(in, l)) {
    ++n;
    if (!l.empty() && l[0] == '[') current = l.substr(1, l.find(']') - 1);
    if (!done && current == table && l.rfind(key + " =", 0) == 0) {
      done = true;
      if (at) *at = n;
      if (line.empty()) continue;
      out += line + "\n";
      continue;
    }
    out += l + "\n";
  }
  EXPECT_TRUE(done) << "no key " << key << " in [" << table << "]";
  return out;
}

// 1-based line of the header [table] (or of the first line starting with `s`).
int line_of(const std::string& text, const std::string& s) {
  std::istringstream in(text);
  std::string l;
  for (int n = 1; std::getline(in, l); ++n)
    if (l.rfind(s, 0) == 0) return n;
  ADD_FAILURE() << "no line starting with " << s;
  return -1;
}

struct Parsed {
  bool ok;
  Params p;
  std::vector<ParamsFileError> errors;
};

Parsed parse(const std::string& text, ParamsReadOptions opt = {}) {
  Parsed r{false, Params{}, {}};
  r.ok = parse_params(text, "test.toml", r.p, r.errors, opt);
  return r;
}

// The single error of a text that should fail exactly once.
ParamsFileError only_error(const std::string& text, ParamsReadOptions opt = {}) {
  const Parsed r = parse(text, opt);
  EXPECT_FALSE(r.ok);
  for (const auto& e : r.errors) EXPECT_EQ(e.file, "test.toml");
  if (r.errors.size() != 1) {
    std::string all;
    for (const auto& e : r.errors) all += "  " + e.what() + "\n";
    ADD_FAILURE() << "expected one error, got " << r.errors.size() << ":\n" << all;
  }
  return r.errors.empty() ? ParamsFileError{} : r.errors.front();
}

#define EXPECT_CONTAINS(s, sub) EXPECT_NE(std::string(s).find(sub), std::string::npos) << (s)

// ------------------------------------------------------------------ schema

TEST(ParamsSchema, CoversEveryFieldOfParamsOnce) {
  // Give every schema slot a distinct value; the struct must then hold
  // exactly these 45 values (no field missed, none written twice).
  Params p;
  std::memset(static_cast<void*>(&p), 0, sizeof p);
  int slot = 0;
  for (const ParamKey& k : param_keys())
    for (int j = 0; j < k.size; ++j) k.set(p, j, 1000.0 + slot++);
  EXPECT_EQ(slot, kParamDoubles);
  std::set<double> seen;
  double v[kParamDoubles];
  std::memcpy(v, &p, sizeof p);
  for (double x : v) seen.insert(x);
  EXPECT_EQ(seen.size(), std::size_t(kParamDoubles));
  EXPECT_EQ(*seen.begin(), 1000.0);
}

TEST(ParamsSchema, EveryValidateFieldHasAFileKey) {
  // NaN everywhere makes validate() name every field it checks one by one.
  Params p;
  for (const ParamKey& k : param_keys())
    for (int j = 0; j < k.size; ++j) k.set(p, j, std::numeric_limits<double>::quiet_NaN());
  auto issues = validate(p);
  // And the fields it checks only as a group, or only once the lengths are fine.
  Params q;
  q.geometry.l_BC = 1;
  q.servo[0].min = 1;
  q.mass.plate_inertia = {1, 1, 5};
  for (const auto& i : validate(q)) issues.push_back(i);
  ASSERT_GT(issues.size(), 40u);
  for (const ParamIssue& i : issues) {
    const IssueLocation loc = locate_issue(i.field);
    EXPECT_TRUE(loc.key || loc.table) << i.field;
  }
  EXPECT_EQ(locate_issue("mass.plate_inertia.yy").path, "mass.plate.inertia");
  EXPECT_EQ(locate_issue("mass.plate_inertia.yy").element, 1);
  EXPECT_EQ(locate_issue("mass.lower_rod_mass").path, "mass.rods.lower");
  EXPECT_EQ(locate_issue("servo2").path, "servo2");
  EXPECT_NE(locate_issue("servo2").table, nullptr);
  EXPECT_EQ(locate_issue("no.such").key, nullptr);
}

TEST(ParamsSchema, FindByPath) {
  ASSERT_NE(find_param_key("geometry.l_BC"), nullptr);
  EXPECT_EQ(find_param_key("geometry.l_BC")->unit, "m");
  EXPECT_EQ(find_param_key("mass.plate.inertia")->size, 3);
  EXPECT_EQ(find_param_key("gravity")->path(), "gravity");
  EXPECT_EQ(find_param_key("geometry.l_bc"), nullptr);
  EXPECT_EQ(find_param_key("geometryXl_BC"), nullptr);
  EXPECT_NE(find_param_table("mass.rods"), nullptr);
  EXPECT_EQ(find_param_table("mass"), nullptr);
}

// ------------------------------------------------------------------ round trips

TEST(ParamsFile, DefaultRoundTripsBitForBit) {
  for (bool comments : {true, false}) {
    Params out;
    std::memset(static_cast<void*>(&out), 0xff, sizeof out);  // every field must be overwritten
    ParamsFileError err;
    ASSERT_TRUE(parse_params(params_to_toml(Params::table1(), comments), "default", out, err)) << err.what();
    EXPECT_TRUE(same_bits(out, Params::table1()));
  }
}

TEST(ParamsFile, TemplateDocumentsEveryKeyWithItsUnit) {
  const std::string t = default_text();
  for (const ParamKey& k : param_keys()) {
    const int n = line_of(t, std::string(k.name) + " = ");
    ASSERT_GT(n, 0);
  }
  EXPECT_CONTAINS(t, "l_BC = 0.06  # m: lower rod length |B_i C_i|");
  EXPECT_CONTAINS(t, "gravity = 9.81  # m/s^2");
  EXPECT_CONTAINS(t, "[mass.plate]");
  EXPECT_CONTAINS(t, "inertia = [1.3403e-05, 2.6591e-05, 1.3403e-05]  # kg m^2");
  EXPECT_CONTAINS(t, "SI units");
  // Top-level keys must precede the first table, or TOML puts them in it.
  EXPECT_LT(line_of(t, "gravity ="), line_of(t, "["));
  // Zero is written as a float, so that -0.0 keeps its sign.
  EXPECT_CONTAINS(t, "lower = 0.0");
}

TEST(ParamsFile, DocumentationShowsTheCurrentTemplate) {
  std::ifstream f(std::string(SWASHPLATE_SOURCE_DIR) + "/docs/params.md", std::ios::binary);
  ASSERT_TRUE(f.good());
  std::stringstream ss;
  ss << f.rdbuf();
  EXPECT_NE(ss.str().find("```toml\n" + default_text() + "```"), std::string::npos)
      << "docs/params.md: paste params_to_toml(Params::table1()) into its Template section";
}

// A random parameter set that passes validate(): every value perturbed,
// the closures and the inertia inequalities kept.
Params random_valid(test::Sweep& s) {
  Params p;
  auto f = [&] { return std::exp(s.uniform(-1.5, 1.5)); };
  Geometry& g = p.geometry;
  g.L *= f(), g.r *= f(), g.H *= f(), g.H_R *= f(), g.L_R *= f(), g.r_R *= f();
  g.l_BC = g.H;
  g.l_ED = std::hypot(g.L_R - g.r_R, g.H_R);
  for (auto& r : p.mass.rocker) r.mass *= f(), r.com *= f(), r.inertia_z *= f();
  auto inertia = [&](Inertia& I) {
    const double k = f();
    I.xx *= k, I.yy *= k, I.zz *= k;
  };
  p.mass.plate_mass *= f(), p.mass.ring_mass *= f(), p.mass.grip_mass *= f();
  inertia(p.mass.plate_inertia), inertia(p.mass.ring_inertia), inertia(p.mass.grip_inertia),
      inertia(p.mass.blade_inertia);
  p.mass.grip_com_x = s.uniform(-0.01, 0.01);
  p.mass.grip_com_z = s.uniform(-0.1, 0.1);
  p.mass.blade_mass = s.uniform(0, 0.5);
  p.mass.blade_com_z = s.uniform(-0.5, 0.5);
  p.mass.lower_rod_mass = s.uniform(0, 0.01);
  p.mass.upper_rod_mass = s.uniform(0, 0.01);
  for (auto& sv : p.servo) sv.min = -s.uniform(1e-3, 3), sv.max = s.uniform(1e-3, 3);
  p.gravity = s.uniform(0, 20);
  return p;
}

TEST(ParamsFile, RandomValidParamsRoundTripBitForBit) {
  test::Sweep s(20240611);
  for (int i = 0; i < 500; ++i) {
    Params p = random_valid(s);
    // Awkward values: signed zero, subnormal-free extremes of the decimal form.
    if (i % 7 == 0) p.mass.grip_com_x = -0.0;
    if (i % 11 == 0) p.mass.blade_com_z = std::nextafter(p.mass.blade_com_z, 1.0);
    if (i % 13 == 0) p.gravity = 0;
    ASSERT_TRUE(validate(p).empty()) << s.note(i);
    Params out;
    ParamsFileError err;
    ASSERT_TRUE(parse_params(params_to_toml(p, i % 2 == 0), "random", out, err)) << err.what() << " " << s.note(i);
    ASSERT_TRUE(same_bits(out, p)) << s.note(i);
  }
}

TEST(ParamsFile, CommentsLayoutIntegersAndInlineTablesAreAccepted) {
  // The same Table 1 mechanism, written by hand in other valid TOML forms.
  const Params d = Params::table1();
  std::string t = "# hand-written\n\n   gravity = 9.81 # trailing comment\n";
  t += "geometry = { L = 0.025, r = 0.0445, H = 0.06, l_BC = 0.06, H_R = 0.06, L_R = 0.03, r_R = 0.03, l_ED = 0.06 }\n";
  t += "[mass]\n";
  for (int i = 0; i < 3; ++i) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "rocker%d.mass = %.17g\nrocker%d.com = %.17g\nrocker%d.inertia_z = %.17g\n", i + 1,
                  d.mass.rocker[i].mass, i + 1, d.mass.rocker[i].com, i + 1, d.mass.rocker[i].inertia_z);
    t += buf;
  }
  t += "plate = { mass = 58.53e-3, inertia = [ 13.403e-6, # xx\n 26.591e-6, 13.403e-6, ] }\n";
  t += "ring.mass = 52.32e-3\nring.inertia = [9.462e-6, 19.117e-6, 9.793e-6]\n";
  t += "[mass.grip]\nmass = 85.56e-3\ncom_x = 1.68e-3\ncom_z = 54.74e-3\ninertia = [23.282e-6, 26.780e-6, 6.316e-6]\n";
  t += "[mass.blade]\nmass = 0 # an integer\ncom_z = 0\ninertia = [793.943e-6, 794.929e-6, 1.048e-6]\n";
  t += "[mass.rods]\nlower = 0\nupper = 0\n";
  for (int i = 1; i <= 3; ++i)
    t += "[servo" + std::to_string(i) + "]\nmin = -1.0471975511965976\nmax = +1.0471975511965976\n";
  const Parsed r = parse(t);
  ASSERT_TRUE(r.ok) << (r.errors.empty() ? "" : r.errors.front().what());
  EXPECT_TRUE(same_bits(r.p, d));
}

TEST(ParamsFile, IntegersAreNumbers) {
  const Parsed r = parse(edit(default_text(), "", "gravity", "gravity = 10"));
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.p.gravity, 10.0);
}

TEST(ParamsFile, WrittenToDiskAndReadBack) {
  test::Sweep s(77);
  const Params p = random_valid(s);
  const std::string path = ::testing::TempDir() + "swashplate_params_roundtrip.toml";
  {
    std::ofstream f(path, std::ios::binary);
    f << params_to_toml(p);
  }
  Params out;
  ParamsFileError err;
  ASSERT_TRUE(read_params_file(path, out, err)) << err.what();
  EXPECT_TRUE(same_bits(out, p));
  std::remove(path.c_str());
}

TEST(ParamsFile, AllowMissingOverridesOnlyTheGivenKeys) {
  Params base = Params::table1();
  base.mass.blade_mass = 0.1;  // the base is whatever `out` holds on entry
  const std::string t = "gravity = 9.80665\n[mass.rods]\nlower = 2e-3\n";
  Params out = base;
  ParamsFileError err;
  ASSERT_TRUE(parse_params(t, "partial.toml", out, err, {.allow_missing = true})) << err.what();
  Params expect = base;
  expect.gravity = 9.80665;
  expect.mass.lower_rod_mass = 2e-3;
  EXPECT_TRUE(same_bits(out, expect));
  // Strict by default: the same file is an error.
  Params strict = base;
  EXPECT_FALSE(parse_params(t, "partial.toml", strict, err));
  EXPECT_TRUE(same_bits(strict, base)) << "out must be unchanged on failure";
  // An empty file with allow_missing is the base itself.
  Params empty = base;
  ASSERT_TRUE(parse_params("", "empty.toml", empty, err, {.allow_missing = true}));
  EXPECT_TRUE(same_bits(empty, base));
}

// ------------------------------------------------------------------ errors, one kind each

TEST(ParamsFileErrors, WhatFormat) {
  EXPECT_EQ((ParamsFileError{"a.toml", 3, 7, "geometry.L", "must be positive"}).what(),
            "a.toml:3:7: geometry.L: must be positive");
  EXPECT_EQ((ParamsFileError{"a.toml", 0, 0, "gravity", "missing"}).what(), "a.toml: gravity: missing");
  EXPECT_EQ((ParamsFileError{"a.toml", 2, 1, "", "TOML syntax error: x"}).what(), "a.toml:2:1: TOML syntax error: x");
}

TEST(ParamsFileErrors, TomlSyntaxErrorHasItsPosition) {
  int at = 0;
  const std::string t = edit(default_text(), "geometry", "r", "r = = 0.0445", &at);
  const auto e = only_error(t);
  EXPECT_EQ(e.file, "test.toml");
  EXPECT_EQ(e.line, at);
  EXPECT_EQ(e.column, 5);
  EXPECT_EQ(e.key, "");
  EXPECT_CONTAINS(e.message, "TOML syntax error");
  EXPECT_CONTAINS(e.what(), "test.toml:" + std::to_string(at) + ":5: TOML syntax error");
}

TEST(ParamsFileErrors, DuplicateKeyIsASyntaxError) {
  int at = 0;
  const std::string t = edit(default_text(), "geometry", "r", "r = 0.0445\nr = 0.0445", &at);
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
                        edit(default_text(), "geometry", "L", "L = 0.025 # \xc2\xb1 0.1 mm");
  const Parsed r = parse(t);
  ASSERT_TRUE(r.ok) << r.errors.front().what();
  EXPECT_TRUE(same_bits(r.p, Params::table1()));
}

TEST(ParamsFileErrors, NonAsciiOutsideCommentsNamesTheCharacter) {
  // A no-break space pasted between a key and '='.
  int at = 0;
  const auto e = only_error(edit(default_text(), "geometry", "H", "H\xc2\xa0= 0.06", &at));
  EXPECT_EQ(e.line, at);
  EXPECT_EQ(e.column, 2);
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
  EXPECT_EQ(r.errors.front().message, "unknown key 's' at the top level (expected one of: gravity, geometry, mass, "
                                      "servo1, servo2, servo3)");
}

TEST(ParamsFileErrors, UnknownKeySuggestsTheClosest) {
  int at = 0;
  // A case typo: the missing l_BC is explained by it, so it is the only error.
  const auto e = only_error(edit(default_text(), "geometry", "l_BC", "l_bc = 0.06", &at));
  EXPECT_EQ(e.line, at);
  EXPECT_EQ(e.column, 1);
  EXPECT_EQ(e.key, "geometry.l_bc");
  EXPECT_EQ(e.message, "unknown key 'l_bc' in [geometry]; did you mean 'l_BC'?");
  // A dropped character.
  const auto f = only_error(edit(default_text(), "mass.grip", "com_x", "comx = 0.00168"));
  EXPECT_CONTAINS(f.message, "did you mean 'com_x'?");
}

TEST(ParamsFileErrors, UnknownKeyFarFromAnyListsTheKnownOnes) {
  int at = 0;
  const std::string t = edit(default_text(), "mass.rods", "upper", "upper = 0.0\ncolour = 3", &at);
  const auto e = only_error(t);
  EXPECT_EQ(e.line, at + 1);
  EXPECT_EQ(e.key, "mass.rods.colour");
  EXPECT_EQ(e.message, "unknown key 'colour' in [mass.rods] (expected one of: lower, upper)");
}

TEST(ParamsFileErrors, QuotedKeyWithADotIsNotAPath) {
  // "geometry.L" is one key of the root table; reading it as geometry.L
  // would let it silently override [geometry] L.
  const std::string t = "\"geometry.L\" = 0.03\n" + default_text();
  const auto e = only_error(t);
  EXPECT_EQ(e.line, 1);
  EXPECT_EQ(e.key, "\"geometry.L\"");
  EXPECT_CONTAINS(e.message, "a quoted key with a dot is a single key");
}

TEST(ParamsFileErrors, TopLevelKeyAfterATableHeader) {
  // A classic TOML slip: `gravity` written at the end lands in [servo3].
  std::string t = edit(default_text(), "", "gravity", "");
  t += "gravity = 9.81\n";
  const auto e = only_error(t);
  EXPECT_EQ(e.key, "servo3.gravity");
  EXPECT_CONTAINS(e.message, "it is a top-level key: write it before the first [table]");
}

TEST(ParamsFileErrors, ValidateFieldNameWrittenAsAKey) {
  std::string t = edit(default_text(), "mass.plate", "mass", "");
  t += "[mass]\nplate_mass = 0.05853\n";
  const auto e = only_error(t);
  EXPECT_EQ(e.key, "mass.plate_mass");
  EXPECT_CONTAINS(e.message, "write it as 'mass' in [mass.plate]");
}

TEST(ParamsFileErrors, UnknownTableSuggestsTheClosest) {
  std::string t = default_text();
  const std::size_t at = t.find("[geometry]");
  t.replace(at, 10, "[geometri]");
  const auto e = only_error(t);
  EXPECT_EQ(e.line, line_of(t, "[geometri]"));
  EXPECT_EQ(e.column, 2);
  EXPECT_EQ(e.key, "geometri");
  EXPECT_EQ(e.message, "unknown table 'geometri' at the top level; did you mean 'geometry'?");
}

TEST(ParamsFileErrors, MissingKeyNamesItAndItsTable) {
  const std::string t = edit(default_text(), "mass.grip", "com_z", "");
  const auto e = only_error(t);
  EXPECT_EQ(e.key, "mass.grip.com_z");
  EXPECT_EQ(e.line, line_of(t, "[mass.grip]"));
  EXPECT_EQ(e.message, "missing key 'com_z' in [mass.grip]: c_bz: centre of mass Q + R_bi (c_bx, 0, c_bz), in m");
  // A missing top-level key has no line to point at.
  const auto g = only_error(edit(default_text(), "", "gravity", ""));
  EXPECT_EQ(g.line, 0);
  EXPECT_EQ(g.key, "gravity");
  EXPECT_EQ(g.what(), "test.toml: gravity: missing key 'gravity' at the top level: gravitational acceleration, "
                      "along -Y0, in m/s^2");
}

TEST(ParamsFileErrors, MissingTableIsOneError) {
  std::string t = default_text();
  const std::size_t a = t.find("[servo2]"), b = t.find("[servo3]");
  t.erase(a, b - a);
  const auto e = only_error(t);
  EXPECT_EQ(e.key, "servo2");
  EXPECT_EQ(e.line, 0);
  EXPECT_EQ(e.message, "missing table [servo2] (keys: min, max)");
}

TEST(ParamsFileErrors, StringWhereANumberIsExpected) {
  int at = 0;
  const auto e = only_error(edit(default_text(), "geometry", "r_R", "r_R = \"0.03\"", &at));
  EXPECT_EQ(e.line, at);
  EXPECT_EQ(e.column, 7);  // the value
  EXPECT_EQ(e.key, "geometry.r_R");
  EXPECT_EQ(e.message, "must be a number (m), got a string");
}

TEST(ParamsFileErrors, OtherWrongTypes) {
  EXPECT_EQ(only_error(edit(default_text(), "", "gravity", "gravity = true")).message,
            "must be a number (m/s^2), got a boolean");
  EXPECT_EQ(only_error(edit(default_text(), "servo1", "min", "min = [1]")).message,
            "must be a number (rad), got an array");
  EXPECT_EQ(only_error(edit(default_text(), "servo1", "min", "min = 1979-05-27")).message,
            "must be a number (rad), got a date");
  EXPECT_EQ(only_error(edit(default_text(), "servo1", "min", "min = { a = 1 }")).message,
            "must be a number (rad), got a table");
}

TEST(ParamsFileErrors, ValueWhereATableIsExpected) {
  std::string t = default_text();
  const std::size_t a = t.find("[mass.rods]"), b = t.find("[servo1]");
  t.erase(a, b - a);
  t = "gravity = 9.81\n[mass]\nrods = 0.0\n" + t.substr(t.find("[geometry]"));
  const auto e = only_error(t);
  EXPECT_EQ(e.key, "mass.rods");
  EXPECT_EQ(e.line, 3);
  EXPECT_EQ(e.message, "must be a table (write [mass.rods]), got a number");
}

TEST(ParamsFileErrors, InertiaMustBeThreeNumbers) {
  int at = 0;
  const auto e = only_error(edit(default_text(), "mass.ring", "inertia", "inertia = [1e-5, 2e-5]", &at));
  EXPECT_EQ(e.line, at);
  EXPECT_EQ(e.key, "mass.ring.inertia");
  EXPECT_EQ(e.message, "must be an array of 3 numbers [xx, yy, zz] (kg m^2), got an array of 2");
  EXPECT_EQ(only_error(edit(default_text(), "mass.ring", "inertia", "inertia = 1e-5")).message,
            "must be an array of 3 numbers [xx, yy, zz] (kg m^2), got a number");
  // An element of the wrong type is located on the element itself.
  const auto f = only_error(edit(default_text(), "mass.ring", "inertia", "inertia = [1e-5, 2e-5, \"1e-5\"]", &at));
  EXPECT_EQ(f.line, at);
  EXPECT_EQ(f.column, 24);
  EXPECT_EQ(f.message, "zz: must be a number (kg m^2), got a string");
}

TEST(ParamsFileErrors, NonFiniteValues) {
  int at = 0;
  const auto e = only_error(edit(default_text(), "mass.rods", "upper", "upper = nan", &at));
  EXPECT_EQ(e.line, at);
  EXPECT_EQ(e.column, 9);
  EXPECT_EQ(e.key, "mass.rods.upper");
  EXPECT_EQ(e.message, "must be a finite number, got nan");
  EXPECT_EQ(only_error(edit(default_text(), "geometry", "L", "L = -inf")).message,
            "must be a finite number, got -inf");
  EXPECT_EQ(only_error(edit(default_text(), "mass.plate", "inertia", "inertia = [1e-5, +inf, 1e-5]")).message,
            "yy: must be a finite number, got inf");
  // Overflowing decimals are a TOML error (toml++ rejects them), not an infinity.
  const auto big = only_error(edit(default_text(), "geometry", "L", "L = 1e999"));
  EXPECT_TRUE(big.message.find("TOML syntax error") != std::string::npos ||
              big.message.find("finite") != std::string::npos)
      << big.what();
}

TEST(ParamsFileErrors, NonPositiveLength) {
  int at = 0;
  const auto e = only_error(edit(default_text(), "geometry", "r", "r = -0.0445", &at));
  EXPECT_EQ(e.line, at);
  EXPECT_EQ(e.column, 1);
  EXPECT_EQ(e.key, "geometry.r");
  EXPECT_CONTAINS(e.message, "must be positive");
}

TEST(ParamsFileErrors, ImpossibleInertiaPointsAtTheElement) {
  int at = 0;
  const auto e = only_error(
      edit(default_text(), "mass.grip", "inertia", "inertia = [2.3282e-05, 2.678e-05, 6.316e-05]", &at));
  EXPECT_EQ(e.line, at);
  EXPECT_EQ(e.column, 35);  // the zz element
  EXPECT_EQ(e.key, "mass.grip.inertia");
  EXPECT_CONTAINS(e.message, "zz: breaks the triangle inequality");
  const auto f = only_error(edit(default_text(), "mass.plate", "inertia", "inertia = [1e-5, -1e-5, 1e-5]"));
  EXPECT_EQ(f.column, 18);
  EXPECT_CONTAINS(f.message, "yy: principal moment must be positive");
}

TEST(ParamsFileErrors, ReferenceConfigurationDoesNotClose) {
  int at = 0;
  const std::string t = edit(default_text(), "geometry", "H", "H = 0.07", nullptr);
  edit(t, "geometry", "l_BC", "", &at);  // where l_BC is
  const auto e = only_error(t);
  EXPECT_EQ(e.line, at);
  EXPECT_EQ(e.key, "geometry.l_BC");
  EXPECT_CONTAINS(e.message, "reference configuration does not close");
  const auto f = only_error(edit(default_text(), "geometry", "l_ED", "l_ED = 0.061"));
  EXPECT_EQ(f.key, "geometry.l_ED");
  EXPECT_CONTAINS(f.message, "upper rod must equal");
}

TEST(ParamsFileErrors, ServoTravelMustContainZero) {
  const std::string t = edit(default_text(), "servo2", "min", "min = 0.1");
  const auto e = only_error(t);
  EXPECT_EQ(e.key, "servo2");
  EXPECT_EQ(e.line, line_of(t, "[servo2]"));
  EXPECT_CONTAINS(e.message, "must contain the reference angle 0");
}

TEST(ParamsFileErrors, NegativeMass) {
  int at = 0;
  const auto e = only_error(edit(default_text(), "mass.rocker2", "mass", "mass = -1e-3", &at));
  EXPECT_EQ(e.line, at);
  EXPECT_EQ(e.key, "mass.rocker2.mass");
  EXPECT_CONTAINS(e.message, "must not be negative");
}

TEST(ParamsFileErrors, ValidateIssueOnAKeyTheFileDoesNotSet) {
  // With allow_missing the offending value may come from the base.
  const auto e = only_error("[geometry]\nH = 0.07\n", {.allow_missing = true});
  EXPECT_EQ(e.key, "geometry.l_BC");
  EXPECT_EQ(e.line, 0);
  EXPECT_CONTAINS(e.message, "the file does not set it");
}

TEST(ParamsFileErrors, EveryErrorIsReportedInFileOrder) {
  std::string t = default_text();
  t = edit(t, "geometry", "L", "L = \"x\"");
  t = edit(t, "mass.plate", "mass", "mas = 1");
  t = edit(t, "servo3", "max", "max = inf");
  t = edit(t, "mass.rods", "lower", "");
  const Parsed r = parse(t);
  ASSERT_FALSE(r.ok);
  ASSERT_EQ(r.errors.size(), 4u);
  EXPECT_EQ(r.errors[0].key, "geometry.L");
  EXPECT_EQ(r.errors[1].key, "mass.plate.mas");
  EXPECT_EQ(r.errors[2].key, "mass.rods.lower");  // at its table header
  EXPECT_EQ(r.errors[3].key, "servo3.max");
  for (std::size_t i = 1; i < r.errors.size(); ++i) EXPECT_LE(r.errors[i - 1].line, r.errors[i].line);
  // The single-error API reports the first.
  Params p;
  ParamsFileError first;
  EXPECT_FALSE(parse_params(t, "test.toml", p, first));
  EXPECT_EQ(first.key, "geometry.L");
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
