// Baseline (b): the Simbody reference computing the servo torques
// of the same states and of the same whole scenario as bench_core.cpp, so the
// speed-up of the closed form is a ratio measured in one run.
#include <benchmark/benchmark.h>

#include "ops.hpp"
#include "swashplate/reference/simbody_model.hpp"

namespace swashplate::bench {
namespace {

const Inputs<double>& inputs_d() {
  static const Inputs<double> in;
  return in;
}

reference::State to_reference(const MechanismState<double>& s, const BladeMoments<double>& l) {
  reference::State r;
  for (int k = 0; k < kMaxServos; ++k) r.phi[k] = s.phi[k], r.phi_dot[k] = s.phi_dot[k], r.phi_ddot[k] = s.phi_ddot[k];
  r.azimuth = s.azimuth, r.azimuth_rate = s.azimuth_rate, r.azimuth_accel = s.azimuth_accel;
  for (int k = 0; k < kMaxBlades; ++k) r.blade_moment[k] = l[k];
  return r;
}

// One state, assembled from the previous sample (as our tracking is).
void BM_SimbodyInverseDynamics(benchmark::State& s) {
  const Inputs<double>& in = inputs_d();
  reference::SimbodyMechanism ref{Params::table1()};
  reference::Result r;
  int k = 0;
  for (auto _ : s) {
    ref.evaluate(to_reference(in.state[k], in.loads[k]), r);
    benchmark::DoNotOptimize(r.tau[0]);
    k = (k + 1) & (kRing - 1);
    if (k == 0) ref.reset();  // the ring wraps: start the series again
  }
  s.SetItemsProcessed(s.iterations());
}

// The whole paper example (2001 samples), each from the previous.
void BM_SimbodyPaperExample(benchmark::State& s) {
  const Scenario sc = Scenario::paper();
  for (auto _ : s) {
    reference::SimbodyMechanism ref{Params::table1()};
    reference::Result r;
    double acc = 0;
    for (long k = 0; k < sc.samples(); ++k) {
      MechanismState<double> st;
      BladeMoments<double> l;
      sample(sc, sc.time(k), 2, st, l);
      ref.evaluate(to_reference(st, l), r);
      acc += r.tau[0];
    }
    benchmark::DoNotOptimize(acc);
  }
  s.SetItemsProcessed(s.iterations() * sc.samples());
}

BENCHMARK(BM_SimbodyInverseDynamics)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SimbodyPaperExample)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace swashplate::bench
