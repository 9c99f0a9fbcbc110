// Google Benchmark suite of the real-time core, double and float.
// Results are read as ratios against baselines measured in the same run
// (bench/README.md); `scripts/bench` runs it and prints the ratios.
#include <benchmark/benchmark.h>

#include <vector>

#include "ops.hpp"
#include "swashplate/analysis/batch.hpp"

namespace swashplate::bench {
namespace {

template <class T>
const Inputs<T>& inputs() {
  static const Inputs<T> in;
  return in;
}

template <class T, class F>
void loop(benchmark::State& state, F&& f) {
  int k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f(k));
    k = (k + 1) & (kRing - 1);
  }
  state.SetItemsProcessed(state.iterations());
}

template <class T>
void BM_ServoAngles(benchmark::State& s) {
  const Ops<T> op{inputs<T>()};
  loop<T>(s, [&](int k) { return op.servo_angles_op(k); });
}
template <class T, Closure V>
void BM_Mix(benchmark::State& s) {
  const Ops<T> op{inputs<T>()};
  loop<T>(s, [&](int k) { return op.mix_op(k, V); });
}
template <class T, ArmCorrection A>
void BM_LinearMix(benchmark::State& s) {
  const Ops<T> op{inputs<T>()};
  loop<T>(s, [&](int k) { return op.linear_mix_op(k, A); });
}
template <class T, Closure V>
void BM_BladePitch(benchmark::State& s) {
  const Ops<T> op{inputs<T>()};
  loop<T>(s, [&](int k) { return op.blade_pitch_op(k, V); });
}
template <class T>
void BM_TrackPose(benchmark::State& s) {
  const Ops<T> op{inputs<T>()};
  loop<T>(s, [&](int k) { return op.track_op(k); });
}
template <class T>
void BM_AssemblyModes(benchmark::State& s) {
  const Ops<T> op{inputs<T>()};
  loop<T>(s, [&](int k) { return op.assembly_modes_op(k); });
}
template <class T>
void BM_ServoJacobian(benchmark::State& s) {
  const Ops<T> op{inputs<T>()};
  loop<T>(s, [&](int k) { return op.servo_jacobian_op(k); });
}
template <class T>
void BM_ServoBias(benchmark::State& s) {
  const Ops<T> op{inputs<T>()};
  loop<T>(s, [&](int k) { return op.servo_bias_op(k); });
}
template <class T, Closure V>
void BM_InverseDynamics(benchmark::State& s) {
  const Ops<T> op{inputs<T>()};
  loop<T>(s, [&](int k) { return op.inverse_dynamics_op(k, V); });
}
template <class T, Closure V>
void BM_PaperExample(benchmark::State& s) {
  const Ops<T> op{inputs<T>()};
  for (auto _ : s) benchmark::DoNotOptimize(op.paper_example_op(V));
  s.SetItemsProcessed(s.iterations() * Scenario::paper().samples());
}

// Batch throughput: independent states (continuation DK + inverse dynamics
// each) over 1 and 2 threads; items/s gives the scaling.
void BM_BatchInverseDynamics(benchmark::State& s) {
  const Inputs<double>& in = inputs<double>();
  const std::size_t n = 4096;
  std::vector<MechanismState<double>> st(n);
  std::vector<BladeMoments<double>> ld(n);
  for (std::size_t i = 0; i < n; ++i) st[i] = in.state[i % kRing], ld[i] = in.loads[i % kRing];
  std::vector<InverseDynamics<double>> out(n);
  std::vector<Status<double>> status(n);
  const BatchOptions o{unsigned(s.range(0))};
  for (auto _ : s) {
    benchmark::DoNotOptimize(batch_inverse_dynamics<double>(in.model, st, ld, Closure::exact, out, status, o));
  }
  s.SetItemsProcessed(s.iterations() * n);
}

using exact_t = std::integral_constant<Closure, Closure::exact>;

#define SWP_BENCH_T(fn)                \
  BENCHMARK_TEMPLATE(fn, double);      \
  BENCHMARK_TEMPLATE(fn, float);
#define SWP_BENCH_TV(fn)                               \
  BENCHMARK_TEMPLATE(fn, double, Closure::exact);      \
  BENCHMARK_TEMPLATE(fn, double, Closure::paper);      \
  BENCHMARK_TEMPLATE(fn, float, Closure::exact);       \
  BENCHMARK_TEMPLATE(fn, float, Closure::paper);

SWP_BENCH_T(BM_ServoAngles)
SWP_BENCH_TV(BM_Mix)
BENCHMARK_TEMPLATE(BM_LinearMix, double, ArmCorrection::none);
BENCHMARK_TEMPLATE(BM_LinearMix, double, ArmCorrection::asin);
BENCHMARK_TEMPLATE(BM_LinearMix, float, ArmCorrection::none);
BENCHMARK_TEMPLATE(BM_LinearMix, float, ArmCorrection::asin);
SWP_BENCH_TV(BM_BladePitch)
SWP_BENCH_T(BM_TrackPose)
SWP_BENCH_T(BM_AssemblyModes)
SWP_BENCH_T(BM_ServoJacobian)
SWP_BENCH_T(BM_ServoBias)
SWP_BENCH_TV(BM_InverseDynamics)
BENCHMARK_TEMPLATE(BM_PaperExample, double, Closure::exact)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_PaperExample, double, Closure::paper)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_PaperExample, float, Closure::exact)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BatchInverseDynamics)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace swashplate::bench

BENCHMARK_MAIN();
