// The clock-driven trigger: the loop sleeps until an absolute deadline on a
// monotonic clock (on Linux clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME),
// ilc/timing/monotonic_clock.hpp; on a microcontroller a timer). Sleeping to
// an absolute time, not for a relative duration, keeps the period exact: the
// time spent in the cycle and in computing the sleep does not accumulate.
#pragma once

#include "ilc/loop/wake.hpp"

namespace ilc::loop {

template <MonotonicClock Clock>
class ClockTrigger {
 public:
  static constexpr bool kReleasesFollowSchedule = true;

  explicit constexpr ClockTrigger(Clock& clock) noexcept : clock_(clock) {}

  Nanos now() noexcept { return clock_.now(); }

  // A deadline already in the past returns at once (the kCount policy relies
  // on that to catch up). not_before is meaningless for a clock: the
  // executor's schedule already lies in the future under kSkip.
  Wake wait(Nanos expected, Nanos /*not_before*/) noexcept {
    Wake w;
    w.release = expected;
    if (!clock_.sleep_until(expected)) {
      w.status = WaitStatus::kError;
    }
    w.woke = clock_.now();
    return w;
  }

  Clock& clock() noexcept { return clock_; }

 private:
  Clock& clock_;
};

}  // namespace ilc::loop
