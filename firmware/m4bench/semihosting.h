/* Minimal Arm semihosting (the "Semihosting for AArch32 and AArch64"
 * specification): text out and the exit status to the host that runs us
 * (qemu-system-arm -semihosting-config enable=on,target=native). On an
 * M-profile core the call is BKPT 0xAB with the operation in r0 and its
 * argument in r1. Without a debugger or emulator behind it, BKPT faults:
 * these calls are for the emulator only. */
#ifndef SWP_M4BENCH_SEMIHOSTING_H
#define SWP_M4BENCH_SEMIHOSTING_H

#ifdef __cplusplus
extern "C" {
#endif

/* SYS_WRITE0: a NUL-terminated string to the host's console (QEMU: stdout
 * or the chardev named in -semihosting-config). */
void sh_write(const char* text);

/* Decimal text of v (unsigned, 64-bit) and of a signed int. */
void sh_write_u64(unsigned long long v);
void sh_write_int(int v);

/* SYS_EXIT_EXTENDED (ADP_Stopped_ApplicationExit, subcode = status): QEMU
 * exits with `status` as its own exit status. Never returns. */
void sh_exit(int status) __attribute__((noreturn));

#ifdef __cplusplus
}
#endif

#endif
