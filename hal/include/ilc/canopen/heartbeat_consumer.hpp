// Heartbeat consumer (CiA 301 object 0x1016): the last heartbeat and NMT state
// of each watched node, timeout detection, and boot-up (reboot) detection.
// Fixed table of kCapacity nodes, no allocation. Times are receive timestamps
// on the monotonic clock. A node is lost when `now - last > timeout`, where
// `last` is its newest heartbeat or, before the first one, the watch() time.
#pragma once

#include <array>
#include <cstdint>

#include "ilc/canopen/node_set.hpp"
#include "ilc/hal/dictionary.hpp"
#include "ilc/hal/heartbeat_codec.hpp"
#include "ilc/hal/time.hpp"

namespace ilc::canopen {

using hal::Nanos;

class HeartbeatConsumer {
 public:
  static constexpr int kCapacity = 16;

  // Supervises `node`, counting `since` as its last sign of life. False for
  // node 0 / > 127, a non-positive timeout, or a full table.
  bool watch(std::uint8_t node, Nanos timeout, Nanos since) noexcept;
  void unwatch(std::uint8_t node) noexcept;
  void unwatch_all() noexcept;
  [[nodiscard]] bool watching(std::uint8_t node) const noexcept { return find(node) != nullptr; }

  // Records a heartbeat of a watched node (ignored otherwise; returns whether watched).
  bool on_heartbeat(const hal::Heartbeat& hb, Nanos at) noexcept;

  struct Changes {
    NodeSet lost;       // overdue since the last update()
    NodeSet recovered;  // was lost, heard again
    NodeSet rebooted;   // sent a boot-up message
    [[nodiscard]] bool any() const noexcept { return lost.any() || recovered.any() || rebooted.any(); }
  };
  // Edge-triggered: what changed up to `now`.
  Changes update(Nanos now) noexcept;

  [[nodiscard]] bool overdue(std::uint8_t node, Nanos now) const noexcept;
  [[nodiscard]] bool lost(std::uint8_t node) const noexcept;
  // The earliest instant at which a watched node that is not yet lost becomes
  // overdue (kNever if none): when update() next has something to report.
  [[nodiscard]] Nanos next_deadline() const noexcept;
  // Last heartbeat time and state; false if none since watch().
  [[nodiscard]] bool last_seen(std::uint8_t node, Nanos& at) const noexcept;
  [[nodiscard]] bool last_state(std::uint8_t node, hal::dict::NmtState& state) const noexcept;

 private:
  struct Entry {
    std::uint8_t node = 0;  // 0 = free
    bool heard = false;
    bool lost = false;
    Nanos timeout = 0;
    Nanos last = 0;
    hal::dict::NmtState state = hal::dict::NmtState::BootUp;
  };
  [[nodiscard]] const Entry* find(std::uint8_t node) const noexcept;
  Entry* find(std::uint8_t node) noexcept;

  std::array<Entry, kCapacity> entries_{};
  NodeSet pending_recovered_;
  NodeSet pending_rebooted_;
};

}  // namespace ilc::canopen
