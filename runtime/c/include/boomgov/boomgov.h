/* boomgov C API: the Explicit Reference Governor of a compiled site, for controllers written in
 * C or any language with a C FFI (docs/api_c.md). C99; no C++ exception crosses it.
 *
 * Use: load an artifact once (allocates), reset with the crane's state, then call
 * boomgov_governor_step every governor period (boomgov_governor_period, 10 ms by default) with
 * the measured state and the operator's requested reference; apply the returned v through the
 * inner loop, whose torque boomgov_governor_torque gives at the control period. step and torque
 * allocate nothing and never fail silently: they return a status.
 *
 * Units: SI. x = [theta1, theta2, theta3, theta4, dtheta1, dtheta2, dtheta3, dtheta4] [rad, rad/s]
 * (theta1, theta2 the payload's radial and tangential swing, theta3 the boom pitch from the
 * vertical, theta4 the yaw); references r and v = [theta3, theta4] [rad]; torques [N m].
 *
 * A handle is not thread-safe: one thread steps it. Distinct handles are independent. */
#ifndef BOOMGOV_BOOMGOV_H
#define BOOMGOV_BOOMGOV_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* What a reset or step did; the same values as boomgov::GovernorStatus. */
typedef enum boomgov_status {
  BOOMGOV_OK = 0,               /* v moved towards r, or has reached it */
  BOOMGOV_HOLDING = 1,          /* the candidate failed the one-step check: v kept */
  BOOMGOV_STALLED = 2,          /* r not reached and v has not moved for erg.stall_time */
  BOOMGOV_INFEASIBLE_START = 3, /* the state violates a constraint: v is held, nothing moves */
  BOOMGOV_INVALID_INPUT = 4,    /* a non-finite state or reference, or a null pointer */
  BOOMGOV_NOT_RESET = 5,        /* step before a successful reset */
  BOOMGOV_PAYLOAD_REFUSED = 6   /* set_payload: outside the compiled payload range, accuracy worse than compiled, or not a measurement */
} boomgov_status;

typedef struct boomgov_governor boomgov_governor; /* opaque */

/* The limits the governor enforces, as compiled into the artifact. */
typedef struct boomgov_limits {
  double pitch_min, pitch_max; /* theta3 [rad] */
  double swing;                /* |theta1|, |theta2| <= swing [rad] */
  double ground_z;             /* the load stays above it [m] */
  double load_radius;          /* [m] */
  int obstacles;               /* obstacle boxes of the site */
  int polygons;                /* convex pieces of their tangent embedding */
} boomgov_limits;

/* Loads and checks a compiled artifact (docs/formats.md). On failure returns NULL and writes a
 * one-line message naming the file and the field into error (truncated to error_size, always
 * NUL-terminated when error_size > 0; error may be NULL). */
boomgov_governor* boomgov_governor_load(const char* artifact_path, char* error, size_t error_size);
/* The same, refusing an artifact that is unsigned or not signed by the key in the public key file
 * trusted_key_path (written by `boomgov keygen`; docs/formats.md "Signatures and trust"). For
 * artifacts that cross a trust boundary, e.g. from the office to the crane. */
boomgov_governor* boomgov_governor_load_signed(const char* artifact_path, const char* trusted_key_path, char* error,
                                               size_t error_size);
void boomgov_governor_free(boomgov_governor* governor); /* NULL is allowed */

/* Starts from state x0 with applied reference v0 (usually x0's pitch and yaw). Writes the applied
 * reference to v and the dynamic safety margin to margin (either may be NULL). */
boomgov_status boomgov_governor_reset(boomgov_governor* governor, const double x0[8], const double v0[2], double v[2],
                                      double* margin);
/* Why reset would refuse this start (BOOMGOV_INFEASIBLE_START), as one line in `text` (truncated
 * to text_size, always terminated): the constraint the state violates, the torque limit, the
 * pitch the measured payload's inner loop is not certified for (with the certified range), or
 * the constraint that makes the margin negative; "" when reset accepts it. Returns 0, or -1 for
 * a NULL argument. Allocates: for the operator's message, not for the control loop. */
int boomgov_governor_start_problem(const boomgov_governor* governor, const double x0[8], const double v0[2], char* text,
                                   size_t text_size);
/* The payload measured at the start of a lift [kg] and the load cell's relative accuracy (0.05 for
 * +-5 %), without recompiling: the inner loop's gravity feed-forward and the governor's prediction
 * take this mass, the gain and the certified pitch range come from its compiled load case
 * (docs/erg.md, "Payload"). Allocates nothing. BOOMGOV_PAYLOAD_REFUSED (previous payload kept)
 * outside the artifact's payload range, with an accuracy worse than it was certified for, or for
 * a mass or accuracy that is not finite (or not positive, or negative);
 * BOOMGOV_OK otherwise, after which the governor must be reset before it steps. Until called, the
 * artifact's nominal payload (crane.payload_mass) measured exactly. */
boomgov_status boomgov_governor_set_payload(boomgov_governor* governor, double mass, double accuracy);
/* One governor period: x measured, r requested; v the reference to apply until the next step. */
boomgov_status boomgov_governor_step(boomgov_governor* governor, const double x[8], const double r[2], double v[2],
                                     double* margin);
/* The inner loop (paper eq 20): u = -K (x - x_v) + u_eq(v), with the artifact's gain (or its
 * schedule at v's pitch). With integral action (an artifact compiled with controller.integral)
 * u = -K (x - x_v) - K_i xi + u_eq(v), and the handle keeps xi: reset sets it to 0, each torque
 * call advances it by one control period (call it exactly once per control period), each step
 * reads it. Returns BOOMGOV_OK or BOOMGOV_INVALID_INPUT. */
boomgov_status boomgov_governor_torque(const boomgov_governor* governor, const double x[8], const double v[2], double u[2]);

/* The governor period Ts [s] and the inner loop's control period [s] the artifact was compiled for. */
double boomgov_governor_period(const boomgov_governor* governor);
double boomgov_control_period(const boomgov_governor* governor);
/* Fills *limits; returns 0, or -1 for a NULL argument. */
int boomgov_governor_limits(const boomgov_governor* governor, boomgov_limits* limits);
/* The constraint that set the last margin ("wall (polygon 3)", "swing_radial_max", ...) or "". */
const char* boomgov_governor_limiting(const boomgov_governor* governor);
/* The payload the boom's pitch torque held while the crane was still for a second or more [kg]
 * (the current or the last rest, since the last reset or set_payload); NaN before, or for NULL.
 * Far from the payload given to boomgov_governor_set_payload, the load cell is wrong. */
double boomgov_governor_payload_at_rest(const boomgov_governor* governor);

/* "ok", "holding", ...; "unknown" for any other int (a status read back from a PLC register). */
const char* boomgov_status_string(int status);
const char* boomgov_version(void);

#ifdef __cplusplus
}
#endif

#endif /* BOOMGOV_BOOMGOV_H */
