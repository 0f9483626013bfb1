// What a trigger's wait returns to the executor, and the concept a trigger
// satisfies. Three triggers exist: ClockTrigger (absolute-time sleeps on a
// monotonic clock, clock_trigger.hpp), ExternalTrigger (the hardware
// delivers the tick, e.g. a CANopen SYNC, external_trigger.hpp) and
// ImmediateTrigger (lockstep: every release at once, immediate_trigger.hpp).
#pragma once

#include <concepts>
#include <cstdint>

#include "ilc/loop/cycle_status.hpp"
#include "ilc/loop/loop_time.hpp"

namespace ilc::loop {

struct Wake {
  WaitStatus status = WaitStatus::kOk;
  Nanos release = 0;         // the time the cycle is released for (the deadline slept to, or the tick's time)
  Nanos woke = 0;            // when the loop thread actually ran again (same clock)
  std::uint32_t missed = 0;  // releases the trigger itself had to drop (external ticks)
};

// A trigger:
//   now()                      the monotonic clock the schedule is kept on;
//   wait(expected, not_before) block until the next release. `expected` is the
//                              scheduled release (ClockTrigger sleeps until it;
//                              ExternalTrigger uses it for its timeout);
//                              `not_before` asks an external trigger to drop
//                              ticks stamped earlier (OverrunPolicy::kSkip).
//   kReleasesFollowSchedule    true when the release is always `expected`
//                              (ClockTrigger): then the releases the skip
//                              policy drops are counted from the schedule. False
//                              when the trigger decides (ExternalTrigger,
//                              ImmediateTrigger): then
//                              only the ticks it really dropped are counted, in
//                              Wake::missed, so that nothing is counted twice.
template <typename T>
concept CycleTrigger = requires(T t, Nanos n) {
  { t.now() } noexcept -> std::same_as<Nanos>;
  { t.wait(n, n) } noexcept -> std::same_as<Wake>;
  { T::kReleasesFollowSchedule } -> std::convertible_to<bool>;
};

// A monotonic clock for ClockTrigger: now() in ns; sleep_until(t) returns
// when now() >= t (absolute deadline, so that the schedule does not drift by
// the time spent computing the sleep), false on a clock failure.
template <typename C>
concept MonotonicClock = requires(C c, Nanos n) {
  { c.now() } noexcept -> std::same_as<Nanos>;
  { c.sleep_until(n) } noexcept -> std::same_as<bool>;
};

}  // namespace ilc::loop
