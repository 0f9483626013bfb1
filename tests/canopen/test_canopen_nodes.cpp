// The parts of ilc::canopen one at a time: node sets, the heartbeat producer
// and consumer, the NMT slave, the PDO collector with its SYNC-counter checks,
// the EMCY consumer, the in-image bus, and the return move's law.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <type_traits>

#include "ilc/canopen/emcy_consumer.hpp"
#include "ilc/canopen/heartbeat_consumer.hpp"
#include "ilc/canopen/heartbeat_producer.hpp"
#include "ilc/canopen/nmt_slave.hpp"
#include "ilc/canopen/node_set.hpp"
#include "ilc/canopen/master.hpp"
#include "ilc/canopen/pdo_collector.hpp"
#include "ilc/canopen/return_move.hpp"
#include "ilc/hal/camera_codec.hpp"
#include "ilc/hal/cia402_pdo_codec.hpp"
#include "ilc/hal/drive_feedback_codec.hpp"
#include "ilc/hal/heartbeat_codec.hpp"
#include "ilc/hal/message_id.hpp"
#include "ilc/hal/static_bus.hpp"
#include "ilc/hal/sync_codec.hpp"
#include "ilc/loop/servo_image.hpp"

namespace co = ilc::canopen;
namespace hal = ilc::hal;
namespace dict = ilc::hal::dict;
using hal::milliseconds;
using hal::Nanos;

TEST(NodeSet, SetTestCountAndOutOfRangeIds) {
  co::NodeSet s;
  EXPECT_TRUE(s.none());
  s.set(1);
  s.set(0x10);
  s.set(127);
  s.set(200);  // ignored
  EXPECT_EQ(s.count(), 3);
  EXPECT_TRUE(s.test(127));
  EXPECT_FALSE(s.test(200));
  EXPECT_EQ(s.first(), 1);
  co::NodeSet t;
  t.set(0x10);
  EXPECT_TRUE(s.contains(t));
  EXPECT_FALSE(t.contains(s));
  EXPECT_EQ(s.minus(t).count(), 2);
  s.reset(1);
  EXPECT_EQ(s.first(), 0x10);
}

TEST(HeartbeatProducer, BootUpFirstThenTheStateOnAGridWithoutBursts) {
  co::HeartbeatProducer p(dict::kMasterNode, milliseconds(50));
  hal::CanFrame f;
  EXPECT_FALSE(p.due(0, dict::NmtState::Operational, f)) << "nothing before boot()";
  p.boot(milliseconds(10));
  ASSERT_TRUE(p.due(milliseconds(10), dict::NmtState::Operational, f));
  EXPECT_EQ(hal::decode_heartbeat(f).value().state, dict::NmtState::BootUp);
  EXPECT_FALSE(p.due(milliseconds(59), dict::NmtState::Operational, f));
  ASSERT_TRUE(p.due(milliseconds(60), dict::NmtState::Operational, f));
  EXPECT_EQ(hal::decode_heartbeat(f).value(), (hal::Heartbeat{dict::kMasterNode, dict::NmtState::Operational}));
  // A stall of 1 s: one heartbeat, then a new grid.
  ASSERT_TRUE(p.due(milliseconds(1060), dict::NmtState::Operational, f));
  EXPECT_FALSE(p.due(milliseconds(1061), dict::NmtState::Operational, f));
  EXPECT_EQ(p.next_due(), milliseconds(1110));
}

TEST(HeartbeatConsumer, DetectsTimeoutOnceRecoveryAndReboot) {
  co::HeartbeatConsumer m;
  ASSERT_TRUE(m.watch(1, milliseconds(150), 0));
  EXPECT_FALSE(m.watch(0, milliseconds(100), 0));
  EXPECT_FALSE(m.watch(128, milliseconds(100), 0));
  EXPECT_FALSE(m.watch(2, 0, 0));
  EXPECT_EQ(m.next_deadline(), milliseconds(150) + 1);
  EXPECT_TRUE(m.update(milliseconds(150)).lost.none()) << "exactly the timeout is not overdue";
  EXPECT_TRUE(m.update(milliseconds(151)).lost.test(1));
  EXPECT_TRUE(m.update(milliseconds(500)).lost.none()) << "reported once";
  EXPECT_EQ(m.next_deadline(), hal::kNever);
  EXPECT_TRUE(m.on_heartbeat({1, dict::NmtState::Operational}, milliseconds(600)));
  const auto c = m.update(milliseconds(600));
  EXPECT_TRUE(c.recovered.test(1));
  EXPECT_FALSE(m.on_heartbeat({3, dict::NmtState::Operational}, milliseconds(600))) << "3 is not watched";
  EXPECT_TRUE(m.on_heartbeat({1, dict::NmtState::BootUp}, milliseconds(610)));
  EXPECT_TRUE(m.update(milliseconds(610)).rebooted.test(1));
  dict::NmtState st{};
  ASSERT_TRUE(m.last_state(1, st));
  EXPECT_EQ(st, dict::NmtState::BootUp);
  // The table is fixed: more nodes than it holds are refused.
  for (std::uint8_t n = 2; n < 2 + co::HeartbeatConsumer::kCapacity - 1; ++n) ASSERT_TRUE(m.watch(n, milliseconds(1), 0));
  EXPECT_FALSE(m.watch(100, milliseconds(1), 0));
}

TEST(NmtSlave, Cia301Transitions) {
  co::NmtSlave n(3, milliseconds(50));
  EXPECT_TRUE(n.initialising());
  EXPECT_EQ(n.state(), dict::NmtState::BootUp);
  EXPECT_EQ(n.apply({dict::NmtCommand::Start, 3}), co::NmtEffect::kNone) << "only resets while initialising";
  n.boot(0);
  EXPECT_EQ(n.state(), dict::NmtState::PreOperational);
  EXPECT_FALSE(n.operational());
  EXPECT_TRUE(n.emcy_allowed());
  EXPECT_EQ(n.apply({dict::NmtCommand::Start, 4}), co::NmtEffect::kNone) << "another node";
  EXPECT_EQ(n.apply({dict::NmtCommand::Start, 0}), co::NmtEffect::kStateChanged) << "broadcast";
  EXPECT_TRUE(n.operational());
  EXPECT_EQ(n.apply({dict::NmtCommand::Start, 3}), co::NmtEffect::kNone) << "no change";
  EXPECT_EQ(n.apply({dict::NmtCommand::Stop, 3}), co::NmtEffect::kStateChanged);
  EXPECT_FALSE(n.emcy_allowed());
  EXPECT_EQ(n.apply({dict::NmtCommand::ResetCommunication, 3}), co::NmtEffect::kResetCommunication);
  EXPECT_TRUE(n.initialising());
  EXPECT_EQ(n.next_heartbeat(), hal::kNever);
  n.boot(milliseconds(5));
  hal::CanFrame f;
  ASSERT_TRUE(n.heartbeat_due(milliseconds(5), f));
  EXPECT_EQ(hal::decode_heartbeat(f).value().state, dict::NmtState::BootUp);
  EXPECT_EQ(n.apply({dict::NmtCommand::ResetNode, 0}), co::NmtEffect::kResetApplication);
}

namespace {

hal::ReceivedFrame rx(const hal::CanFrame& f, Nanos t = 0) { return {f, t}; }

}  // namespace

TEST(PdoCollector, TakesOneCycleRejectsOtherSyncsDuplicatesAndMalformedFrames) {
  co::PdoCollector c;
  const hal::SyncCounter s = hal::SyncCounter::from_raw(7).value();
  auto feed = [&](const hal::CanFrame& f, Nanos t = 0) { return c.accept(rx(f, t), hal::identify(f)); };
  EXPECT_EQ(feed(hal::encode_drive_feedback(1, {0.1, 0, 0, s}).value()), co::PdoVerdict::kStale) << "not collecting";
  c.begin(s, milliseconds(1));
  EXPECT_EQ(feed(hal::encode_drive_feedback(1, {0.1, 0, 0, s.previous()}).value()), co::PdoVerdict::kStale);
  for (std::uint8_t d = 1; d <= 6; ++d)
    EXPECT_EQ(feed(hal::encode_drive_feedback(d, {0.1 * d, 0.5, 0x37, s}).value(), milliseconds(1) + d),
              co::PdoVerdict::kTaken);
  EXPECT_EQ(feed(hal::encode_drive_feedback(2, {0.2, 0, 0, s}).value()), co::PdoVerdict::kDuplicate);
  const std::uint8_t bad[3] = {1, 2, 3};
  EXPECT_EQ(feed(hal::CanFrame::classic(dict::drive_feedback_cob(3), bad).value()), co::PdoVerdict::kMalformed);
  EXPECT_FALSE(c.complete());
  for (std::size_t p = 0; p < 4; ++p)
    EXPECT_EQ(feed(hal::encode_camera_point(p, {1e-3, -1e-3, true}, s).value(), milliseconds(2)), co::PdoVerdict::kTaken);
  EXPECT_EQ(feed(hal::encode_camera_point(0, {1e-3, -1e-3, true}, s).value()), co::PdoVerdict::kDuplicate);
  EXPECT_TRUE(c.complete());
  EXPECT_DOUBLE_EQ(c.positions()[4], 0.5);
  EXPECT_EQ(c.statuswords()[0], 0x37);
  EXPECT_EQ(c.last_rx(), milliseconds(2));
  EXPECT_EQ(feed(hal::encode_sync(s)), co::PdoVerdict::kNotAPdo);
  c.end();
  EXPECT_EQ(feed(hal::encode_drive_feedback(1, {0.1, 0, 0, s}).value()), co::PdoVerdict::kStale);
}

TEST(PdoCollector, TheStandardLayoutTakesADriveTpdoOnlyInsideItsSynchronousWindow) {
  co::PdoCollector c;
  c.set_layout(co::PdoLayout::kStandard);
  c.set_window(milliseconds(10));
  std::array<hal::Cia402Units, 6> units{};
  units[3].position_resolution = 1.0 / 4096;  // drive 4 counts 4096 per rad
  c.set_units(units);
  const hal::SyncCounter s = hal::SyncCounter::from_raw(9).value();
  auto feed = [&](std::uint8_t d, Nanos t, double q = 0.25) {
    const hal::CanFrame f = hal::encode_cia402_feedback(d, {0x0237, q}, units[d - 1U]).value();
    return c.accept(rx(f, t), hal::identify(f));
  };
  EXPECT_EQ(feed(1, milliseconds(99)), co::PdoVerdict::kOutsideWindow) << "no window open";
  c.begin(s, milliseconds(100));
  EXPECT_EQ(c.window_end(), milliseconds(110));
  EXPECT_EQ(feed(1, milliseconds(100) - 1), co::PdoVerdict::kOutsideWindow) << "received before the SYNC went out";
  EXPECT_EQ(feed(1, milliseconds(100)), co::PdoVerdict::kTaken);
  EXPECT_EQ(feed(2, milliseconds(110)), co::PdoVerdict::kTaken) << "the window's last instant";
  EXPECT_EQ(feed(3, milliseconds(110) + 1), co::PdoVerdict::kOutsideWindow);
  EXPECT_EQ(feed(4, milliseconds(101), 0.5), co::PdoVerdict::kTaken);
  EXPECT_EQ(c.positions()[3], 2048 * (1.0 / 4096)) << "drive 4's counts scaled by its units";
  EXPECT_EQ(c.positions()[0], 250'000 * 1e-6) << "the others in the project's 1e-6 rad";
  EXPECT_EQ(c.drives_missing(), 0x34) << "drives 3, 5, 6";
  c.end();
  EXPECT_EQ(feed(5, milliseconds(102)), co::PdoVerdict::kOutsideWindow) << "the collection is over";
  // Without a window the collection alone bounds it (until end(), the reply budget).
  c.set_window(0);
  c.begin(s.next(), milliseconds(200));
  EXPECT_EQ(c.window_end(), hal::kNever);
  EXPECT_EQ(feed(1, milliseconds(390)), co::PdoVerdict::kTaken);
}

TEST(MasterSetpoints, TheStandardLayoutSendsEachDriveInItsOwnUnits) {
  hal::StaticMedium<64, 2> medium({"master", "bus"});
  co::MasterConfig config = co::MasterConfig::cell(false);
  config.layout = co::PdoLayout::kStandard;
  config.units[1].velocity_resolution = 1.0 / 4096;  // drive 2: 4096 counts per rad/s
  config.units[1].velocity_max_raw = 131072;          // 32 rad/s
  co::Master master(medium.endpoint(0), config);
  ASSERT_TRUE(master.send_setpoints({0.5, 0.5, 0.5, 0.5, 0.5, 0.5}, {true, false, false, false}, true));
  std::array<std::int32_t, 6> raw{};
  hal::ReceivedFrame f;
  while (medium.endpoint(1).receive(f, 0) == hal::Status::kOk) {
    ASSERT_EQ(f.frame.size(), 6U);
    raw[f.frame.id() - 0x201U] = static_cast<std::int32_t>(co::decode_integer(co::DataType::kInteger32, f.frame.data().subspan(2, 4)));
  }
  EXPECT_EQ(raw[0], 500'000) << "1e-6 rad/s";
  EXPECT_EQ(raw[1], 2048) << "drive 2's counts";
  // Saturated at 32 rad/s in each drive's counts.
  ASSERT_TRUE(master.send_setpoints({40, 40, 40, 40, 40, 40}, {true, false, false, false}, true));
  while (medium.endpoint(1).receive(f, 0) == hal::Status::kOk)
    raw[f.frame.id() - 0x201U] = static_cast<std::int32_t>(co::decode_integer(co::DataType::kInteger32, f.frame.data().subspan(2, 4)));
  EXPECT_EQ(raw[0], 32'000'000);
  EXPECT_EQ(raw[1], 131072);
}

TEST(EmcyConsumer, CountsErrorsAndKeepsTheNewest) {
  co::EmcyConsumer e;
  for (std::uint16_t i = 0; i < 20; ++i) e.on_emcy({1, static_cast<std::uint16_t>(i == 5 ? 0 : 0x8000 + i), 0x11, {}}, i);
  EXPECT_EQ(e.received(), 20u);
  EXPECT_EQ(e.errors(), 19u);
  co::EmcyRecord r;
  ASSERT_TRUE(e.recent(0, r));
  EXPECT_EQ(r.emcy.code, 0x8000 + 19);
  ASSERT_TRUE(e.recent(15, r));
  EXPECT_EQ(r.at, 4);
  EXPECT_FALSE(e.recent(16, r)) << "older ones were overwritten";
}

TEST(StaticBus, DeliversToTheOthersInOrderAndCountsOverflow) {
  hal::StaticMedium<4, 3> medium({"a", "b", "c"});
  auto& a = medium.endpoint(0);
  auto& b = medium.endpoint(1);
  auto& c = medium.endpoint(2);
  EXPECT_EQ(b.name(), "b");
  medium.advance(milliseconds(3));
  for (std::uint8_t i = 1; i <= 5; ++i)
    ASSERT_EQ(a.send(hal::encode_sync(hal::SyncCounter::from_raw(i).value())), hal::Status::kOk);
  hal::ReceivedFrame r;
  EXPECT_EQ(a.receive(r, 0), hal::Status::kWouldBlock) << "not to the sender";
  for (std::uint8_t i = 1; i <= 4; ++i) {
    ASSERT_EQ(b.receive(r, 0), hal::Status::kOk);
    EXPECT_EQ(hal::decode_sync(r.frame).value().value(), i);
    EXPECT_EQ(r.timestamp, milliseconds(3));
  }
  EXPECT_EQ(b.receive(r, milliseconds(1)), hal::Status::kTimeout) << "it never waits";
  EXPECT_EQ(b.statistics().rx_dropped, 1u);
  EXPECT_EQ(c.queued(), 4u);
  const std::uint8_t fd[12] = {};
  EXPECT_EQ(a.send(hal::CanFrame::fd(0x123, fd).value()), hal::Status::kFdNotSupported);
  static_assert(std::is_trivially_destructible_v<hal::StaticMedium<4, 3>>, "placeable statically on bare metal");
}

TEST(ReturnMove, ConvergesWithOnePeriodOfDelayAndStaysBounded) {
  using Image = ilc::loop::ServoImage<8, 6>;
  Image image;
  co::ReturnMoveConfig cfg;
  cfg.target = {0.3, -0.2, 0.1, 0.0, 0.5, -0.4};
  co::ReturnMove<Image> move(image, cfg);
  ASSERT_TRUE(move.start());
  // A plant with one period of actuation delay (the CANopen cycle): the
  // command of cycle k moves the joints over [k+1, k+2].
  std::array<double, 6> q{}, pending{};
  int cycles = 0;
  double fastest = 0;
  ilc::loop::UpdateResult r = ilc::loop::UpdateResult::kContinue;
  for (; cycles < 1000 && r == ilc::loop::UpdateResult::kContinue; ++cycles) {
    image.joints = q;
    r = move.update(0, 0);
    for (std::size_t j = 0; j < 6; ++j) {
      q[j] += 0.02 * pending[j];
      fastest = std::max(fastest, std::fabs(image.command[j]));
    }
    pending = image.halt ? std::array<double, 6>{} : image.command;
  }
  ASSERT_EQ(r, ilc::loop::UpdateResult::kFinished) << "after " << cycles << " cycles";
  EXPECT_TRUE(image.halt);
  EXPECT_LE(fastest, 0.5);
  for (std::size_t j = 0; j < 6; ++j) EXPECT_NEAR(q[j], cfg.target[j], 3e-6) << "joint " << j + 1;
  EXPECT_LT(cycles, 200);
  // A non-finite measurement stops it; an unusable configuration is refused.
  image.joints[2] = std::nan("");
  ASSERT_TRUE(move.start());
  EXPECT_EQ(move.update(0, 0), ilc::loop::UpdateResult::kError);
  cfg.gain = 0;
  co::ReturnMove<Image> bad(image, cfg);
  EXPECT_FALSE(bad.start());
}
