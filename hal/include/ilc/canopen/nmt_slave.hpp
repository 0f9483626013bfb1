// The communication side every slave shares: its CiA 301 NMT state machine and
// its heartbeat producer. Initialising -> (boot-up message) PreOperational;
// Start / Stop / EnterPreOperational move between PreOperational, Operational
// and Stopped; ResetNode / ResetCommunication go back to Initialising from any
// state, and the node's owner resets what the command covers, then calls
// boot() again (a new boot-up message). PDOs only in Operational; EMCY in
// PreOperational and Operational; SDO too.
#pragma once

#include <cstdint>

#include "ilc/canopen/heartbeat_producer.hpp"
#include "ilc/hal/dictionary.hpp"
#include "ilc/hal/nmt_codec.hpp"

namespace ilc::canopen {

enum class NmtEffect : std::uint8_t {
  kNone,                // not addressed to this node, or no change
  kStateChanged,        // moved between PreOperational / Operational / Stopped
  kResetApplication,    // ResetNode: re-initialise the application, then boot()
  kResetCommunication,  // ResetCommunication: re-initialise communication, then boot()
};

class NmtSlave {
 public:
  constexpr NmtSlave(std::uint8_t node, Nanos heartbeat_period) noexcept : heartbeat_(node, heartbeat_period) {}

  // Finishes (re)initialisation: PreOperational, boot-up message due at `now`.
  void boot(Nanos now) noexcept {
    initialising_ = false;
    state_ = hal::dict::NmtState::PreOperational;
    heartbeat_.boot(now);
  }

  // Applies an NMT command if it addresses this node (directly or broadcast).
  NmtEffect apply(const hal::NmtMessage& m) noexcept {
    using hal::dict::NmtCommand;
    if (!hal::nmt_addresses(m, node())) return NmtEffect::kNone;
    if (m.command == NmtCommand::ResetNode || m.command == NmtCommand::ResetCommunication) {
      initialising_ = true;
      heartbeat_.halt();
      return m.command == NmtCommand::ResetNode ? NmtEffect::kResetApplication : NmtEffect::kResetCommunication;
    }
    if (initialising_) return NmtEffect::kNone;  // only resets are honoured while initialising
    hal::dict::NmtState next = state_;
    switch (m.command) {
      case NmtCommand::Start: next = hal::dict::NmtState::Operational; break;
      case NmtCommand::Stop: next = hal::dict::NmtState::Stopped; break;
      case NmtCommand::EnterPreOperational: next = hal::dict::NmtState::PreOperational; break;
      default: break;
    }
    if (next == state_) return NmtEffect::kNone;
    state_ = next;
    return NmtEffect::kStateChanged;
  }

  // The heartbeat (or boot-up) frame due at `now`, if any.
  bool heartbeat_due(Nanos now, hal::CanFrame& out) noexcept {
    return !initialising_ && heartbeat_.due(now, state_, out);
  }
  [[nodiscard]] Nanos next_heartbeat() const noexcept { return initialising_ ? hal::kNever : heartbeat_.next_due(); }

  [[nodiscard]] bool initialising() const noexcept { return initialising_; }
  // The state the heartbeat reports (BootUp while initialising).
  [[nodiscard]] hal::dict::NmtState state() const noexcept {
    return initialising_ ? hal::dict::NmtState::BootUp : state_;
  }
  [[nodiscard]] bool operational() const noexcept {
    return !initialising_ && state_ == hal::dict::NmtState::Operational;
  }
  [[nodiscard]] bool emcy_allowed() const noexcept {
    return !initialising_ && state_ != hal::dict::NmtState::Stopped;
  }
  // SDO is served in PreOperational and Operational (CiA 301), as EMCY.
  [[nodiscard]] bool sdo_allowed() const noexcept { return emcy_allowed(); }
  // The producer heartbeat time (object 0x1017), from the next heartbeat on.
  void set_heartbeat_period(Nanos period) noexcept { heartbeat_.set_period(period); }
  [[nodiscard]] Nanos heartbeat_period() const noexcept { return heartbeat_.period(); }
  [[nodiscard]] std::uint8_t node() const noexcept { return heartbeat_.node(); }

 private:
  HeartbeatProducer heartbeat_;
  bool initialising_ = true;
  hal::dict::NmtState state_ = hal::dict::NmtState::PreOperational;
};

}  // namespace ilc::canopen
