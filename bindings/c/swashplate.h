/* swashplate C API: the exact mixer, the reachable-set limiter and the blade
 * pitch of the flybar-less swashplate for flight-controller firmware.
 *
 * C99, no C++ in this header. Implemented in swashplate_c.cpp over the
 * library's single-precision (float) core: no heap, no exceptions, no I/O,
 * bounded time. Angles in radians, lengths in metres (docs/flight.md). Any
 * mechanism of docs/model.md: 3 or 4 servos, 1 to 8 blades.
 *
 * Every function returns an int status: SWP_OK (0) or one of SWP_E_*, whose
 * values are those of swashplate::Error (core/errors.def). On failure the output
 * arguments are left untouched (a controller keeps its last good output);
 * on success they are finite (never NaN).
 */
#ifndef SWASHPLATE_C_H
#define SWASHPLATE_C_H

#ifdef __cplusplus
extern "C" {
#endif

/* Status codes: the table swashplate/core/errors.def, one line each (the
 * build fails if this list and the table differ: swashplate_c.cpp). What
 * Status::index and ::amount carry in C++ is in the table; here the index
 * says which servo, blade or input where it matters (swp_status_string
 * names the code). */
#define SWP_OK 0
#define SWP_E_NON_FINITE_INPUT 1      /* an input was NaN or infinite */
#define SWP_E_INVALID_MODEL 2         /* swp_init rejected the parameters (or was not called) */
#define SWP_E_LOWER_ROD_UNREACHABLE 3 /* a servo's pushrod cannot reach between its ball and its arm */
#define SWP_E_UPPER_ROD_UNREACHABLE 4 /* a pitch link cannot reach between its ring ball and its horn */
#define SWP_E_COMMAND_UNREACHABLE 5   /* no plate pose gives this pitch command */
#define SWP_E_ROCKER_SINGULAR 6       /* a servo arm is tangent to its pushrod (serial singularity) */
#define SWP_E_PLATE_SINGULAR 7        /* the plate's constraints are singular (parallel singularity) */
#define SWP_E_BLADE_SINGULAR 8        /* a pitch horn is tangent to its link */
#define SWP_E_NOT_CONVERGED 9         /* swp_track_pose: Newton did not converge */
#define SWP_E_INVALID_ARGUMENT 10     /* null pointer, unknown variant, ... */
#define SWP_E_DEGENERATE 11           /* all-modes elimination degenerate (not returned by this API) */
#define SWP_E_SERVO_TRAVEL_EXCEEDED 12 /* swp_mix: a servo angle beyond its travel (servo_min/max) */
#define SWP_E_NON_FINITE_RESULT 13    /* finite inputs so large that a result overflowed */
#define SWP_E_COMMAND_OFF_BRANCH 14   /* a pitch command past the pitch horn's dead point */
#define SWP_E_MODE_LOST 15            /* tracking jumped to another assembly mode */
#define SWP_E_CLOSURE_UNSUPPORTED 16  /* the paper closure on a rotor that is not the paper's */
#define SWP_E_NO_MASS_DATA 17         /* dynamics on a model without mass data */
#define SWP_STATUS_COUNT 18           /* number of codes: 0 .. SWP_STATUS_COUNT - 1 */

/* The rotating side's closure (swashplate::Closure). */
#define SWP_CLOSURE_EXACT 0 /* the 3-D closure (default) */
#define SWP_CLOSURE_PAPER 1 /* the paper's planar closure (the paper's rotor topology only) */

/* How the ring's yaw is set (swashplate::RingYaw). */
#define SWP_RING_RELATIVE 0 /* R_R = R_NR Ry(theta_t) */
#define SWP_RING_DRIVER 1   /* a driver pin at driver_azimuth */

/* Which way the rotor turns seen from above (swashplate::Rotation); pitch > 0
 * is leading edge up for both: a CW rotor's blade 1 extends along -u. */
#define SWP_ROTATION_CCW 0
#define SWP_ROTATION_CW 1

/* Limits a command can meet (swashplate::Constraint). */
#define SWP_LIMIT_NONE 0
#define SWP_LIMIT_SERVO_MIN 1 /* index: servo 1..n */
#define SWP_LIMIT_SERVO_MAX 2 /* index: servo 1..n */
#define SWP_LIMIT_LOWER_ROD 3 /* index: pushrod 1..n */
#define SWP_LIMIT_UPPER_ROD 4 /* index: 1 collective, 2 az0, 3 az90 */
#define SWP_LIMIT_OTHER 5

/* Capacities: arrays of servo angles have SWP_MAX_SERVOS entries (the
 * model's servo count used, the rest zero), arrays of blade pitches
 * SWP_MAX_BLADES. */
#define SWP_MAX_SERVOS 4
#define SWP_MAX_BLADES 8

/* One servo (docs/model.md, section 2; m, rad, in {0}: X0 to the nose, Y0 up
 * the shaft, Z0 to the right). The arm's ball is pivot + Rot(axis, phi) arm. */
typedef struct swp_servo {
  float pivot[3];  /* A_i: a point on the output axis */
  float axis[3];   /* a_i: unit vector; phi > 0 turns right-handed about it */
  float arm[3];    /* c_i: pivot to the arm's ball at phi = 0 */
  float ball[3];   /* B_i^p: the plate's ball, plate frame, from the plate centre */
  float rod;       /* l_i: pushrod length */
  float travel_min, travel_max; /* rad; must contain phi_ref strictly */
} swp_servo;

/* The kinematic description of a mechanism (the C API needs no mass data). */
typedef struct swp_params {
  float plate_height;   /* H */
  float guide_azimuth;  /* psi_g (rad) */
  int servo_count;      /* 3 or 4 */
  swp_servo servo[SWP_MAX_SERVOS];
  int blades;           /* 1..8 */
  float hub_height;     /* H_R */
  int ring_yaw;         /* SWP_RING_* */
  float driver_azimuth; /* psi_d (rad, CCW from the nose seen from above, at theta_t = 0), with SWP_RING_DRIVER */
  float feathering_axis[3]; /* blade 1 at theta_t = 0: u (unit) */
  float horn[3];        /* E^0 - Q */
  float ring_ball[3];   /* D^R, ring frame from the plate centre */
  float link;           /* l_R */
  int rotation;         /* SWP_ROTATION_* (swp_default_params: CCW) */
} swp_params;

/* The model: opaque storage for the float core's model, filled by swp_init.
 * Plain memory (static, stack or a struct member), no allocation. */
#define SWP_MODEL_WORDS 640
typedef struct swp_model {
  float storage[SWP_MODEL_WORDS];
} swp_model;

/* The paper's pitch command (rad): collective, blade 1's pitch at azimuth 0
 * and at azimuth 90 deg. Cyclic vector: (az0 - collective, az90 - collective). */
typedef struct swp_command {
  float collective;
  float az0;
  float az90;
} swp_command;

/* The first-harmonic command (rad, docs/model.md eq. 4.6): blade 1's pitch
 * over a revolution has mean `collective` and first harmonic
 * s (lateral cos psi - longitudinal sin psi), psi blade 1's azimuth (CCW from
 * the nose seen from above), s = +1 for a CCW rotor, -1 for a CW one:
 * lateral > 0 rolls right (right disc down), longitudinal > 0 pitches the
 * nose up, given the disc's 90 deg lag. */
typedef struct swp_harmonic {
  float collective;
  float lateral;
  float longitudinal;
} swp_harmonic;

/* Plate pose: height h (m) from the design pose, tilts alpha, beta (rad). */
typedef struct swp_pose {
  float h;
  float alpha;
  float beta;
} swp_pose;

/* What swp_limit did. */
typedef struct swp_limit_info {
  int limited;            /* 1 if the command was changed */
  int collective_clamped; /* 1 if the collective alone was out of reach */
  int active;             /* SWP_LIMIT_*: constraint at the returned boundary point */
  int index;              /* its servo / rod / input index */
  float collective_scale; /* collective out / in */
  float cyclic_scale;     /* cyclic vector out / in */
} swp_limit_info;

/* Table 1 of the paper (SI) with +-60 deg servo travel. */
void swp_default_params(swp_params* p);

/* Build the model from p (NULL: the defaults). SWP_E_INVALID_MODEL if the
 * parameters describe no mechanism (the model is then marked invalid and
 * every call on it returns SWP_E_INVALID_MODEL); SWP_E_INVALID_ARGUMENT if m
 * is NULL. */
int swp_init(swp_model* m, const swp_params* p);

/* The model's servo and blade counts (0 for an invalid model or NULL). */
int swp_servo_count(const swp_model* m);
int swp_blade_count(const swp_model* m);

/* The exact mixer: pitch command -> servo angles (rad). */
int swp_mix(const swp_model* m, const swp_command* cmd, int closure, float servo[SWP_MAX_SERVOS]);

/* The same for a first-harmonic command. */
int swp_mix_harmonic(const swp_model* m, const swp_harmonic* cmd, int closure, float servo[SWP_MAX_SERVOS]);

/* Pitch command -> plate pose (the mixer's first half). */
int swp_plate_pose(const swp_model* m, const swp_command* cmd, int closure, swp_pose* pose);

/* Plate pose -> servo angles (the mixer's second half; no travel check). */
int swp_servo_angles(const swp_model* m, const swp_pose* pose, float servo[SWP_MAX_SERVOS]);

/* Bring any command into the reachable set (servo travel and rods): kept if
 * feasible; else the collective is clamped first (if needed) and the cyclic
 * vector scaled along its ray to the boundary, by a fixed 24-step bisection
 * (at most 52 mixer evaluations; 1 when the command is inside). out and
 * servo receive the reachable command and its servo angles; info (may be
 * NULL) what was done. */
int swp_limit(const swp_model* m, const swp_command* in, int closure, swp_command* out,
              float servo[SWP_MAX_SERVOS], swp_limit_info* info);

/* Blade pitches (rad) at rotor azimuth (rad) for a plate pose (from
 * swp_plate_pose or swp_track_pose). */
int swp_blade_pitch(const swp_model* m, const swp_pose* pose, float azimuth, int closure,
                    float pitch[SWP_MAX_BLADES]);

/* Measured servo angles -> plate pose by Newton from the previous pose:
 * pose is the seed on input and the result on output (start from a zeroed
 * pose, the design pose). At most max_iterations steps (<= 0: 10). With 4
 * servos the least-squares pose; binding (may be NULL) receives the largest
 * rod-length mismatch there (m; 0 with 3 servos). */
int swp_track_pose(const swp_model* m, const float servo[SWP_MAX_SERVOS], int max_iterations, swp_pose* pose,
                   float* binding);

/* Name of a status code (static string). */
const char* swp_status_string(int status);

#ifdef __cplusplus
}
#endif

#endif /* SWASHPLATE_C_H */
