// Real-time guarantees of the core: no heap allocation in any call (double and
// float), float agreeing with double, and no NaN/inf behind an ok status for
// random and extreme inputs.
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
#include "support/test_util.hpp"
#include "swashplate/core/constants.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/plate_kinematics.hpp"
#include "swashplate/core/rotor_kinematics.hpp"

using namespace swashplate;
using swashplate::test::NoAllocScope;
using swashplate::test::Sweep;
using swashplate::kPi;

namespace {


template <class T>
PoseTrig<T> trig_of(const PlatePose<T>& x) {
  return {x.h, std::cos(x.alpha), std::sin(x.alpha), std::cos(x.beta), std::sin(x.beta)};
}

template <class T>
bool finite(const PlatePose<T>& x) {
  return std::isfinite(x.h) && std::isfinite(x.alpha) && std::isfinite(x.beta);
}
template <class M>
bool finite(const Eigen::MatrixBase<M>& m) {
  return m.allFinite();
}
template <class T>
bool finite(const BladePitch<T>& b) {
  return std::isfinite(b.b1) && std::isfinite(b.b2);
}

// Every real-time entry point once, with its outputs. `fails` collects the
// name of each call whose status is ok but whose output is not finite; the
// statuses are kept so a caller can also require success.
template <class T>
struct Outcome {
  int ok = 0, calls = 0;
  const char* bad_output[32] = {};
  int n_bad = 0;
  const char* failed[32] = {};
  int n_failed = 0;
  void note(const char* name, const Status<T>& s, bool outputs_finite) {
    ++calls;
    if (s.ok()) {
      ++ok;
      if (!outputs_finite && n_bad < 32) bad_output[n_bad++] = name;
    } else if (n_failed < 32) {
      failed[n_failed++] = name;
    }
  }
};

template <class T>
struct Results {
  ServoAngles<T> phi;
  Mat3<T> J;
  Vec3<T> xi, xd, xd2, xdd;
  BladePitch<T> pitch[2];
  Mat24<T> JR[2];
  Vec2<T> xiR[2];
  PlatePose<T> pose_cmd[2], tracked, dk;
  ServoAngles<T> mixed[2];
  AssemblyModes<T> modes;
};

// Calls everything at (x, azimuth, rates, command, seed). No gtest macro (they
// may allocate) and no allocation of its own: safe inside NoAllocScope.
template <class T>
void run_all(const Model<T>& m, const PlatePose<T>& x, T az, const Vec3<T>& v, T azd, const PitchCommand<T>& cmd,
             const PlatePose<T>& seed, bool with_modes, Results<T>& r, Outcome<T>& o) noexcept {
  Status<T> s = servo_angles(m, x, r.phi);
  o.note("servo_angles", s, finite(r.phi.phi));
  const bool have_phi = s.ok();
  s = servo_angles(m, trig_of(x), r.phi);
  o.note("servo_angles(trig)", s, finite(r.phi.phi));
  s = nr_jacobian(m, x, r.phi, r.J);
  o.note("nr_jacobian", s, finite(r.J));
  s = nr_bias(m, x, r.phi, v, r.xi);
  o.note("nr_bias", s, finite(r.xi));
  NrLoops<T> L;
  evaluate_loops(m, trig_of(x), r.phi, L);
  const Vec3<T> phid = have_phi ? Vec3<T>(r.J * v) : v;
  s = nr_pose_rates(L, phid, r.xd);
  o.note("nr_pose_rates", s, finite(r.xd));
  s = nr_pose_accelerations(L, phid, v, r.xd2, r.xdd);
  o.note("nr_pose_accelerations", s, finite(r.xd2) && finite(r.xdd));
  const Variant vs[2] = {Variant::exact, Variant::paper};
  for (int k = 0; k < 2; ++k) {
    s = blade_pitch(m, x, az, vs[k], r.pitch[k]);
    o.note(k ? "blade_pitch(paper)" : "blade_pitch(exact)", s, finite(r.pitch[k]));
    s = rotor_jacobian(m, x, az, vs[k], r.JR[k]);
    o.note(k ? "rotor_jacobian(paper)" : "rotor_jacobian(exact)", s, finite(r.JR[k]));
    s = rotor_bias(m, x, az, vs[k], v, azd, r.xiR[k]);
    o.note(k ? "rotor_bias(paper)" : "rotor_bias(exact)", s, finite(r.xiR[k]));
    s = plate_pose(m, cmd, vs[k], r.pose_cmd[k]);
    o.note(k ? "plate_pose(paper)" : "plate_pose(exact)", s, finite(r.pose_cmd[k]));
    s = mix(m, cmd, vs[k], r.mixed[k]);
    o.note(k ? "mix(paper)" : "mix(exact)", s, finite(r.mixed[k].phi));
  }
  s = track_pose(m, r.phi, seed, r.tracked);
  o.note("track_pose", s, finite(r.tracked));
  s = direct_kinematics(m, r.phi, r.dk);
  o.note("direct_kinematics", s, finite(r.dk));
  if (with_modes) {
    s = assembly_modes(m, r.phi, r.modes);
    bool f = r.modes.count >= 0 && r.modes.count <= AssemblyModes<T>::capacity;
    for (int k = 0; f && k < r.modes.count; ++k) f = finite(r.modes.mode[k]);
    o.note("assembly_modes", s, f);
  }
}

template <class T>
std::string list(const char* const* names, int n) {
  std::string s;
  for (int i = 0; i < n; ++i) s += std::string(names[i]) + " ";
  return s;
}

template <class T>
void no_allocation_in_any_call() {
  const Model<T> m;
  Sweep s(51);
  Results<T> r;
  // Warm-up outside the scope (first calls may initialise libm/Eigen statics).
  Outcome<T> warm;
  run_all(m, PlatePose<T>{}, T(0), Vec3<T>(T(0), T(0), T(0)), T(0), PitchCommand<T>{}, PlatePose<T>{}, true, r, warm);
  int redrawn = 0;
  for (int i = 0; i < 50; ++i) {
    const PlatePose<double> xd = test::random_pose(s, 8e-3, 0.2, 0.2);
    const PlatePose<T> x{T(xd.h), T(xd.alpha), T(xd.beta)};
    const Vec3<T> v(T(s.uniform(-0.1, 0.1)), T(s.uniform(-5, 5)), T(s.uniform(-5, 5)));
    const PitchCommand<T> cmd{T(s.uniform(-0.2, 0.2)), T(s.uniform(-0.2, 0.2)), T(s.uniform(-0.2, 0.2))};
    const PlatePose<T> seed{x.h + T(1e-4), x.alpha - T(1e-3), x.beta + T(1e-3)};
    const T az = T(s.uniform(-kPi, kPi));
    // Only inputs on which every call computes (a failing status could be an
    // early return that proves nothing about the computing path): checked
    // first outside the scope, redrawn otherwise.
    Outcome<T> pre;
    run_all(m, x, az, v, T(5 * kPi), cmd, seed, i < 10, r, pre);
    if (pre.n_failed > 0) {
      ++redrawn;
      --i;
      ASSERT_LT(redrawn, 500) << list<T>(pre.failed, pre.n_failed);
      continue;
    }
    Outcome<T> o;
    std::size_t count;
    {
      NoAllocScope scope;
      run_all(m, x, az, v, T(5 * kPi), cmd, seed, i < 10, r, o);
      count = scope.count();
    }
    EXPECT_EQ(count, 0u) << s.note(i);
    EXPECT_EQ(o.n_failed, 0) << list<T>(o.failed, o.n_failed) << s.note(i);
    EXPECT_EQ(o.n_bad, 0) << list<T>(o.bad_output, o.n_bad) << s.note(i);
  }
}

}  // namespace

TEST(Realtime, NoHeapAllocationDouble) { no_allocation_in_any_call<double>(); }
TEST(Realtime, NoHeapAllocationFloat) { no_allocation_in_any_call<float>(); }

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

TEST(Realtime, FloatAgreesWithDouble) {
  // The same calls in float and double over the paper's working region.
  // Angles (servo, pose, blade pitch) agree to 1e-5 rad and h to 1e-5 * l_BC
  // (float eps 6e-8 times condition numbers of order 10-100); Jacobians and
  // biases to 1e-4 relative to their largest entry. Measured worst printed.
  const Model<double> md;
  const Model<float> mf = md.cast<float>();
  Sweep s(52);
  double worst_angle = 0, worst_h = 0, worst_rel = 0;
  auto angle = [&](double a, float b, const std::string& what, int i) {
    worst_angle = std::max(worst_angle, std::abs(a - double(b)));
    EXPECT_LE(std::abs(a - double(b)), 1e-5) << what << " " << s.note(i);
  };
  auto height = [&](double a, float b, const std::string& what, int i) {
    worst_h = std::max(worst_h, std::abs(a - double(b)) / md.l_BC);
    EXPECT_LE(std::abs(a - double(b)), 1e-5 * md.l_BC) << what << " " << s.note(i);
  };
  auto matrix = [&](const auto& a, const auto& b, const std::string& what, int i) {
    const double e = (a - b.template cast<double>()).cwiseAbs().maxCoeff() / std::max(a.cwiseAbs().maxCoeff(), 1.0);
    worst_rel = std::max(worst_rel, e);
    EXPECT_LE(e, 1e-4) << what << " " << s.note(i);
  };
  for (int i = 0; i < 500; ++i) {
    const PlatePose<double> xd = test::random_pose(s, 8e-3, 0.2, 0.2);
    const PlatePose<float> xf{float(xd.h), float(xd.alpha), float(xd.beta)};
    const double az = s.uniform(-kPi, kPi);
    const Vec3<double> v(s.uniform(-0.1, 0.1), s.uniform(-5, 5), s.uniform(-5, 5));
    const Vec3<float> vf = v.cast<float>();
    ServoAngles<double> pd;
    ServoAngles<float> pf;
    ASSERT_TRUE(servo_angles(md, xd, pd).ok()) << s.note(i);
    ASSERT_TRUE(servo_angles(mf, xf, pf).ok()) << s.note(i);
    for (int k = 0; k < 3; ++k) angle(pd[k], pf[k], "servo_angles", i);
    Mat3<double> Jd;
    Mat3<float> Jf;
    ASSERT_TRUE(nr_jacobian(md, xd, pd, Jd).ok());
    ASSERT_TRUE(nr_jacobian(mf, xf, pf, Jf).ok());
    Jd.col(0) *= md.r;  // compare per r of travel
    Jf.col(0) *= mf.r;
    matrix(Jd, Jf, "nr_jacobian", i);
    Vec3<double> xid;
    Vec3<float> xif;
    ASSERT_TRUE(nr_bias(md, xd, pd, v, xid).ok());
    ASSERT_TRUE(nr_bias(mf, xf, pf, vf, xif).ok());
    matrix(xid, xif, "nr_bias", i);
    for (Variant var : {Variant::exact, Variant::paper}) {
      BladePitch<double> bd;
      BladePitch<float> bf;
      ASSERT_TRUE(blade_pitch(md, xd, az, var, bd).ok());
      ASSERT_TRUE(blade_pitch(mf, xf, float(az), var, bf).ok());
      angle(bd.b1, bf.b1, "blade_pitch b1", i);
      angle(bd.b2, bf.b2, "blade_pitch b2", i);
      Mat24<double> JRd;
      Mat24<float> JRf;
      ASSERT_TRUE(rotor_jacobian(md, xd, az, var, JRd).ok());
      ASSERT_TRUE(rotor_jacobian(mf, xf, float(az), var, JRf).ok());
      JRd.col(0) *= md.r_R;
      JRf.col(0) *= mf.r_R;
      matrix(JRd, JRf, "rotor_jacobian", i);
      Vec2<double> xiRd;
      Vec2<float> xiRf;
      ASSERT_TRUE(rotor_bias(md, xd, az, var, v, 5 * kPi, xiRd).ok());
      ASSERT_TRUE(rotor_bias(mf, xf, float(az), var, vf, float(5 * kPi), xiRf).ok());
      matrix(xiRd, xiRf, "rotor_bias", i);
      const PitchCommand<double> cd{s.uniform(-0.15, 0.15), s.uniform(-0.15, 0.15), s.uniform(-0.15, 0.15)};
      const PitchCommand<float> cf{float(cd.collective), float(cd.az0), float(cd.az90)};
      PlatePose<double> yd;
      PlatePose<float> yf;
      ServoAngles<double> md_phi;
      ServoAngles<float> mf_phi;
      const Status<double> sd = mix(md, cd, var, md_phi, &yd);
      const Status<float> sf = mix(mf, cf, var, mf_phi, &yf);
      ASSERT_EQ(sd.ok(), sf.ok()) << s.note(i);
      if (sd.ok()) {
        height(yd.h, yf.h, "plate_pose h", i);
        angle(yd.alpha, yf.alpha, "plate_pose alpha", i);
        angle(yd.beta, yf.beta, "plate_pose beta", i);
        for (int k = 0; k < 3; ++k) angle(md_phi[k], mf_phi[k], "mix", i);
      }
    }
    // Direct kinematics: tracking from a nearby seed and continuation.
    PlatePose<double> td, dd;
    PlatePose<float> tf, df;
    const PlatePose<double> seed{xd.h + 1e-4, xd.alpha - 1e-3, xd.beta + 1e-3};
    ASSERT_TRUE(track_pose(md, pd, seed, td).ok());
    const Status<float> stf =
        track_pose(mf, pf, PlatePose<float>{float(seed.h), float(seed.alpha), float(seed.beta)}, tf);
    ASSERT_TRUE(stf.ok()) << stf << " " << s.note(i);
    ASSERT_TRUE(direct_kinematics(md, pd, dd).ok());
    const Status<float> sdf = direct_kinematics(mf, pf, df);
    ASSERT_TRUE(sdf.ok()) << sdf << " " << s.note(i);
    for (const auto& [a, b] : {std::pair{td, tf}, std::pair{dd, df}}) {
      height(a.h, b.h, "direct h", i);
      angle(a.alpha, b.alpha, "direct alpha", i);
      angle(a.beta, b.beta, "direct beta", i);
    }
    if (i < 20) {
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
  RecordProperty("float_vs_double_worst_angle_rad", std::to_string(worst_angle));
  std::cout << "[ measured ] float vs double: worst angle " << worst_angle << " rad, worst h " << worst_h
            << " l_BC, worst Jacobian/bias (relative) " << worst_rel << "\n";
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
void fuzz() {
  // 4000 draws of every input (pose, azimuth, rates, command, seed) half
  // ordinary, half from the extreme pool; assembly_modes on every 20th.
  // Violations are gathered per call, each reported once with its first
  // sample (replayable with the seed) and the inputs that produced it.
  const Model<T> m;
  Pool<T> pool;
  Sweep s(std::is_same_v<T, double> ? 53 : 54);
  int ok = 0, calls = 0;
  std::map<std::string, std::pair<int, std::string>> violations;  // call -> (count, first example)
  std::size_t allocations = 0;
  Results<T> r;
  for (int i = 0; i < 4000; ++i) {
    const PlatePose<T> x{pool.draw(s, 0.01), pool.draw(s, 0.3), pool.draw(s, 0.3)};
    const Vec3<T> v(pool.draw(s, 0.1), pool.draw(s, 5), pool.draw(s, 5));
    const T az = pool.draw(s, 3.2), azd = pool.draw(s, 20);
    const PitchCommand<T> cmd{pool.draw(s, 0.3), pool.draw(s, 0.3), pool.draw(s, 0.3)};
    const PlatePose<T> seed{pool.draw(s, 0.01), pool.draw(s, 0.3), pool.draw(s, 0.3)};
    Outcome<T> o;
    {
      NoAllocScope scope;
      run_all(m, x, az, v, azd, cmd, seed, i % 20 == 0, r, o);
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
    ADD_FAILURE() << call << ": ok status with a non-finite output in " << e.first << " of 4000 draws; first: "
                  << e.second;
  EXPECT_EQ(allocations, 0u) << "allocations on extreme inputs";
  // The fuzz must exercise both outcomes.
  EXPECT_GT(ok, calls / 20);
  EXPECT_LT(ok, calls);
  std::cout << "[ measured ] fuzz (" << (std::is_same_v<T, double> ? "double" : "float") << "): " << calls
            << " calls, " << ok << " ok, " << violations.size() << " calls with non-finite outputs behind ok\n";
}

}  // namespace

TEST(Realtime, FuzzNeverReturnsNonFiniteBehindOk) { fuzz<double>(); }
TEST(Realtime, FuzzNeverReturnsNonFiniteBehindOkFloat) { fuzz<float>(); }
