// A monotonic clock whose time moves only when someone sleeps on it: the
// clock of a simulation in simulated time (the in-process experiment without
// a bus, tests). sleep_until(t) jumps to t; time never runs backwards.
// Satisfies MonotonicClock (wake.hpp), so ClockTrigger<ManualClock> runs a
// loop at a real period's spacing, deterministically and at once.
#pragma once

#include "ilc/loop/loop_time.hpp"

namespace ilc::loop {

class ManualClock {
 public:
  explicit constexpr ManualClock(Nanos start = 0) noexcept : now_(start) {}
  constexpr Nanos now() noexcept { return now_; }
  constexpr bool sleep_until(Nanos t) noexcept {
    if (t > now_) now_ = t;
    return true;
  }
  constexpr void advance(Nanos d) noexcept {
    if (d > 0) now_ = add_saturating(now_, d);
  }

 private:
  Nanos now_;
};

}  // namespace ilc::loop
