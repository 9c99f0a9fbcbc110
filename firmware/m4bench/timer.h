/* Instruction counting on QEMU's mps2-an386 with -icount shift=0 (bench/README.md
 * "Cortex-M4F under QEMU"): with icount, QEMU's virtual clock advances by
 * exactly 2^shift ns per guest instruction, so with shift=0 one instruction
 * is one virtual nanosecond. The board's CMSDK APB timer 0 (0x40000000)
 * counts down at the 25 MHz peripheral clock of that virtual time: one tick
 * is 40 instructions. Reading it twice and differencing gives instructions
 * to +-40; runs of N1 and N2 calls, differenced and divided by N2 - N1,
 * give instructions per call free of the set-up and of the rounding. On
 * real hardware the same code counts 25 MHz ticks, i.e. time. */
#ifndef SWP_M4BENCH_TIMER_H
#define SWP_M4BENCH_TIMER_H

#include <stdint.h>

#define M4BENCH_TIMER_HZ 25000000u
/* Instructions per timer tick at -icount shift=0 (1e9 ns/s / 25 MHz). */
#define M4BENCH_INSTRUCTIONS_PER_TICK 40u

typedef struct {
  volatile uint32_t ctrl;   /* bit 0: enable */
  volatile uint32_t value;  /* current count, down */
  volatile uint32_t reload; /* value reloaded at zero */
  volatile uint32_t intstatus;
} cmsdk_timer;

#define M4BENCH_TIMER0 ((cmsdk_timer*)0x40000000u)

/* Free-running from 0xFFFFFFFF (wraps after 171 s of virtual time). */
static inline void m4bench_timer_start(void) {
  M4BENCH_TIMER0->ctrl = 0u;
  M4BENCH_TIMER0->reload = 0xFFFFFFFFu;
  M4BENCH_TIMER0->value = 0xFFFFFFFFu;
  M4BENCH_TIMER0->ctrl = 1u;
}

static inline uint32_t m4bench_timer_now(void) { return M4BENCH_TIMER0->value; }

/* Ticks from `start` to `end` (a down counter; modulo 2^32). */
static inline uint32_t m4bench_ticks(uint32_t start, uint32_t end) { return start - end; }

#endif
