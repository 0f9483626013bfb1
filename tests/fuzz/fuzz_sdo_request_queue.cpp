// Fuzz target: the master's SDO request queue (sdo_request_queue.hpp) under an
// arbitrary mix of submissions, releases, server responses of four nodes and
// time moving. Besides the sanitizers: a submission is refused as kFull
// exactly when every slot is held and then holds nothing new; no more
// transfers run than there are clients, and never two to one node; every frame the queue sends is an 8-byte request on 0x600 + one of the
// nodes; a finished upload holds at most kMaxObjectSize bytes; and once
// everything is released and the timeouts passed, nothing runs or is held.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "fuzz_check.hpp"
#include "ilc/canopen/sdo_request_queue.hpp"
#include "ilc/hal/static_bus.hpp"

namespace co = ilc::canopen;
namespace hal = ilc::hal;
using Queue = co::SdoRequestQueue;

namespace {
constexpr std::uint8_t kFirstNode = 1;
constexpr std::uint8_t kNodes = 4;

// The queue's frames since the last look: each a request to one of the nodes.
void check_sent(hal::StaticMedium<256, 2>& medium) {
  hal::ReceivedFrame rx;
  while (medium.endpoint(1).receive(rx, 0) == hal::Status::kOk) {
    ILC_FUZZ_CHECK(rx.frame.size() == 8);
    ILC_FUZZ_CHECK(rx.frame.id() >= 0x600U + kFirstNode && rx.frame.id() < 0x600U + kFirstNode + kNodes);
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static hal::StaticMedium<256, 2> medium({"master", "servers"});
  co::Transmitter tx(medium.endpoint(0));
  check_sent(medium);
  Queue queue(hal::milliseconds(100));
  std::array<bool, Queue::kCapacity> mine{};  // tickets this harness holds
  hal::Nanos now = 0;
  // Each operation: one control byte, then up to 8 bytes of payload for a response.
  while (size > 0) {
    const std::uint8_t op = data[0];
    ++data;
    --size;
    const auto node = static_cast<std::uint8_t>(kFirstNode + ((op >> 2) & 0x03));
    switch (op & 0x03) {
      case 0: {  // submit a read or a write of 1..kMaxObjectSize bytes
        co::SdoRequest r = (op & 0x10) != 0 ? co::SdoRequest::read(node, 0x2000, op >> 5)
                                            : co::SdoRequest::write(node, 0x2000, op >> 5, 4, op);
        if ((op & 0x30) == 0x20) r.size = static_cast<std::uint8_t>(1 + (op >> 6) * 10);  // a segmented download
        const std::size_t before = queue.held();
        Queue::Ticket t = 0;
        const co::SdoQueueStatus s = queue.submit(r, now, tx, t);
        ILC_FUZZ_CHECK((s == co::SdoQueueStatus::kFull) == (before == Queue::kCapacity));
        if (s == co::SdoQueueStatus::kOk) {
          ILC_FUZZ_CHECK(t < Queue::kCapacity && !mine[t]);
          mine[t] = true;
          ILC_FUZZ_CHECK(queue.held() == before + 1);
        } else {
          ILC_FUZZ_CHECK(queue.held() == before);
        }
        break;
      }
      case 1: {  // release one of the held tickets
        const std::size_t t = (op >> 2) % Queue::kCapacity;
        if (mine[t]) {
          queue.release(static_cast<Queue::Ticket>(t), tx);
          mine[t] = false;
        }
        break;
      }
      case 2: {  // a response of `node` (arbitrary bytes, sometimes not 8 of them)
        std::uint8_t b[8] = {};
        const std::size_t n = size < 8 ? size : 8;
        std::memcpy(b, data, n);
        data += n;
        size -= n;
        const std::size_t dlc = (op & 0x80) != 0 ? 7 : 8;
        if (const auto f = hal::CanFrame::classic(0x580U + node, std::span<const std::uint8_t>(b, dlc)))
          (void)queue.on_frame({f.value(), now}, tx);
        break;
      }
      default:  // time moves
        now += static_cast<hal::Nanos>(op >> 2) * hal::milliseconds(5);
        (void)queue.process(now, tx);
        break;
    }
    ILC_FUZZ_CHECK(queue.running() <= Queue::kClients);
    for (std::uint8_t n = kFirstNode; n < kFirstNode + kNodes; ++n) ILC_FUZZ_CHECK(queue.transfers_to(n) <= 1);
    std::size_t busy = 0;
    for (std::size_t t = 0; t < Queue::kCapacity; ++t) {
      if (!mine[t]) continue;
      const co::SdoTransferState s = queue.state(static_cast<Queue::Ticket>(t));
      ILC_FUZZ_CHECK(s == co::SdoTransferState::kBusy || s == co::SdoTransferState::kDone ||
                     s == co::SdoTransferState::kAborted);
      if (s == co::SdoTransferState::kBusy) ++busy;
      ILC_FUZZ_CHECK(queue.result(static_cast<Queue::Ticket>(t)).data().size() <= co::kMaxObjectSize);
    }
    ILC_FUZZ_CHECK(queue.running() <= busy);
    check_sent(medium);
  }
  for (std::size_t t = 0; t < Queue::kCapacity; ++t)
    if (mine[t]) queue.release(static_cast<Queue::Ticket>(t), tx);
  (void)queue.process(now + hal::seconds(1), tx);
  ILC_FUZZ_CHECK(queue.held() == 0);
  ILC_FUZZ_CHECK(queue.running() == 0);
  check_sent(medium);
  return 0;
}
