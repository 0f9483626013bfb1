// The master's view of its slaves' NMT states: what each node should be in (from
// the NMT commands the master sent) against what its heartbeat reports. A node
// whose heartbeat disagrees with the commanded state (e.g. it rebooted into
// PreOperational during a trial) is "out of step" and needs commanding again.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "ilc/hal/dictionary.hpp"
#include "ilc/hal/heartbeat_codec.hpp"
#include "ilc/hal/nmt_codec.hpp"

namespace ilc::hal {

class NmtStateTracker {
 public:
  // Adds a node to the set the master manages (its expected state starts as PreOperational).
  void manage(std::uint8_t node);
  [[nodiscard]] bool managed(std::uint8_t node) const;

  // Records a command the master sent: expected states of the addressed managed nodes.
  void on_command_sent(const NmtMessage& message);
  // Records a heartbeat. A boot-up message means the node is now PreOperational.
  void on_heartbeat(const Heartbeat& heartbeat);

  [[nodiscard]] std::optional<dict::NmtState> reported(std::uint8_t node) const;
  [[nodiscard]] std::optional<dict::NmtState> expected(std::uint8_t node) const;
  // Managed and heard, and the reported state equals the expected one.
  [[nodiscard]] bool in_step(std::uint8_t node) const;
  // Every managed node is in step and in `state`.
  [[nodiscard]] bool all_in(dict::NmtState state) const;

 private:
  struct Entry {
    bool managed = false;
    bool heard = false;
    dict::NmtState expected = dict::NmtState::PreOperational;
    dict::NmtState reported = dict::NmtState::BootUp;
  };
  std::array<Entry, dict::kMaxNodeId + 1> entries_{};
};

}  // namespace ilc::hal
