// Heartbeat consumer (CiA 301 0x1016): last-seen time and NMT state per watched
// node, timeout detection, boot-up (reboot) detection. Fixed storage for node ids
// 1..127, no allocation. Times are the monotonic receive timestamps.
#pragma once

#include <array>
#include <bitset>
#include <cstdint>
#include <optional>

#include "ilc/hal/can_bus.hpp"
#include "ilc/hal/codec_status.hpp"
#include "ilc/hal/dictionary.hpp"
#include "ilc/hal/heartbeat_codec.hpp"
#include "ilc/hal/time.hpp"

namespace ilc::hal {

using NodeSet = std::bitset<dict::kMaxNodeId + 1>;  // bit n = node n

class HeartbeatMonitor {
 public:
  // Supervises `node` with a consumer timeout. `since` counts as the last sign of
  // life, so a node that never speaks is lost at since + timeout.
  // InvalidNode for node 0 / > 127; OutOfRange for a non-positive timeout.
  CodecStatus watch(std::uint8_t node, Nanos timeout, Nanos since);
  void unwatch(std::uint8_t node);
  [[nodiscard]] bool watching(std::uint8_t node) const;

  // Feeds a received frame. True if it was a valid heartbeat of a watched node.
  bool on_frame(const ReceivedFrame& rx);
  // Records a decoded heartbeat of a watched node (ignored otherwise).
  bool on_heartbeat(const Heartbeat& hb, Nanos at);

  struct Changes {
    NodeSet lost;       // heartbeat overdue since the last update()
    NodeSet recovered;  // was lost, heard again
    NodeSet rebooted;   // sent a boot-up message (it reset: restart it and re-run fault reset)
    [[nodiscard]] bool any() const { return lost.any() || recovered.any() || rebooted.any(); }
  };
  // Edge-triggered report of what changed up to `now`.
  Changes update(Nanos now);

  // Whether the node's heartbeat is overdue at `now` (watched nodes only).
  [[nodiscard]] bool overdue(std::uint8_t node, Nanos now) const;
  [[nodiscard]] NodeSet overdue_nodes(Nanos now) const;
  [[nodiscard]] bool all_alive(Nanos now) const { return overdue_nodes(now).none(); }
  // Last heartbeat received (nullopt if none since watch()).
  [[nodiscard]] std::optional<Nanos> last_seen(std::uint8_t node) const;
  [[nodiscard]] std::optional<dict::NmtState> last_state(std::uint8_t node) const;

 private:
  struct Entry {
    bool watched = false;
    bool heard = false;
    bool lost = false;  // reported lost and not yet recovered
    Nanos timeout{};
    Nanos last;  // last heartbeat, or the watch() time
    dict::NmtState state = dict::NmtState::BootUp;
  };
  std::array<Entry, dict::kMaxNodeId + 1> entries_{};
  NodeSet pending_recovered_;
  NodeSet pending_rebooted_;
};

}  // namespace ilc::hal
