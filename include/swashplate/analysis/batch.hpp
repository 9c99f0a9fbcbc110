// Many independent evaluations on all cores (design sweeps, load envelopes):
// chunks of the index range over plain std::threads. Each worker calls
// the real-time core only, so the threads share nothing but the constant Model
// and write disjoint output slots.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <span>
#include <thread>
#include <vector>

#include "swashplate/core/dynamics.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/direct_kinematics.hpp"

namespace swashplate {

struct BatchOptions {
  unsigned threads = 0;  // 0: std::thread::hardware_concurrency()
};

inline unsigned batch_threads(const BatchOptions& o, std::size_t n) {
  unsigned t = o.threads ? o.threads : std::max(1u, std::thread::hardware_concurrency());
  return unsigned(std::min<std::size_t>(t, std::max<std::size_t>(n, 1)));
}

// Calls f(i) for i in [0, n) over the threads. Work is handed out in chunks
// from a shared counter, so threads that draw cheap items (e.g. states near
// the reference, whose continuation is short) take more: static halves left
// the 2-thread speed-up at 1.74x, dynamic chunks reach the 1.8x target.
template <class F>
void parallel_for(std::size_t n, const BatchOptions& o, F&& f) {
  const unsigned t = batch_threads(o, n);
  if (t <= 1) {
    for (std::size_t i = 0; i < n; ++i) f(i);
    return;
  }
  // Chunks small enough to balance, large enough that the counter is cold.
  const std::size_t chunk = std::max<std::size_t>(1, std::min<std::size_t>(64, n / (8 * t)));
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (;;) {
      const std::size_t b = next.fetch_add(chunk, std::memory_order_relaxed);
      if (b >= n) return;
      const std::size_t e = std::min(n, b + chunk);
      for (std::size_t i = b; i < e; ++i) f(i);
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(t - 1);
  for (unsigned k = 1; k < t; ++k) pool.emplace_back(worker);
  worker();  // the calling thread works too
  for (std::thread& th : pool) th.join();
}

// Inverse dynamics of independent states. Each state's plate pose is found by
// continuation from the reference (direct_kinematics) unless `seeds` is given
// (then tracking from seeds[i]). Returns the number of failed states; their
// status[i] says why and out[i] is left default.
template <class T>
std::size_t batch_inverse_dynamics(const Model<T>& m, std::span<const MechanismState<T>> states,
                                   std::span<const BladeMoments<T>> loads, Variant v,
                                   std::span<InverseDynamics<T>> out, std::span<Status<T>> status,
                                   const BatchOptions& o = {}, std::span<const PlatePose<T>> seeds = {}) {
  const std::size_t n = states.size();
  parallel_for(n, o, [&](std::size_t i) {
    PlatePose<T> seed{};
    if (!seeds.empty()) {
      seed = seeds[i];
    } else {
      ServoAngles<T> phi;
      phi.phi = states[i].q.template head<3>();
      const Status<T> s = direct_kinematics(m, phi, seed);
      if (!s) {
        status[i] = s;
        return;
      }
    }
    status[i] = inverse_dynamics(m, states[i], loads.empty() ? BladeMoments<T>{} : loads[i], v, out[i], seed);
  });
  return std::size_t(std::count_if(status.begin(), status.begin() + n, [](const Status<T>& s) { return !s.ok(); }));
}

// The mixer over many commands.
template <class T>
std::size_t batch_mix(const Model<T>& m, std::span<const PitchCommand<T>> cmds, Variant v,
                      std::span<ServoAngles<T>> out, std::span<Status<T>> status, const BatchOptions& o = {}) {
  parallel_for(cmds.size(), o, [&](std::size_t i) { status[i] = mix(m, cmds[i], v, out[i]); });
  return std::size_t(std::count_if(status.begin(), status.begin() + cmds.size(), [](const Status<T>& s) { return !s.ok(); }));
}

}  // namespace swashplate
