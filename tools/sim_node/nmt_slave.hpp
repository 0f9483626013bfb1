// The communication side every simulated node shares: its CiA 301 NMT slave
// state machine and its heartbeat producer (0x700 + node: a boot-up message
// after (re)initialisation, then the NMT state every heartbeat period).
#pragma once

#include <cstdint>
#include <optional>

#include "ilc/hal/can_frame.hpp"
#include "ilc/hal/nmt_state_machine.hpp"
#include "ilc/hal/time.hpp"

namespace ilc::sim_node {

class NmtSlave {
 public:
  NmtSlave(std::uint8_t node, hal::Nanos heartbeat_period);

  // Finishes (re)initialisation: PreOperational, and the boot-up message is due now.
  void boot(hal::Nanos now);
  // Applies an NMT command. A reset leaves the node initialising; the caller
  // resets what the command covers and calls boot() again.
  hal::NmtEffect apply(const hal::NmtMessage& message) { return nmt_.apply(message); }

  // The heartbeat (or boot-up) frame to send now, if one is due.
  std::optional<hal::CanFrame> heartbeat_due(hal::Nanos now);
  // When the next heartbeat is due (max() while initialising).
  [[nodiscard]] hal::Nanos next_heartbeat() const;

  [[nodiscard]] bool operational() const { return nmt_.pdo_allowed(); }
  // EMCY may be sent in PreOperational and Operational (not Stopped, not while initialising).
  [[nodiscard]] bool emcy_allowed() const {
    return !nmt_.initialising() && nmt_.state() != ilc::hal::dict::NmtState::Stopped;
  }
  [[nodiscard]] ilc::hal::dict::NmtState state() const { return nmt_.state(); }
  [[nodiscard]] std::uint8_t node() const { return nmt_.node(); }

 private:
  hal::NmtStateMachine nmt_;
  hal::Nanos period_{};
  bool boot_up_pending_ = false;
  hal::Nanos next_{hal::kNever};
};

}  // namespace ilc::sim_node
