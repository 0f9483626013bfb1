// The tick source of a SYNC-driven slave loop (loop::ExternalTrigger's
// TickSource): wait_for_tick() serves the bus until the next SYNC arrives and
// returns its receive time as the tick, so the slaves' cycle executor runs
// one read -> update -> write per SYNC. Every other frame goes to the node
// (its on_frame), and the node's timers (heartbeats, RPDO timeout, master
// supervision) run between frames (its process(now) -> next timer).
//
//   Node:  void on_frame(const hal::ReceivedFrame&) noexcept
//          void on_receive_status(hal::Status) noexcept      error frames, link down
//          void on_malformed_sync() noexcept                 a SYNC that does not decode (e.g. DLC 0)
//          void on_sync(hal::SyncCounter, Nanos at, Nanos now) noexcept
//                                                            the SYNC about to be returned as the tick,
//                                                            received at `at`, handled at `now`
//          Nanos process(Nanos now) noexcept
//   Clock: Nanos now() noexcept, bool sleep_until(Nanos) noexcept
//
// A timeout of 0 makes the wait non-blocking: it handles what is queued and
// returns kTimeout when no SYNC is among it (an in-process simulation runs the
// slaves that way). A SYNC whose counter skips values reports the skipped
// ones as `missed`. The optional stop flag ends a wait with kError (the
// executor then stops).
#pragma once

#include <atomic>
#include <cstdint>

#include "ilc/hal/can_bus.hpp"
#include "ilc/hal/message_id.hpp"
#include "ilc/hal/sync_codec.hpp"
#include "ilc/loop/external_trigger.hpp"

namespace ilc::canopen {

template <typename Node, typename Clock>
class SyncTickSource {
 public:
  // poll: the longest single wait, so the stop flag is seen in time.
  SyncTickSource(hal::CanBus& bus, Node& node, Clock& clock, const std::atomic<bool>* stop = nullptr,
                 hal::Nanos poll = hal::milliseconds(50)) noexcept
      : bus_(bus), node_(node), clock_(clock), stop_(stop), poll_(poll > 0 ? poll : 1) {}

  loop::Tick wait_for_tick(hal::Nanos timeout) noexcept {
    const hal::Nanos start = clock_.now();
    const hal::Nanos deadline = hal::add_saturating(start, timeout > 0 ? timeout : 0);
    hal::ReceivedFrame rx;
    for (;;) {
      if (stop_ != nullptr && stop_->load(std::memory_order_acquire)) return {loop::WaitStatus::kError, 0, 0};
      const hal::Nanos now = clock_.now();
      const hal::Nanos next = node_.process(now);
      hal::Nanos until = deadline;
      if (next < until) until = next;
      const hal::Nanos poll_until = hal::add_saturating(now, poll_);
      if (poll_until < until) until = poll_until;
      const hal::Status s = bus_.receive(rx, until > now ? until - now : 0);
      if (s == hal::Status::kOk) {
        if (hal::identify(rx.frame).kind != hal::MessageKind::Sync) {
          node_.on_frame(rx);
          continue;
        }
        const auto c = hal::decode_sync(rx.frame);
        if (!c) {
          node_.on_malformed_sync();
          continue;
        }
        loop::Tick t;
        t.time = rx.timestamp;
        if (have_counter_) {
          const std::uint8_t gap = c.value().periods_since(counter_);
          t.missed = gap > 1 ? static_cast<std::uint32_t>(gap - 1) : 0;
        }
        counter_ = c.value();
        have_counter_ = true;
        ++ticks_;
        node_.on_sync(counter_, rx.timestamp, clock_.now());
        return t;
      }
      if (s == hal::Status::kWouldBlock || s == hal::Status::kTimeout) {
        if (clock_.now() >= deadline) return {loop::WaitStatus::kTimeout, 0, 0};
        continue;
      }
      node_.on_receive_status(s);
      if (s != hal::Status::kErrorFrame && s != hal::Status::kBusOff) {
        // Link down: do not spin; the nodes recover with the bus.
        if (timeout <= 0) return {loop::WaitStatus::kTimeout, 0, 0};
        const hal::Nanos later = hal::add_saturating(clock_.now(), hal::milliseconds(10));
        (void)clock_.sleep_until(later < deadline ? later : deadline);
      }
    }
  }

  // The counter of the last SYNC returned as a tick.
  [[nodiscard]] hal::SyncCounter counter() const noexcept { return counter_; }
  [[nodiscard]] std::uint64_t ticks() const noexcept { return ticks_; }

 private:
  hal::CanBus& bus_;
  Node& node_;
  Clock& clock_;
  const std::atomic<bool>* stop_;
  hal::Nanos poll_;
  hal::SyncCounter counter_{};
  bool have_counter_ = false;
  std::uint64_t ticks_ = 0;
};

}  // namespace ilc::canopen
