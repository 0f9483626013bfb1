// The externally driven trigger: the cycle is released by an event the
// hardware delivers (a CANopen SYNC frame, a drive's interrupt, a camera's
// frame), not by the clock. The executor is the same; only the wait differs.
//
// A tick source (canopen::SyncTickSource, hal/include/ilc/canopen/
// sync_tick_source.hpp, serves a CAN bus and ticks on each SYNC: the simulated
// cell's loop, hal/include/ilc/canopen/slave_cell_loop.hpp; tests/loop/test_external_trigger.cpp
// has a fake one) provides
//     Tick wait_for_tick(Nanos timeout) noexcept;
// which blocks for at most `timeout` ns (relative) and returns
//   - status kOk and the tick's time stamp on the trigger's clock (the time the
//     tick was received; stamp it as early as possible, e.g. in the receive
//     path, so that the wake-up latency means something), and the number of
//     ticks it had to drop itself since the last call (`missed`, e.g. a jump
//     in a SYNC counter or an overflowed queue);
//   - kTimeout when no tick came; kError when the source failed.
// It must be callable from the loop thread only and must itself follow the
// loop rules (no allocation, no lock a non-real-time thread may hold: a
// futex-based wait on a lock-free queue, a blocking read on a socket or a
// semaphore posted from an interrupt are fine).
//
// Timeout: the tick for the release expected at E must arrive by E + margin,
// otherwise the executor stops safely (LoopExit::kTriggerTimeout): a bus that
// has gone quiet must stop the robot.
// Skip policy: after an overrun the executor asks for a tick not before the
// time the late cycle finished; stale ticks already queued are dropped (at
// most max_stale per wait, bounded work) and counted as missed.
#pragma once

#include <concepts>
#include <cstdint>

#include "ilc/loop/wake.hpp"

namespace ilc::loop {

struct Tick {
  WaitStatus status = WaitStatus::kOk;
  Nanos time = 0;            // when the tick arrived, on the trigger's clock
  std::uint32_t missed = 0;  // ticks the source dropped before this one
};

template <typename T>
concept TickSource = requires(T t, Nanos n) {
  { t.wait_for_tick(n) } noexcept -> std::same_as<Tick>;
};

template <typename Clock, TickSource Source>
  requires requires(Clock c) {
    { c.now() } noexcept -> std::same_as<Nanos>;
  }
class ExternalTrigger {
 public:
  static constexpr bool kReleasesFollowSchedule = false;  // the ticks decide; drops are counted in Wake::missed

  // margin: how long after the expected release a tick may still come
  // (e.g. one period). max_stale: stale ticks dropped per wait at most.
  constexpr ExternalTrigger(Clock& clock, Source& source, Nanos margin, std::uint32_t max_stale = 8) noexcept
      : clock_(clock), source_(source), margin_(margin > 0 ? margin : 0), max_stale_(max_stale) {}

  Nanos now() noexcept { return clock_.now(); }

  Wake wait(Nanos expected, Nanos not_before) noexcept {
    Wake w;
    w.release = expected;
    const Nanos until = expected + margin_;
    for (std::uint32_t dropped = 0;; ++dropped) {
      const Nanos left = until - clock_.now();
      const Tick t = source_.wait_for_tick(left > 0 ? left : 0);
      w.woke = clock_.now();
      if (t.status != WaitStatus::kOk) {
        w.status = t.status;
        return w;
      }
      w.missed += t.missed;
      if (t.time >= not_before || dropped >= max_stale_) {
        w.release = t.time;
        return w;
      }
      ++w.missed;  // a tick that belongs to a cycle the overrun already cost: drop it
    }
  }

 private:
  Clock& clock_;
  Source& source_;
  Nanos margin_;
  std::uint32_t max_stale_;
};

}  // namespace ilc::loop
