// Something else on the in-process cell's medium, run by the co-simulation
// beside the cell (InProcessCell::set_disturbance): a babbling node, a tool
// that replays frames, a schedule of faults. The co-simulation services it
// right after the cell, every time it services the cell, and its timer bounds
// the co-simulation's time steps like the cell's own timers do, so it acts at
// exact instants of the simulated clock and a run stays reproducible.
#pragma once

#include "ilc/hal/time.hpp"

namespace ilc::sim {

class Disturbance {
 public:
  virtual ~Disturbance() = default;
  // Handles what is due at `now` (frames it sends go out at `now`).
  virtual void service(hal::Nanos now) = 0;
  // The next instant it has something to do (hal::kNever if none).
  [[nodiscard]] virtual hal::Nanos next_timer() const = 0;
};

}  // namespace ilc::sim
