// Real-time guarantees of the core: no heap allocation in any call (double and
// float) on every template and random general mechanism, float agreeing with
// double, and no NaN/inf behind an ok status for random and extreme inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <vector>

#include "support/alloc_counter.hpp"
#include "support/paper_motion.hpp"
#include "support/printers.hpp"
#include "support/random_mechanism.hpp"
#include "support/test_util.hpp"
#include "swashplate/core/constants.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/dynamics.hpp"
#include "swashplate/core/limiter.hpp"
#include "swashplate/core/linear_mixer.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/pitch_curve.hpp"
#include "swashplate/core/plate_kinematics.hpp"
#include "swashplate/core/rotor_kinematics.hpp"
#include "swashplate/core/tilt.hpp"

using namespace swashplate;
using swashplate::kPi;
using swashplate::test::NoAllocScope;
using swashplate::test::Rig;
using swashplate::test::Sweep;
using swashplate::test::trig_of;

namespace {

template <class T>
bool finite(const PlatePose<T>& x) {
  return std::isfinite(x.h) && std::isfinite(x.alpha) && std::isfinite(x.beta);
}
template <class M>
bool finite(const Eigen::MatrixBase<M>& m) {
  return m.allFinite();
}

// Every real-time entry point once, with its outputs. `bad_output` collects
// the name of each call whose status is ok but whose output is not finite;
// `failed` the calls that did not succeed.
template <class T>
struct Outcome {
  int ok = 0, calls = 0;
  const char* bad_output[48] = {};
  int n_bad = 0;
  const char* failed[48] = {};
  int n_failed = 0;
  void note(const char* name, const Status<T>& s, bool outputs_finite) {
    ++calls;
    if (s.ok()) {
      ++ok;
      if (!outputs_finite && n_bad < 48) bad_output[n_bad++] = name;
    } else if (n_failed < 48) {
      failed[n_failed++] = name;
    }
  }
};

template <class T>
struct Results {
  ServoAngles<T> phi;
  ServoJacobian<T> J;
  ServoVector<T> xi;
  Vec3<T> xd, xd2, xdd;
  BladePitch<T> pitch[2];
  RotorJacobian<T> JR[2];
  BladeVector<T> xiR[2];
  PlatePose<T> pose_cmd[2], pose_harm[2], tracked, followed, dk;
  ServoAngles<T> mixed[2], mixed_harm[2];
  AssemblyModes<T> modes;
  InverseDynamics<T> id;
  LimitedCommand<T> limited;
  LinearMixer<T> law;
  ServoAngles<T> linear;
  PitchHarmonics<T> harmonics;
  T curve[64 * kMaxBlades];
};

// Calls everything at (x, azimuth, rates, command, seed). No gtest macro (they
// may allocate) and no allocation of its own: safe inside NoAllocScope.
// `heavy` adds assembly_modes and the limiter (costlier).
template <class T>
void run_all(const Model<T>& m, const PlatePose<T>& x, T az, const Vec3<T>& v, T azd, const PitchCommand<T>& cmd,
             const PlatePose<T>& seed, bool heavy, Results<T>& r, Outcome<T>& o) noexcept {
  Status<T> s = servo_angles(m, x, r.phi);
  o.note("servo_angles", s, finite(r.phi.phi));
  const bool have_phi = s.ok();
  s = servo_angles(m, trig_of(x), r.phi);
  o.note("servo_angles(trig)", s, finite(r.phi.phi));
  s = servo_jacobian(m, x, r.phi, r.J);
  o.note("servo_jacobian", s, finite(r.J));
  s = servo_bias(m, x, r.phi, v, r.xi);
  o.note("servo_bias", s, finite(r.xi));
  PlateLoops<T> L;
  evaluate_loops(m, trig_of(x), r.phi, L);
  const ServoVector<T> phid = have_phi ? ServoVector<T>(r.J * v) : ServoVector<T>(ServoVector<T>::Ones());
  s = pose_rates(L, m, phid, r.xd);
  o.note("pose_rates", s, finite(r.xd));
  s = pose_accelerations(L, m, phid, phid, r.xd2, r.xdd);
  o.note("pose_accelerations", s, finite(r.xd2) && finite(r.xdd));
  const Closure cs[2] = {Closure::exact, Closure::paper};
  const int nc = m.rotor.paper_topology ? 2 : 1;
  for (int k = 0; k < nc; ++k) {
    s = blade_pitch(m, x, az, cs[k], r.pitch[k]);
    o.note(k ? "blade_pitch(paper)" : "blade_pitch(exact)", s, finite(r.pitch[k].theta));
    s = rotor_jacobian(m, x, az, cs[k], r.JR[k]);
    o.note(k ? "rotor_jacobian(paper)" : "rotor_jacobian(exact)", s, finite(r.JR[k]));
    s = rotor_bias(m, x, az, cs[k], v, azd, r.xiR[k]);
    o.note(k ? "rotor_bias(paper)" : "rotor_bias(exact)", s, finite(r.xiR[k]));
    s = plate_pose(m, cmd, cs[k], r.pose_cmd[k]);
    o.note(k ? "plate_pose(paper)" : "plate_pose(exact)", s, finite(r.pose_cmd[k]));
    s = mix(m, cmd, cs[k], r.mixed[k]);
    o.note(k ? "mix(paper)" : "mix(exact)", s, finite(r.mixed[k].phi));
    const HarmonicCommand<T> hc{cmd.collective, cmd.az0 - cmd.collective, cmd.az90 - cmd.collective};
    s = plate_pose(m, hc, cs[k], r.pose_harm[k]);
    o.note(k ? "plate_pose(harmonic, paper)" : "plate_pose(harmonic, exact)", s, finite(r.pose_harm[k]));
    s = mix(m, hc, cs[k], r.mixed_harm[k]);
    o.note(k ? "mix(harmonic, paper)" : "mix(harmonic, exact)", s, finite(r.mixed_harm[k].phi));
  }
  T theta, dtheta;
  s = level_pitch(m, x.h, theta, &dtheta);
  o.note("level_pitch", s, std::isfinite(theta) && std::isfinite(dtheta));
  s = track_pose(m, r.phi, seed, r.tracked);
  o.note("track_pose", s, finite(r.tracked));
  s = follow_pose(m, m.phi_ref, PlatePose<T>{}, r.phi, r.followed, &seed);
  o.note("follow_pose", s, finite(r.followed));
  s = direct_kinematics(m, r.phi, r.dk);
  o.note("direct_kinematics", s, finite(r.dk));
  // binding and the tilt conversions return plain values (no status): finite
  // for finite inputs of a physical size (|h| of 1e308 m overflows a distance).
  if (finite(x) && finite(r.phi.phi) && std::abs(x.h) < T(1e6)) {
    const T b = binding(m, x, r.phi);
    o.note("binding", Status<T>::success(), std::isfinite(b));
    const TiltAngles<T> tilt = tilt_angles(m, x);
    T a2, b2;
    pose_from_tilt(m, tilt, a2, b2);
    o.note("tilt", Status<T>::success(), std::isfinite(a2) && std::isfinite(b2));
  }
  MechanismState<T> ms;
  ms.phi = r.phi.phi;
  ms.phi_dot = phid;
  ms.azimuth = az;
  ms.azimuth_rate = azd;
  BladeMoments<T> loads;
  loads.moment.setConstant(T(0.1));
  if (m.has_mass_data) {
    s = inverse_dynamics(m, ms, loads, Closure::exact, r.id);
    o.note("inverse_dynamics", s, finite(r.id.total.tau) && std::isfinite(r.id.total.tau_t));
  }
  s = linearize(m, Closure::exact, r.law);
  o.note("linearize", s, finite(r.law.k));
  s = linear_mix(r.law, cmd, ArmCorrection::asin, r.linear);
  o.note("linear_mix", s, finite(r.linear.phi));
  s = pitch_curve(m, x, 64, r.curve, r.harmonics);
  o.note("pitch_curve", s, std::isfinite(r.harmonics.collective));
  if (heavy) {
    s = assembly_modes(m, r.phi, r.modes);
    bool f = r.modes.count >= 0 && r.modes.count <= AssemblyModes<T>::capacity;
    for (int k = 0; f && k < r.modes.count; ++k) f = finite(r.modes.mode[k]);
    o.note("assembly_modes", s, f);
    s = limit_command(m, cmd, Closure::exact, r.limited);
    o.note("limit_command", s, finite(r.limited.servo.phi));
  }
}

template <class T>
std::string list(const char* const* names, int n) {
  std::string s;
  for (int i = 0; i < n; ++i) s += std::string(names[i]) + " ";
  return s;
}

template <class T>
void no_allocation_in_any_call(const Rig& rig, int samples) {
  const Model<T> m(rig.p);
  Sweep s(51);
  Results<T> r;
  const PitchCommand<T> d = design_command(m);
  // Warm-up outside the scope (first calls may initialise libm/Eigen statics).
  Outcome<T> warm;
  run_all(m, PlatePose<T>{}, T(0), Vec3<T>(T(0), T(0), T(0)), T(0), d, PlatePose<T>{}, true, r, warm);
  int redrawn = 0;
  for (int i = 0; i < samples; ++i) {
    const PlatePose<double> xd = test::random_pose(s, test::pose_box(rig.p, 0.6));
    const PlatePose<T> x{T(xd.h), T(xd.alpha), T(xd.beta)};
    const Vec3<T> v(T(s.uniform(-0.1, 0.1)), T(s.uniform(-5, 5)), T(s.uniform(-5, 5)));
    const PitchCommand<T> cmd{d.collective + T(s.uniform(-0.15, 0.15)), d.az0 + T(s.uniform(-0.15, 0.15)),
                              d.az90 + T(s.uniform(-0.15, 0.15))};
    const PlatePose<T> seed{x.h + T(1e-4), x.alpha - T(1e-3), x.beta + T(1e-3)};
    const T az = T(s.uniform(-kPi, kPi));
    // A rotor turning clockwise (negative rate) on every other sample.
    const T azd = T((i % 2 ? -1 : 1) * 5 * kPi);
    // Only inputs on which every call computes (a failing status could be an
    // early return that proves nothing about the computing path): checked
    // first outside the scope, redrawn otherwise.
    Outcome<T> pre;
    run_all(m, x, az, v, azd, cmd, seed, i < 5, r, pre);
    if (pre.n_failed > 0) {
      ++redrawn;
      --i;
      ASSERT_LT(redrawn, 1000) << list<T>(pre.failed, pre.n_failed);
      continue;
    }
    Outcome<T> o;
    std::size_t count;
    {
      NoAllocScope scope;
      run_all(m, x, az, v, azd, cmd, seed, i < 5, r, o);
      count = scope.count();
    }
    EXPECT_EQ(count, 0u) << s.note(i);
    EXPECT_EQ(o.n_failed, 0) << list<T>(o.failed, o.n_failed) << s.note(i);
    EXPECT_EQ(o.n_bad, 0) << list<T>(o.bad_output, o.n_bad) << s.note(i);
  }
}

}  // namespace

TEST(Realtime, NoHeapAllocationDouble) {
  for (const Rig& r : test::rigs()) {
    SCOPED_TRACE(r.name);
    no_allocation_in_any_call<double>(r, r.table1() ? 50 : 10);
  }
}
TEST(Realtime, NoHeapAllocationFloat) {
  for (const Rig& r : test::rigs()) {
    SCOPED_TRACE(r.name);
    no_allocation_in_any_call<float>(r, r.table1() ? 50 : 10);
  }
}

TEST(Realtime, BuildModelAllocatesNothing) {
  const BasicParams<float> pf = test::rigs().back().p.cast<float>();
  Model<float> mf{ModelNoInit{}};
  Model<double> md{ModelNoInit{}};
  std::size_t count;
  bool ok;
  {
    NoAllocScope scope;
    ok = build_model(pf, mf).ok() && build_model(test::rigs().back().p, md).ok();
    count = scope.count();
  }
  EXPECT_TRUE(ok);
  EXPECT_EQ(count, 0u);
}

TEST(Realtime, AllocationCounterSeesAllocations) {
  // The counter itself works (otherwise the tests above prove nothing).
  std::size_t count;
  {
    NoAllocScope scope;
    std::vector<int>* v = new std::vector<int>(100);
    delete v;
    count = scope.count();
  }
  EXPECT_GE(count, 2u);
  // C allocations too (Eigen's aligned_malloc, libc): volatile so that the
  // compiler cannot drop the pair.
  {
    NoAllocScope scope;
    void* volatile p = std::malloc(24);
    std::free(p);
    void* volatile q = std::calloc(3, 8);
    q = std::realloc(q, 4096);
    std::free(q);
    count = scope.count();
  }
  EXPECT_GE(count, 3u);
}

namespace {

// The same calls in float and double over a mechanism's working region.
// Angles (servo, pose, blade pitch) agree to `angle_tol` rad and h to
// angle_tol of the shortest rod (float eps 6e-8 times condition numbers of
// order 10-100); Jacobians and biases to 1e-4 relative to their largest
// entry. Measured worst printed.
void float_agrees_with_double(const Rig& rig, int samples, double angle_tol, const test::PoseBox& box) {
  const Model<double>& md = rig.m;
  const Model<float> mf = md.cast<float>();
  const double l = md.scale_rod, r = md.scale_plate;
  Sweep s(52);
  double worst_angle = 0, worst_h = 0, worst_rel = 0;
  auto angle = [&](double a, float b, const std::string& what, int i) {
    worst_angle = std::max(worst_angle, std::abs(a - double(b)));
    EXPECT_LE(std::abs(a - double(b)), angle_tol) << what << " " << s.note(i);
  };
  auto height = [&](double a, float b, const std::string& what, int i) {
    worst_h = std::max(worst_h, std::abs(a - double(b)) / l);
    EXPECT_LE(std::abs(a - double(b)), angle_tol * l) << what << " " << s.note(i);
  };
  auto matrix = [&](const auto& a, const auto& b, const std::string& what, int i) {
    const double e = (a - b.template cast<double>()).cwiseAbs().maxCoeff() / std::max(a.cwiseAbs().maxCoeff(), 1.0);
    worst_rel = std::max(worst_rel, e);
    EXPECT_LE(e, 1e-4) << what << " " << s.note(i);
  };
  const PitchCommand<double> d = design_command(md);
  int used = 0;
  for (int i = 0; used < samples && i < 20 * samples; ++i) {
    const PlatePose<double> xd = test::random_pose(s, box);
    const PlatePose<float> xf{float(xd.h), float(xd.alpha), float(xd.beta)};
    const double az = s.uniform(-kPi, kPi);
    const Vec3<double> v(s.uniform(-0.1, 0.1), s.uniform(-5, 5), s.uniform(-5, 5));
    const Vec3<float> vf = v.cast<float>();
    ServoAngles<double> pd;
    ServoAngles<float> pf;
    BladePitch<double> bd0;
    if (!servo_angles(md, xd, pd) || !blade_pitch(md, xd, az, Closure::exact, bd0)) continue;
    // Away from the arms' dead points (|arm/rod cosine| >= 0.2, as the
    // finite-difference tests): there the bias amplifies rounding by 1/c^3.
    double c = 1;
    for (int k = 0; k < rig.n(); ++k) c = std::min(c, std::abs(rig.ref.arm_cos(k, xd.h, xd.alpha, xd.beta, pd[k])));
    if (c < 0.2) continue;
    ++used;
    ASSERT_TRUE(servo_angles(mf, xf, pf).ok()) << s.note(i);
    for (int k = 0; k < rig.n(); ++k) angle(pd[k], pf[k], "servo_angles", i);
    ServoJacobian<double> Jd;
    ServoJacobian<float> Jf;
    ASSERT_TRUE(servo_jacobian(md, xd, pd, Jd).ok());
    ASSERT_TRUE(servo_jacobian(mf, xf, pf, Jf).ok());
    Jd.col(0) *= r;  // compare per plate radius of travel
    Jf.col(0) *= float(r);
    matrix(Jd, Jf, "servo_jacobian", i);
    ServoVector<double> xid;
    ServoVector<float> xif;
    ASSERT_TRUE(servo_bias(md, xd, pd, v, xid).ok());
    ASSERT_TRUE(servo_bias(mf, xf, pf, vf, xif).ok());
    matrix(xid, xif, "servo_bias", i);
    for (Closure var : {Closure::exact, Closure::paper}) {
      if (var == Closure::paper && !md.rotor.paper_topology) continue;
      BladePitch<double> bd;
      BladePitch<float> bf;
      ASSERT_TRUE(blade_pitch(md, xd, az, var, bd).ok());
      ASSERT_TRUE(blade_pitch(mf, xf, float(az), var, bf).ok()) << s.note(i);
      for (int k = 0; k < rig.blades(); ++k) angle(bd[k], bf[k], "blade_pitch", i);
      RotorJacobian<double> JRd;
      RotorJacobian<float> JRf;
      ASSERT_TRUE(rotor_jacobian(md, xd, az, var, JRd).ok());
      ASSERT_TRUE(rotor_jacobian(mf, xf, float(az), var, JRf).ok());
      JRd.col(0) *= r;
      JRf.col(0) *= float(r);
      matrix(JRd, JRf, "rotor_jacobian", i);
      BladeVector<double> xiRd;
      BladeVector<float> xiRf;
      ASSERT_TRUE(rotor_bias(md, xd, az, var, v, -5 * kPi, xiRd).ok());
      ASSERT_TRUE(rotor_bias(mf, xf, float(az), var, vf, float(-5 * kPi), xiRf).ok());
      matrix(xiRd, xiRf, "rotor_bias", i);
      const PitchCommand<double> cd{d.collective + s.uniform(-0.15, 0.15), d.az0 + s.uniform(-0.15, 0.15),
                                    d.az90 + s.uniform(-0.15, 0.15)};
      const PitchCommand<float> cf{float(cd.collective), float(cd.az0), float(cd.az90)};
      PlatePose<double> yd;
      PlatePose<float> yf;
      ServoAngles<double> md_phi;
      ServoAngles<float> mf_phi;
      const Status<double> sd = mix(md, cd, var, md_phi, &yd);
      const Status<float> sf = mix(mf, cf, var, mf_phi, &yf);
      if (sd.ok() && sf.ok()) {
        height(yd.h, yf.h, "plate_pose h", i);
        angle(yd.alpha, yf.alpha, "plate_pose alpha", i);
        angle(yd.beta, yf.beta, "plate_pose beta", i);
        for (int k = 0; k < rig.n(); ++k) angle(md_phi[k], mf_phi[k], "mix", i);
      } else {
        // Only at the edge of a limit may the two disagree.
        EXPECT_EQ(sd.error == Error::none || sd.error == Error::servo_travel_exceeded,
                  sf.error == Error::none || sf.error == Error::servo_travel_exceeded)
            << sd << " vs " << sf << " " << s.note(i);
      }
    }
    // Direct kinematics: tracking from a nearby seed and continuation.
    PlatePose<double> td, dd;
    PlatePose<float> tf, df;
    const PlatePose<double> seed{xd.h + 1e-4, xd.alpha - 1e-3, xd.beta + 1e-3};
    ASSERT_TRUE(track_pose(md, pd, seed, td).ok());
    const Status<float> stf = track_pose(mf, pf, PlatePose<float>{float(seed.h), float(seed.alpha), float(seed.beta)}, tf);
    ASSERT_TRUE(stf.ok()) << stf << " " << s.note(i);
    ASSERT_TRUE(direct_kinematics(md, pd, dd).ok());
    const Status<float> sdf = direct_kinematics(mf, pf, df);
    ASSERT_TRUE(sdf.ok()) << sdf << " " << s.note(i);
    for (const auto& [a, b] : {std::pair{td, tf}, std::pair{dd, df}}) {
      height(a.h, b.h, "direct h", i);
      angle(a.alpha, b.alpha, "direct alpha", i);
      angle(a.beta, b.beta, "direct beta", i);
    }
    if (used < 5) {
      AssemblyModes<double> ad;
      AssemblyModes<float> af;
      ASSERT_TRUE(assembly_modes(md, pd, ad).ok());
      ASSERT_TRUE(assembly_modes(mf, pf, af).ok());
      EXPECT_EQ(ad.count, af.count) << s.note(i);
      ASSERT_TRUE(ad.working_first && af.working_first) << s.note(i);
      height(ad.mode[0].h, af.mode[0].h, "assembly_modes[0] h", i);
      angle(ad.mode[0].alpha, af.mode[0].alpha, "assembly_modes[0] alpha", i);
      angle(ad.mode[0].beta, af.mode[0].beta, "assembly_modes[0] beta", i);
    }
  }
  EXPECT_EQ(used, samples);
  std::cout << "[ measured ] " << rig.name << ": float vs double: worst angle " << worst_angle << " rad, worst h "
            << worst_h << " of the shortest rod, worst Jacobian/bias (relative) " << worst_rel << "\n";
}

}  // namespace

TEST(Realtime, FloatAssemblyModesOfFourServosIncludeTheWorkingMode) {
  // The minimal case of FloatAgreesWithDoubleGeneral's assembly-mode
  // failures on 4-servo mechanisms: h4-90 in float, consistent servo angles
  // (servo_angles of a pose). assembly_modes lists no mode at all (13 of 173
  // random poses of 60 % of its box do this, h4-45 5 of 173), although
  // direct_kinematics finds the pose and the plate binds by float rounding
  // only. assembly_modes.cpp keeps a mode of servos 1-3 when servo 4's rod
  // closes to 1e-7 of the shortest rod (6e-9 m here), below what the float
  // model's rounded geometry and angles allow (measured up to 1.6e-8 m).
  Params p;
  ASSERT_TRUE(mechanism_template("h4-90", p));
  const Model<float> m(p);
  const PlatePose<float> x{0.00483977934f, -0.0508965403f, 0.134722233f};
  ServoAngles<float> phi;
  ASSERT_TRUE(servo_angles(m, x, phi).ok());
  PlatePose<float> dk;
  ASSERT_TRUE(direct_kinematics(m, phi, dk).ok());
  EXPECT_LE(binding(m, dk, phi), 2e-8f);
  AssemblyModes<float> am;
  ASSERT_TRUE(assembly_modes(m, phi, am).ok());
  EXPECT_GE(am.count, 1);
  EXPECT_TRUE(am.working_first);
}

TEST(Realtime, FloatAgreesWithDoubleTable1) {
  // Table 1 over the paper's working region: 1e-5 rad, as before.
  float_agrees_with_double(test::rigs().front(), 500, 1e-5, {8e-3, 0.2});
}

TEST(Realtime, FloatAgreesWithDoubleGeneral) {
  // Every other mechanism over 60 % of its box: 3e-5 rad (the general
  // mixer's Newton and the tilted axes add a few float roundings).
  for (const Rig& r : test::rigs()) {
    if (r.table1()) continue;
    SCOPED_TRACE(r.name);
    float_agrees_with_double(r, 40, 3e-5, test::pose_box(r.p, 0.6));
  }
}

namespace {

// Inputs for the fuzz: ordinary values at several scales and the extremes.
template <class T>
struct Pool {
  std::vector<T> v;
  Pool() {
    using L = std::numeric_limits<T>;
    for (T x : {T(0), L::denorm_min(), L::min(), T(1e-30), T(1e-8), T(1e-3), T(0.05), T(0.3), T(1), T(3.2),
                T(100), T(1e6), T(1e30), L::max(), L::infinity(), L::quiet_NaN()}) {
      v.push_back(x);
      v.push_back(-x);
    }
  }
  T draw(Sweep& s, double normal_scale) {
    // Half of the draws ordinary values, half from the pool.
    if (s.uniform(0, 1) < 0.5) return T(s.uniform(-normal_scale, normal_scale));
    return v[std::size_t(s.uniform(0, double(v.size()) - 1e-9))];
  }
};

template <class T>
void fuzz(const Params& p, int draws, std::uint64_t seed) {
  // `draws` draws of every input (pose, azimuth, rates, command, seed) half
  // ordinary, half from the extreme pool; the heavy calls on every 20th.
  // Violations are gathered per call, each reported once with its first
  // sample (replayable with the seed) and the inputs that produced it.
  const Model<T> m(p);
  Pool<T> pool;
  Sweep s(seed);
  int ok = 0, calls = 0;
  std::map<std::string, std::pair<int, std::string>> violations;  // call -> (count, first example)
  std::size_t allocations = 0;
  Results<T> r;
  for (int i = 0; i < draws; ++i) {
    const PlatePose<T> x{pool.draw(s, 0.01), pool.draw(s, 0.3), pool.draw(s, 0.3)};
    const Vec3<T> v(pool.draw(s, 0.1), pool.draw(s, 5), pool.draw(s, 5));
    const T az = pool.draw(s, 3.2), azd = pool.draw(s, 20);
    const PitchCommand<T> cmd{pool.draw(s, 0.3), pool.draw(s, 0.3), pool.draw(s, 0.3)};
    const PlatePose<T> sd{pool.draw(s, 0.01), pool.draw(s, 0.3), pool.draw(s, 0.3)};
    Outcome<T> o;
    {
      NoAllocScope scope;
      run_all(m, x, az, v, azd, cmd, sd, i % 20 == 0, r, o);
      allocations += scope.count();
    }
    ok += o.ok;
    calls += o.calls;
    for (int k = 0; k < o.n_bad; ++k) {
      auto& e = violations[o.bad_output[k]];
      if (e.first++ == 0) {
        std::ostringstream os;
        os << "x (" << x.h << ", " << x.alpha << ", " << x.beta << "), azimuth " << az << ", rates ("
           << v.transpose() << "), azimuth rate " << azd << ", " << s.note(i);
        e.second = os.str();
      }
    }
  }
  for (const auto& [call, e] : violations)
    ADD_FAILURE() << call << ": ok status with a non-finite output in " << e.first << " of " << draws
                  << " draws; first: " << e.second;
  EXPECT_EQ(allocations, 0u) << "allocations on extreme inputs";
  // The fuzz must exercise both outcomes.
  EXPECT_GT(ok, calls / 20);
  EXPECT_LT(ok, calls);
  std::cout << "[ measured ] fuzz (" << (std::is_same_v<T, double> ? "double" : "float") << "): " << calls
            << " calls, " << ok << " ok, " << violations.size() << " calls with non-finite outputs behind ok\n";
}

}  // namespace

TEST(Realtime, FuzzNeverReturnsNonFiniteBehindOk) { fuzz<double>(Params{}, 4000, 53); }
TEST(Realtime, FuzzNeverReturnsNonFiniteBehindOkFloat) { fuzz<float>(Params{}, 4000, 54); }
TEST(Realtime, FuzzNeverReturnsNonFiniteBehindOkGeneral) {
  // A 4-servo template, a driver ring with 5 blades and two random mechanisms.
  for (const char* name : {"h4-90", "h3-90"}) {
    Params p;
    ASSERT_TRUE(mechanism_template(name, p));
    SCOPED_TRACE(name);
    fuzz<double>(p, 1000, 55);
    fuzz<float>(p, 1000, 56);
  }
  for (int k : {1, 2}) {
    const Rig& r = test::rigs()[test::rigs().size() - k];
    SCOPED_TRACE(r.name);
    fuzz<double>(r.p, 1000, 57);
    fuzz<float>(r.p, 1000, 58);
  }
}
