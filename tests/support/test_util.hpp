// Shared test helpers: seeded random sweeps (the seed is printed on failure),
// central differences, and per-scalar tolerances.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <random>
#include <string>

#include "swashplate/core/model.hpp"

namespace swashplate::test {

// Seed of a sweep: SWASHPLATE_SEED overrides the default so a failure can be
// replayed; every assertion in a sweep streams seed_note().
inline std::uint64_t sweep_seed(std::uint64_t fallback) {
  if (const char* s = std::getenv("SWASHPLATE_SEED")) return std::strtoull(s, nullptr, 10);
  return fallback;
}

struct Sweep {
  std::uint64_t seed;
  std::mt19937_64 rng;
  explicit Sweep(std::uint64_t fallback) : seed(sweep_seed(fallback)), rng(seed) {}
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }
  std::string note(int i) const {
    return "seed " + std::to_string(seed) + " sample " + std::to_string(i) +
           " (replay: SWASHPLATE_SEED=" + std::to_string(seed) + ")";
  }
};

// Central difference of f: R -> vector-like at t with step h.
template <class F>
auto central(F&& f, double t, double h) {
  return ((f(t + h) - f(t - h)) / (2 * h)).eval();
}

// Poses spread over the working region of the Table 1 mechanism (the paper's
// motion reaches |h| ~ 8 mm, |alpha| ~ 12 deg, |beta| ~ 15 deg).
inline PlatePose<double> random_pose(Sweep& s, double h = 10e-3, double a = 0.30, double b = 0.30) {
  return {s.uniform(-h, h), s.uniform(-a, a), s.uniform(-b, b)};
}

// The sines and cosines of a pose.
template <class T>
PoseTrig<T> trig_of(const PlatePose<T>& x) {
  using std::cos;
  using std::sin;
  return {x.h, cos(x.alpha), sin(x.alpha), cos(x.beta), sin(x.beta)};
}

}  // namespace swashplate::test
