// The Cortex-M4F bench program (scripts/bench-m4, bench/README.md "Cortex-M4F
// under QEMU"): runs on QEMU's mps2-an386 with -icount shift=0 and
// semihosting, and prints, one line each (parsed by report.py):
//   tick_instructions 40
//   calibration loop4 N1 TICKS1 N2 TICKS2   a loop of exactly 4 instructions
//                                           per iteration (the method's check)
//   check NAME MISMATCHES WORST_E9          against the host float core's
//                                           outcomes (status and outputs;
//                                           worst difference / range, 1e-9)
//   count NAME N1 TICKS1 N2 TICKS2          N1 and N2 calls over the input ring
//   done
// Exit status: 0, or 1 if a result differs from the host's beyond the
// tolerance, 2 if the models could not be built, 3 on a fault (startup.c).
#include <cmath>
#include <cstdint>

#include "m4bench_ops.hpp"
#include "semihosting.h"
#include "timer.h"

namespace {

using namespace m4bench;

// Calls per measurement: one and 17 passes over the ring. The counts are
// deterministic, so the difference is exactly 16 passes: the ring's mean,
// to +-2 ticks (80 instructions) / 4096 calls = +-0.02 instructions.
constexpr int kN1 = kRing;
constexpr int kN2 = 17 * kRing;

// Agreement with the host's float core: the same status, and each output
// within kTolerance of that output's range over the ring,
//   |m4 - host| <= kTolerance * max over the 256 inputs of |host|
// (outputs are radians, metres or newton metres; a range is the natural
// scale of an angle near zero or of a height of a few millimetres). The
// same code's float results differ across compilers and libms in the last
// bits (newlib's sinf/atan2f vs glibc's, Thumb-2 vs x86-64 code), and the
// Newton iterations carry such differences up to their stopping tolerance:
// at -O2 the largest difference is 1.0e-5 of the range (track_pose's h,
// 79 nm of 8 mm), the mixer's 2e-6 (1.3e-6 rad), the dynamics' 1.6e-6.
// 3e-5 of the range is 250 float epsilons.
constexpr float kTolerance = 3e-5f;

// Exactly 4 instructions per iteration: subs, nop, nop, bne.
__attribute__((noinline)) void loop4(std::uint32_t n) {
  __asm__ volatile(
      "1: subs %0, %0, #1\n"
      "   nop\n"
      "   nop\n"
      "   bne 1b\n"
      : "+r"(n)
      :
      : "cc");
}

std::uint32_t time_loop4(std::uint32_t n) {
  const std::uint32_t t0 = m4bench_timer_now();
  loop4(n);
  return m4bench_ticks(t0, m4bench_timer_now());
}

// N calls of one operation over the ring, as bench/icount.cpp's loop.
template <float (*F)(const Context&, int, Outcome&)>
__attribute__((noinline)) std::uint32_t time_op(const Context& c, int n) {
  Outcome unused;
  volatile float sink = 0.0f;
  const std::uint32_t t0 = m4bench_timer_now();
  for (int i = 0; i < n; ++i) sink = sink + F(c, i & (kRing - 1), unused);
  return m4bench_ticks(t0, m4bench_timer_now());
}

void put_line(const char* a, const char* name, const std::uint64_t* v, int n) {
  sh_write(a);
  if (name[0] != '\0') {
    sh_write(" ");
    sh_write(name);
  }
  for (int i = 0; i < n; ++i) {
    sh_write(" ");
    sh_write_u64(v[i]);
  }
  sh_write("\n");
}

// Every input: the same status, the same number of outputs, each within
// tolerance. Prints the mismatches and the largest difference relative to
// the output's range (in 1e-9).
int check(const char* name, int index, float (*run)(const Context&, int, Outcome&), const Context& c) {
  float range[kMaxOutputs] = {};
  for (int k = 0; k < kRing; ++k)
    for (int i = 0; i < kMaxOutputs; ++i) range[i] = std::fmax(range[i], std::fabs(kExpected[index][k].v[i]));
  int mismatches = 0;
  float worst = 0.0f;
  for (int k = 0; k < kRing; ++k) {
    Outcome o{};
    run(c, k, o);
    const Outcome& e = kExpected[index][k];
    bool ok = o.status == e.status && o.count == e.count;
    for (int i = 0; i < kMaxOutputs; ++i) {
      const float d = std::fabs(o.v[i] - e.v[i]);
      if (!(d <= kTolerance * range[i])) ok = false;  // also fails on NaN
      if (range[i] > 0.0f) worst = std::fmax(worst, d / range[i]);
    }
    if (!ok) ++mismatches;
  }
  const std::uint64_t v[2] = {std::uint64_t(mismatches), std::uint64_t(std::lround(double(worst) * 1e9))};
  put_line("check", name, v, 2);
  return mismatches;
}

}  // namespace

int main() {
  m4bench_timer_start();
  {
    const std::uint64_t v[1] = {M4BENCH_INSTRUCTIONS_PER_TICK};
    put_line("tick_instructions", "", v, 1);
  }
  {
    const std::uint32_t n1 = 1000u, n2 = 101000u;
    const std::uint32_t t1 = time_loop4(n1), t2 = time_loop4(n2);
    const std::uint64_t v[4] = {n1, t1, n2, t2};
    put_line("calibration", "loop4", v, 4);
  }

  static const Context ctx(kInputs);  // in .bss: no heap, no stack
  if (ctx.init_status != 0) {
    sh_write("m4bench: swp_init or linearize failed\n");
    return 2;
  }
  {
    static swashplate::Params p{swashplate::ParamsNoInit{}};
    template_params(0, p);
    static const TemplateContext t0(kTemplateInputs[0], p);
    template_params(1, p);
    static const TemplateContext t1(kTemplateInputs[1], p);
    g_templates[0] = &t0;
    g_templates[1] = &t1;
    if (t0.init_status != 0 || t1.init_status != 0) {
      sh_write("m4bench: a template's swp_init failed\n");
      return 2;
    }
  }

  int mismatches = 0;
  int index = 0;
#define M4BENCH_CHECK(name) mismatches += check(#name, index++, &op::name<true>, ctx);
  M4BENCH_OPERATIONS(M4BENCH_CHECK)
#undef M4BENCH_CHECK

#define M4BENCH_COUNT(name)                                                        \
  {                                                                                \
    const std::uint32_t t1 = time_op<&op::name<false>>(ctx, kN1);                  \
    const std::uint32_t t2 = time_op<&op::name<false>>(ctx, kN2);                  \
    const std::uint64_t v[4] = {std::uint64_t(kN1), t1, std::uint64_t(kN2), t2};   \
    put_line("count", #name, v, 4);                                                \
  }
  M4BENCH_OPERATIONS(M4BENCH_COUNT)
#undef M4BENCH_COUNT

  sh_write("done\n");
  return mismatches == 0 ? 0 : 1;
}
