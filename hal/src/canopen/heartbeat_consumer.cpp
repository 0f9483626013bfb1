#include "ilc/canopen/heartbeat_consumer.hpp"

namespace ilc::canopen {

const HeartbeatConsumer::Entry* HeartbeatConsumer::find(std::uint8_t node) const noexcept {
  if (node == 0) return nullptr;
  for (const Entry& e : entries_)
    if (e.node == node) return &e;
  return nullptr;
}

HeartbeatConsumer::Entry* HeartbeatConsumer::find(std::uint8_t node) noexcept {
  return const_cast<Entry*>(static_cast<const HeartbeatConsumer*>(this)->find(node));
}

bool HeartbeatConsumer::watch(std::uint8_t node, Nanos timeout, Nanos since) noexcept {
  if (!hal::dict::is_valid_node(node) || timeout <= 0) return false;
  Entry* e = find(node);
  if (e == nullptr) {
    for (Entry& free : entries_)
      if (free.node == 0) {
        e = &free;
        break;
      }
  }
  if (e == nullptr) return false;
  *e = Entry{node, false, false, timeout, since, hal::dict::NmtState::BootUp};
  pending_recovered_.reset(node);
  pending_rebooted_.reset(node);
  return true;
}

void HeartbeatConsumer::unwatch(std::uint8_t node) noexcept {
  if (Entry* e = find(node)) *e = Entry{};
  pending_recovered_.reset(node);
  pending_rebooted_.reset(node);
}

void HeartbeatConsumer::unwatch_all() noexcept {
  entries_ = {};
  pending_recovered_.clear();
  pending_rebooted_.clear();
}

bool HeartbeatConsumer::on_heartbeat(const hal::Heartbeat& hb, Nanos at) noexcept {
  Entry* e = find(hb.node);
  if (e == nullptr) return false;
  if (at > e->last) e->last = at;  // stamps from several sockets may interleave slightly
  e->heard = true;
  e->state = hb.state;
  if (hb.state == hal::dict::NmtState::BootUp) pending_rebooted_.set(hb.node);
  if (e->lost) {
    e->lost = false;
    pending_recovered_.set(hb.node);
  }
  return true;
}

bool HeartbeatConsumer::overdue(std::uint8_t node, Nanos now) const noexcept {
  const Entry* e = find(node);
  return e != nullptr && now - e->last > e->timeout;
}

bool HeartbeatConsumer::lost(std::uint8_t node) const noexcept {
  const Entry* e = find(node);
  return e != nullptr && e->lost;
}

HeartbeatConsumer::Changes HeartbeatConsumer::update(Nanos now) noexcept {
  Changes c;
  c.recovered = pending_recovered_;
  c.rebooted = pending_rebooted_;
  pending_recovered_.clear();
  pending_rebooted_.clear();
  for (Entry& e : entries_) {
    if (e.node != 0 && !e.lost && now - e.last > e.timeout) {
      e.lost = true;
      c.lost.set(e.node);
    }
  }
  return c;
}

Nanos HeartbeatConsumer::next_deadline() const noexcept {
  Nanos t = hal::kNever;
  for (const Entry& e : entries_) {
    if (e.node == 0 || e.lost) continue;
    const Nanos d = hal::add_saturating(hal::add_saturating(e.last, e.timeout), 1);
    if (d < t) t = d;
  }
  return t;
}

bool HeartbeatConsumer::last_seen(std::uint8_t node, Nanos& at) const noexcept {
  const Entry* e = find(node);
  if (e == nullptr || !e->heard) return false;
  at = e->last;
  return true;
}

bool HeartbeatConsumer::last_state(std::uint8_t node, hal::dict::NmtState& state) const noexcept {
  const Entry* e = find(node);
  if (e == nullptr || !e->heard) return false;
  state = e->state;
  return true;
}

}  // namespace ilc::canopen
