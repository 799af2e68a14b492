#pragma once
// The rates of the governed loop, stored once (docs/formats.md, artifact "simulation"): the crane
// model is integrated at plant_step, the inner loop u = -K (x - x_v) + u_eq(v) is held over
// control_every steps, and the governor steps every governor_every steps, which is also the
// horizon of its one-step prediction.

namespace boomgov {

struct LoopTiming {
  double plant_step = 1e-3;  // [s]
  int control_every = 1;     // inner-loop period, in plant steps
  int governor_every = 10;   // governor period Ts, in plant steps (a whole multiple of control_every)
  double control_period() const { return control_every * plant_step; }    // [s]
  double governor_period() const { return governor_every * plant_step; }  // Ts [s]
};

}  // namespace boomgov
