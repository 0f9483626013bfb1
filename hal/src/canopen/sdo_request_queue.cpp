#include "ilc/canopen/sdo_request_queue.hpp"

namespace ilc::canopen {

namespace {
const SdoResult kNoResult{};
const SdoRequest kNoRequest{};
}  // namespace

SdoRequestQueue::SdoRequestQueue(Nanos timeout) noexcept {
  for (SdoClient& c : clients_) c.set_timeout(timeout);
}

std::size_t SdoRequestQueue::transfers_to(std::uint8_t node) const noexcept {
  std::size_t n = 0;
  for (const SdoClient& c : clients_) n += c.busy() && c.node() == node ? 1U : 0U;
  return n;
}

std::size_t SdoRequestQueue::held() const noexcept {
  std::size_t n = 0;
  for (const Slot& s : slots_) n += s.held ? 1U : 0U;
  return n;
}

std::size_t SdoRequestQueue::running() const noexcept {
  std::size_t n = 0;
  for (const SdoClient& c : clients_) n += c.busy() ? 1U : 0U;
  return n;
}

SdoClientCounters SdoRequestQueue::client_counters() const noexcept {
  SdoClientCounters sum;
  for (const SdoClient& c : clients_) {
    const SdoClientCounters& k = c.counters();
    sum.transfers += k.transfers;
    sum.completed += k.completed;
    sum.server_aborts += k.server_aborts;
    sum.client_aborts += k.client_aborts;
    sum.timeouts += k.timeouts;
    sum.malformed += k.malformed;
  }
  return sum;
}

SdoQueueStatus SdoRequestQueue::submit(const SdoRequest& request, Nanos now, Transmitter& tx,
                                       Ticket& ticket) noexcept {
  const bool download = request.direction == SdoDirection::kDownload;
  if (request.node == 0 || request.node > 127 || (download && (request.size == 0 || request.size > kMaxObjectSize))) {
    ++counters_.refused_invalid;
    return SdoQueueStatus::kInvalid;
  }
  std::size_t free = kCapacity;
  for (std::size_t i = 0; i < kCapacity && free == kCapacity; ++i)
    if (!slots_[i].held) free = i;
  if (free == kCapacity) {
    ++counters_.refused_full;
    return SdoQueueStatus::kFull;
  }
  Slot& s = slots_[free];
  s = Slot{};
  s.held = true;
  s.order = next_order_++;
  s.request = request;
  s.result.state = SdoTransferState::kBusy;
  ticket = static_cast<Ticket>(free);
  ++counters_.submitted;
  start_waiting(now, tx);
  return SdoQueueStatus::kOk;
}

bool SdoRequestQueue::start(std::size_t slot, Nanos now, Transmitter& tx) noexcept {
  for (std::size_t c = 0; c < kClients; ++c) {
    SdoClient& client = clients_[c];
    if (client.busy()) continue;
    client.acknowledge();
    const SdoRequest& r = slots_[slot].request;
    const bool started =
        r.direction == SdoDirection::kDownload
            ? client.start_download(r.node, r.index, r.sub, std::span<const std::uint8_t>(r.data.data(), r.size), now, tx)
            : client.start_upload(r.node, r.index, r.sub, now, tx);
    if (!started) return false;  // submit() checked what the client refuses: not reached
    slots_[slot].client = static_cast<std::uint8_t>(c);
    client_slot_[c] = static_cast<std::uint8_t>(slot);
    if (running() > counters_.most_in_parallel) counters_.most_in_parallel = running();
    return true;
  }
  return false;
}

void SdoRequestQueue::start_waiting(Nanos now, Transmitter& tx) noexcept {
  for (;;) {
    // The oldest waiting request of a node without a running transfer.
    std::size_t next = kCapacity;
    for (std::size_t i = 0; i < kCapacity; ++i) {
      const Slot& s = slots_[i];
      if (!s.held || s.client != kNoClient || s.result.state != SdoTransferState::kBusy) continue;
      if (transfers_to(s.request.node) != 0) continue;
      bool older_waits = false;  // the node's requests run in submission order
      for (const Slot& o : slots_)
        older_waits = older_waits || (o.held && o.client == kNoClient && o.result.state == SdoTransferState::kBusy &&
                                      o.request.node == s.request.node && o.order < s.order);
      if (older_waits) continue;
      if (next == kCapacity || s.order < slots_[next].order) next = i;
    }
    if (next == kCapacity || !start(next, now, tx)) return;
  }
}

void SdoRequestQueue::collect(std::size_t client) noexcept {
  SdoClient& c = clients_[client];
  Slot& s = slots_[client_slot_[client]];
  s.client = kNoClient;
  SdoResult& r = s.result;
  r.state = c.state();
  r.abort = c.abort();
  r.abort_code = c.abort_code();
  r.aborted_by_server = c.aborted_by_server();
  r.size = static_cast<std::uint8_t>(c.data().size());
  for (std::size_t i = 0; i < r.size; ++i) r.bytes[i] = c.data()[i];
  if (r.state == SdoTransferState::kDone) {
    ++counters_.completed;
  } else {
    ++counters_.aborted;
  }
  c.acknowledge();
}

bool SdoRequestQueue::on_frame(const hal::ReceivedFrame& rx, Transmitter& tx) noexcept {
  for (std::size_t c = 0; c < kClients; ++c) {
    if (!clients_[c].busy() || !clients_[c].on_frame(rx, tx)) continue;
    if (!clients_[c].busy()) {
      collect(c);
      start_waiting(rx.timestamp, tx);  // the node's next request
    }
    return true;
  }
  ++counters_.unexpected;
  return false;
}

Nanos SdoRequestQueue::process(Nanos now, Transmitter& tx) noexcept {
  for (std::size_t c = 0; c < kClients; ++c) {
    if (!clients_[c].busy()) continue;
    (void)clients_[c].process(now, tx);
    if (!clients_[c].busy()) collect(c);
  }
  start_waiting(now, tx);
  return next_timer();
}

Nanos SdoRequestQueue::next_timer() const noexcept {
  Nanos t = hal::kNever;
  for (const SdoClient& c : clients_)
    if (c.next_timer() < t) t = c.next_timer();
  return t;
}

SdoTransferState SdoRequestQueue::state(Ticket t) const noexcept {
  return valid(t) ? slots_[t].result.state : SdoTransferState::kIdle;
}

const SdoResult& SdoRequestQueue::result(Ticket t) const noexcept { return valid(t) ? slots_[t].result : kNoResult; }

const SdoRequest& SdoRequestQueue::request(Ticket t) const noexcept {
  return valid(t) ? slots_[t].request : kNoRequest;
}

void SdoRequestQueue::release(Ticket t, Transmitter& tx) noexcept {
  if (!valid(t)) return;
  Slot& s = slots_[t];
  if (s.result.state == SdoTransferState::kBusy) {
    ++counters_.withdrawn;
    if (s.client != kNoClient) {
      clients_[s.client].cancel(SdoAbort::kGeneralError, tx);
      clients_[s.client].acknowledge();
    }
  }
  s = Slot{};
}

void SdoRequestQueue::clear(SdoAbort why, Transmitter& tx) noexcept {
  for (std::size_t i = 0; i < kCapacity; ++i) {
    Slot& s = slots_[i];
    if (!s.held) continue;
    if (s.result.state == SdoTransferState::kBusy) ++counters_.withdrawn;
    if (s.client != kNoClient) {
      clients_[s.client].cancel(why, tx);
      clients_[s.client].acknowledge();
    }
    s = Slot{};
  }
}

}  // namespace ilc::canopen
