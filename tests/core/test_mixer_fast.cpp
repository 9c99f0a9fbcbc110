// The mixer's fast paths (src/core/mixer_fast.hpp, docs/model.md eq. 4.7-4.11)
// against the general Newton they fall back to (detail::mixer_pose with
// fast_path = false: the mixer as it was before the fast paths), on every
// template and the random mechanisms of support/random_mechanism.hpp:
//  - three-point command: the same pose (<= 1e-12 rad) and, everywhere, the
//    same status, index and amount; the fast path taken on the whole
//    envelope of the templates, the general Newton outside the domain, on
//    the other branch, at the edge of reach;
//  - first-harmonic command: the same pose (<= 1e-12 rad);
//  - the partials the fast paths use, against central differences of the
//    same closures.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "../../src/core/mixer_detail.hpp"
#include "../../src/core/mixer_fast.hpp"
#include "support/random_mechanism.hpp"
#include "support/test_util.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/rotor_kinematics.hpp"

using namespace swashplate;
using swashplate::test::Rig;
using swashplate::test::Sweep;

namespace {

constexpr double kHalfTurn = test::kRefPi;
constexpr double kDegree = kHalfTurn / 180;

const std::vector<Rig>& rigs() { return test::rigs(); }

double pose_difference(const Model<double>& m, const PlatePose<double>& a, const PlatePose<double>& b) {
  return std::max({std::abs(a.h - b.h) / m.scale_rod, std::abs(a.alpha - b.alpha), std::abs(a.beta - b.beta)});
}

double design_pitch(const Model<double>& m) {
  double t = 0;
  EXPECT_TRUE(level_pitch(m, 0.0, t).ok());
  return t;
}

// The same status: error, index and amount (bit for bit: the fallback is the general Newton itself).
void expect_same_status(const Status<double>& a, const Status<double>& b, const std::string& note) {
  EXPECT_EQ(a.error, b.error) << note;
  EXPECT_EQ(a.index, b.index) << note;
  if (!(std::isnan(a.amount) && std::isnan(b.amount))) EXPECT_EQ(a.amount, b.amount) << note;
}

// The envelope: collective theta_d + [-12, 12] deg in 2 deg steps, cyclic 0..12 deg in 3 deg steps, 12 directions.
template <class F>
void envelope(double theta_d, F&& f) {
  for (int ic = -6; ic <= 6; ++ic)
    for (int ir = 0; ir <= 4; ++ir)
      for (int id = 0; id < 12; ++id) {
        const double col = theta_d + 2 * ic * kDegree, cyc = 3 * ir * kDegree, dir = 30 * id * kDegree;
        f(col, cyc * std::cos(dir), cyc * std::sin(dir));
      }
}

}  // namespace

TEST(MixerFast, ThreePointEqualsTheGeneralNewtonOnTheEnvelope) {
  // Every mechanism, 780 commands of the envelope. Measured: worst 3e-15
  // rad (templates) and 5e-14 (random mechanisms), every command on the
  // fast path. The bound 1e-12 rad is the mixer's stated agreement.
  for (const Rig& r : rigs()) {
    SCOPED_TRACE(r.name);
    const double td = design_pitch(r.m);
    if (r.m.rotor.separable) {
      // Table 1 and its kin keep the closed form (4.3-4.4): no Newton at all.
      PlatePose<double> x;
      detail::MixerPath path = detail::MixerPath::general;
      ASSERT_TRUE(detail::mixer_pose(r.m, PitchCommand<double>{td, td + 0.1, td - 0.1}, x, true, &path));
      EXPECT_EQ(path, detail::MixerPath::closed_form);
      continue;
    }
    double worst = 0;
    int n = 0, fast = 0, ok = 0;
    envelope(td, [&](double col, double cx, double cy) {
      const PitchCommand<double> cmd{col, col + cx, col + cy};
      PlatePose<double> a, b;
      detail::MixerPath path;
      const Status<double> sa = detail::mixer_pose(r.m, cmd, a, true, &path);
      const Status<double> sb = detail::mixer_pose(r.m, cmd, b, false);
      ++n;
      fast += path == detail::MixerPath::fast;
      expect_same_status(sa, sb, "command " + std::to_string(col) + " " + std::to_string(cx) + " " + std::to_string(cy));
      if (!sa || !sb) return;
      ++ok;
      const double e = pose_difference(r.m, a, b);
      worst = std::max(worst, e);
      EXPECT_LE(e, 1e-12) << col << " " << cx << " " << cy;
    });
    if (!r.random) EXPECT_EQ(fast, n) << "every template command of the envelope takes the fast path";
    EXPECT_GT(ok, n / 2);
    std::cout << "[ measured ] " << r.name << ": fast three-point vs general Newton worst " << worst << " rad over "
              << ok << " poses; fallback " << n - fast << " of " << n << " commands\n";
  }
}

TEST(MixerFast, ThreePointKeepsEveryStatusOverAWideBox) {
  // Commands of +-100 deg (far past the horns' dead points and the links'
  // reach) and +-40 deg: the fast path where it applies, the general Newton
  // elsewhere, and together exactly the general Newton's statuses, indices
  // and amounts, and its poses to 1e-12 rad.
  for (const Rig& r : rigs()) {
    if (r.m.rotor.separable) continue;
    SCOPED_TRACE(r.name);
    Sweep s(2311);
    int fast = 0, general = 0;
    for (int i = 0; i < 3000; ++i) {
      const double w = i % 2 ? 1.75 : 40 * kDegree;
      const PitchCommand<double> cmd{s.uniform(-w, w), s.uniform(-w, w), s.uniform(-w, w)};
      PlatePose<double> a, b;
      detail::MixerPath path;
      const Status<double> sa = detail::mixer_pose(r.m, cmd, a, true, &path);
      const Status<double> sb = detail::mixer_pose(r.m, cmd, b, false);
      fast += path == detail::MixerPath::fast;
      general += path == detail::MixerPath::general;
      expect_same_status(sa, sb, s.note(i));
      if (sa && sb) EXPECT_LE(pose_difference(r.m, a, b), 1e-12) << s.note(i);
    }
    EXPECT_GT(fast, 100);
    EXPECT_GT(general, 300);
  }
}

TEST(MixerFast, OutsideTheDomainTheGeneralNewtonAnswers) {
  // |theta_0| > 30 deg or a cyclic > 30 deg: always the general Newton.
  Params p;
  ASSERT_TRUE(mechanism_template("h3-120", p));
  const Model<double> m(p);
  const PitchCommand<double> cmds[] = {{31 * kDegree, 31 * kDegree, 31 * kDegree},
                                       {-31 * kDegree, -31 * kDegree, -31 * kDegree},
                                       {0, 22 * kDegree, 22 * kDegree},
                                       {0, -31 * kDegree, 0}};
  for (const PitchCommand<double>& c : cmds) {
    PlatePose<double> x;
    detail::MixerPath path;
    detail::mixer_pose(m, c, x, true, &path);
    EXPECT_EQ(path, detail::MixerPath::general);
  }
  // Just inside: the fast path.
  PlatePose<double> x;
  detail::MixerPath path;
  ASSERT_TRUE(detail::mixer_pose(m, PitchCommand<double>{29 * kDegree, 29 * kDegree, 29 * kDegree}, x, true, &path));
  EXPECT_EQ(path, detail::MixerPath::fast);
}

TEST(MixerFast, TheWorkingBranchTestIsTheClosuresOwn) {
  // The fast path's branch test, (p - d) . (s horn_u - c horn_w) signed by
  // the branch, against the closure's own test of eq. 3.5 (w . horn_u,
  // w . horn_w with w = Q - D + horn_par) at random horn pitches and ring
  // balls of every mechanism: the same answer wherever the sign is clear
  // (|a s - b c| above 1e-12 of its scale), both signs seen.
  for (const Rig& r : rigs()) {
    SCOPED_TRACE(r.name);
    const RotorModel<double>& q = r.m.rotor;
    Sweep s(4242);
    int on = 0, off = 0;
    for (int i = 0; i < 400; ++i) {
      const int j = i % 2;
      const double h = s.uniform(-0.01, 0.01), th = s.uniform(-kHalfTurn, kHalfTurn);
      const double c = std::cos(th), sn = std::sin(th);
      Vec3<double> p = q.cmd_horn_par[j] + c * q.cmd_horn_u[j] + sn * q.cmd_horn_w[j];
      p[1] += q.hub_height - h;
      const Vec3<double> d = Vec3<double>(s.uniform(-1, 1), s.uniform(-1, 1), s.uniform(-1, 1)).normalized() *
                             q.ring_ball.norm();
      const Vec3<double> D = geom::plate_centre(r.m, h) + d;
      const Vec3<double> w = geom::hub_centre(r.m) - D + q.cmd_horn_par[j];
      const double a = w.dot(q.cmd_horn_u[j]), b = w.dot(q.cmd_horn_w[j]);
      if (std::abs(a * sn - b * c) <= 1e-12 * w.norm() * q.cmd_horn_u[j].norm()) continue;
      const bool ref = detail::on_branch(a, b, c, sn, q.branch);
      EXPECT_EQ(detail::fastmix::horn_on_branch(q, j, p, d, c, sn), ref) << s.note(i);
      (ref ? on : off)++;
    }
    EXPECT_GT(on, 50);
    EXPECT_GT(off, 50);
  }
}

TEST(MixerFast, CommandsAtTheEdgeOfReach) {
  // Along rays of cyclic from the design command, the last reachable
  // command (bisected to 1e-10 rad on the general Newton's status) and
  // commands 1e-9 rad either side of it: the same statuses and amounts,
  // the same poses.
  for (const Rig& r : rigs()) {
    if (r.m.rotor.separable || r.random) continue;
    SCOPED_TRACE(r.name);
    const double td = design_pitch(r.m);
    for (int id = 0; id < 8; ++id) {
      const double dir = 45 * id * kDegree;
      auto cmd = [&](double c) { return PitchCommand<double>{td, td + c * std::cos(dir), td + c * std::sin(dir)}; };
      auto ok = [&](double c) {
        PlatePose<double> x;
        return detail::mixer_pose(r.m, cmd(c), x, false).ok();
      };
      double lo = 0, hi = 1.75;
      if (ok(hi)) continue;
      while (hi - lo > 1e-10) {
        const double mid = 0.5 * (lo + hi);
        (ok(mid) ? lo : hi) = mid;
      }
      for (double c : {lo - 1e-9, lo, hi, hi + 1e-9}) {
        PlatePose<double> a, b;
        const Status<double> sa = detail::mixer_pose(r.m, cmd(c), a, true);
        const Status<double> sb = detail::mixer_pose(r.m, cmd(c), b, false);
        expect_same_status(sa, sb, "cyclic " + std::to_string(c) + " direction " + std::to_string(id));
        if (sa && sb) EXPECT_LE(pose_difference(r.m, a, b), 1e-12);
      }
    }
  }
}

TEST(MixerFast, HarmonicEqualsTheGeneralNewton) {
  // First-harmonic commands of the envelope (collective theta_d +-12 deg,
  // cyclic <= 12 deg) on every mechanism: the fast path's pose equals the
  // general Newton's to 1e-12 rad (measured worst 3.5e-14; both solve the
  // same 24-sample equations, to round-off), with the same status.
  for (const Rig& r : rigs()) {
    SCOPED_TRACE(r.name);
    const double td = design_pitch(r.m);
    double worst = 0;
    int n = 0, fast = 0;
    for (int ic = -6; ic <= 6; ic += 3)
      for (int ir = 0; ir <= 4; ++ir)
        for (int id = 0; id < 12; id += 2) {
          const double cyc = 3 * ir * kDegree, dir = 30 * id * kDegree;
          const HarmonicCommand<double> cmd{td + 2 * ic * kDegree, cyc * std::cos(dir), cyc * std::sin(dir)};
          PlatePose<double> a, b;
          detail::MixerPath path;
          const Status<double> sa = detail::mixer_pose(r.m, cmd, a, true, &path);
          const Status<double> sb = detail::mixer_pose(r.m, cmd, b, false);
          ++n;
          fast += path == detail::MixerPath::fast;
          EXPECT_EQ(sa.error, sb.error);
          if (!sa || !sb) continue;
          const double e = pose_difference(r.m, a, b);
          worst = std::max(worst, e);
          EXPECT_LE(e, 1e-12);
        }
    if (!r.random) EXPECT_EQ(fast, n);
    std::cout << "[ measured ] " << r.name << ": fast harmonic vs general Newton worst " << worst << " rad; fallback "
              << n - fast << " of " << n << "\n";
  }
}

TEST(MixerFast, HarmonicOutsideTheDomainFallsBack) {
  Params p;
  ASSERT_TRUE(mechanism_template("h4-45", p));
  const Model<double> m(p);
  PlatePose<double> a, b;
  detail::MixerPath path;
  const HarmonicCommand<double> cmd{0.1, 25 * kDegree, 20 * kDegree};  // cyclic 32 deg
  const Status<double> sa = detail::mixer_pose(m, cmd, a, true, &path);
  const Status<double> sb = detail::mixer_pose(m, cmd, b, false);
  EXPECT_EQ(path, detail::MixerPath::general);
  EXPECT_EQ(sa.error, sb.error);
  if (sa) {
    EXPECT_EQ(a.h, b.h);
    EXPECT_EQ(a.alpha, b.alpha);
    EXPECT_EQ(a.beta, b.beta);
  }
}

TEST(MixerFast, ClosureRowPartialsMatchDifferences) {
  // f_j = p . d(alpha, beta) - k of both ring models (closure_row), its
  // level-pose form and its quadratic part about the level pose, against
  // central differences of the ring ball of rotor_kinematics (blade_pitch's
  // loops): the partials to 1e-8 relative (step 1e-5: truncation 1e-10,
  // round-off 1e-11), f itself to 1e-15 m^2.
  for (const Rig& r : rigs()) {
    if (r.random && r.m.rotor.ring_yaw != RingYaw::driver) continue;
    SCOPED_TRACE(r.name);
    const Model<double>& m = r.m;
    const bool driver = m.rotor.ring_yaw == RingYaw::driver;
    Sweep s(77);
    for (int i = 0; i < 20; ++i) {
      const double h = s.uniform(-0.003, 0.003), a = s.uniform(-0.3, 0.3), b = s.uniform(-0.3, 0.3);
      const int j = i % 2;
      detail::fastmix::Azimuth<double> az;
      az.p = Vec3<double>(s.uniform(-0.05, 0.05), s.uniform(0.01, 0.08), s.uniform(-0.05, 0.05));
      az.k = 0.001;
      az.cT = j == 0 ? m.rotor.driver_c : -m.rotor.driver_s;
      az.sT = j == 0 ? m.rotor.driver_s : m.rotor.driver_c;
      az.g = Vec3<double>(-az.cT * az.p[1], az.cT * az.p[0] - az.sT * az.p[2], az.sT * az.p[1]);
      az.q = az.sT * az.p[0] + az.cT * az.p[2];
      const Vec3<double>& v = driver ? m.rotor.driver_ball[0] : m.rotor.cmd_ring_ball[j];
      // Reference: d = D - O' of blade 1 from rotor_kinematics at theta_t = 0 / 90 deg.
      auto f_ref = [&](double al, double be) {
        RotorLoops<double> L;
        BladePitch<double> bp;
        const PoseTrig<double> t{h, std::cos(al), std::sin(al), std::cos(be), std::sin(be)};
        blade_pitch(m, t, j == 0 ? 1.0 : 0.0, j == 0 ? 0.0 : 1.0, Closure::exact, bp, &L);
        return az.p.dot(L.blade[0].d) - az.k;
      };
      const PoseTrig<double> t{h, std::cos(a), std::sin(a), std::cos(b), std::sin(b)};
      double f, fa, fb;
      const bool ok = driver ? detail::fastmix::closure_row<double, true>(t, v, az, f, fa, fb)
                             : detail::fastmix::closure_row<double, false>(t, v, az, f, fa, fb);
      ASSERT_TRUE(ok);
      const double e = 1e-5;
      const double fa_fd = (f_ref(a + e, b) - f_ref(a - e, b)) / (2 * e);
      const double fb_fd = (f_ref(a, b + e) - f_ref(a, b - e)) / (2 * e);
      const double scale = az.p.norm() * v.norm();
      EXPECT_NEAR(f, f_ref(a, b), 1e-15);
      EXPECT_NEAR(fa, fa_fd, 1e-8 * scale) << s.note(i);
      EXPECT_NEAR(fb, fb_fd, 1e-8 * scale) << s.note(i);
      // The level pose and the quadratic part: f(a, b) - (f0 + fa0 a + fb0 b + f2(a, b)) = O(|x|^3).
      double f0, fa0, fb0;
      if (driver)
        detail::fastmix::closure_row_level<double, true>(v, az, f0, fa0, fb0);
      else
        detail::fastmix::closure_row_level<double, false>(v, az, f0, fa0, fb0);
      EXPECT_NEAR(f0, f_ref(0, 0), 1e-15);
      EXPECT_NEAR(fa0, (f_ref(e, 0) - f_ref(-e, 0)) / (2 * e), 1e-8 * scale);
      EXPECT_NEAR(fb0, (f_ref(0, e) - f_ref(0, -e)) / (2 * e), 1e-8 * scale);
      for (double k : {1e-2, 2e-2}) {
        const double q = driver ? detail::fastmix::seed_quadratic<double, true>(v, az, k * a, k * b)
                                : detail::fastmix::seed_quadratic<double, false>(v, az, k * a, k * b);
        const double rest = f_ref(k * a, k * b) - (f0 + fa0 * k * a + fb0 * k * b + q);
        // Third order: |x|^3 |p| |v| with |x| <= 0.3 k (a generous constant 2).
        EXPECT_LE(std::abs(rest), 2 * std::pow(0.3 * k, 3) * scale) << "k " << k << " " << s.note(i);
      }
    }
  }
}

TEST(MixerFast, HarmonicSamplesAreAtFifteenDegreeSteps) {
  // The table of the 24 rotor azimuths: cos and sin of 15 j deg to 1 ulp
  // of libm (long double).
  const detail::fastmix::HarmonicTable<double>& tb = detail::fastmix::harmonic_table<double>();
  for (int j = 0; j < 24; ++j) {
    const long double a = 2.0L * 3.14159265358979323846264338327950288L * j / 24;
    EXPECT_NEAR(tb.c[j], double(std::cos(a)), 1.2e-16) << j;
    EXPECT_NEAR(tb.s[j], double(std::sin(a)), 1.2e-16) << j;
  }
}

TEST(MixerFast, HarmonicSampleGradientMatchesDifferences) {
  // The first-harmonic sampler's pitch equals blade_pitch's blade 1 at the
  // same rotor azimuth (1e-15 rad), and its gradient in (h, alpha, beta)
  // the central differences of blade_pitch (1e-7 relative, step 1e-6).
  for (const Rig& r : rigs()) {
    SCOPED_TRACE(r.name);
    const Model<double>& m = r.m;
    const bool driver = m.rotor.ring_yaw == RingYaw::driver;
    detail::fastmix::HarmonicSamples<double> hs(m, 1.0, 0.0);
    const detail::fastmix::HarmonicTable<double>& tb = detail::fastmix::harmonic_table<double>();
    Sweep s(91);
    for (int i = 0; i < 10; ++i) {
      const PlatePose<double> x{s.uniform(-0.002, 0.002), s.uniform(-0.15, 0.15), s.uniform(-0.15, 0.15)};
      const int j = (5 * i) % 24;
      auto pitch = [&](const PlatePose<double>& y) {
        BladePitch<double> b;
        blade_pitch(m, geom::trig(y), tb.c[j], tb.s[j], Closure::exact, b);
        return b[0];
      };
      const PoseTrig<double> t = geom::trig(x);
      double theta = 0;
      Vec3<double> g;
      hs.known[j] = false;
      const bool ok = driver ? detail::fastmix::PitchSampler<double, true>(m, t).sample<true>(hs, j, theta, &g)
                             : detail::fastmix::PitchSampler<double, false>(m, t).sample<true>(hs, j, theta, &g);
      if (!ok) continue;  // a link that cannot reach at this pose
      // Measured up to 1.4e-14 (two formulas' round-off, amplified where a link nears its dead point).
      EXPECT_NEAR(theta, pitch(x), 1e-13);
      const double e[3] = {1e-6 * m.scale_rod, 1e-6, 1e-6};
      for (int k = 0; k < 3; ++k) {
        PlatePose<double> xp = x, xm = x;
        (k == 0 ? xp.h : k == 1 ? xp.alpha : xp.beta) += e[k];
        (k == 0 ? xm.h : k == 1 ? xm.alpha : xm.beta) -= e[k];
        const double fd = (pitch(xp) - pitch(xm)) / (2 * e[k]);
        EXPECT_NEAR(g[k], fd, 1e-7 * (std::abs(fd) + (k == 0 ? 1 / m.scale_rod : 1.0))) << k << " " << s.note(i);
      }
    }
  }
}

TEST(MixerFast, FloatFollowsDouble) {
  // The float fast paths against the double mixer: poses within 2e-6 rad
  // (measured ~5e-7: float rounding through the Newton's stopping tolerance).
  for (const char* name : {"h3-120", "h3-135", "h4-90", "h4-45"}) {
    Params p;
    ASSERT_TRUE(mechanism_template(name, p));
    const Model<double> md(p);
    const Model<float> mf = md.cast<float>();
    double worst = 0;
    envelope(0.0, [&](double col, double cx, double cy) {
      PlatePose<double> a;
      PlatePose<float> b;
      const Status<double> sa = plate_pose(md, PitchCommand<double>{col, col + cx, col + cy}, Closure::exact, a);
      const Status<float> sb = plate_pose(
          mf, PitchCommand<float>{float(col), float(col + cx), float(col + cy)}, Closure::exact, b);
      ASSERT_TRUE(sa.ok() && sb.ok()) << name;
      worst = std::max({worst, std::abs(a.alpha - b.alpha), std::abs(a.beta - b.beta)});
    });
    EXPECT_LE(worst, 2e-6) << name;
    std::cout << "[ measured ] " << name << ": float vs double mixer worst " << worst << " rad\n";
  }
}
