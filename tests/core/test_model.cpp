// The one model construction, build_model (core/model.hpp): the float model
// built from a float description (the C API's path) against the double model
// cast to float, every impossible description refused with its ParamKey, the
// guide frame, no heap, and the casts of every member type: a double ->
// float -> double round trip, the identity cast, operator== and defaults on
// every field.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <new>
#include <functional>
#include <iostream>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "support/alloc_counter.hpp"
#include "support/printers.hpp"
#include "support/random_mechanism.hpp"
#include "support/test_util.hpp"
#include "swashplate/core/linear_mixer.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/model.hpp"

namespace swashplate {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Largest |a - b| over a vector, relative to `scale`.
template <class A, class B>
double diff(const A& a, const B& b, double scale) {
  return (a.template cast<double>() - b.template cast<double>()).cwiseAbs().maxCoeff() / scale;
}

TEST(BuildModel, FloatDescriptionGivesTheCastOfTheDoubleModel) {
  // The float model computed in float from BasicParams<float> (the C API's
  // freestanding path) against Model<double> cast to float (computed in
  // double, rounded once). The flags and branches must be identical; every
  // length within 4 float eps of the mechanism's size (measured worst
  // printed), the reference angles within 3e-6 rad (float atan2 of a closed
  // form; measured 6e-7).
  double worst_len = 0, worst_angle = 0;
  for (const test::MechanismCase& c : test::mechanism_cases()) {
    SCOPED_TRACE(c.name);
    Model<double> md{ModelNoInit{}};
    ASSERT_TRUE(build_model(c.params, md).ok());
    const Model<float> cast = md.cast<float>();
    Model<float> mf{ModelNoInit{}};
    const Status<float> st = build_model(c.params.cast<float>(), mf);
    ASSERT_TRUE(st.ok()) << st;
    EXPECT_TRUE(mf.valid);
    EXPECT_EQ(mf.servo_count, cast.servo_count);
    EXPECT_EQ(mf.has_mass_data, cast.has_mass_data);
    const double size = md.H + md.rotor.hub_height;
    auto len = [&](double e, const char* what, int i) {
      worst_len = std::max(worst_len, e);
      EXPECT_LE(e, 4 * 1.2e-7) << what << " " << i;
    };
    for (int i = 0; i < md.servo_count; ++i) {
      const ServoModel<float>& a = mf.servo[i];
      const ServoModel<float>& b = cast.servo[i];
      EXPECT_EQ(a.branch, b.branch) << i;
      len(diff(a.pivot, b.pivot, size), "pivot", i);
      len(diff(a.axis, b.axis, 1.0), "axis", i);
      len(diff(a.centre, b.centre, size), "centre", i);
      len(diff(a.u, b.u, size), "u", i);
      len(diff(a.w, b.w, size), "w", i);
      len(diff(a.ball, b.ball, size), "ball", i);
      len(std::abs(a.rod - b.rod) / size, "rod", i);
      len(diff(a.centre_m, b.centre_m, size), "centre_m", i);
      len(diff(a.u_m, b.u_m, size), "u_m", i);
      EXPECT_EQ(a.travel_min, b.travel_min) << i;
      EXPECT_EQ(a.travel_max, b.travel_max) << i;
      EXPECT_EQ(a.mass, b.mass) << i;
      worst_angle = std::max(worst_angle, double(std::abs(a.phi_ref - b.phi_ref)));
      EXPECT_LE(std::abs(a.phi_ref - b.phi_ref), 3e-6) << i;
      EXPECT_EQ(mf.phi_ref[i], a.phi_ref) << i;
    }
    len(std::abs(mf.H - cast.H) / size, "H", 0);
    len(std::abs(mf.guide_c - cast.guide_c), "guide_c", 0);
    len(std::abs(mf.guide_s - cast.guide_s), "guide_s", 0);
    const RotorModel<float>& a = mf.rotor;
    const RotorModel<float>& b = cast.rotor;
    EXPECT_EQ(a.blades, b.blades);
    EXPECT_EQ(a.ring_yaw, b.ring_yaw);
    EXPECT_EQ(a.branch, b.branch);
    EXPECT_EQ(a.level_root, b.level_root);
    EXPECT_EQ(a.paper_topology, b.paper_topology);
    EXPECT_EQ(a.separable, b.separable);
    EXPECT_EQ(a.az0_sign, b.az0_sign);
    EXPECT_EQ(a.az90_sign, b.az90_sign);
    for (int k = 0; k < a.blades; ++k) {
      // cos and sin of 2 pi k / n_b - psi_g, an argument of up to 3 pi
      // rounded in float (ulp 9.5e-7 near 8): 1.2e-6.
      EXPECT_LE(std::abs(a.offset_c[k] - b.offset_c[k]), 1.2e-6) << k;
      EXPECT_LE(std::abs(a.offset_s[k] - b.offset_s[k]), 1.2e-6) << k;
      len(diff(a.driver_ball[k], b.driver_ball[k], size), "driver_ball", k);
    }
    len(diff(a.horn_par, b.horn_par, size), "horn_par", 0);
    len(diff(a.horn_u, b.horn_u, size), "horn_u", 0);
    len(diff(a.horn_w, b.horn_w, size), "horn_w", 0);
    len(std::abs(a.link - b.link) / size, "link", 0);
    len(diff(a.ring.tensor.reshaped(), b.ring.tensor.reshaped(), b.ring.tensor.cwiseAbs().maxCoeff()), "ring tensor", 0);
    len(diff(mf.plate.tensor.reshaped(), cast.plate.tensor.reshaped(), cast.plate.tensor.cwiseAbs().maxCoeff()),
        "plate tensor", 0);
    // The two float models mix alike (the float build is a usable model).
    ServoAngles<float> p1, p2;
    const PitchCommand<float> cmd = design_command(cast);
    ASSERT_TRUE(mix(mf, cmd, Closure::exact, p1).ok());
    ASSERT_TRUE(mix(cast, cmd, Closure::exact, p2).ok());
    EXPECT_LE(diff(p1.phi, p2.phi, 1.0), 2e-5);
  }
  std::cout << "[ measured ] float build vs cast double model: worst length " << worst_len
            << " of the size, worst phi_ref " << worst_angle << " rad\n";
}

TEST(BuildModel, RandomMechanismsCoverTheGeneralCases) {
  // The generator of tests/support/random_mechanism.hpp: 3 and 4 servos,
  // both ring yaws, 1 to 8 blades, non-zero reference angles and design
  // pitches, no paper topology, and most draws usable.
  test::Sweep s(20261216);
  int draws = 0, three = 0, four = 0, driver = 0, relative = 0;
  std::set<int> blades;
  const int n = 60;
  for (int i = 0; i < n; ++i) {
    int d = 0;
    const Params p = test::random_mechanism(s, &d);
    draws += d;
    const Model<double> m(p);
    ASSERT_TRUE(m.valid) << s.note(i);
    (p.servo_count == 3 ? three : four)++;
    (p.rotor.ring_yaw == RingYaw::driver ? driver : relative)++;
    blades.insert(p.rotor.blades);
    EXPECT_GT(m.phi_ref.phi.cwiseAbs().maxCoeff(), 1e-4) << s.note(i);
    double theta = 0;
    ASSERT_TRUE(level_pitch(m, 0.0, theta)) << s.note(i);
    EXPECT_GT(std::abs(theta), 1e-5) << s.note(i);
    EXPECT_FALSE(m.rotor.paper_topology) << s.note(i);
  }
  EXPECT_GE(three, 15);
  EXPECT_GE(four, 15);
  EXPECT_GE(driver, 15);
  EXPECT_GE(relative, 15);
  EXPECT_EQ(blades.size(), 8u);
  EXPECT_LT(draws, 3 * n);
  std::cout << "[ measured ] random mechanisms: " << n << " usable of " << draws << " draws; " << three
            << " with 3 servos, " << four << " with 4; " << driver << " driver rings\n";
}

// An object of type X made by `make(buffer)` in storage first filled with
// `byte`: a member without a default keeps that byte pattern.
template <class X, class Make>
X* made_in(unsigned char (&buffer)[sizeof(X)], unsigned char byte, Make make) {
  std::memset(buffer, byte, sizeof buffer);
  return make(static_cast<void*>(buffer));
}

TEST(ModelCast, EveryFieldHasADefault) {
  // A model or description made without a mechanism (ModelNoInit,
  // ParamsNoInit) in storage of 0x00 bytes and in storage of 0xFF bytes (a
  // NaN in every double and float): equal only if no member is left
  // uninitialised. Break it by removing one default (RotorModel::link_mass,
  // say): the two differ.
  alignas(Model<double>) unsigned char a[sizeof(Model<double>)], b[sizeof(Model<double>)];
  const auto md = [](void* at) { return new (at) Model<double>(ModelNoInit{}); };
  EXPECT_TRUE(*made_in<Model<double>>(a, 0x00, md) == *made_in<Model<double>>(b, 0xFF, md));
  alignas(Model<float>) unsigned char fa[sizeof(Model<float>)], fb[sizeof(Model<float>)];
  const auto mf = [](void* at) { return new (at) Model<float>(ModelNoInit{}); };
  EXPECT_TRUE(*made_in<Model<float>>(fa, 0x00, mf) == *made_in<Model<float>>(fb, 0xFF, mf));
  alignas(Params) unsigned char pa[sizeof(Params)], pb[sizeof(Params)];
  const auto pd = [](void* at) { return new (at) Params(ParamsNoInit{}); };
  EXPECT_TRUE(*made_in<Params>(pa, 0x00, pd) == *made_in<Params>(pb, 0xFF, pd));
  alignas(BasicParams<float>) unsigned char qa[sizeof(BasicParams<float>)], qb[sizeof(BasicParams<float>)];
  const auto pf = [](void* at) { return new (at) BasicParams<float>(ParamsNoInit{}); };
  EXPECT_TRUE(*made_in<BasicParams<float>>(qa, 0x00, pf) == *made_in<BasicParams<float>>(qb, 0xFF, pf));
}

TEST(ModelCast, RoundTripsOverRandomMechanisms) {
  // Over every template and 24 random mechanisms (3 and 4 servos, both ring
  // yaws, 1-8 blades, guides and drivers anywhere, with and without mass):
  //  - the identity cast is the model itself, member for member (a member a
  //    cast() forgets is left at its default, and these models have almost
  //    none at their defaults);
  //  - double -> float -> double -> float is the float model again exactly
  //    (float -> double is exact, and so is the way back);
  //  - double -> float -> double moves each model by float rounding only:
  //    the round trip of a member equals the member rounded to float;
  //  - the same for the description, BasicParams.
  int cases = 0;
  for (const test::MechanismCase& c : test::mechanism_cases(24, 20261225)) {
    SCOPED_TRACE(c.name);
    const Model<double> m(c.params);
    ASSERT_TRUE(m.valid);
    EXPECT_TRUE(m.cast<double>() == m);
    const Model<float> f = m.cast<float>();
    EXPECT_TRUE(f.cast<double>().cast<float>() == f);
    const Model<double> back = f.cast<double>();
    EXPECT_FALSE(back == m) << "a mechanism whose every number is a float: pick another seed";
    EXPECT_EQ(back.servo[0].centre, m.servo[0].centre.cast<float>().cast<double>());
    EXPECT_EQ(back.rotor.cmd_horn_w[1], m.rotor.cmd_horn_w[1].cast<float>().cast<double>());
    EXPECT_EQ(back.rotor.driver_ball[std::size_t(m.rotor.blades - 1)],
              m.rotor.driver_ball[std::size_t(m.rotor.blades - 1)].cast<float>().cast<double>());
    EXPECT_EQ(back.rotor.grip.tensor, m.rotor.grip.tensor.cast<float>().cast<double>());
    EXPECT_EQ(back.phi_ref.phi, m.phi_ref.phi.cast<float>().cast<double>());
    EXPECT_EQ(back.rotor.separable, m.rotor.separable);
    EXPECT_EQ(back.rotor.ring_yaw, m.rotor.ring_yaw);
    EXPECT_EQ(back.servo_count, m.servo_count);
    // The description.
    const Params& p = c.params;
    EXPECT_TRUE(p.cast<double>() == p);
    const BasicParams<float> pf = p.cast<float>();
    EXPECT_TRUE(pf.cast<double>().cast<float>() == pf);
    EXPECT_EQ(pf.cast<double>().rotor.blade.grip_com, p.rotor.blade.grip_com.cast<float>().cast<double>());
    EXPECT_EQ(pf.servo[p.servo_count - 1].rod, float(p.servo[p.servo_count - 1].rod));
    EXPECT_EQ(pf.rotor.ring_yaw, p.rotor.ring_yaw);
    EXPECT_EQ(pf.has_mass_data, p.has_mass_data);
    ++cases;
  }
  EXPECT_GE(cases, 30);
}

TEST(ModelCast, EqualityLooksAtEveryKindOfMember) {
  // operator== must not be trivially true: one member changed in a copy, of
  // each kind (a number in an array of structs, a vector in a std::array, a
  // matrix, a flag, an enumeration, a count), makes the copies differ.
  const Model<double> m(test::mechanism_cases(1).back().params);
  const std::vector<std::function<void(Model<double>&)>> edits = {
      [](Model<double>& x) { x.servo[3].rod_mass += 1e-12; },
      [](Model<double>& x) { x.rotor.driver_ball[7][2] += 1e-12; },
      [](Model<double>& x) { x.rotor.axis_cross2(2, 1) += 1e-12; },
      [](Model<double>& x) { x.rotor.offset_s[5] += 1e-12; },
      [](Model<double>& x) { x.rotor.blade.tensor(0, 0) += 1e-12; },
      [](Model<double>& x) { x.rotor.separable = !x.rotor.separable; },
      [](Model<double>& x) { x.rotor.ring_yaw = x.rotor.ring_yaw == RingYaw::driver ? RingYaw::relative : RingYaw::driver; },
      [](Model<double>& x) { x.servo_count = 7 - x.servo_count; },
      [](Model<double>& x) { x.phi_ref.phi[0] += 1e-12; },
      [](Model<double>& x) { x.valid = !x.valid; },
  };
  for (std::size_t e = 0; e < edits.size(); ++e) {
    Model<double> x = m;
    EXPECT_TRUE(x == m);
    edits[e](x);
    EXPECT_FALSE(x == m) << "edit " << e;
  }
  Params p = test::mechanism_cases(1).back().params;
  const Params q = p;
  p.rotor.blade.blade_inertia[1] *= 1 + 1e-12;
  EXPECT_FALSE(p == q);
}

TEST(BuildModel, ModelConstructorIsBuildModel) {
  for (const test::MechanismCase& c : test::mechanism_cases(4)) {
    SCOPED_TRACE(c.name);
    Model<double> b{ModelNoInit{}};
    ASSERT_TRUE(build_model(c.params, b).ok());
    const Model<double> m(c.params);
    EXPECT_TRUE(m.valid);
    for (int i = 0; i < m.servo_count; ++i) {
      EXPECT_EQ(m.servo[i].centre, b.servo[i].centre);
      EXPECT_EQ(m.servo[i].phi_ref, b.servo[i].phi_ref);
    }
    EXPECT_EQ(m.rotor.horn_u, b.rotor.horn_u);
    // Model<float>(p) is the double model rounded.
    const Model<float> f(c.params);
    EXPECT_EQ(f.servo[0].centre, b.servo[0].centre.cast<float>());
    EXPECT_EQ(f.rotor.level_root, float(b.rotor.level_root));
  }
}

TEST(BuildModel, EveryPointIsStoredInTheGuideFrame) {
  // model.hpp: {G} is {0} turned by -psi_g about Y0. Independently:
  // Ry(-psi_g) of the description's vectors, with Ry as docs/model.md section 2.1 defines it.
  for (const test::MechanismCase& c : test::mechanism_cases(6)) {
    SCOPED_TRACE(c.name);
    const Model<double> m(c.params);
    ASSERT_TRUE(m.valid);
    const test::M3 G = test::Ry(-c.params.plate.guide_azimuth);
    for (int i = 0; i < m.servo_count; ++i) {
      const ServoDescription<double>& d = c.params.servo[i];
      EXPECT_LE((m.servo[i].pivot - G * d.pivot).norm(), 1e-16) << i;
      EXPECT_LE((m.servo[i].ball - G * d.ball).norm(), 1e-16) << i;
      EXPECT_LE((m.servo[i].axis - G * d.axis.normalized()).norm(), 1e-15) << i;
      // The arm's circle: centre on the axis through the pivot, radius the
      // arm's part normal to the axis.
      const test::V3 a = d.axis.normalized();
      const test::V3 normal = d.arm - d.arm.dot(a) * a;
      EXPECT_NEAR(std::sqrt(m.servo[i].radius2), normal.norm(), 1e-16) << i;
      EXPECT_LE((m.servo[i].centre - G * (d.pivot + d.arm.dot(a) * a)).norm(), 1e-16) << i;
    }
    EXPECT_NEAR(m.guide_c, std::cos(c.params.plate.guide_azimuth), 1e-16);
    EXPECT_NEAR(m.guide_s, std::sin(c.params.plate.guide_azimuth), 1e-16);
  }
}

TEST(BuildModel, EveryTemplateBuildsInDoubleAndFloat) {
  for (const MechanismTemplate& t : mechanism_templates()) {
    const Params p = t.build();
    Model<double> md{ModelNoInit{}};
    ParamIssues issues;
    const Status<double> s = build_model(p, md, &issues);
    EXPECT_TRUE(s.ok()) << t.name << ": " << s;
    EXPECT_TRUE(issues.empty()) << t.name;
    Model<float> mf{ModelNoInit{}};
    EXPECT_TRUE(build_model(p.cast<float>(), mf).ok()) << t.name;
  }
}

// One impossible description: the change, and the finding it must produce.
struct Bad {
  const char* what;
  std::function<void(Params&)> change;
  ParamKey key;
  int index, component;
  ParamProblem problem;
};

std::vector<Bad> bad_descriptions() {
  using K = ParamKey;
  using P = ParamProblem;
  return {
      {"gravity NaN", [](Params& p) { p.gravity = kNaN; }, K::gravity, 0, -1, P::not_finite},
      {"gravity < 0", [](Params& p) { p.gravity = -1; }, K::gravity, 0, -1, P::negative},
      {"H = 0", [](Params& p) { p.plate.height = 0; }, K::plate_height, 0, -1, P::not_positive},
      {"guide inf", [](Params& p) { p.plate.guide_azimuth = INFINITY; }, K::plate_guide_azimuth, 0, -1, P::not_finite},
      {"plate mass < 0", [](Params& p) { p.plate.mass = -1; }, K::plate_mass, 0, -1, P::negative},
      {"plate inertia", [](Params& p) { p.plate.inertia = {1e-6, -1e-6, 1e-6}; }, K::plate_inertia, 0, 1,
       P::inertia_sign},
      {"plate triangle", [](Params& p) { p.plate.inertia = {1e-6, 3e-6, 1e-6}; }, K::plate_inertia, 0, 1,
       P::inertia_triangle},
      {"2 servos", [](Params& p) { p.servo_count = 2; }, K::servo_tables, 0, -1, P::count},
      {"5 servos", [](Params& p) { p.servo_count = 5; }, K::servo_tables, 0, -1, P::count},
      {"pivot NaN", [](Params& p) { p.servo[2].pivot[1] = kNaN; }, K::servo_pivot, 3, 1, P::not_finite},
      {"axis not unit", [](Params& p) { p.servo[1].axis = {0, 0, -0.9}; }, K::servo_axis, 2, -1, P::not_unit},
      {"arm along axis", [](Params& p) { p.servo[0].arm = {0, 0, 0.02}; }, K::servo_arm, 1, -1, P::parallel},
      {"ball NaN", [](Params& p) { p.servo[0].ball[2] = kNaN; }, K::servo_ball, 1, 2, P::not_finite},
      {"rod < 0", [](Params& p) { p.servo[1].rod = -0.06; }, K::servo_rod, 2, -1, P::not_positive},
      {"rod too long", [](Params& p) { p.servo[2].rod = 0.2; }, K::servo_rod, 3, -1, P::unreachable},
      {"travel order", [](Params& p) { p.servo[0].travel_min = 1.2; }, K::servo_travel, 1, -1, P::travel_order},
      {"travel excludes", [](Params& p) { p.servo[0].travel_max = -0.1; }, K::servo_travel, 1, -1, P::travel_excludes},
      {"servo mass < 0", [](Params& p) { p.servo[1].mass = -1e-3; }, K::servo_mass, 2, -1, P::negative},
      {"servo com NaN", [](Params& p) { p.servo[1].com[0] = kNaN; }, K::servo_com, 2, 0, P::not_finite},
      {"servo inertia < 0", [](Params& p) { p.servo[2].inertia = -1e-9; }, K::servo_inertia, 3, -1, P::negative},
      {"rod mass < 0", [](Params& p) { p.servo[0].rod_mass = -1e-3; }, K::servo_rod_mass, 1, -1, P::negative},
      {"0 blades", [](Params& p) { p.rotor.blades = 0; }, K::rotor_blades, 0, -1, P::count},
      {"9 blades", [](Params& p) { p.rotor.blades = 9; }, K::rotor_blades, 0, -1, P::count},
      {"H_R < 0", [](Params& p) { p.rotor.hub_height = -0.06; }, K::rotor_hub_height, 0, -1, P::not_positive},
      {"ring yaw", [](Params& p) { p.rotor.ring_yaw = RingYaw(3); }, K::rotor_ring_yaw, 0, -1, P::count},
      {"rotation", [](Params& p) { p.rotor.rotation = Rotation(2); }, K::rotor_rotation, 0, -1, P::count},
      {"driver NaN", [](Params& p) { p.rotor.driver_azimuth = kNaN; }, K::rotor_driver_azimuth, 0, -1, P::not_finite},
      {"ring mass < 0", [](Params& p) { p.rotor.ring_mass = -1; }, K::rotor_ring_mass, 0, -1, P::negative},
      {"ring inertia", [](Params& p) { p.rotor.ring_inertia = {9e-6, 30e-6, 9e-6}; }, K::rotor_ring_inertia, 0, 1,
       P::inertia_triangle},
      {"feathering not unit", [](Params& p) { p.rotor.blade.feathering_axis = {0, 0.1, 1}; }, K::blade_feathering_axis,
       0, -1, P::not_unit},
      {"horn along u", [](Params& p) { p.rotor.blade.horn = {0, 0, 0.03}; }, K::blade_horn, 0, -1, P::parallel},
      {"horn NaN", [](Params& p) { p.rotor.blade.horn[0] = kNaN; }, K::blade_horn, 0, 0, P::not_finite},
      {"ring ball NaN", [](Params& p) { p.rotor.blade.ring_ball[1] = kNaN; }, K::blade_ring_ball, 0, 1, P::not_finite},
      {"link = 0", [](Params& p) { p.rotor.blade.link = 0; }, K::blade_link, 0, -1, P::not_positive},
      {"link too short", [](Params& p) { p.rotor.blade.link = 0.02; }, K::blade_link, 0, -1, P::unreachable},
      {"link mass < 0", [](Params& p) { p.rotor.blade.link_mass = -1; }, K::blade_link_mass, 0, -1, P::negative},
      {"grip mass < 0", [](Params& p) { p.rotor.blade.grip_mass = -1; }, K::blade_grip_mass, 0, -1, P::negative},
      {"grip com inf", [](Params& p) { p.rotor.blade.grip_com[2] = INFINITY; }, K::blade_grip_com, 0, 2, P::not_finite},
      {"grip inertia", [](Params& p) { p.rotor.blade.grip_inertia[2] = 0; }, K::blade_grip_inertia, 0, 2,
       P::inertia_sign},
      {"blade mass < 0", [](Params& p) { p.rotor.blade.blade_mass = -1; }, K::blade_blade_mass, 0, -1, P::negative},
      {"blade com NaN", [](Params& p) { p.rotor.blade.blade_com[0] = kNaN; }, K::blade_blade_com, 0, 0, P::not_finite},
      {"blade inertia", [](Params& p) { p.rotor.blade.blade_inertia = {1e-3, 1e-3, 3e-3}; }, K::blade_blade_inertia, 0,
       2, P::inertia_triangle},
  };
}

TEST(BuildModel, RejectsEveryImpossibleDescriptionWithItsKey) {
  // Each change of Table 1 alone: the status names the first finding's key
  // (index 1 + ParamKey), the issues list it with its servo, element and
  // problem, the model is marked invalid and every call then refuses it.
  // In double and in float, and from a general template too (h4-90: 4
  // servos, 4 blades), where the description's servo count allows it.
  std::set<int> covered;
  Params h4;
  ASSERT_TRUE(mechanism_template("h4-90", h4));
  for (const Bad& b : bad_descriptions()) {
    for (const Params* base : std::initializer_list<const Params*>{nullptr, &h4}) {
      Params p = base ? *base : Params{};
      b.change(p);
      SCOPED_TRACE(std::string(b.what) + (base ? " (h4-90)" : " (table1)"));
      Model<double> m{ModelNoInit{}};
      m.valid = true;
      ParamIssues issues;
      const Status<double> st = build_model(p, m, &issues);
      EXPECT_EQ(st.error, Error::invalid_model);
      EXPECT_FALSE(m.valid);
      EXPECT_TRUE(std::isfinite(st.amount));
      bool found = false;
      for (int k = 0; k < issues.count; ++k) {
        const ParamIssue& is = issues.issue[k];
        EXPECT_TRUE(std::isfinite(is.amount));
        found |= is.key == b.key && is.index == b.index && is.component == b.component && is.problem == b.problem;
      }
      EXPECT_TRUE(found) << "no issue (key " << int(b.key) << ", index " << b.index << ", component " << b.component
                         << ", problem " << int(b.problem) << ") among " << issues.count;
      ASSERT_GE(issues.count, 1);
      EXPECT_EQ(st.index, 1 + int(issues.issue[0].key));
      // A single change makes a single finding here (nothing downstream of a
      // bad value is checked with it).
      EXPECT_EQ(issues.count, 1);
      EXPECT_EQ(st.index, 1 + int(b.key));
      covered.insert(int(b.key));
      ServoAngles<double> phi;
      EXPECT_EQ(mix(m, PitchCommand<double>{}, Closure::exact, phi).error, Error::invalid_model);
      // The same from the float description.
      Model<float> f{ModelNoInit{}};
      const Status<float> sf = build_model(p.cast<float>(), f);
      EXPECT_EQ(sf.error, Error::invalid_model);
      EXPECT_EQ(sf.index, st.index);
      EXPECT_FALSE(f.valid);
    }
  }
  // Every key of core/param_keys.def is exercised.
  int keys = 0;
#define SWASHPLATE_PARAM_KEY(id, table, name, kind, unit, meaning)                        \
  EXPECT_TRUE(covered.count(int(ParamKey::id))) << "no impossible description for " #id; \
  ++keys;
#include "swashplate/core/param_keys.def"
#undef SWASHPLATE_PARAM_KEY
  EXPECT_EQ(int(covered.size()), keys);
}

TEST(BuildModel, IssuesBeyondTheCapacityAreCounted) {
  // NaN in every number of the description: more findings than the 48 slots.
  Params p;
  p.servo_count = 4;
  p.gravity = p.plate.height = p.plate.guide_azimuth = p.plate.mass = kNaN;
  p.plate.inertia.setConstant(kNaN);
  for (auto& s : p.servo) {
    s.pivot.setConstant(kNaN), s.axis.setConstant(kNaN), s.arm.setConstant(kNaN), s.ball.setConstant(kNaN);
    s.rod = s.travel_min = s.travel_max = s.mass = s.inertia = s.rod_mass = kNaN;
    s.com.setConstant(kNaN);
  }
  Model<double> m{ModelNoInit{}};
  ParamIssues issues;
  EXPECT_EQ(build_model(p, m, &issues).error, Error::invalid_model);
  EXPECT_EQ(issues.count, ParamIssues::capacity);
  EXPECT_GT(issues.dropped, 0);
  EXPECT_FALSE(issues.empty());
  EXPECT_EQ(issues.issue[0].key, ParamKey::gravity);
}

TEST(BuildModel, AllocatesNothing) {
  const Params good = test::mechanism_cases(1).back().params;
  Params bad = good;
  bad.servo[0].rod = 1.0;
  const BasicParams<float> gf = good.cast<float>(), bf = bad.cast<float>();
  Model<double> md{ModelNoInit{}};
  Model<float> mf{ModelNoInit{}};
  ParamIssues issues;
  bool ok[4];
  std::size_t count;
  {
    test::NoAllocScope scope;
    ok[0] = bool(build_model(good, md, &issues));
    ok[1] = bool(build_model(gf, mf, &issues));
    ok[2] = bool(build_model(bad, md, &issues));
    ok[3] = bool(build_model(bf, mf));
    count = scope.count();
  }
  EXPECT_EQ(count, 0u);
  EXPECT_TRUE(ok[0] && ok[1]);
  EXPECT_FALSE(ok[2] || ok[3]);
}

}  // namespace
}  // namespace swashplate
