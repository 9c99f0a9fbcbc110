/* Host test of the C API, compiled as C99 (-std=c99 -Wall -Wextra -pedantic):
 * results equal the C++ float core (bit for bit on the same model, to float
 * rounding on the model built through Params), error codes and their
 * "outputs untouched, never NaN" contract. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "swashplate.h"

/* test_capi_ref.cpp: the C++ float core. which = 0: the same construction
 * as the C API (build_model<float> of the float description); 1:
 * Model<double>(Params).cast<float>(). ref_use selects the mechanism: a
 * template of io/templates.hpp by name (and fills its swp_params). */
int ref_use(const char* template_name, swp_params* out);
int ref_mix(int which, const float cmd[3], int closure, float out[SWP_MAX_SERVOS]);
int ref_limit(int which, const float cmd[3], int closure, float out[3], float servo[SWP_MAX_SERVOS], int* active,
              int* index);
int ref_feasible(int which, const float cmd[3], int closure);
int ref_blade_pitch(int which, const float pose[3], float azimuth, int closure, float out[SWP_MAX_BLADES]);

static int failures = 0;
static int checks = 0;

#define CHECK(cond)                                                   \
  do {                                                                \
    ++checks;                                                         \
    if (!(cond)) {                                                    \
      ++failures;                                                     \
      fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
    }                                                                 \
  } while (0)

static float deg(float d) { return d * 0.017453292519943295f; }

static int all_finite(const float* v, int n) {
  int i;
  for (i = 0; i < n; ++i)
    if (!isfinite(v[i])) return 0;
  return 1;
}

static void test_init(void) {
  swp_model m;
  swp_params p;
  memset(&m, 0, sizeof m);
  CHECK(swp_init(NULL, NULL) == SWP_E_INVALID_ARGUMENT);
  CHECK(swp_init(&m, NULL) == SWP_OK);
  swp_default_params(&p);
  CHECK(p.servo_count == 3 && p.blades == 2);
  CHECK(fabsf(p.servo[0].arm[0] + 0.025f) < 1e-9f && fabsf(p.link - 0.06f) < 1e-9f);
  CHECK(swp_init(&m, &p) == SWP_OK);
  CHECK(swp_servo_count(&m) == 3 && swp_blade_count(&m) == 2);

  /* Parameters that describe no mechanism: the model is marked invalid. */
  p.servo[1].rod = 0.2f; /* too long to reach at the design pose */
  CHECK(swp_init(&m, &p) == SWP_E_INVALID_MODEL);
  CHECK(swp_servo_count(&m) == 0);
  {
    swp_command c = {0.0f, 0.0f, 0.0f};
    float servo[SWP_MAX_SERVOS] = {7.0f, 7.0f, 7.0f, 7.0f};
    CHECK(swp_mix(&m, &c, SWP_CLOSURE_EXACT, servo) == SWP_E_INVALID_MODEL);
    CHECK(servo[0] == 7.0f && servo[1] == 7.0f && servo[2] == 7.0f);
  }
  swp_default_params(&p);
  p.servo[1].travel_min = 0.1f; /* travel must contain phi_ref = 0 */
  CHECK(swp_init(&m, &p) == SWP_E_INVALID_MODEL);
  swp_default_params(&p);
  p.servo[0].rod = -1.0f;
  CHECK(swp_init(&m, &p) == SWP_E_INVALID_MODEL);
  p.servo[0].rod = NAN;
  CHECK(swp_init(&m, &p) == SWP_E_INVALID_MODEL);
  swp_default_params(&p);
  p.servo_count = 5;
  CHECK(swp_init(&m, &p) == SWP_E_INVALID_MODEL);
  swp_default_params(&p);
  p.blades = 9;
  CHECK(swp_init(&m, &p) == SWP_E_INVALID_MODEL);
  swp_default_params(&p);
  p.servo[2].axis[2] = -0.5f; /* not a unit vector */
  CHECK(swp_init(&m, &p) == SWP_E_INVALID_MODEL);
  swp_default_params(&p);
  p.ring_yaw = 7;
  CHECK(swp_init(&m, &p) == SWP_E_INVALID_MODEL);

  /* A model never initialized (zeroed storage) is rejected. */
  {
    swp_model z;
    swp_command c = {0.0f, 0.0f, 0.0f};
    float servo[SWP_MAX_SERVOS];
    memset(&z, 0, sizeof z);
    CHECK(swp_mix(&z, &c, SWP_CLOSURE_EXACT, servo) == SWP_E_INVALID_MODEL);
    CHECK(swp_mix(NULL, &c, SWP_CLOSURE_EXACT, servo) == SWP_E_INVALID_MODEL);
  }
}

static const char* const kMechanisms[] = {"table1", "h3-120", "h3-140", "h3-90", "h4-90", "h4-45"};

static void test_mix(void) {
  swp_model m;
  swp_params p;
  int v, i, j, k, t;
  for (t = 0; t < (int)(sizeof kMechanisms / sizeof kMechanisms[0]); ++t) {
  CHECK(ref_use(kMechanisms[t], &p) == 0);
  CHECK(swp_init(&m, &p) == SWP_OK);
  for (v = 0; v <= (t == 0 ? 1 : 0); ++v)
    for (i = -2; i <= 2; ++i)
      for (j = -2; j <= 2; ++j)
        for (k = -2; k <= 2; ++k) {
          const float t0 = deg(6.0f * (float)i);
          swp_command c;
          float cmd[3], servo[SWP_MAX_SERVOS], ref0[SWP_MAX_SERVOS], ref1[SWP_MAX_SERVOS];
          int s, s0, s1, n;
          c.collective = t0;
          c.az0 = t0 + deg(5.0f * (float)j);
          c.az90 = t0 + deg(5.0f * (float)k);
          cmd[0] = c.collective, cmd[1] = c.az0, cmd[2] = c.az90;
          s = swp_mix(&m, &c, v, servo);
          s0 = ref_mix(0, cmd, v, ref0);
          s1 = ref_mix(1, cmd, v, ref1);
          CHECK(s == s0 && s == s1);
          if (s != SWP_OK) continue;
          CHECK(all_finite(servo, SWP_MAX_SERVOS));
          for (n = 0; n < SWP_MAX_SERVOS; ++n) {
            CHECK(servo[n] == ref0[n]);                 /* same model: bit-identical */
            CHECK(fabsf(servo[n] - ref1[n]) <= 5e-6f);  /* double construction, cast: float rounding */
          }
          if (p.servo_count == 3) CHECK(servo[3] == 0.0f);
        }
  }
  CHECK(ref_use("table1", &p) == 0);
  CHECK(swp_init(&m, &p) == SWP_OK);

  /* Errors: outputs untouched. */
  {
    swp_command c = {0.0f, 0.0f, 0.0f};
    float servo[SWP_MAX_SERVOS] = {5.0f, 5.0f, 5.0f, 5.0f};
    c.az0 = NAN;
    CHECK(swp_mix(&m, &c, SWP_CLOSURE_EXACT, servo) == SWP_E_NON_FINITE_INPUT);
    CHECK(servo[0] == 5.0f && servo[1] == 5.0f && servo[2] == 5.0f);
    c.az0 = INFINITY;
    CHECK(swp_mix(&m, &c, SWP_CLOSURE_EXACT, servo) == SWP_E_NON_FINITE_INPUT);
    c.az0 = 0.0f;
    CHECK(swp_mix(&m, &c, 7, servo) == SWP_E_INVALID_ARGUMENT);
    CHECK(swp_mix(&m, NULL, SWP_CLOSURE_EXACT, servo) == SWP_E_INVALID_ARGUMENT);
    CHECK(swp_mix(&m, &c, SWP_CLOSURE_EXACT, NULL) == SWP_E_INVALID_ARGUMENT);
    c.collective = deg(90.0f); /* the upper rod of blade 1 cannot reach this pitch */
    c.az0 = deg(-90.0f);
    CHECK(swp_mix(&m, &c, SWP_CLOSURE_EXACT, servo) == SWP_E_COMMAND_UNREACHABLE);
    CHECK(servo[0] == 5.0f && servo[1] == 5.0f && servo[2] == 5.0f);
    c.collective = deg(170.0f); /* a pose exists, but lower rod 1 cannot reach it */
    c.az0 = 0.0f;
    CHECK(swp_mix(&m, &c, SWP_CLOSURE_EXACT, servo) == SWP_E_LOWER_ROD_UNREACHABLE);
    CHECK(servo[0] == 5.0f && servo[1] == 5.0f && servo[2] == 5.0f);
    CHECK(strcmp(swp_status_string(SWP_E_COMMAND_UNREACHABLE), "pitch command unreachable") == 0);
    CHECK(strcmp(swp_status_string(SWP_OK), "ok") == 0);
    CHECK(strcmp(swp_status_string(99), "unknown status") == 0);
  }
}

static void test_limit(void) {
  swp_model m;
  int i, k;
  CHECK(swp_init(&m, NULL) == SWP_OK);
  CHECK(ref_use("table1", NULL) == 0);
  for (i = -3; i <= 3; ++i)
    for (k = 0; k < 16; ++k) {
      const float t0 = deg(20.0f * (float)i), a = deg(8.0f * (float)(k % 8) + 4.0f);
      const float psi = 0.39269908f * (float)k;
      swp_command c, out;
      swp_limit_info info;
      float cmd[3], ref[3], servo[SWP_MAX_SERVOS], ref_servo[SWP_MAX_SERVOS], outv[3];
      int s, active = -1, index = -1;
      c.collective = t0, c.az0 = t0 + a * cosf(psi), c.az90 = t0 + a * sinf(psi);
      cmd[0] = c.collective, cmd[1] = c.az0, cmd[2] = c.az90;
      s = swp_limit(&m, &c, SWP_CLOSURE_EXACT, &out, servo, &info);
      CHECK(s == SWP_OK);
      CHECK(ref_limit(0, cmd, SWP_CLOSURE_EXACT, ref, ref_servo, &active, &index) == SWP_OK);
      CHECK(out.collective == ref[0] && out.az0 == ref[1] && out.az90 == ref[2]);
      CHECK(servo[0] == ref_servo[0] && servo[1] == ref_servo[1] && servo[2] == ref_servo[2]);
      CHECK(info.active == active && info.index == index);
      outv[0] = out.collective, outv[1] = out.az0, outv[2] = out.az90;
      CHECK(all_finite(outv, 3) && all_finite(servo, SWP_MAX_SERVOS));
      CHECK(ref_feasible(0, outv, SWP_CLOSURE_EXACT) == 1);
      if (ref_feasible(0, cmd, SWP_CLOSURE_EXACT)) {
        CHECK(info.limited == 0 && info.active == SWP_LIMIT_NONE);
        CHECK(out.collective == c.collective && out.az0 == c.az0 && out.az90 == c.az90);
      } else {
        CHECK(info.limited == 1 && info.active != SWP_LIMIT_NONE);
        CHECK(info.cyclic_scale >= 0.0f && info.cyclic_scale <= 1.0f);
      }
    }
  /* Far outside: collective clamped, then the cyclic. */
  {
    swp_command c = {1.2f, 1.6f, 1.2f}, out;
    swp_limit_info info;
    float servo[SWP_MAX_SERVOS];
    CHECK(swp_limit(&m, &c, SWP_CLOSURE_EXACT, &out, servo, &info) == SWP_OK);
    CHECK(info.collective_clamped == 1 && info.limited == 1);
    CHECK(out.collective < 1.2f && out.collective > 0.0f);
    CHECK(swp_limit(&m, &c, SWP_CLOSURE_EXACT, &out, servo, NULL) == SWP_OK);
    c.az90 = NAN;
    servo[0] = 3.0f;
    CHECK(swp_limit(&m, &c, SWP_CLOSURE_EXACT, &out, servo, &info) == SWP_E_NON_FINITE_INPUT);
    CHECK(servo[0] == 3.0f);
  }
}

static void test_pitch_and_pose(void) {
  swp_model m;
  swp_command c;
  swp_pose pose, tracked;
  float pitch[SWP_MAX_BLADES], ref[SWP_MAX_BLADES], servo[SWP_MAX_SERVOS], p3[3], binding;
  int v;
  CHECK(ref_use("table1", NULL) == 0);
  CHECK(swp_init(&m, NULL) == SWP_OK);
  c.collective = deg(4.0f), c.az0 = deg(9.0f), c.az90 = deg(-2.0f);
  for (v = 0; v <= 1; ++v) {
    CHECK(swp_plate_pose(&m, &c, v, &pose) == SWP_OK);
    p3[0] = pose.h, p3[1] = pose.alpha, p3[2] = pose.beta;
    CHECK(swp_blade_pitch(&m, &pose, 0.0f, v, pitch) == SWP_OK);
    CHECK(ref_blade_pitch(0, p3, 0.0f, v, ref) == SWP_OK);
    CHECK(pitch[0] == ref[0] && pitch[1] == ref[1] && pitch[2] == 0.0f);
    /* The mixer's pose gives the commanded pitch at azimuth 0 and 90 deg. */
    CHECK(fabsf(pitch[0] - c.az0) < 2e-6f);
    CHECK(swp_blade_pitch(&m, &pose, 1.5707964f, v, pitch) == SWP_OK);
    CHECK(fabsf(pitch[0] - c.az90) < 5e-6f);
    CHECK(ref_blade_pitch(1, p3, 1.5707964f, v, ref) == SWP_OK);
    CHECK(fabsf(pitch[0] - ref[0]) < 2e-6f && fabsf(pitch[1] - ref[1]) < 2e-6f);
  }
  /* Servo feedback -> pose -> pitch closes the loop. */
  CHECK(swp_plate_pose(&m, &c, SWP_CLOSURE_EXACT, &pose) == SWP_OK);
  CHECK(swp_mix(&m, &c, SWP_CLOSURE_EXACT, servo) == SWP_OK);
  memset(&tracked, 0, sizeof tracked);
  CHECK(swp_track_pose(&m, servo, 0, &tracked, &binding) == SWP_OK);
  CHECK(binding == 0.0f);
  CHECK(fabsf(tracked.h - pose.h) < 1e-6f && fabsf(tracked.alpha - pose.alpha) < 1e-5f &&
        fabsf(tracked.beta - pose.beta) < 1e-5f);
  pose.beta = NAN;
  pitch[0] = pitch[1] = 9.0f;
  CHECK(swp_blade_pitch(&m, &pose, 0.0f, SWP_CLOSURE_EXACT, pitch) == SWP_E_NON_FINITE_INPUT);
  CHECK(pitch[0] == 9.0f && pitch[1] == 9.0f);
  CHECK(swp_blade_pitch(&m, NULL, 0.0f, SWP_CLOSURE_EXACT, pitch) == SWP_E_INVALID_ARGUMENT);
  servo[0] = NAN;
  CHECK(swp_track_pose(&m, servo, 5, &tracked, NULL) == SWP_E_NON_FINITE_INPUT);
  /* The mixer's other half, and the harmonic command. */
  {
    swp_harmonic hc;
    float s2[SWP_MAX_SERVOS];
    CHECK(swp_plate_pose(&m, &c, SWP_CLOSURE_EXACT, &pose) == SWP_OK);
    CHECK(swp_servo_angles(&m, &pose, s2) == SWP_OK);
    CHECK(swp_mix(&m, &c, SWP_CLOSURE_EXACT, servo) == SWP_OK);
    CHECK(fabsf(s2[0] - servo[0]) < 1e-6f && fabsf(s2[1] - servo[1]) < 1e-6f && fabsf(s2[2] - servo[2]) < 1e-6f);
    hc.collective = deg(4.0f), hc.lateral = deg(3.0f), hc.longitudinal = deg(-2.0f);
    CHECK(swp_mix_harmonic(&m, &hc, SWP_CLOSURE_EXACT, servo) == SWP_OK);
    CHECK(all_finite(servo, SWP_MAX_SERVOS));
  }
}

/* A 4-servo plate: consistent servo angles track with no binding, a
 * perturbed fourth servo binds. */
static void test_four_servos(void) {
  swp_model m;
  swp_params p;
  swp_command c;
  swp_pose pose;
  float servo[SWP_MAX_SERVOS], binding = -1.0f;
  CHECK(ref_use("h4-90", &p) == 0);
  CHECK(swp_init(&m, &p) == SWP_OK);
  CHECK(swp_servo_count(&m) == 4 && swp_blade_count(&m) == 4);
  c.collective = deg(3.0f), c.az0 = deg(6.0f), c.az90 = deg(1.0f);
  CHECK(swp_mix(&m, &c, SWP_CLOSURE_EXACT, servo) == SWP_OK);
  memset(&pose, 0, sizeof pose);
  CHECK(swp_track_pose(&m, servo, 0, &pose, &binding) == SWP_OK);
  CHECK(binding >= 0.0f && binding < 2e-7f);
  servo[3] += 0.02f;
  CHECK(swp_track_pose(&m, servo, 30, &pose, &binding) == SWP_OK);
  CHECK(binding > 5e-5f); /* 0.02 rad on a 17 mm arm moves its ball ~0.3 mm */
  /* The paper closure is only for the paper's rotor. */
  {
    float pitch[SWP_MAX_BLADES];
    CHECK(swp_blade_pitch(&m, &pose, 0.0f, SWP_CLOSURE_PAPER, pitch) == SWP_E_CLOSURE_UNSUPPORTED);
  }
}

int main(void) {
  test_init();
  test_mix();
  test_limit();
  test_pitch_and_pose();
  test_four_servos();
  printf("test_capi: %d checks, %d failures\n", checks, failures);
  return failures == 0 ? 0 : 1;
}
