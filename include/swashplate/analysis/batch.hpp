// Many independent evaluations on all cores (design sweeps, load envelopes)
// over the one thread pool (thread_pool.hpp). Each worker calls the
// real-time core only, so the threads share nothing but the constant Model
// and write disjoint output slots.
#pragma once

#include <algorithm>
#include <cstddef>
#include <span>

#include "swashplate/analysis/thread_pool.hpp"
#include "swashplate/core/dynamics.hpp"
#include "swashplate/core/mixer.hpp"

namespace swashplate {

using BatchOptions = ThreadOptions;

// Inverse dynamics of independent states: each state's plate pose by
// continuation from the design pose (direct_kinematics), unless `seeds` is
// given (then tracking from seeds[i], e.g. the previous sample of a time
// series). Returns the number of failed states; their status[i] says why and
// out[i] is left default.
template <class T>
std::size_t batch_inverse_dynamics(const Model<T>& m, std::span<const MechanismState<T>> states,
                                   std::span<const BladeMoments<T>> loads, Closure c,
                                   std::span<InverseDynamics<T>> out, std::span<Status<T>> status,
                                   const BatchOptions& o = {}, std::span<const TrackingSeed<T>> seeds = {}) {
  const std::size_t n = states.size();
  parallel_for(n, o, [&](std::size_t i) {
    status[i] = inverse_dynamics(m, states[i], loads.empty() ? BladeMoments<T>{} : loads[i], c, out[i],
                                 seeds.empty() ? nullptr : &seeds[i]);
  });
  return std::size_t(std::count_if(status.begin(), status.begin() + n, [](const Status<T>& s) { return !s.ok(); }));
}

// The mixer over many commands.
template <class T>
std::size_t batch_mix(const Model<T>& m, std::span<const PitchCommand<T>> cmds, Closure c,
                      std::span<ServoAngles<T>> out, std::span<Status<T>> status, const BatchOptions& o = {}) {
  parallel_for(cmds.size(), o, [&](std::size_t i) { status[i] = mix(m, cmds[i], c, out[i]); });
  return std::size_t(std::count_if(status.begin(), status.begin() + cmds.size(), [](const Status<T>& s) { return !s.ok(); }));
}

}  // namespace swashplate
