// What the cycle executor measures: counters and two fixed-bin histograms
// (wake-up latency = woke - release; update time = duration of the update
// step). Owned by the loop thread; read it after run() has returned.
#pragma once

#include <cstdint>

#include "ilc/loop/latency_histogram.hpp"

namespace ilc::loop {

template <std::uint32_t Bins>
struct CycleStatistics {
  std::uint64_t cycles = 0;       // cycles executed (read + update + write)
  std::uint32_t overruns = 0;     // cycles that finished after their deadline
  std::uint32_t skipped = 0;      // releases dropped (kSkip) or ticks missed (external trigger)
  std::uint32_t log_drops = 0;    // log records the log refused (its push() returned false)
  Nanos worst_finish_late = 0;    // max over overrunning cycles of (finished - deadline)
  LatencyHistogram<Bins> wake_latency{};
  LatencyHistogram<Bins> update_time{};

  constexpr void reset() noexcept { *this = CycleStatistics{}; }
};

}  // namespace ilc::loop
