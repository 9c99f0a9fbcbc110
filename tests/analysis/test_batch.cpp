// The batch API gives exactly the sequential results, whatever the thread count.
#include <gtest/gtest.h>

#include <vector>

#include "support/test_util.hpp"
#include "swashplate/analysis/batch.hpp"

namespace swashplate {
namespace {

TEST(Batch, InverseDynamicsEqualsSequentialLoop) {
  const Model<double> m;
  test::Sweep sw(31);
  const std::size_t n = 301;
  std::vector<MechanismState<double>> st(n);
  std::vector<BladeMoments<double>> ld(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      st[i].phi[k] = sw.uniform(-0.3, 0.3);
      st[i].phi_dot[k] = sw.uniform(-5, 5);
      st[i].phi_ddot[k] = sw.uniform(-50, 50);
    }
    st[i].azimuth = sw.uniform(0, 6.28);
    st[i].azimuth_rate = 15.7;
    ld[i][0] = sw.uniform(-0.6, 0.6);
    ld[i][1] = sw.uniform(-0.6, 0.6);
  }
  st[7].phi[0] = NAN;  // one failing state: reported, the rest unaffected
  for (unsigned threads : {1u, 2u, 3u}) {
    std::vector<InverseDynamics<double>> out(n);
    std::vector<Status<double>> status(n);
    const std::size_t failed = batch_inverse_dynamics<double>(m, st, ld, Closure::exact, out, status, {threads});
    EXPECT_EQ(failed, 1u);
    EXPECT_EQ(status[7].error, Error::non_finite_input);
    for (std::size_t i = 0; i < n; ++i) {
      if (i == 7) continue;
      InverseDynamics<double> ref;
      ASSERT_TRUE(inverse_dynamics(m, st[i], ld[i], Closure::exact, ref));
      // Same code on the same inputs: bitwise equal.
      EXPECT_EQ(out[i].total.tau, ref.total.tau) << sw.note(int(i)) << " threads " << threads;
      EXPECT_EQ(out[i].total.tau_t, ref.total.tau_t);
    }
  }
}

TEST(Batch, MixEqualsSequential) {
  const Model<float> m;
  test::Sweep sw(32);
  std::vector<PitchCommand<float>> cmds(1000);
  for (auto& c : cmds) c = {float(sw.uniform(-0.2, 0.2)), float(sw.uniform(-0.2, 0.2)), float(sw.uniform(-0.2, 0.2))};
  std::vector<ServoAngles<float>> out(cmds.size());
  std::vector<Status<float>> status(cmds.size());
  const std::size_t failed = batch_mix<float>(m, cmds, Closure::exact, out, status, {2});
  std::size_t failed_ref = 0;
  for (std::size_t i = 0; i < cmds.size(); ++i) {
    ServoAngles<float> ref;
    const Status<float> s = mix(m, cmds[i], Closure::exact, ref);
    EXPECT_EQ(s.error, status[i].error) << sw.note(int(i));
    if (!s) {
      ++failed_ref;
      continue;
    }
    EXPECT_EQ(out[i].phi, ref.phi);
  }
  EXPECT_EQ(failed, failed_ref);
  EXPECT_LT(failed, cmds.size() / 2);  // most of this command box is reachable
}

}  // namespace
}  // namespace swashplate
