// What the cycle executor measures: counters and fixed-bin histograms of the
// wake-up latency (woke - release) and of the time each part of the cycle
// took (read, update, write). Owned by the loop thread; read it after run()
// has returned.
#pragma once

#include <cstdint>

#include "ilc/loop/latency_histogram.hpp"

namespace ilc::loop {

template <std::uint32_t Bins>
struct CycleStatistics {
  // latency_bin: the wake-up latency's bin width; work_bin: read, update and
  // write's (0: the same as latency_bin). A step of a few hundred ns needs
  // bins of ns, a wake-up latency of ms a range of 100 ms.
  explicit constexpr CycleStatistics(Nanos latency_bin = kNanosPerMicro, Nanos work_bin = 0) noexcept
      : wake_latency(latency_bin),
        read_time(work_bin > 0 ? work_bin : latency_bin),
        update_time(work_bin > 0 ? work_bin : latency_bin),
        write_time(work_bin > 0 ? work_bin : latency_bin) {}

  std::uint64_t cycles = 0;       // cycles executed (read + update + write)
  std::uint32_t overruns = 0;     // cycles that finished after their deadline
  std::uint32_t skipped = 0;      // releases dropped (kSkip) or ticks missed (external trigger)
  std::uint32_t log_drops = 0;    // log records the log refused (its push() returned false)
  Nanos worst_finish_late = 0;    // max over overrunning cycles of (finished - deadline)
  LatencyHistogram<Bins> wake_latency;
  LatencyHistogram<Bins> read_time;
  LatencyHistogram<Bins> update_time;
  LatencyHistogram<Bins> write_time;

  constexpr void reset() noexcept { *this = CycleStatistics(wake_latency.bin_width(), update_time.bin_width()); }
};

}  // namespace ilc::loop
