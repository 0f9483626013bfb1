// The clock of a simulated cell on a medium with a manual clock (the in-process
// loopback medium, the firmware's in-image StaticMedium): now() is the medium's
// time, and sleeping until t advances the medium to t at once. The cell loop
// and the co-simulation run on it without real time passing.
#pragma once

#include "ilc/loop/loop_time.hpp"

namespace ilc::canopen {

template <typename Medium>
struct MediumClock {
  Medium* medium;
  loop::Nanos now() noexcept { return medium->now(); }
  bool sleep_until(loop::Nanos t) noexcept {
    const loop::Nanos n = medium->now();
    if (t > n) medium->advance(t - n);
    return true;
  }
};

}  // namespace ilc::canopen
