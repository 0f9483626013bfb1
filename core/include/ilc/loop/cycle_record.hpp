// The one per-cycle record: what the executor pushes into its log ring
// (spsc_ring.hpp / overwriting_spsc_ring.hpp) after every cycle, for a
// thread or a phase outside the loop to drain and write out. Trivially
// copyable, fixed-width fields.
//
// The timing part is the executor's. `payload` is the application's: the
// executor default-constructs it and then, if the hardware or the update
// step has `void annotate(Payload&) noexcept`, lets each fill in what it
// knows (the measurement and command of the cycle, bus timestamps, ...). The
// log's value_type says which payload a log carries; NoPayload records only
// the timing.
#pragma once

#include <cstdint>
#include <type_traits>

#include "ilc/loop/loop_time.hpp"

namespace ilc::loop {

struct NoPayload {};

template <typename Payload = NoPayload>
struct CycleRecord {
  std::uint64_t cycle = 0;     // executed-cycle index since the executor's statistics were reset
  Nanos release = 0;           // release time of the cycle (the deadline it was woken for, or the tick's time)
  Nanos wake_latency = 0;      // woke - release
  Nanos read_time = 0;         // duration of hardware.read()
  Nanos update_time = 0;       // duration of the update step
  Nanos write_time = 0;        // duration of hardware.write()
  Nanos work_time = 0;         // woke -> write() returned
  std::uint32_t overruns = 0;  // overruns so far
  std::uint32_t skipped = 0;   // releases skipped so far (policy kSkip, or ticks the trigger missed)
  [[no_unique_address]] Payload payload{};
};

static_assert(std::is_trivially_copyable_v<CycleRecord<>>);
static_assert(sizeof(CycleRecord<>) == 64);

// A log that discards everything (the default of CycleExecutor::run()).
struct NoCycleLog {
  using value_type = CycleRecord<>;
  constexpr bool push(const value_type&) noexcept { return true; }
};

}  // namespace ilc::loop
