/* Minimal Arm semihosting: see semihosting.h. */
#include "semihosting.h"

enum {
  SYS_WRITE0 = 0x04,
  SYS_EXIT = 0x18,
  SYS_EXIT_EXTENDED = 0x20,
  ADP_STOPPED_APPLICATION_EXIT = 0x20026
};

static int sh_call(int op, const void* arg) {
  register int r0 __asm__("r0") = op;
  register const void* r1 __asm__("r1") = arg;
  __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

void sh_write(const char* text) { sh_call(SYS_WRITE0, text); }

void sh_write_u64(unsigned long long v) {
  char buf[24];
  int i = (int)sizeof buf - 1;
  buf[i] = '\0';
  do {
    buf[--i] = (char)('0' + (int)(v % 10u));
    v /= 10u;
  } while (v != 0u);
  sh_write(&buf[i]);
}

void sh_write_int(int v) {
  if (v < 0) {
    sh_write("-");
    sh_write_u64(0ull - (unsigned long long)(long long)v);
  } else {
    sh_write_u64((unsigned long long)v);
  }
}

void sh_exit(int status) {
  const unsigned block[2] = {ADP_STOPPED_APPLICATION_EXIT, (unsigned)status};
  sh_call(SYS_EXIT_EXTENDED, block);
  /* A host without SYS_EXIT_EXTENDED: the plain exit (status 0 or 1 only). */
  sh_call(SYS_EXIT, (const void*)(status == 0 ? ADP_STOPPED_APPLICATION_EXIT : 0x20023 /* RunTimeErrorUnknown */));
  for (;;) {
  }
}
