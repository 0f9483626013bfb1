// Heartbeat producer (CiA 301 object 0x1017): a boot-up message (state 0)
// when the node (re)initialises, then the node's NMT state every period on a
// fixed grid. After a stall longer than a period the grid restarts instead of
// sending a burst of late heartbeats. Used by the master (node 0x7F) and by
// every slave (nmt_slave.hpp). A period of 0 (0x1017 = 0) produces the
// boot-up message only.
#pragma once

#include <cstdint>

#include "ilc/hal/can_frame.hpp"
#include "ilc/hal/dictionary.hpp"
#include "ilc/hal/heartbeat_codec.hpp"
#include "ilc/hal/time.hpp"

namespace ilc::canopen {

using hal::Nanos;

class HeartbeatProducer {
 public:
  constexpr HeartbeatProducer(std::uint8_t node, Nanos period) noexcept : node_(node), period_(period) {}

  // (Re)initialised: the boot-up message is due at `now`.
  void boot(Nanos now) noexcept {
    boot_up_pending_ = true;
    next_ = now;
    running_ = true;
  }
  // Stop producing (while the node initialises, or for good).
  void halt() noexcept {
    running_ = false;
    next_ = hal::kNever;
  }

  // A new producer time (an SDO write of 0x1017): the next heartbeat is due
  // one new period after the last one sent (at once if that has passed).
  void set_period(Nanos period) noexcept {
    period_ = period;
    if (!running_ || boot_up_pending_) return;
    next_ = period_ > 0 ? hal::add_saturating(last_, period_) : hal::kNever;
  }

  // The frame to send at `now` if one is due: the boot-up message first, then
  // `state`. Advances the schedule; the caller sends the frame.
  bool due(Nanos now, hal::dict::NmtState state, hal::CanFrame& out) noexcept {
    if (!running_ || now < next_) return false;
    const hal::dict::NmtState reported = boot_up_pending_ ? hal::dict::NmtState::BootUp : state;
    const auto frame = hal::encode_heartbeat({node_, reported});
    if (!frame) return false;  // node ids come from the dictionary: cannot fail
    boot_up_pending_ = false;
    last_ = now;
    if (period_ <= 0) {
      next_ = hal::kNever;
    } else {
      next_ = hal::add_saturating(next_, period_);
      if (next_ <= now) next_ = hal::add_saturating(now, period_);
    }
    out = frame.value();
    ++sent_;
    return true;
  }

  // When the next heartbeat is due (kNever when not running).
  [[nodiscard]] Nanos next_due() const noexcept { return running_ ? next_ : hal::kNever; }
  [[nodiscard]] bool boot_up_pending() const noexcept { return running_ && boot_up_pending_; }
  [[nodiscard]] std::uint8_t node() const noexcept { return node_; }
  [[nodiscard]] Nanos period() const noexcept { return period_; }
  [[nodiscard]] std::uint64_t produced() const noexcept { return sent_; }

 private:
  std::uint8_t node_;
  Nanos period_;
  bool running_ = false;
  bool boot_up_pending_ = false;
  Nanos next_ = hal::kNever;
  Nanos last_ = 0;  // when the last heartbeat (or boot-up) was sent
  std::uint64_t sent_ = 0;
};

}  // namespace ilc::canopen
