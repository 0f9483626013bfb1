#include "ilc/hal/heartbeat_monitor.hpp"

namespace ilc::hal {

CodecStatus HeartbeatMonitor::watch(std::uint8_t node, Nanos timeout, Nanos since) {
  if (!dict::is_valid_node(node)) return CodecStatus::kInvalidNode;
  if (timeout <= Nanos{0}) return CodecStatus::kOutOfRange;
  entries_[node] = Entry{true, false, false, timeout, since, dict::NmtState::BootUp};
  pending_recovered_.reset(node);
  pending_rebooted_.reset(node);
  return CodecStatus::kOk;
}

void HeartbeatMonitor::unwatch(std::uint8_t node) {
  if (node <= dict::kMaxNodeId) entries_[node] = Entry{};
}

bool HeartbeatMonitor::watching(std::uint8_t node) const { return node <= dict::kMaxNodeId && entries_[node].watched; }

bool HeartbeatMonitor::on_frame(const ReceivedFrame& rx) {
  const auto hb = decode_heartbeat(rx.frame);
  return hb.ok() && on_heartbeat(hb.value(), rx.timestamp);
}

bool HeartbeatMonitor::on_heartbeat(const Heartbeat& hb, Nanos at) {
  if (!watching(hb.node)) return false;
  Entry& e = entries_[hb.node];
  if (at > e.last) e.last = at;  // stamps from several sockets may interleave slightly
  e.heard = true;
  e.state = hb.state;
  if (hb.state == dict::NmtState::BootUp) pending_rebooted_.set(hb.node);
  if (e.lost) {
    e.lost = false;
    pending_recovered_.set(hb.node);
  }
  return true;
}

bool HeartbeatMonitor::overdue(std::uint8_t node, Nanos now) const {
  if (!watching(node)) return false;
  const Entry& e = entries_[node];
  return now - e.last > e.timeout;
}

NodeSet HeartbeatMonitor::overdue_nodes(Nanos now) const {
  NodeSet s;
  for (std::uint8_t n = 1; n <= dict::kMaxNodeId; ++n) {
    if (overdue(n, now)) s.set(n);
  }
  return s;
}

HeartbeatMonitor::Changes HeartbeatMonitor::update(Nanos now) {
  Changes c;
  c.recovered = pending_recovered_;
  c.rebooted = pending_rebooted_;
  pending_recovered_.reset();
  pending_rebooted_.reset();
  for (std::uint8_t n = 1; n <= dict::kMaxNodeId; ++n) {
    Entry& e = entries_[n];
    if (e.watched && !e.lost && now - e.last > e.timeout) {
      e.lost = true;
      c.lost.set(n);
    }
  }
  return c;
}

std::optional<Nanos> HeartbeatMonitor::last_seen(std::uint8_t node) const {
  if (!watching(node) || !entries_[node].heard) return std::nullopt;
  return entries_[node].last;
}

std::optional<dict::NmtState> HeartbeatMonitor::last_state(std::uint8_t node) const {
  if (!watching(node) || !entries_[node].heard) return std::nullopt;
  return entries_[node].state;
}

}  // namespace ilc::hal
