// The master's SDO request queue (sdo_request_queue.hpp) against SDO servers of
// several nodes on an in-image bus: one transfer per node at a time, the nodes
// in parallel, a node's requests in their order, a full queue refused (never a
// silent drop), a withdrawn request, a silent node that times out while the
// others go on, and more nodes than clients. What goes on the bus is read back
// frame by frame.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <string>
#include <vector>

#include "ilc/canopen/sdo_request_queue.hpp"
#include "ilc/canopen/sdo_server.hpp"
#include "ilc/hal/static_bus.hpp"

namespace co = ilc::canopen;
namespace hal = ilc::hal;
using co::SdoQueueStatus;
using co::SdoRequest;
using co::SdoRequestQueue;
using co::SdoTransferState;
using hal::milliseconds;

namespace {

constexpr std::array<co::ObjectEntry, 2> kEntries{{
    {0x1008, 0, co::DataType::kVisibleString, co::Access::kConstant, false, 12, 0, 0, "Manufacturer device name"},
    {0x1017, 0, co::DataType::kUnsigned16, co::Access::kReadWrite, false, 2, 0, 0xFFFF, "Producer heartbeat time"},
}};

struct Values final : co::ObjectValues {
  std::uint16_t heartbeat = 50;
  void read(const co::ObjectEntry& e, std::span<std::uint8_t> out) const noexcept override {
    if (e.index == 0x1008) std::memcpy(out.data(), "a long name.", 12);
    if (e.index == 0x1017) co::encode_integer(heartbeat, out);
  }
  co::SdoAbort write(const co::ObjectEntry&, std::span<const std::uint8_t> v) noexcept override {
    heartbeat = static_cast<std::uint16_t>(co::decode_integer(co::DataType::kUnsigned16, v));
    return co::SdoAbort::kNone;
  }
};

constexpr std::size_t kNodes = SdoRequestQueue::kClients + 2;  // more servers than the queue has clients

struct Node {
  Values values;
  co::SdoServer server;
  explicit Node(std::uint8_t n) : server(n, milliseconds(500)) {}
};

struct Queue : ::testing::Test {
  hal::StaticMedium<256, 2> medium{{"master", "servers"}};
  co::Transmitter master_tx{medium.endpoint(0)};
  co::Transmitter server_tx{medium.endpoint(1)};
  SdoRequestQueue queue{milliseconds(100)};
  std::vector<Node> nodes;
  std::vector<std::uint8_t> silent;  // nodes whose server does not answer
  hal::Nanos now = 0;

  Queue() {
    nodes.reserve(kNodes);
    for (std::size_t i = 0; i < kNodes; ++i) nodes.emplace_back(static_cast<std::uint8_t>(i + 1));
  }

  // The requests on the bus since the last call, as node ids (one per frame), answered by their servers.
  std::vector<std::uint8_t> serve() {
    std::vector<std::uint8_t> from;
    hal::ReceivedFrame rx;
    while (medium.endpoint(1).receive(rx, 0) == hal::Status::kOk) {
      const auto node = static_cast<std::uint8_t>(rx.frame.id() - 0x600);
      from.push_back(node);
      if (std::find(silent.begin(), silent.end(), node) != silent.end()) continue;
      Values& v = nodes[node - 1U].values;
      co::ObjectDictionary od(kEntries, v);
      nodes[node - 1U].server.on_request(rx, od, server_tx);
    }
    return from;
  }
  // The servers' answers to the queue; returns how many.
  int deliver() {
    int n = 0;
    hal::ReceivedFrame rx;
    while (medium.endpoint(0).receive(rx, 0) == hal::Status::kOk) {
      ++n;
      rx.timestamp = now;
      EXPECT_TRUE(queue.on_frame(rx, master_tx)) << "a response nobody waits for: 0x" << std::hex << rx.frame.id();
    }
    return n;
  }
  SdoRequestQueue::Ticket submit(const SdoRequest& r) {
    SdoRequestQueue::Ticket t = 0xEE;
    EXPECT_EQ(queue.submit(r, now, master_tx, t), SdoQueueStatus::kOk);
    return t;
  }
};

}  // namespace

TEST_F(Queue, DifferentNodesRunInParallelAndOneNodesRequestsInTheirOrder) {
  const auto a = submit(SdoRequest::read(1, 0x1017, 0));
  const auto b = submit(SdoRequest::write(1, 0x1017, 0, 2, 75));
  const auto c = submit(SdoRequest::read(1, 0x1017, 0));
  const auto d = submit(SdoRequest::read(2, 0x1008, 0));  // segmented: two more exchanges
  const auto e = submit(SdoRequest::read(3, 0x1017, 0));
  // The first request of each node went out at once; node 1's second and third wait.
  EXPECT_EQ(serve(), (std::vector<std::uint8_t>{1, 2, 3}));
  EXPECT_EQ(queue.running(), 3U);
  EXPECT_EQ(queue.state(b), SdoTransferState::kBusy);
  ASSERT_EQ(deliver(), 3);
  EXPECT_EQ(queue.state(a), SdoTransferState::kDone);
  EXPECT_EQ(queue.state(e), SdoTransferState::kDone);
  EXPECT_EQ(co::decode_integer(co::DataType::kUnsigned16, queue.result(a).data()), 50);
  // Node 1's write (the next in its order) and node 2's first segment.
  EXPECT_EQ(serve(), (std::vector<std::uint8_t>{1, 2}));
  ASSERT_EQ(deliver(), 2);
  EXPECT_EQ(queue.state(b), SdoTransferState::kDone);
  EXPECT_EQ(nodes[0].values.heartbeat, 75);
  EXPECT_EQ(serve(), (std::vector<std::uint8_t>{1, 2}));
  ASSERT_EQ(deliver(), 2);
  EXPECT_EQ(co::decode_integer(co::DataType::kUnsigned16, queue.result(c).data()), 75) << "read after the write";
  ASSERT_EQ(queue.state(d), SdoTransferState::kDone);
  const auto name = queue.result(d).data();
  EXPECT_EQ(std::string(name.begin(), name.end()), "a long name.");
  EXPECT_EQ(queue.counters().most_in_parallel, 3U);
  EXPECT_EQ(queue.held(), 5U) << "results stay until released";
  for (auto t : {a, b, c, d, e}) queue.release(t, master_tx);
  EXPECT_EQ(queue.held(), 0U);
  EXPECT_TRUE(serve().empty()) << "releasing finished requests sends nothing";
}

TEST_F(Queue, AFullQueueIsRefusedAndNothingIsDropped) {
  std::vector<SdoRequestQueue::Ticket> held;
  for (std::size_t i = 0; i < SdoRequestQueue::kCapacity; ++i)
    held.push_back(submit(SdoRequest::write(4, 0x1017, 0, 2, static_cast<std::uint32_t>(100 + i))));
  SdoRequestQueue::Ticket t = 0xEE;
  EXPECT_EQ(queue.submit(SdoRequest::read(5, 0x1017, 0), now, master_tx, t), SdoQueueStatus::kFull);
  EXPECT_EQ(t, 0xEE) << "no ticket for a refused request";
  EXPECT_EQ(queue.counters().refused_full, 1U);
  // Every held request is carried out, in order, one at a time.
  for (std::size_t i = 0; i < SdoRequestQueue::kCapacity; ++i) {
    ASSERT_EQ(serve(), std::vector<std::uint8_t>{4});
    ASSERT_EQ(deliver(), 1);
    EXPECT_EQ(nodes[3].values.heartbeat, 100 + i);
  }
  for (auto h : held) EXPECT_EQ(queue.state(h), SdoTransferState::kDone);
  EXPECT_EQ(queue.submit(SdoRequest::read(5, 0x1017, 0), now, master_tx, t), SdoQueueStatus::kFull)
      << "finished results hold their slots until released";
  queue.release(held[0], master_tx);
  EXPECT_EQ(queue.submit(SdoRequest::read(5, 0x1017, 0), now, master_tx, t), SdoQueueStatus::kOk);
  EXPECT_EQ(t, held[0]) << "the freed slot";
}

TEST_F(Queue, RequestsNoTransferCanCarryAreInvalid) {
  SdoRequestQueue::Ticket t = 0;
  EXPECT_EQ(queue.submit(SdoRequest::read(0, 0x1017, 0), now, master_tx, t), SdoQueueStatus::kInvalid);
  EXPECT_EQ(queue.submit(SdoRequest::read(128, 0x1017, 0), now, master_tx, t), SdoQueueStatus::kInvalid);
  SdoRequest empty = SdoRequest::write(1, 0x1017, 0, 2, 1);
  empty.size = 0;
  EXPECT_EQ(queue.submit(empty, now, master_tx, t), SdoQueueStatus::kInvalid);
  empty.size = co::kMaxObjectSize + 1;
  EXPECT_EQ(queue.submit(empty, now, master_tx, t), SdoQueueStatus::kInvalid);
  EXPECT_EQ(queue.held(), 0U);
  EXPECT_TRUE(serve().empty());
}

TEST_F(Queue, ASilentNodeTimesOutWhileTheOthersGoOn) {
  silent = {2};
  const auto a = submit(SdoRequest::read(2, 0x1017, 0));
  const auto b = submit(SdoRequest::read(2, 0x1008, 0));
  const auto c = submit(SdoRequest::read(3, 0x1017, 0));
  EXPECT_EQ(serve(), (std::vector<std::uint8_t>{2, 3}));
  ASSERT_EQ(deliver(), 1);
  EXPECT_EQ(queue.state(c), SdoTransferState::kDone);
  EXPECT_EQ(queue.next_timer(), milliseconds(100) + 1);
  now = milliseconds(101);
  (void)queue.process(now, master_tx);
  ASSERT_EQ(queue.state(a), SdoTransferState::kAborted);
  EXPECT_EQ(queue.result(a).abort, co::SdoAbort::kProtocolTimedOut);
  EXPECT_FALSE(queue.result(a).aborted_by_server);
  // The abort to node 2, then its next request.
  EXPECT_EQ(serve(), (std::vector<std::uint8_t>{2, 2}));
  EXPECT_EQ(queue.state(b), SdoTransferState::kBusy);
}

TEST_F(Queue, AReleasedRequestIsWithdrawnAndARunningOneAborted) {
  const auto a = submit(SdoRequest::read(6, 0x1008, 0));
  const auto b = submit(SdoRequest::read(6, 0x1017, 0));
  EXPECT_EQ(serve(), std::vector<std::uint8_t>{6});
  queue.release(b, master_tx);  // waiting: withdrawn, nothing sent
  EXPECT_TRUE(serve().empty());
  ASSERT_EQ(deliver(), 1);      // the initiate response: the client asks for the first segment
  queue.release(a, master_tx);  // running: aborted to the server
  hal::ReceivedFrame rx;
  ASSERT_EQ(medium.endpoint(1).receive(rx, 0), hal::Status::kOk);
  EXPECT_EQ(rx.frame[0], 0x60) << "the segment request";
  ASSERT_EQ(medium.endpoint(1).receive(rx, 0), hal::Status::kOk);
  EXPECT_EQ(rx.frame.id(), 0x606U);
  EXPECT_EQ(rx.frame[0], 0x80) << "then the abort";
  EXPECT_EQ(queue.counters().withdrawn, 2U);
  EXPECT_EQ(queue.held(), 0U);
  EXPECT_EQ(queue.running(), 0U);
}

TEST_F(Queue, MoreNodesThanClientsWaitForAFreeClient) {
  std::vector<SdoRequestQueue::Ticket> t;
  for (std::size_t n = 1; n <= kNodes; ++n) t.push_back(submit(SdoRequest::read(static_cast<std::uint8_t>(n), 0x1017, 0)));
  EXPECT_EQ(serve().size(), SdoRequestQueue::kClients);
  EXPECT_EQ(queue.running(), SdoRequestQueue::kClients);
  ASSERT_EQ(deliver(), static_cast<int>(SdoRequestQueue::kClients));
  // The freed clients took the two that waited.
  EXPECT_EQ(serve(), (std::vector<std::uint8_t>{static_cast<std::uint8_t>(kNodes - 1), static_cast<std::uint8_t>(kNodes)}));
  ASSERT_EQ(deliver(), 2);
  for (auto x : t) EXPECT_EQ(queue.state(x), SdoTransferState::kDone);
  queue.clear(co::SdoAbort::kGeneralError, master_tx);
  EXPECT_EQ(queue.held(), 0U);
}
