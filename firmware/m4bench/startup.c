/* Reset and fault handling of the bench program on QEMU's mps2-an386
 * (Cortex-M4F), with the linker script an386.ld: the vector table, the
 * FPU switched on, .data copied, .bss zeroed, C++ constructors run, then
 * main(); its return value is the exit status (semihosting). A fault ends
 * the run with a message and exit status 3 instead of a silent hang. */
#include <stdint.h>

#include "semihosting.h"

extern uint32_t __data_start[], __data_end[], __data_load[], __bss_start[], __bss_end[];
extern uint32_t __stack_top[];
extern void __libc_init_array(void);
int main(void);

void swp_reset_handler(void) __attribute__((noreturn, used));
static void fault_handler(void) __attribute__((noreturn));

/* __libc_init_array calls _init after the .preinit/.init arrays; with no
 * crti/crtn linked (-nostartfiles) these are empty. */
void _init(void) {}
void _fini(void) {}

void swp_reset_handler(void) {
  /* CPACR (0xE000ED88): full access to CP10 and CP11, the FPU, before any
   * floating-point instruction; DSB/ISB make it take effect. */
  __asm__ volatile(
      "ldr r0, =0xE000ED88\n"
      "ldr r1, [r0]\n"
      "orr r1, r1, #(0xF << 20)\n"
      "str r1, [r0]\n"
      "dsb\n"
      "isb\n" ::: "r0", "r1", "memory");
  for (uint32_t *s = __data_load, *d = __data_start; d < __data_end;) *d++ = *s++;
  for (uint32_t* d = __bss_start; d < __bss_end;) *d++ = 0u;
  __libc_init_array();
  sh_exit(main());
}

static void fault_handler(void) {
  sh_write("m4bench: fault (HardFault, MemManage, BusFault or UsageFault)\n");
  sh_exit(3);
}

/* The vector table (ARMv7-M: initial stack pointer, then the handlers). */
typedef void (*vector)(void);
__attribute__((section(".vectors"), used)) static const vector vectors[16] = {
    (vector)(uintptr_t)__stack_top,
    swp_reset_handler,
    fault_handler, /* NMI */
    fault_handler, /* HardFault */
    fault_handler, /* MemManage */
    fault_handler, /* BusFault */
    fault_handler, /* UsageFault */
    0, 0, 0, 0,
    fault_handler, /* SVCall */
    fault_handler, /* DebugMonitor */
    0,
    fault_handler, /* PendSV */
    fault_handler, /* SysTick (never enabled) */
};
