// What the cycle loop does when a cycle overruns, as a pure function of the
// schedule (no clock, no OS: tested with plain numbers).
//
// Cycle n is released at R_n and must be finished by its deadline, the next
// release R_n + period. It overruns when it finishes at F > R_n + period
// (finishing exactly at the deadline is on time). Then:
//   kCount  keep the schedule: the next release stays R_n + period (already
//           past, so the next cycle starts at once and the loop catches up by
//           running late cycles back to back); the overrun is counted. No
//           cycle is lost; latency piles up until the loop has caught up.
//   kSkip   drop the releases that were missed and realign to the grid: the
//           next release is the first R_n + j * period that lies strictly
//           after F (j >= 2); the j - 1 dropped releases are counted as
//           skipped. The time grid (phase) is kept, the cycle count is not.
//   kStop   stop safely: the executor commands the hardware's safe_stop()
//           and returns LoopExit::kOverrun.
// With period <= 0 there is no schedule: the caller rejects that before use.
#pragma once

#include <cstdint>

#include "ilc/loop/loop_time.hpp"

namespace ilc::loop {

enum class OverrunPolicy : std::uint8_t { kCount, kSkip, kStop };

constexpr const char* to_string(OverrunPolicy p) noexcept {
  switch (p) {
    case OverrunPolicy::kCount: return "count";
    case OverrunPolicy::kSkip: return "skip";
    case OverrunPolicy::kStop: return "stop";
  }
  return "unknown";
}

struct NextRelease {
  Nanos release = 0;          // when the next cycle is released
  std::uint32_t skipped = 0;  // releases dropped (kSkip only)
  bool overrun = false;       // this cycle finished after its deadline
  bool stop = false;          // kStop and overrun: do not run another cycle
};

// release: R_n of the cycle that just finished; finished: F. period > 0.
constexpr NextRelease plan_next_release(Nanos release, Nanos period, Nanos finished, OverrunPolicy policy) noexcept {
  NextRelease next;
  const Nanos deadline = release + period;
  next.release = deadline;
  next.overrun = finished > deadline;
  if (!next.overrun) return next;
  switch (policy) {
    case OverrunPolicy::kCount:
      break;
    case OverrunPolicy::kSkip: {
      // smallest j with R_n + j * period > F: j = floor((F - R_n) / period) + 1 (>= 2 here)
      const Nanos j = (finished - release) / period + 1;
      next.release = release + j * period;
      const Nanos dropped = j - 1;
      next.skipped = dropped > static_cast<Nanos>(UINT32_MAX) ? UINT32_MAX : static_cast<std::uint32_t>(dropped);
      break;
    }
    case OverrunPolicy::kStop:
      next.stop = true;
      break;
  }
  return next;
}

}  // namespace ilc::loop
