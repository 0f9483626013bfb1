// The lockstep trigger: every cycle is released at once, as soon as the
// previous one is done (the release is the time of the wait). Used to run a
// loop as fast as its parts allow (tests, lockstep runs over a bus where the
// hardware's read() itself waits for the answers). The executor's period
// stays the nominal one: a cycle that takes longer than it is counted as an
// overrun, so the statistics say whether the loop would have kept a real
// period.
#pragma once

#include "ilc/loop/wake.hpp"

namespace ilc::loop {

template <typename Clock>
  requires requires(Clock c) {
    { c.now() } noexcept -> std::same_as<Nanos>;
  }
class ImmediateTrigger {
 public:
  static constexpr bool kReleasesFollowSchedule = false;  // releases are "now", not the schedule

  explicit constexpr ImmediateTrigger(Clock& clock) noexcept : clock_(clock) {}

  Nanos now() noexcept { return clock_.now(); }

  Wake wait(Nanos /*expected*/, Nanos /*not_before*/) noexcept {
    Wake w;
    w.release = clock_.now();
    w.woke = w.release;
    return w;
  }

  Clock& clock() noexcept { return clock_; }

 private:
  Clock& clock_;
};

}  // namespace ilc::loop
