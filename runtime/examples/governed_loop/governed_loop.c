/* The same governed loop through the C API (boomgov/boomgov.h), as a PLC integration would write
 * it. The crane here is an idealised stand-in: the joints follow the applied reference v with a
 * first-order lag and the load does not swing; a real controller reads x from its sensors.
 *   governed_loop_c ARTIFACT.json START_PITCH START_YAW GOAL_PITCH GOAL_YAW   (degrees)
 * Exits 0 when v reaches the goal, 1 otherwise, 2 on bad input. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "boomgov/boomgov.h"

int main(int argc, char** argv) {
  const double deg = 3.14159265358979323846 / 180.0;
  if (argc != 6) {
    fprintf(stderr, "usage: %s ARTIFACT.json START_PITCH START_YAW GOAL_PITCH GOAL_YAW (deg)\n", argv[0]);
    return 2;
  }
  char error[512];
  boomgov_governor* g = boomgov_governor_load(argv[1], error, sizeof error);
  if (!g) {
    fprintf(stderr, "governed_loop_c: %s\n", error);
    return 2;
  }
  double x[8] = {0, 0, atof(argv[2]) * deg, atof(argv[3]) * deg, 0, 0, 0, 0};
  const double r[2] = {atof(argv[4]) * deg, atof(argv[5]) * deg};
  const double v0[2] = {x[2], x[3]};
  double v[2], margin = 0.0;
  int status = boomgov_governor_reset(g, x, v0, v, &margin);
  const double period = boomgov_governor_period(g), lag = 0.5; /* [s] */
  for (int k = 0; status != BOOMGOV_INFEASIBLE_START && k < (int)(60.0 / period); ++k) {
    status = boomgov_governor_step(g, x, r, v, &margin);
    if (status == BOOMGOV_INVALID_INPUT) break;
    for (int j = 0; j < 2; ++j) { /* the stand-in crane over one period */
      x[6 + j] = (v[j] - x[2 + j]) / lag;
      x[2 + j] += period * x[6 + j];
    }
    if (v[0] == r[0] && v[1] == r[1]) {
      printf("v reached the goal after %.2f s (status %s)\n", (k + 1) * period, boomgov_status_string(status));
      boomgov_governor_free(g);
      return 0;
    }
  }
  printf("v did not reach the goal: status %s, limiting %s\n", boomgov_status_string(status), boomgov_governor_limiting(g));
  boomgov_governor_free(g);
  return 1;
}
