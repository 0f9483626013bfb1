#include "ilc/hal/nmt_state_tracker.hpp"

namespace ilc::hal {

void NmtStateTracker::manage(std::uint8_t node) {
  if (dict::is_valid_node(node)) entries_[node] = Entry{true, false, dict::NmtState::PreOperational, dict::NmtState::BootUp};
}

bool NmtStateTracker::managed(std::uint8_t node) const { return node <= dict::kMaxNodeId && entries_[node].managed; }

void NmtStateTracker::on_command_sent(const NmtMessage& m) {
  using dict::NmtCommand;
  dict::NmtState next = dict::NmtState::PreOperational;
  switch (m.command) {
    case NmtCommand::Start: next = dict::NmtState::Operational; break;
    case NmtCommand::Stop: next = dict::NmtState::Stopped; break;
    case NmtCommand::EnterPreOperational:
    case NmtCommand::ResetNode:
    case NmtCommand::ResetCommunication: next = dict::NmtState::PreOperational; break;  // after the boot-up
  }
  for (std::uint8_t n = 1; n <= dict::kMaxNodeId; ++n) {
    if (entries_[n].managed && nmt_addresses(m, n)) entries_[n].expected = next;
  }
}

void NmtStateTracker::on_heartbeat(const Heartbeat& hb) {
  if (!managed(hb.node)) return;
  Entry& e = entries_[hb.node];
  e.heard = true;
  // A boot-up message means the node just finished initialising into PreOperational.
  e.reported = hb.state == dict::NmtState::BootUp ? dict::NmtState::PreOperational : hb.state;
}

std::optional<dict::NmtState> NmtStateTracker::reported(std::uint8_t node) const {
  if (!managed(node) || !entries_[node].heard) return std::nullopt;
  return entries_[node].reported;
}

std::optional<dict::NmtState> NmtStateTracker::expected(std::uint8_t node) const {
  if (!managed(node)) return std::nullopt;
  return entries_[node].expected;
}

bool NmtStateTracker::in_step(std::uint8_t node) const {
  return managed(node) && entries_[node].heard && entries_[node].reported == entries_[node].expected;
}

bool NmtStateTracker::all_in(dict::NmtState state) const {
  bool any = false;
  for (std::uint8_t n = 1; n <= dict::kMaxNodeId; ++n) {
    const Entry& e = entries_[n];
    if (!e.managed) continue;
    any = true;
    if (!e.heard || e.reported != state || e.expected != state) return false;
  }
  return any;
}

}  // namespace ilc::hal
