// Master building blocks: SYNC counter, heartbeat monitor, NMT state machine and tracker.
#include <gtest/gtest.h>

#include "ilc/hal/heartbeat_codec.hpp"
#include "ilc/hal/heartbeat_monitor.hpp"
#include "ilc/hal/nmt_state_machine.hpp"
#include "ilc/hal/nmt_state_tracker.hpp"
#include "ilc/hal/sync_counter.hpp"

using namespace ilc::hal;
namespace d = ilc::hal::dict;

namespace {
Nanos ms(std::int64_t t) { return Nanos(t * 1000000); }
}  // namespace

TEST(SyncCounter, StartsAtOneAndWrapsAfter240) {
  SyncCounter c;
  EXPECT_EQ(c.value(), 1);
  for (int i = 1; i < 240; ++i) ++c;
  EXPECT_EQ(c.value(), 240);
  EXPECT_EQ(c.next().value(), 1);
  EXPECT_EQ(SyncCounter().previous().value(), 240);
  EXPECT_EQ(SyncCounter::from_raw(0).status(), CodecStatus::kOutOfRange);
  EXPECT_EQ(SyncCounter::from_raw(241).status(), CodecStatus::kOutOfRange);
  EXPECT_TRUE(SyncCounter::from_raw(240).ok());
  const SyncCounter a = SyncCounter::from_raw(238).value();
  const SyncCounter b = SyncCounter::from_raw(3).value();
  EXPECT_EQ(b.periods_since(a), 5);
  EXPECT_EQ(a.periods_since(b), 235);
  EXPECT_EQ(a.periods_since(a), 0);
}

TEST(HeartbeatMonitor, DetectsTimeoutOnceAndRecovery) {
  HeartbeatMonitor m;
  ASSERT_EQ(m.watch(1, milliseconds(150), ms(0)), CodecStatus::kOk);
  ASSERT_EQ(m.watch(d::kMasterNode, milliseconds(100), ms(0)), CodecStatus::kOk);
  EXPECT_EQ(m.watch(0, milliseconds(100), ms(0)), CodecStatus::kInvalidNode);
  EXPECT_EQ(m.watch(128, milliseconds(100), ms(0)), CodecStatus::kInvalidNode);
  EXPECT_EQ(m.watch(2, Nanos{0}, ms(0)), CodecStatus::kOutOfRange);
  EXPECT_FALSE(m.last_seen(1).has_value());

  EXPECT_TRUE(m.on_heartbeat({1, d::NmtState::Operational}, ms(50)));
  EXPECT_FALSE(m.on_heartbeat({2, d::NmtState::Operational}, ms(50)));  // not watched
  EXPECT_EQ(m.last_seen(1), ms(50));
  EXPECT_EQ(m.last_state(1), d::NmtState::Operational);
  EXPECT_TRUE(m.all_alive(ms(100)));
  EXPECT_FALSE(m.update(ms(100)).any());

  // The master never spoke: overdue after its 100 ms from watch().
  EXPECT_FALSE(m.overdue(d::kMasterNode, ms(100)));
  EXPECT_TRUE(m.overdue(d::kMasterNode, ms(101)));
  auto c = m.update(ms(101));
  EXPECT_TRUE(c.lost.test(d::kMasterNode));
  EXPECT_EQ(c.lost.count(), 1U);
  EXPECT_FALSE(m.update(ms(120)).lost.any());  // reported once

  // Node 1: last seen at 50 -> overdue after 200.
  EXPECT_FALSE(m.overdue(1, ms(200)));
  c = m.update(ms(201));
  EXPECT_TRUE(c.lost.test(1));
  EXPECT_TRUE(m.overdue_nodes(ms(201)).test(1));

  // Comes back.
  ReceivedFrame rx{encode_heartbeat({1, d::NmtState::Operational}).value(), ms(230)};
  EXPECT_TRUE(m.on_frame(rx));
  c = m.update(ms(231));
  EXPECT_TRUE(c.recovered.test(1));
  EXPECT_FALSE(c.lost.test(1));
  EXPECT_FALSE(m.overdue(1, ms(231)));
  // A non-heartbeat frame is not consumed.
  EXPECT_FALSE(m.on_frame(ReceivedFrame{CanFrame::classic(0x181, {}).value(), ms(232)}));
}

TEST(HeartbeatMonitor, BootUpIsReportedAsReboot) {
  HeartbeatMonitor m;
  ASSERT_EQ(m.watch(3, milliseconds(150), ms(0)), CodecStatus::kOk);
  m.on_heartbeat({3, d::NmtState::Operational}, ms(10));
  m.on_heartbeat({3, d::NmtState::BootUp}, ms(20));
  auto c = m.update(ms(21));
  EXPECT_TRUE(c.rebooted.test(3));
  EXPECT_FALSE(m.update(ms(22)).rebooted.any());
  EXPECT_EQ(m.last_state(3), d::NmtState::BootUp);
  // An older stamp does not move last_seen back.
  m.on_heartbeat({3, d::NmtState::PreOperational}, ms(15));
  EXPECT_EQ(m.last_seen(3), ms(20));
  m.unwatch(3);
  EXPECT_FALSE(m.watching(3));
  EXPECT_FALSE(m.overdue(3, ms(10000)));
}

TEST(NmtStateMachine, Cia301Transitions) {
  NmtStateMachine n(4);
  EXPECT_TRUE(n.initialising());
  EXPECT_EQ(n.state(), d::NmtState::BootUp);
  EXPECT_EQ(n.apply({d::NmtCommand::Start, 4}), NmtEffect::None);  // not before boot
  n.boot();
  EXPECT_EQ(n.state(), d::NmtState::PreOperational);
  EXPECT_FALSE(n.pdo_allowed());
  EXPECT_EQ(n.apply({d::NmtCommand::Start, 5}), NmtEffect::None);  // other node
  EXPECT_EQ(n.apply({d::NmtCommand::Start, 0}), NmtEffect::StateChanged);  // broadcast
  EXPECT_EQ(n.state(), d::NmtState::Operational);
  EXPECT_TRUE(n.pdo_allowed());
  EXPECT_EQ(n.apply({d::NmtCommand::Start, 4}), NmtEffect::None);
  EXPECT_EQ(n.apply({d::NmtCommand::Stop, 4}), NmtEffect::StateChanged);
  EXPECT_EQ(n.state(), d::NmtState::Stopped);
  EXPECT_FALSE(n.pdo_allowed());
  EXPECT_EQ(n.apply({d::NmtCommand::EnterPreOperational, 4}), NmtEffect::StateChanged);
  EXPECT_EQ(n.state(), d::NmtState::PreOperational);
  EXPECT_EQ(n.apply({d::NmtCommand::ResetNode, 4}), NmtEffect::ResetApplication);
  EXPECT_EQ(n.state(), d::NmtState::BootUp);
  n.boot();
  EXPECT_EQ(n.apply({d::NmtCommand::ResetCommunication, 0}), NmtEffect::ResetCommunication);
  EXPECT_TRUE(n.initialising());
}

TEST(NmtStateTracker, ExpectedVersusReported) {
  NmtStateTracker t;
  for (std::uint8_t n = 1; n <= 6; ++n) t.manage(n);
  EXPECT_FALSE(t.managed(7));
  EXPECT_FALSE(t.all_in(d::NmtState::Operational));
  t.on_command_sent({d::NmtCommand::Start, 0});
  EXPECT_EQ(t.expected(3), d::NmtState::Operational);
  for (std::uint8_t n = 1; n <= 6; ++n) t.on_heartbeat({n, d::NmtState::Operational});
  EXPECT_TRUE(t.all_in(d::NmtState::Operational));
  // Drive 2 reboots: its boot-up puts it in PreOperational, out of step.
  t.on_heartbeat({2, d::NmtState::BootUp});
  EXPECT_EQ(t.reported(2), d::NmtState::PreOperational);
  EXPECT_FALSE(t.in_step(2));
  EXPECT_FALSE(t.all_in(d::NmtState::Operational));
  t.on_command_sent({d::NmtCommand::Start, 2});
  t.on_heartbeat({2, d::NmtState::Operational});
  EXPECT_TRUE(t.in_step(2));
  EXPECT_TRUE(t.all_in(d::NmtState::Operational));
  t.on_command_sent({d::NmtCommand::Stop, 5});
  EXPECT_FALSE(t.in_step(5));
  EXPECT_FALSE(t.reported(9).has_value());
}
