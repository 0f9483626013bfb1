// CLOCK_MONOTONIC for the cycle loop on Linux: now() via clock_gettime (vDSO,
// no system call) and sleep_until() via clock_nanosleep(CLOCK_MONOTONIC,
// TIMER_ABSTIME), the cyclictest way: an absolute deadline, so the period does
// not drift by the time spent in the cycle. Satisfies ilc::loop::MonotonicClock.
#pragma once

#include "ilc/loop/loop_time.hpp"

namespace ilc::timing {

class MonotonicClock {
 public:
  loop::Nanos now() noexcept;
  // Returns when CLOCK_MONOTONIC >= deadline (at once if it already is).
  // EINTR (a signal) resumes the same absolute sleep; any other error returns
  // false.
  bool sleep_until(loop::Nanos deadline) noexcept;
};

}  // namespace ilc::timing
