/* The C API (runtime/c/include/boomgov/boomgov.h), compiled as C99: load errors, reset, a
 * governed loop in which the C caller integrates a crude model of its own (the governor only
 * sees states), invalid input, status strings. Run under ASan + UBSan in CI like every test.
 * Usage: boomgov_test_c_api ARTIFACT.json SIGNED.json KEY.pub OTHER.pub (SIGNED signed with KEY) */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "boomgov/boomgov.h"

static int failures = 0;
#define CHECK(condition)                                              \
  do {                                                                \
    if (!(condition)) {                                               \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #condition); \
      ++failures;                                                     \
    }                                                                 \
  } while (0)

static const double kDeg = 3.14159265358979323846 / 180.0;

int main(int argc, char** argv) {
  if (argc != 5) {
    fprintf(stderr, "usage: %s ARTIFACT.json SIGNED.json KEY.pub OTHER.pub\n", argv[0]);
    return 2;
  }
  char error[512];

  /* A missing file: NULL and a message naming it; a tiny buffer truncates and terminates. */
  CHECK(boomgov_governor_load("/nonexistent/site.artifact.json", error, sizeof error) == NULL);
  CHECK(strstr(error, "/nonexistent/site.artifact.json") != NULL);
  char tiny[8];
  CHECK(boomgov_governor_load("/nonexistent/site.artifact.json", tiny, sizeof tiny) == NULL);
  CHECK(strlen(tiny) == 7);
  CHECK(boomgov_governor_load(NULL, error, sizeof error) == NULL);
  CHECK(boomgov_governor_load("/nonexistent", NULL, 0) == NULL);
  boomgov_governor_free(NULL);

  /* Signatures: the signed artifact loads with its key; refused unsigned, or with another key. */
  boomgov_governor* signed_one = boomgov_governor_load_signed(argv[2], argv[3], error, sizeof error);
  CHECK(signed_one != NULL);
  boomgov_governor_free(signed_one);
  CHECK(boomgov_governor_load_signed(argv[1], argv[3], error, sizeof error) == NULL);
  CHECK(strstr(error, "signature") != NULL);
  CHECK(boomgov_governor_load_signed(argv[2], argv[4], error, sizeof error) == NULL);
  CHECK(boomgov_governor_load_signed(argv[2], NULL, error, sizeof error) == NULL);
  CHECK(boomgov_governor_load_signed(argv[2], "/nonexistent/key.pub", error, sizeof error) == NULL);
  CHECK(strstr(error, "/nonexistent/key.pub") != NULL);

  boomgov_governor* g = boomgov_governor_load(argv[1], error, sizeof error);
  if (!g) {
    fprintf(stderr, "load failed: %s\n", error);
    return 1;
  }
  CHECK(error[0] == '\0');
  CHECK(fabs(boomgov_governor_period(g) - 0.01) < 1e-12);
  CHECK(boomgov_control_period(g) > 0.0 && boomgov_control_period(g) <= boomgov_governor_period(g));
  boomgov_limits limits;
  CHECK(boomgov_governor_limits(g, &limits) == 0);
  CHECK(boomgov_governor_limits(g, NULL) == -1);
  CHECK(fabs(limits.swing - 5.0 * kDeg) < 1e-12);
  CHECK(limits.pitch_min < limits.pitch_max);
  CHECK(limits.obstacles == 3 && limits.polygons > 0);

  /* The paper's start: at rest at (105, 90) deg; reference 1 (59, -48) deg. */
  double x[8] = {0, 0, 105 * kDeg, 90 * kDeg, 0, 0, 0, 0};
  const double v0[2] = {105 * kDeg, 90 * kDeg}, r[2] = {59 * kDeg, -48 * kDeg};
  double v[2] = {0, 0}, margin = -1, u[2];
  CHECK(boomgov_governor_step(g, x, r, v, &margin) == BOOMGOV_NOT_RESET);
  CHECK(boomgov_governor_reset(g, x, v0, v, &margin) == BOOMGOV_OK);
  CHECK(v[0] == v0[0] && v[1] == v0[1] && margin > 0.0);

  /* 20 s of governor periods over a first-order stand-in for the closed loop (each joint follows
   * v with a 1 s time constant, no swing): v must move monotonically towards r and stay finite. */
  const double ts = boomgov_governor_period(g);
  double distance = hypot(r[0] - v[0], r[1] - v[1]);
  int moved = 0;
  for (int k = 0; k < 2000; ++k) {
    const boomgov_status s = boomgov_governor_step(g, x, r, v, &margin);
    CHECK(s == BOOMGOV_OK || s == BOOMGOV_HOLDING || s == BOOMGOV_STALLED);
    CHECK(isfinite(v[0]) && isfinite(v[1]) && margin >= 0.0);
    CHECK(boomgov_governor_torque(g, x, v, u) == BOOMGOV_OK && isfinite(u[0]) && isfinite(u[1]));
    const double now = hypot(r[0] - v[0], r[1] - v[1]);
    CHECK(now <= distance + 1e-12);
    moved += now < distance;
    distance = now;
    for (int j = 2; j < 4; ++j) {
      x[j + 4] = (v[j - 2] - x[j]) / 1.0;
      x[j] += ts * x[j + 4];
    }
  }
  CHECK(moved > 100);
  CHECK(strlen(boomgov_governor_limiting(g)) > 0);
  /* A payload once the crane was still for a second, NaN before; NULL reads NaN. */
  CHECK(isnan(boomgov_governor_payload_at_rest(g)) || boomgov_governor_payload_at_rest(g) > 0.0);
  CHECK(isnan(boomgov_governor_payload_at_rest(NULL)));

  /* Invalid input: NaN, NULL; the governor keeps working afterwards. */
  double bad[8];
  memcpy(bad, x, sizeof bad);
  bad[2] = NAN;
  CHECK(boomgov_governor_step(g, bad, r, v, &margin) == BOOMGOV_INVALID_INPUT);
  CHECK(boomgov_governor_step(g, NULL, r, v, &margin) == BOOMGOV_INVALID_INPUT);
  CHECK(boomgov_governor_step(NULL, x, r, v, &margin) == BOOMGOV_INVALID_INPUT);
  CHECK(boomgov_governor_torque(g, x, v, NULL) == BOOMGOV_INVALID_INPUT);
  const double inf_r[2] = {INFINITY, 0};
  CHECK(boomgov_governor_step(g, x, inf_r, v, &margin) == BOOMGOV_INVALID_INPUT);
  CHECK(boomgov_governor_step(g, x, r, NULL, NULL) != BOOMGOV_INVALID_INPUT);

  /* A start beyond the swing limit (10 deg against 5) is refused. */
  double swinging[8] = {10 * kDeg, 0, 105 * kDeg, 90 * kDeg, 0, 0, 0, 0};
  CHECK(boomgov_governor_reset(g, swinging, v0, v, &margin) == BOOMGOV_INFEASIBLE_START);
  char why[256];
  CHECK(boomgov_governor_start_problem(g, swinging, v0, why, sizeof why) == 0);
  CHECK(strstr(why, "the state violates swing") == why);
  const double at_rest[8] = {0, 0, 105 * kDeg, 90 * kDeg, 0, 0, 0, 0};
  CHECK(boomgov_governor_start_problem(g, at_rest, v0, why, sizeof why) == 0 && why[0] == '\0');
  CHECK(boomgov_governor_start_problem(g, swinging, v0, NULL, 0) == -1);
  CHECK(boomgov_governor_step(g, x, r, v, &margin) == BOOMGOV_INFEASIBLE_START);

  /* The payload of a lift: the paper's artifact covers its nominal 3.5 kg, measured exactly, only;
   * a refusal keeps the payload, an accepted one asks for a reset before the next step. */
  CHECK(boomgov_governor_set_payload(g, 4.0, 0.0) == BOOMGOV_PAYLOAD_REFUSED);
  CHECK(boomgov_governor_set_payload(g, 3.5, 0.05) == BOOMGOV_PAYLOAD_REFUSED);
  CHECK(boomgov_governor_set_payload(g, NAN, 0.0) == BOOMGOV_PAYLOAD_REFUSED);
  CHECK(boomgov_governor_set_payload(NULL, 3.5, 0.0) == BOOMGOV_INVALID_INPUT);
  CHECK(boomgov_governor_set_payload(g, 3.5, 0.0) == BOOMGOV_OK);
  CHECK(boomgov_governor_step(g, x, r, v, &margin) == BOOMGOV_NOT_RESET);
  const double rest[8] = {0, 0, 105 * kDeg, 90 * kDeg, 0, 0, 0, 0};
  CHECK(boomgov_governor_reset(g, rest, v0, v, &margin) == BOOMGOV_OK);
  CHECK(boomgov_governor_step(g, rest, r, v, &margin) == BOOMGOV_OK);
  CHECK(strcmp(boomgov_status_string(BOOMGOV_PAYLOAD_REFUSED), "payload_refused") == 0);

  CHECK(strcmp(boomgov_status_string(BOOMGOV_HOLDING), "holding") == 0);
  CHECK(strcmp(boomgov_status_string(BOOMGOV_NOT_RESET), "not_reset") == 0);
  CHECK(strcmp(boomgov_status_string(42), "unknown") == 0);
  CHECK(strcmp(boomgov_status_string(-1), "unknown") == 0);
  CHECK(strlen(boomgov_version()) > 0);
  boomgov_governor_free(g);
  if (failures) fprintf(stderr, "%d checks failed\n", failures);
  else printf("C API: all checks passed\n");
  return failures ? 1 : 0;
}
