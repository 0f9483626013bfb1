#include "ilc/hal/nmt_state_machine.hpp"

namespace ilc::hal {

void NmtStateMachine::boot() {
  if (!initialising_) return;
  initialising_ = false;
  state_ = dict::NmtState::PreOperational;
}

NmtEffect NmtStateMachine::apply(const NmtMessage& m) {
  if (!nmt_addresses(m, node_)) return NmtEffect::None;
  using dict::NmtCommand;
  switch (m.command) {
    case NmtCommand::ResetNode:
      initialising_ = true;
      return NmtEffect::ResetApplication;
    case NmtCommand::ResetCommunication:
      initialising_ = true;
      return NmtEffect::ResetCommunication;
    default:
      break;
  }
  if (initialising_) return NmtEffect::None;  // only resets are honoured while initialising
  dict::NmtState next = state_;
  switch (m.command) {
    case NmtCommand::Start: next = dict::NmtState::Operational; break;
    case NmtCommand::Stop: next = dict::NmtState::Stopped; break;
    case NmtCommand::EnterPreOperational: next = dict::NmtState::PreOperational; break;
    default: break;
  }
  if (next == state_) return NmtEffect::None;
  state_ = next;
  return NmtEffect::StateChanged;
}

}  // namespace ilc::hal
