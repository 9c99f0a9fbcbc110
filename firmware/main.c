/* A minimal firmware loop over the C API, linked into an ELF only to measure
 * code size and to prove what gets linked (scripts/firmware-build). It runs
 * on nothing: newlib's crt0 and nosys stubs, the toolchain's default linker
 * script. `volatile` keeps the compiler from folding the loop away. */
#include "swashplate.h"

static swp_model model; /* .bss: no heap */
volatile float command_in[3];
volatile float servo_out[SWP_MAX_SERVOS];
volatile float pitch_out[2];
volatile int status_out;

int main(void) {
  unsigned k;
  if (swp_init(&model, 0) != SWP_OK) return 1;
  for (k = 0; k < 1000u; ++k) {
    swp_command c;
    float servo[SWP_MAX_SERVOS];
    c.collective = command_in[0];
    c.az0 = command_in[1];
    c.az90 = command_in[2];
#ifdef SWP_FW_MIX_ONLY
    status_out = swp_mix(&model, &c, SWP_CLOSURE_EXACT, servo);
#else
    {
      swp_command limited;
      swp_limit_info info;
      swp_pose pose = {0.0f, 0.0f, 0.0f};
      float pitch[SWP_MAX_BLADES];
      status_out = swp_limit(&model, &c, SWP_CLOSURE_EXACT, &limited, servo, &info);
      status_out |= swp_mix(&model, &limited, SWP_CLOSURE_EXACT, servo);
      status_out |= swp_track_pose(&model, servo, 5, &pose, 0);
      status_out |= swp_blade_pitch(&model, &pose, 0.01f * (float)k, SWP_CLOSURE_EXACT, pitch);
      pitch_out[0] = pitch[0];
      pitch_out[1] = pitch[1];
    }
#endif
    servo_out[0] = servo[0];
    servo_out[1] = servo[1];
    servo_out[2] = servo[2];
  }
  return 0;
}
