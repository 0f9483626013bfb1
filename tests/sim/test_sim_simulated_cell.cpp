// The simulated cell (canopen::SlaveCell: the CANopen drive and camera slaves
// and the world node around a sim::World, run by its SYNC-driven SlaveCellLoop)
// seen from a test master on an in-process loopback bus with a manual clock:
// boot-up and heartbeats, NMT, the SYNC cycle (answers, set-points taking
// effect at the next SYNC, stale set-points), trial control, the failure
// reactions (RPDO timeout, master heartbeat lost, fault reset), and the cell
// without a world node (a real cell: the plant moves at every SYNC).
#include <gtest/gtest.h>

#include <vector>

#include "ilc/hal/camera_codec.hpp"
#include "ilc/hal/drive_feedback_codec.hpp"
#include "ilc/hal/drive_setpoint_codec.hpp"
#include "ilc/hal/emcy_codec.hpp"
#include "ilc/hal/heartbeat_codec.hpp"
#include "ilc/hal/loopback_bus.hpp"
#include "ilc/hal/message_id.hpp"
#include "ilc/hal/nmt_codec.hpp"
#include "ilc/hal/node_filters.hpp"
#include "ilc/hal/sync_codec.hpp"
#include "ilc/hal/trial_codec.hpp"
#include "ilc/canopen/slave_cell_loop.hpp"
#include "ilc/canopen/medium_clock.hpp"
#include "ilc/sim/world.hpp"
#include "ilc/sim/world_plant.hpp"

namespace hal = ilc::hal;
namespace dict = ilc::hal::dict;
namespace canopen = ilc::canopen;
using hal::Nanos;
using hal::milliseconds;
using hal::seconds;
using hal::nanoseconds;
using hal::kNever;

namespace {

using MediumClock = canopen::MediumClock<hal::LoopbackMedium>;
using Loop = canopen::SlaveCellLoop<ilc::sim::WorldPlant, MediumClock>;

class Cell : public ::testing::Test {
 protected:
  explicit Cell(canopen::SlaveCellConfig options = {})
      : medium_(hal::LoopbackMedium::create({.manual_clock = true})),
        clock_{medium_.get()},
        master_(medium_, "master"),
        node_bus_(medium_, "sim"),
        world_(ilc::sim::WorldConfig{}),
        plant_(world_),
        loop_(plant_, node_bus_, clock_, options, 0) {
    const auto filters = hal::cell_filters(options.world_node);
    EXPECT_TRUE(filters.ok());
    EXPECT_EQ(node_bus_.set_filters(filters.value().view()), hal::Status::kOk);
  }
  const Loop::Cell& nodes() const { return loop_.cell(); }

  // Sends as the master and lets the nodes react; returns what they sent.
  std::vector<hal::CanFrame> exchange(const hal::CanFrame& f) {
    EXPECT_EQ(master_.send(f), hal::Status::kOk);
    return run();
  }
  std::vector<hal::CanFrame> run() {
    (void)loop_.service();
    std::vector<hal::CanFrame> out;
    hal::ReceivedFrame rx;
    while (master_.receive(rx, Nanos{0}) == hal::Status::kOk) out.push_back(rx.frame);
    return out;
  }
  std::vector<hal::CanFrame> advance(Nanos d) {
    medium_->advance(d);
    return run();
  }
  static std::vector<hal::CanFrame> of_kind(const std::vector<hal::CanFrame>& fs, hal::MessageKind k) {
    std::vector<hal::CanFrame> r;
    for (const auto& f : fs)
      if (hal::identify(f).kind == k) r.push_back(f);
    return r;
  }
  std::vector<hal::CanFrame> nmt(dict::NmtCommand c, std::uint8_t node = 0) {
    return exchange(hal::encode_nmt({c, node}).value());
  }
  std::vector<hal::CanFrame> sync(hal::SyncCounter c) { return exchange(hal::encode_sync(c)); }
  std::vector<hal::CanFrame> trial(std::uint16_t i, dict::TrialCommand c) {
    return exchange(hal::encode_trial_control({i, c}).value());
  }
  void setpoints(double v, hal::SyncCounter c, hal::DriveControl control = {.enable = true}) {
    for (std::uint8_t d = 1; d <= 6; ++d)
      ASSERT_EQ(master_.send(hal::encode_drive_setpoint(d, {v, c, control}).value()), hal::Status::kOk);
    (void)run();
  }
  std::vector<hal::CanFrame> master_heartbeat() {
    return exchange(hal::encode_heartbeat({dict::kMasterNode, dict::NmtState::Operational}).value());
  }
  // Boot-up consumed, nodes operational, trial 0 running.
  void operational_trial() {
    (void)run();
    (void)nmt(dict::NmtCommand::Start);
    (void)trial(0, dict::TrialCommand::ResetWorld);
    (void)trial(0, dict::TrialCommand::StartTrial);
  }
  double feedback_position(const std::vector<hal::CanFrame>& fs, std::uint8_t drive, hal::SyncCounter c) {
    for (const auto& f : of_kind(fs, hal::MessageKind::DriveFeedback))
      if (hal::identify(f).node == drive) return hal::decode_drive_feedback(f, drive, c).value().position;
    ADD_FAILURE() << "no feedback of drive " << int(drive);
    return 0;
  }
  std::vector<std::uint16_t> emcy_codes(const std::vector<hal::CanFrame>& fs) {
    std::vector<std::uint16_t> codes;
    for (const auto& f : of_kind(fs, hal::MessageKind::Emcy)) codes.push_back(hal::decode_emcy(f).value().code);
    return codes;
  }

  std::shared_ptr<hal::LoopbackMedium> medium_;
  MediumClock clock_;
  hal::LoopbackBus master_;
  hal::LoopbackBus node_bus_;
  ilc::sim::World world_;
  ilc::sim::WorldPlant plant_;
  Loop loop_;
};

}  // namespace

TEST_F(Cell, BootsWithBootUpThenHeartbeatsEvery50ms) {
  const auto boot = of_kind(run(), hal::MessageKind::Heartbeat);
  ASSERT_EQ(boot.size(), 8u);  // 6 drives, camera, world
  for (const auto& f : boot) EXPECT_EQ(hal::decode_heartbeat(f).value().state, dict::NmtState::BootUp);
  EXPECT_TRUE(of_kind(advance(milliseconds(49)), hal::MessageKind::Heartbeat).empty());
  const auto hb = of_kind(advance(milliseconds(1)), hal::MessageKind::Heartbeat);
  ASSERT_EQ(hb.size(), 8u);
  for (const auto& f : hb) EXPECT_EQ(hal::decode_heartbeat(f).value().state, dict::NmtState::PreOperational);
}

TEST_F(Cell, AnswersSyncOnlyWhenOperationalWithThatCounter) {
  (void)run();
  hal::SyncCounter c;
  EXPECT_TRUE(sync(c).empty()) << "pre-operational nodes must not send PDOs";
  (void)nmt(dict::NmtCommand::Start);
  c = c.next();
  const auto replies = sync(c);
  EXPECT_EQ(of_kind(replies, hal::MessageKind::DriveFeedback).size(), 6u);
  const auto cam = of_kind(replies, hal::MessageKind::CameraPoint);
  ASSERT_EQ(cam.size(), 4u);
  for (std::size_t p = 0; p < 4; ++p) {
    const auto pt = hal::decode_camera_point(cam[p], p, c);
    ASSERT_TRUE(pt.ok()) << hal::to_string(pt.status());
    EXPECT_TRUE(pt.value().valid);
    EXPECT_NEAR(pt.value().u, world_.camera_features()(2 * p), 1e-9);
  }
  (void)nmt(dict::NmtCommand::Stop, 3);  // drive 3 only
  EXPECT_EQ(of_kind(sync(c.next()), hal::MessageKind::DriveFeedback).size(), 5u);
}

TEST_F(Cell, SetpointTakesEffectAtTheNextSyncForExactlyOnePeriod) {
  operational_trial();
  hal::SyncCounter c;
  const auto s0 = sync(c);
  const double q0 = feedback_position(s0, 1, c);
  setpoints(0.5, c);
  EXPECT_EQ(world_.sample_index(), 0u) << "the world must not move before the next SYNC";
  const auto s1 = sync(c.next());
  EXPECT_EQ(world_.sample_index(), 1u);
  EXPECT_NEAR(feedback_position(s1, 1, c.next()) - q0, 0.5 * world_.config().tau, 2e-6);
  // No new set-point: the drive holds the last one for the next period.
  const auto s2 = sync(c.next().next());
  EXPECT_NEAR(feedback_position(s2, 1, c.next().next()) - q0, 2 * 0.5 * world_.config().tau, 2e-6);
}

TEST_F(Cell, RejectsSetpointsComputedForAnotherSync) {
  operational_trial();
  hal::SyncCounter c;
  (void)sync(c);
  setpoints(0.5, c.next());  // claims the next SYNC: stale / early
  EXPECT_EQ(nodes().drive(0).counters().setpoints_stale, 1u);
  EXPECT_EQ(nodes().drive(0).counters().setpoints_accepted, 0u);
  (void)sync(c.next());
  EXPECT_EQ(nodes().drive(0).commanded_velocity(), 0.0);
}

// The world node plays the teacher (docs/teach.md): PlayDemonstration is
// answered Demonstrating, the first SYNC reports the teacher's sample 0 and
// each later one the next sample, whatever the drives command; the camera's
// points are the demonstration's x_d(k) within the PDO's half LSB; StartTrial
// is refused meanwhile, StopTrial ends it, ResetWorld returns to a trial.
TEST_F(Cell, PlaysTheDemonstrationOneSamplePerSync) {
  (void)run();
  (void)nmt(dict::NmtCommand::Start);
  const auto ack = of_kind(trial(3, dict::TrialCommand::PlayDemonstration), hal::MessageKind::TrialStatus);
  ASSERT_EQ(ack.size(), 1u);
  EXPECT_EQ(hal::decode_trial_status(ack[0]).value(), (hal::TrialStatus{3, dict::TrialState::Demonstrating}));
  EXPECT_EQ(nodes().counters().demonstrations, 1u);
  EXPECT_TRUE(world_.demonstrating());
  const ilc::sim::Demonstration& demo = world_.demonstration();
  hal::SyncCounter c;
  for (std::size_t k = 0; k < 12; ++k) {
    const auto replies = sync(c);
    EXPECT_EQ(world_.sample_index(), k);
    const auto cam = of_kind(replies, hal::MessageKind::CameraPoint);
    ASSERT_EQ(cam.size(), 4u);
    for (std::size_t p = 0; p < 4; ++p) {
      const auto pt = hal::decode_camera_point(cam[p], p, c).value();
      EXPECT_NEAR(pt.u, demo.x_d(k)(2 * static_cast<int>(p)), 0.5e-9 + 1e-15) << "sample " << k;
      EXPECT_NEAR(pt.v, demo.x_d(k)(2 * static_cast<int>(p) + 1), 0.5e-9 + 1e-15) << "sample " << k;
    }
    EXPECT_NEAR(feedback_position(replies, 2, c), demo.theta_d(k)(1), 1e-6);
    setpoints(1.5, c);  // the drives' set-points do not move the teacher's arm
    c = c.next();
  }
  const auto refused = of_kind(trial(3, dict::TrialCommand::StartTrial), hal::MessageKind::TrialStatus);
  ASSERT_EQ(refused.size(), 1u);
  EXPECT_EQ(hal::decode_trial_status(refused[0]).value().state, dict::TrialState::Demonstrating);
  const auto stop = of_kind(trial(3, dict::TrialCommand::StopTrial), hal::MessageKind::TrialStatus);
  ASSERT_EQ(stop.size(), 1u);
  EXPECT_EQ(hal::decode_trial_status(stop[0]).value(), (hal::TrialStatus{3, dict::TrialState::Idle}));
  (void)sync(c);
  EXPECT_EQ(world_.sample_index(), 11u) << "a stopped demonstration must not move";
  (void)trial(0, dict::TrialCommand::ResetWorld);
  EXPECT_FALSE(world_.demonstrating());
  EXPECT_EQ(world_.sample_index(), 0u);
}

TEST_F(Cell, FirstSyncOfATrialReportsSampleZeroAndResetIsIdempotent) {
  operational_trial();
  hal::SyncCounter c;
  (void)sync(c);
  setpoints(1.0, c);
  (void)sync(c.next());
  EXPECT_EQ(world_.sample_index(), 1u);
  const auto ack = of_kind(trial(7, dict::TrialCommand::ResetWorld), hal::MessageKind::TrialStatus);
  ASSERT_EQ(ack.size(), 1u);
  EXPECT_EQ(hal::decode_trial_status(ack[0]).value(), (hal::TrialStatus{7, dict::TrialState::Ready}));
  EXPECT_EQ(world_.sample_index(), 0u);
  EXPECT_EQ(world_.trial_index(), 7u);
  // StartTrial for a trial that was not reset is refused (the answer shows the real state)
  const auto refused = of_kind(trial(8, dict::TrialCommand::StartTrial), hal::MessageKind::TrialStatus);
  ASSERT_EQ(refused.size(), 1u);
  EXPECT_EQ(hal::decode_trial_status(refused[0]).value(), (hal::TrialStatus{7, dict::TrialState::Ready}));
  (void)trial(7, dict::TrialCommand::StartTrial);
  (void)sync(c.next().next());
  EXPECT_EQ(world_.sample_index(), 0u) << "first SYNC after the reset must report sample 0";
}

TEST_F(Cell, RpdoTimeoutStopsTheDriveWithEmcy8250UntilFaultReset) {
  operational_trial();
  hal::SyncCounter c;
  (void)sync(c);
  setpoints(0.5, c);
  (void)sync(c.next());
  EXPECT_TRUE(emcy_codes(advance(dict::kRpdoTimeout - milliseconds(1))).empty());
  const auto codes = emcy_codes(advance(milliseconds(2)));
  ASSERT_EQ(codes.size(), 6u);
  for (auto code : codes) EXPECT_EQ(code, dict::emcy_code::kRpdoTimeout);
  EXPECT_TRUE(nodes().drive(0).faulted());
  EXPECT_EQ(nodes().drive(0).commanded_velocity(), 0.0);
  const auto fb = of_kind(sync(c.next().next()), hal::MessageKind::DriveFeedback);
  ASSERT_EQ(fb.size(), 6u);
  EXPECT_NE(hal::decode_drive_feedback(fb[0], 1, c.next().next()).value().statusword & dict::statusword::kFault, 0);
  // A fault reset (rising edge) clears it and is reported with EMCY 0x0000.
  setpoints(0.5, c.next().next(), {.enable = true, .fault_reset = true});
  const auto after = sync(c.next().next().next());
  const auto reset_codes = emcy_codes(after);
  ASSERT_EQ(reset_codes.size(), 6u);
  EXPECT_EQ(reset_codes[0], dict::emcy_code::kErrorReset);
  EXPECT_FALSE(nodes().drive(0).faulted());
  EXPECT_EQ(nodes().drive(0).commanded_velocity(), 0.5);
}

TEST_F(Cell, HaltedDrivesDoNotTimeOut) {
  operational_trial();
  hal::SyncCounter c;
  (void)sync(c);
  setpoints(0.0, c, {.enable = true, .halt = true});
  (void)sync(c.next());
  EXPECT_TRUE(emcy_codes(advance(seconds(1))).empty());
}

TEST_F(Cell, LostMasterHeartbeatStopsOperationalDrivesWithEmcy8130) {
  operational_trial();
  (void)master_heartbeat();
  hal::SyncCounter c;
  (void)sync(c);
  setpoints(0.5, c, {.enable = true, .halt = true});  // halted: no RPDO timeout in the way
  (void)sync(c.next());
  (void)advance(milliseconds(100));
  (void)master_heartbeat();
  EXPECT_TRUE(emcy_codes(advance(dict::kHeartbeatTimeout)).empty());
  const auto codes = emcy_codes(advance(milliseconds(1)));
  ASSERT_EQ(codes.size(), 6u);
  for (auto code : codes) EXPECT_EQ(code, dict::emcy_code::kHeartbeatLost);
  for (std::size_t j = 0; j < 6; ++j) EXPECT_EQ(nodes().drive(j).counters().heartbeat_faults, 1u);
  EXPECT_TRUE(nodes().drive(5).faulted());
}

TEST_F(Cell, PreOperationalNodesIgnoreTheMastersDisappearance) {
  operational_trial();
  (void)master_heartbeat();
  (void)nmt(dict::NmtCommand::EnterPreOperational);
  EXPECT_TRUE(emcy_codes(advance(seconds(1))).empty());
}

TEST_F(Cell, ResetNodeRebootsWithBootUpAndResetCommunicationKeepsTheWorld) {
  operational_trial();
  hal::SyncCounter c;
  (void)sync(c);
  setpoints(1.0, c);
  (void)sync(c.next());
  ASSERT_EQ(world_.sample_index(), 1u);
  auto boot = of_kind(nmt(dict::NmtCommand::ResetCommunication), hal::MessageKind::Heartbeat);
  EXPECT_EQ(boot.size(), 8u);
  EXPECT_EQ(world_.sample_index(), 1u);
  EXPECT_EQ(nodes().drive(0).commanded_velocity(), 0.0) << "not operational any more";
  boot = of_kind(nmt(dict::NmtCommand::ResetNode, dict::kWorldNode), hal::MessageKind::Heartbeat);
  ASSERT_EQ(boot.size(), 1u);
  EXPECT_EQ(hal::identify(boot[0]).node, dict::kWorldNode);
  EXPECT_EQ(hal::decode_heartbeat(boot[0]).value().state, dict::NmtState::BootUp);
  EXPECT_EQ(world_.sample_index(), 0u);
}

TEST_F(Cell, MalformedFramesAreCountedAndChangeNothing) {
  operational_trial();
  hal::SyncCounter c;
  (void)sync(c);
  const std::uint8_t bad_dlc[3] = {1, 2, 3};
  EXPECT_TRUE(exchange(hal::CanFrame::classic(dict::drive_setpoint_cob(2), bad_dlc).value()).empty());
  const std::uint8_t bad_sync[1] = {0};  // counter 0 does not exist
  EXPECT_TRUE(exchange(hal::CanFrame::classic(dict::kCobSync, bad_sync).value()).empty());
  // A SYNC without its counter (DLC 0) is no SYNC either: nothing answers, nothing moves.
  EXPECT_TRUE(exchange(hal::CanFrame::classic(dict::kCobSync, {}).value()).empty());
  EXPECT_EQ(nodes().drive(1).counters().setpoints_malformed, 1u);
  EXPECT_EQ(nodes().counters().frames_malformed, 2u);
  EXPECT_EQ(nodes().counters().syncs, 1u) << "only the well-formed SYNC was a cycle";
  EXPECT_EQ(world_.sample_index(), 0u);
}

// The edge cases docs/can.md ("The bus contract") states, one by one.
TEST_F(Cell, TheContractsEdgeCases) {
  (void)run();
  (void)nmt(dict::NmtCommand::Start);
  hal::SyncCounter c;
  auto statusword = [&](const std::vector<hal::CanFrame>& fs, hal::SyncCounter at) {
    for (const auto& f : of_kind(fs, hal::MessageKind::DriveFeedback))
      if (hal::identify(f).node == 1) return hal::decode_drive_feedback(f, 1, at).value().statusword;
    ADD_FAILURE() << "no feedback of drive 1";
    return std::uint8_t{0};
  };
  EXPECT_EQ(statusword(sync(c), c), 0x50) << "disabled after boot";
  // StartTrial without ResetWorld: refused, answered with the world's own state {0, Idle}.
  auto status = [&](std::uint16_t i, dict::TrialCommand cmd) {
    const auto st = of_kind(trial(i, cmd), hal::MessageKind::TrialStatus);
    EXPECT_EQ(st.size(), 1u);
    return st.empty() ? hal::TrialStatus{} : hal::decode_trial_status(st[0]).value();
  };
  EXPECT_EQ(status(3, dict::TrialCommand::StartTrial), (hal::TrialStatus{0, dict::TrialState::Idle}));
  // Any u16 index is a trial; StopTrial is answered with the index of the trial the world was in.
  EXPECT_EQ(status(65535, dict::TrialCommand::ResetWorld), (hal::TrialStatus{65535, dict::TrialState::Ready}));
  EXPECT_EQ(world_.trial_index(), 65535u);
  EXPECT_EQ(status(65535, dict::TrialCommand::StartTrial), (hal::TrialStatus{65535, dict::TrialState::Running}));
  EXPECT_EQ(status(12, dict::TrialCommand::StopTrial), (hal::TrialStatus{65535, dict::TrialState::Idle}));
  // Master supervision does not start before the first master heartbeat: a second without one is no fault.
  setpoints(0.0, c, {.enable = true, .halt = true});
  c = c.next();
  EXPECT_EQ(statusword(sync(c), c), 0x37) << "enabled (halted)";
  EXPECT_TRUE(emcy_codes(advance(seconds(1))).empty());
  // A rejected set-point (another SYNC's counter) does not re-arm the RPDO timeout.
  setpoints(0.2, c);  // enabled, not halted: arms the 60 ms timeout
  c = c.next();
  (void)sync(c);
  (void)advance(milliseconds(40));
  setpoints(0.2, c.next());  // computed for a SYNC that has not come: rejected
  EXPECT_EQ(nodes().drive(0).counters().setpoints_stale, 1u);
  const auto codes = emcy_codes(advance(milliseconds(25)));
  ASSERT_EQ(codes.size(), 6u) << "the timeout ran from the last accepted set-point";
  EXPECT_EQ(codes[0], dict::emcy_code::kRpdoTimeout);
  c = c.next();
  EXPECT_EQ(statusword(sync(c), c), 0x18) << "fault";
  // NMT reset node puts the world back to trial 0's start.
  (void)trial(7, dict::TrialCommand::ResetWorld);
  (void)trial(7, dict::TrialCommand::StartTrial);
  (void)nmt(dict::NmtCommand::ResetNode);
  EXPECT_EQ(world_.trial_index(), 0u);
  EXPECT_EQ(world_.sample_index(), 0u);
  EXPECT_EQ(nodes().trial_state(), dict::TrialState::Idle);
  EXPECT_FALSE(nodes().drive(0).faulted()) << "reset node resets the drive's application, fault included";
}

class FdCameraCell : public Cell {
 protected:
  FdCameraCell() : Cell({.camera_fd = true}) {}
};

class CellWithoutWorldNode : public Cell {
 protected:
  CellWithoutWorldNode() : Cell({.world_node = false}) {}
};

TEST_F(CellWithoutWorldNode, SixDrivesAndACameraBootAndThePlantMovesAtEverySync) {
  const auto boot = of_kind(run(), hal::MessageKind::Heartbeat);
  ASSERT_EQ(boot.size(), 7u);  // no world node
  for (const auto& f : boot) EXPECT_NE(hal::identify(f).node, dict::kWorldNode);
  (void)nmt(dict::NmtCommand::Start);
  EXPECT_TRUE(trial(0, dict::TrialCommand::ResetWorld).empty()) << "nobody answers trial control";
  EXPECT_EQ(nodes().counters().frames_ignored, 0u) << "the socket's filters keep trial control out";
  hal::SyncCounter c;
  const double q0 = feedback_position(sync(c), 1, c);
  EXPECT_EQ(world_.sample_index(), 1u) << "without a world node every SYNC integrates a period";
  setpoints(0.5, c);
  const auto s1 = sync(c.next());
  EXPECT_EQ(world_.sample_index(), 2u);
  EXPECT_NEAR(feedback_position(s1, 1, c.next()) - q0, 0.5 * world_.config().tau, 2e-6);
  // NMT reset node leaves the arm where it is (there is no world to reset).
  (void)nmt(dict::NmtCommand::ResetNode);
  EXPECT_EQ(world_.sample_index(), 2u);
  EXPECT_NEAR(world_.joint_positions()(0) - q0, 0.5 * world_.config().tau, 2e-6);
}

TEST_F(FdCameraCell, SendsAllFourPointsInOneFdFrame) {
  operational_trial();
  hal::SyncCounter c;
  const auto replies = sync(c);
  const auto fd = of_kind(replies, hal::MessageKind::CameraFeaturesFd);
  ASSERT_EQ(fd.size(), 1u);
  EXPECT_TRUE(of_kind(replies, hal::MessageKind::CameraPoint).empty());
  const auto f = hal::decode_camera_features_fd(fd[0], c);
  ASSERT_TRUE(f.ok());
  EXPECT_NEAR(f.value().points[3].v, world_.camera_features()(7), 1e-9);
}
