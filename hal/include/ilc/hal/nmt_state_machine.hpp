// The NMT slave state machine of one node (CiA 301 7.3.2): what a drive, the
// camera or the world node runs. Initialising -> (boot-up message) PreOperational;
// Start / Stop / EnterPreOperational move between PreOperational, Operational and
// Stopped; ResetNode / ResetCommunication go back to Initialising from anywhere.
// PDOs may only be exchanged in Operational.
#pragma once

#include <cstdint>

#include "ilc/hal/dictionary.hpp"
#include "ilc/hal/nmt_codec.hpp"

namespace ilc::hal {

enum class NmtEffect : std::uint8_t {
  None,                // not addressed to this node, or no change
  StateChanged,        // moved to another of PreOperational / Operational / Stopped
  ResetApplication,    // ResetNode: re-initialise the application, then boot()
  ResetCommunication,  // ResetCommunication: re-initialise communication, then boot()
};

class NmtStateMachine {
 public:
  explicit NmtStateMachine(std::uint8_t node) : node_(node) {}

  // Finishes initialisation: Initialising -> PreOperational. The caller then sends
  // the boot-up heartbeat (state 0). No effect in other states.
  void boot();
  // Applies an NMT message if it addresses this node (directly or broadcast).
  NmtEffect apply(const NmtMessage& message);

  // True while initialising (after construction or a reset, before boot()).
  [[nodiscard]] bool initialising() const { return initialising_; }
  // The state the heartbeat reports (BootUp while initialising).
  [[nodiscard]] dict::NmtState state() const { return initialising_ ? dict::NmtState::BootUp : state_; }
  [[nodiscard]] bool pdo_allowed() const { return !initialising_ && state_ == dict::NmtState::Operational; }
  [[nodiscard]] std::uint8_t node() const { return node_; }

 private:
  std::uint8_t node_;
  bool initialising_ = true;
  dict::NmtState state_ = dict::NmtState::PreOperational;
};

}  // namespace ilc::hal
