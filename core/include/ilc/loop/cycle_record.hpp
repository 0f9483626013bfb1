// One log record per executed cycle: what the loop pushes into its log ring
// (spsc_ring.hpp / overwriting_spsc_ring.hpp) for a non-real-time thread to
// drain. Trivially copyable, 48 bytes, no padding surprises across targets
// (fixed-width fields, largest first).
#pragma once

#include <cstdint>
#include <type_traits>

#include "ilc/loop/cycle_status.hpp"
#include "ilc/loop/loop_time.hpp"

namespace ilc::loop {

struct CycleRecord {
  std::uint64_t cycle = 0;      // executed-cycle index since the executor's statistics were reset
  Nanos release = 0;            // release time of the cycle (the deadline it was woken for)
  Nanos wake_latency = 0;       // woke - release
  Nanos update_time = 0;        // duration of the update step
  Nanos work_time = 0;          // woke -> write() returned
  std::uint32_t overruns = 0;   // overruns so far
  std::uint32_t skipped = 0;    // releases skipped so far (policy kSkip, or ticks the trigger missed)
};

static_assert(std::is_trivially_copyable_v<CycleRecord>);
static_assert(sizeof(CycleRecord) == 48);

// A log that discards everything (the default of CycleExecutor::run()).
struct NoCycleLog {
  constexpr bool push(const CycleRecord&) noexcept { return true; }
};

}  // namespace ilc::loop
