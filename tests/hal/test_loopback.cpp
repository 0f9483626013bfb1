// LoopbackBus: delivery semantics, filters, FD, queue overflow, statistics,
// seeded fault injection, ENOBUFS, error frames, bus-off, link down, threads.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

#include "ilc/hal/clock.hpp"
#include "ilc/hal/loopback_bus.hpp"

using namespace ilc::hal;

namespace {

CanFrame frame(std::uint32_t id, std::uint8_t tag = 0) {
  const std::array<std::uint8_t, 4> data{tag, static_cast<std::uint8_t>(id), 0x5A, 0xA5};
  return CanFrame::classic(id, data).value();
}

std::shared_ptr<LoopbackMedium> manual_medium(std::uint64_t seed = 1, bool fd = true) {
  LoopbackMediumOptions o;
  o.manual_clock = true;
  o.fault_seed = seed;
  o.fd_capable = fd;
  return LoopbackMedium::create(o);
}

// Drains an endpoint; returns the frames in order.
std::vector<CanFrame> drain(LoopbackBus& bus) {
  std::vector<CanFrame> out;
  ReceivedFrame rx;
  while (bus.receive(rx, Nanos{0}) == Status::kOk) out.push_back(rx.frame);
  return out;
}

}  // namespace

TEST(LoopbackBus, DeliversToAllOthersInOrderButNotSelf) {
  auto medium = manual_medium();
  LoopbackBus master(medium, "master");
  LoopbackBus drive1(medium, "drive1");
  LoopbackBus drive2(medium, "drive2");
  EXPECT_EQ(medium->endpoint_count(), 3U);
  for (std::uint8_t i = 0; i < 10; ++i) ASSERT_EQ(master.send(frame(0x200 + i, i)), Status::kOk);
  ASSERT_EQ(drive1.send(frame(0x181, 99)), Status::kOk);
  const auto at1 = drain(drive1);
  const auto at2 = drain(drive2);
  const auto atm = drain(master);
  ASSERT_EQ(at1.size(), 10U);  // not its own 0x181
  ASSERT_EQ(at2.size(), 11U);
  ASSERT_EQ(atm.size(), 1U);
  for (std::uint8_t i = 0; i < 10; ++i) {
    EXPECT_EQ(at1[i], frame(0x200 + i, i));
    EXPECT_EQ(at2[i], frame(0x200 + i, i));
  }
  EXPECT_EQ(at2[10], frame(0x181, 99));
  EXPECT_EQ(atm[0], frame(0x181, 99));
  EXPECT_EQ(master.statistics().tx_frames, 10U);
  EXPECT_EQ(master.statistics().rx_frames, 1U);
  EXPECT_EQ(drive2.statistics().rx_frames, 11U);
  EXPECT_EQ(medium->statistics().frames_sent, 11U);
}

TEST(LoopbackBus, ReceiveOwnWhenEnabled) {
  auto medium = manual_medium();
  LoopbackBusOptions own;
  own.receive_own = true;
  LoopbackBus a(medium, "a", own);
  LoopbackBus b(medium, "b");
  ASSERT_EQ(a.send(frame(0x10)), Status::kOk);
  EXPECT_EQ(drain(a).size(), 1U);
  EXPECT_EQ(drain(b).size(), 1U);
}

TEST(LoopbackBus, TimeoutsAndTimestamps) {
  auto medium = manual_medium();
  LoopbackBus a(medium, "a");
  LoopbackBus b(medium, "b");
  ReceivedFrame rx;
  EXPECT_EQ(b.receive(rx, Nanos{0}), Status::kWouldBlock);
  EXPECT_EQ(b.receive(rx, milliseconds(2)), Status::kTimeout);
  medium->advance(milliseconds(40));
  ASSERT_EQ(a.send(frame(0x1)), Status::kOk);
  ASSERT_EQ(b.receive(rx, milliseconds(2)), Status::kOk);
  EXPECT_EQ(rx.timestamp, Nanos(40000000));  // the manual clock
}

TEST(LoopbackBus, FiltersLikeTheKernel) {
  auto medium = manual_medium();
  LoopbackBus master(medium, "master");
  LoopbackBus drive(medium, "drive");
  const std::array<CanFilter, 2> filters{CanFilter::standard(0x080), CanFilter::standard(0x203)};
  ASSERT_EQ(drive.set_filters(filters), Status::kOk);
  ASSERT_EQ(master.send(frame(0x080)), Status::kOk);
  ASSERT_EQ(master.send(frame(0x202)), Status::kOk);
  ASSERT_EQ(master.send(frame(0x203)), Status::kOk);
  ASSERT_EQ(master.send(CanFrame::classic(0x203, {}, IdFormat::Extended).value()), Status::kOk);
  const auto got = drain(drive);
  ASSERT_EQ(got.size(), 2U);
  EXPECT_EQ(got[0].id(), 0x080U);
  EXPECT_EQ(got[1].id(), 0x203U);
  std::vector<CanFilter> too_many(kMaxKernelFilters + 1, CanFilter::all());
  EXPECT_EQ(drive.set_filters(too_many), Status::kInvalidArgument);
}

TEST(LoopbackBus, FdHandling) {
  auto medium = manual_medium();
  LoopbackBusOptions classic;
  classic.fd_enabled = false;
  LoopbackBus fd_node(medium, "fd");
  LoopbackBus classic_node(medium, "classic", classic);
  LoopbackBus other(medium, "other");
  const std::array<std::uint8_t, 12> data{};
  const CanFrame fd = CanFrame::fd(0x190, data).value();
  EXPECT_TRUE(fd_node.fd_enabled());
  EXPECT_FALSE(classic_node.fd_enabled());
  EXPECT_EQ(classic_node.send(fd), Status::kFdNotSupported);
  EXPECT_EQ(classic_node.statistics().tx_failures, 1U);
  ASSERT_EQ(fd_node.send(fd), Status::kOk);
  EXPECT_EQ(drain(other).size(), 1U);
  EXPECT_EQ(drain(classic_node).size(), 0U);  // a classic socket never sees FD frames

  auto classic_medium = manual_medium(1, false);
  LoopbackBus c(classic_medium, "c");
  EXPECT_FALSE(c.fd_enabled());
  EXPECT_EQ(c.send(fd), Status::kFdNotSupported);
}

TEST(LoopbackBus, ErrorFramesCannotBeSent) {
  auto medium = manual_medium();
  LoopbackBus a(medium, "a");
  EXPECT_EQ(a.send(CanFrame::error(error_class::kBusOff, {}).value()), Status::kInvalidFrame);
}

TEST(LoopbackBus, FullQueueDropsAndCounts) {
  auto medium = manual_medium();
  LoopbackBusOptions small;
  small.queue_capacity = 4;
  LoopbackBus tx(medium, "tx");
  LoopbackBus rx(medium, "rx", small);
  for (std::uint8_t i = 0; i < 10; ++i) ASSERT_EQ(tx.send(frame(0x100, i)), Status::kOk);
  EXPECT_EQ(rx.queued(), 4U);
  EXPECT_EQ(rx.statistics().rx_dropped, 6U);
  const auto got = drain(rx);
  ASSERT_EQ(got.size(), 4U);
  EXPECT_EQ(got[0], frame(0x100, 0));  // the oldest are kept, the new ones dropped
  EXPECT_EQ(got[3], frame(0x100, 3));
}

TEST(LoopbackFaults, DropAllAndDropSome) {
  auto medium = manual_medium(42);
  LoopbackBus tx(medium, "tx");
  LoopbackBus rx(medium, "rx", LoopbackBusOptions{20000});
  LoopbackFaults f;
  f.drop_ppm = 1000000;
  medium->set_faults(f);
  for (int i = 0; i < 10; ++i) ASSERT_EQ(tx.send(frame(0x100)), Status::kOk);
  EXPECT_EQ(drain(rx).size(), 0U);
  EXPECT_EQ(medium->statistics().frames_dropped, 10U);
  EXPECT_EQ(tx.statistics().tx_frames, 10U);  // the sender cannot tell

  f.drop_ppm = 300000;  // 30 %
  medium->set_faults(f);
  for (int i = 0; i < 10000; ++i) ASSERT_EQ(tx.send(frame(0x100)), Status::kOk);
  const std::size_t received = drain(rx).size();
  EXPECT_GT(received, 6700U);
  EXPECT_LT(received, 7300U);
  medium->clear_faults();
  ASSERT_EQ(tx.send(frame(0x100)), Status::kOk);
  EXPECT_EQ(drain(rx).size(), 1U);
}

TEST(LoopbackFaults, SameSeedSameFaultsDifferentSeedDifferentFaults) {
  auto run = [](std::uint64_t seed) {
    auto medium = manual_medium(seed);
    LoopbackBus tx(medium, "tx");
    LoopbackBus rx(medium, "rx", LoopbackBusOptions{4096});
    LoopbackFaults f;
    f.drop_ppm = 100000;
    f.corrupt_ppm = 100000;
    f.duplicate_ppm = 100000;
    medium->set_faults(f);
    for (std::uint8_t i = 0; i < 200; ++i) EXPECT_EQ(tx.send(frame(0x300, i)), Status::kOk);
    return drain(rx);
  };
  const auto a = run(7);
  const auto b = run(7);
  const auto c = run(8);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(LoopbackFaults, DuplicateDeliversTwiceBackToBack) {
  auto medium = manual_medium();
  LoopbackBus tx(medium, "tx");
  LoopbackBus rx(medium, "rx");
  LoopbackFaults f;
  f.duplicate_ppm = 1000000;
  f.applies_to = CanFilter::standard(0x181);
  medium->set_faults(f);
  ASSERT_EQ(tx.send(frame(0x181, 1)), Status::kOk);
  ASSERT_EQ(tx.send(frame(0x182, 2)), Status::kOk);  // not subject to faults
  const auto got = drain(rx);
  ASSERT_EQ(got.size(), 3U);
  EXPECT_EQ(got[0], frame(0x181, 1));
  EXPECT_EQ(got[1], frame(0x181, 1));
  EXPECT_EQ(got[2], frame(0x182, 2));
  EXPECT_EQ(medium->statistics().frames_duplicated, 1U);
}

TEST(LoopbackFaults, CorruptFlipsExactlyOneBit) {
  auto medium = manual_medium(3);
  LoopbackBus tx(medium, "tx");
  LoopbackBus rx(medium, "rx");
  LoopbackFaults f;
  f.corrupt_ppm = 1000000;
  medium->set_faults(f);
  for (std::uint8_t i = 0; i < 50; ++i) {
    const CanFrame sent = frame(0x181, i);
    ASSERT_EQ(tx.send(sent), Status::kOk);
    ReceivedFrame got;
    ASSERT_EQ(rx.receive(got, Nanos{0}), Status::kOk);
    ASSERT_EQ(got.frame.size(), sent.size());
    EXPECT_EQ(got.frame.id(), sent.id());
    int flipped = 0;
    for (std::size_t k = 0; k < sent.size(); ++k) flipped += __builtin_popcount(sent[k] ^ got.frame[k]);
    EXPECT_EQ(flipped, 1);
  }
  EXPECT_EQ(medium->statistics().frames_corrupted, 50U);
}

TEST(LoopbackFaults, DelayLetsLaterFramesOvertake) {
  auto medium = manual_medium();
  LoopbackBus tx(medium, "tx");
  LoopbackBus rx(medium, "rx");
  LoopbackFaults f;
  f.delay_ppm = 1000000;
  f.delay = milliseconds(30);
  f.applies_to = CanFilter::standard(0x181);
  medium->set_faults(f);
  ASSERT_EQ(tx.send(frame(0x181, 1)), Status::kOk);  // delayed until t = 30 ms
  ASSERT_EQ(tx.send(frame(0x080, 2)), Status::kOk);
  EXPECT_EQ(drain(rx), (std::vector<CanFrame>{frame(0x080, 2)}));
  medium->advance(milliseconds(29));
  EXPECT_TRUE(drain(rx).empty());
  medium->advance(milliseconds(1));
  ReceivedFrame got;
  ASSERT_EQ(rx.receive(got, Nanos{0}), Status::kOk);
  EXPECT_EQ(got.frame, frame(0x181, 1));
  EXPECT_EQ(got.timestamp, Nanos(30000000));
  EXPECT_EQ(medium->statistics().frames_delayed, 1U);
}

TEST(LoopbackFaults, DelayedFrameWakesABlockedReceiverOnTheRealClock) {
  auto medium = LoopbackMedium::create();  // real clock
  LoopbackBus tx(medium, "tx");
  LoopbackBus rx(medium, "rx");
  LoopbackFaults f;
  f.delay_ppm = 1000000;
  f.delay = milliseconds(20);
  medium->set_faults(f);
  const Nanos t0 = monotonic_now();
  ASSERT_EQ(tx.send(frame(0x181)), Status::kOk);
  ReceivedFrame got;
  ASSERT_EQ(rx.receive(got, seconds(5)), Status::kOk);
  EXPECT_GE(got.timestamp - t0, milliseconds(20));
}

TEST(LoopbackBus, InjectedNoBuffersIsRetriedAndCounted) {
  auto medium = manual_medium();
  LoopbackBus tx(medium, "tx");  // max_send_retries = 3
  LoopbackBus rx(medium, "rx");
  tx.inject_no_buffers(2);
  EXPECT_EQ(tx.send(frame(0x1)), Status::kOk);
  EXPECT_EQ(tx.statistics().tx_retries, 2U);
  tx.inject_no_buffers(5);  // outlasts 1 attempt + 3 retries
  EXPECT_EQ(tx.send(frame(0x2)), Status::kNoBuffers);
  EXPECT_EQ(tx.statistics().tx_retries, 5U);
  EXPECT_EQ(tx.statistics().tx_failures, 1U);
  EXPECT_EQ(tx.send(frame(0x3)), Status::kOk);  // one left, retried once, then fine: never fatal
  EXPECT_EQ(tx.statistics().tx_retries, 6U);
  const auto got = drain(rx);
  ASSERT_EQ(got.size(), 2U);
  EXPECT_EQ(got[0].id(), 0x1U);
  EXPECT_EQ(got[1].id(), 0x3U);
}

TEST(LoopbackBus, InjectedErrorFramesAreClassified) {
  auto medium = manual_medium();
  LoopbackBusOptions no_errors;
  no_errors.error_mask = 0;
  LoopbackBus a(medium, "a");
  LoopbackBus quiet(medium, "quiet", no_errors);
  const std::array<std::uint8_t, 8> passive{0, controller_problem::kTxPassive, 0, 0, 0, 0, 0, 0};
  ASSERT_EQ(medium->inject_error_frame(CanFrame::error(error_class::kController, passive).value()), Status::kOk);
  EXPECT_EQ(medium->inject_error_frame(frame(0x1)), Status::kInvalidFrame);
  ReceivedFrame rx;
  EXPECT_EQ(a.receive(rx, Nanos{0}), Status::kErrorFrame);
  EXPECT_TRUE(rx.frame.is_error());
  EXPECT_EQ(a.controller_state(), ControllerState::ErrorPassive);
  EXPECT_EQ(a.statistics().error_frames, 1U);
  EXPECT_EQ(a.statistics().error_frames_by_class[2], 1U);
  EXPECT_EQ(quiet.receive(rx, Nanos{0}), Status::kWouldBlock);
}

TEST(LoopbackBus, BusOffIsLocalStatusAndRecovers) {
  auto medium = manual_medium();
  LoopbackBus drive(medium, "drive");
  LoopbackBus master(medium, "master");
  drive.set_bus_off(true);
  EXPECT_EQ(drive.controller_state(), ControllerState::BusOff);
  EXPECT_EQ(drive.send(frame(0x181)), Status::kBusOff);
  ReceivedFrame rx;
  EXPECT_EQ(drive.receive(rx, Nanos{0}), Status::kBusOff);
  EXPECT_EQ(drive.statistics().bus_off_events, 1U);
  // The rest of the bus still works.
  ASSERT_EQ(master.send(frame(0x080)), Status::kOk);
  EXPECT_EQ(drive.receive(rx, Nanos{0}), Status::kOk);
  drive.set_bus_off(false);
  EXPECT_EQ(drive.receive(rx, Nanos{0}), Status::kErrorFrame);  // restarted
  EXPECT_EQ(drive.statistics().restarts, 1U);
  EXPECT_EQ(drive.controller_state(), ControllerState::ErrorActive);
  EXPECT_EQ(drive.send(frame(0x181)), Status::kOk);
  EXPECT_EQ(master.receive(rx, Nanos{0}), Status::kOk);
}

TEST(LoopbackBus, LinkDownIsReportedAndRecovers) {
  auto medium = manual_medium();
  LoopbackBus a(medium, "a");
  LoopbackBus b(medium, "b");
  medium->set_link_up(false);
  EXPECT_FALSE(medium->link_up());
  EXPECT_EQ(a.send(frame(0x1)), Status::kLinkDown);
  ReceivedFrame rx;
  EXPECT_EQ(b.receive(rx, milliseconds(1)), Status::kLinkDown);
  EXPECT_EQ(a.statistics().link_down_events, 1U);
  EXPECT_EQ(b.statistics().link_down_events, 1U);
  medium->set_link_up(false);  // no second transition
  EXPECT_EQ(b.statistics().link_down_events, 1U);
  medium->set_link_up(true);
  EXPECT_EQ(a.send(frame(0x2)), Status::kOk);
  EXPECT_EQ(b.receive(rx, Nanos{0}), Status::kOk);
  EXPECT_EQ(rx.frame.id(), 0x2U);
}

TEST(LoopbackBus, LinkDownWakesABlockedReceiver) {
  auto medium = LoopbackMedium::create();
  LoopbackBus b(medium, "b");
  std::atomic<int> result{-1};
  std::thread waiter([&] {
    ReceivedFrame rx;
    result = static_cast<int>(b.receive(rx, seconds(10)));
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  medium->set_link_up(false);
  waiter.join();
  EXPECT_EQ(result.load(), static_cast<int>(Status::kLinkDown));
}

TEST(LoopbackBus, TwoThreadsTwoEndpointsKeepOrder) {
  auto medium = LoopbackMedium::create();
  LoopbackBus tx(medium, "tx");
  LoopbackBus rx(medium, "rx", LoopbackBusOptions{64});
  constexpr int kFrames = 20000;
  std::vector<std::uint16_t> seen;
  seen.reserve(kFrames);
  std::thread consumer([&] {
    ReceivedFrame got;
    while (static_cast<int>(seen.size()) < kFrames) {
      const Status s = rx.receive(got, seconds(5));
      if (s != Status::kOk) break;
      seen.push_back(static_cast<std::uint16_t>(got.frame[0] | (got.frame[1] << 8)));
    }
  });
  for (int i = 0; i < kFrames; ++i) {
    const std::array<std::uint8_t, 2> data{static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(i >> 8)};
    ASSERT_EQ(tx.send(CanFrame::classic(0x100, data).value()), Status::kOk);
    // Keep the producer from outrunning the 64-frame queue (overflow is tested elsewhere).
    while (rx.queued() > 48) std::this_thread::yield();
  }
  consumer.join();
  ASSERT_EQ(seen.size(), static_cast<std::size_t>(kFrames));
  for (int i = 0; i < kFrames; ++i) ASSERT_EQ(seen[static_cast<std::size_t>(i)], static_cast<std::uint16_t>(i));
  EXPECT_EQ(rx.statistics().rx_dropped, 0U);
}

TEST(LoopbackBus, DestroyedEndpointDetaches) {
  auto medium = manual_medium();
  LoopbackBus a(medium, "a");
  {
    LoopbackBus b(medium, "b");
    EXPECT_EQ(medium->endpoint_count(), 2U);
  }
  EXPECT_EQ(medium->endpoint_count(), 1U);
  EXPECT_EQ(a.send(frame(0x1)), Status::kOk);
  EXPECT_EQ(a.name(), "a");
}
