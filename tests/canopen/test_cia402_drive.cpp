// The CiA 402 drive and the camera as SDO servers: the power state machine
// transition by transition, the drive's dictionary (identity, mode, heartbeat
// times, RPDO timeout, 0x6007 reactions to a lost master, the controlword, the
// error history 0x1003, the SYNC objects 0x1005/0x1006/0x1007/0x1019 and the
// synchronous window, quick stop by 0x605A), resets restoring the
// configuration, and the camera's dictionary. Expected
// values come from CiA 301 / 402, not from the code under test.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ilc/canopen/camera_slave.hpp"
#include "ilc/canopen/cia402_power_state.hpp"
#include "ilc/canopen/drive_slave.hpp"
#include "ilc/canopen/sdo_client.hpp"
#include "ilc/hal/emcy_codec.hpp"
#include "ilc/hal/static_bus.hpp"
#include "ilc/hal/sync_codec.hpp"

namespace co = ilc::canopen;
namespace hal = ilc::hal;
namespace dict = ilc::hal::dict;
using co::cia402::PowerState;
using co::SdoAbort;
using hal::milliseconds;
using hal::Nanos;

namespace {
hal::SyncCounter sc(std::uint8_t c) { return hal::SyncCounter::from_raw(c).value(); }
}  // namespace

// ------------------------------------------------------------------ the power state machine

TEST(Cia402PowerStateMachine, EveryTransitionOfTheStandard) {
  co::cia402::PowerStateMachine m;
  EXPECT_EQ(m.state(), PowerState::kNotReadyToSwitchOn);
  m.reset();  // 1: initialisation done
  EXPECT_EQ(m.state(), PowerState::kSwitchOnDisabled);
  EXPECT_EQ(m.statusword(), 0x50);
  m.apply(0x000F);  // enable operation is not a transition from here
  EXPECT_EQ(m.state(), PowerState::kSwitchOnDisabled);
  m.apply(0x0006);  // 2 shutdown
  EXPECT_EQ(m.state(), PowerState::kReadyToSwitchOn);
  EXPECT_EQ(m.statusword(), 0x31);
  m.apply(0x0007);  // 3 switch on
  EXPECT_EQ(m.state(), PowerState::kSwitchedOn);
  EXPECT_EQ(m.statusword(), 0x33);
  m.apply(0x000F);  // 4 enable operation
  EXPECT_EQ(m.state(), PowerState::kOperationEnabled);
  EXPECT_EQ(m.statusword(), 0x37);
  m.apply(0x0007);  // 5 disable operation
  EXPECT_EQ(m.state(), PowerState::kSwitchedOn);
  m.apply(0x0006);  // 6 shutdown
  EXPECT_EQ(m.state(), PowerState::kReadyToSwitchOn);
  m.apply(0x0000);  // 7 disable voltage
  EXPECT_EQ(m.state(), PowerState::kSwitchOnDisabled);
  m.apply(0x0006);
  m.apply(0x000F);  // 3 + 4 at once from Ready to switch on
  EXPECT_EQ(m.state(), PowerState::kOperationEnabled);
  m.apply(0x0006);  // 8 shutdown from Operation enabled
  EXPECT_EQ(m.state(), PowerState::kReadyToSwitchOn);
  m.apply(0x000F);
  m.apply(0x0000);  // 9 disable voltage from Operation enabled
  EXPECT_EQ(m.state(), PowerState::kSwitchOnDisabled);
  m.apply(0x0006);
  m.apply(0x0007);
  m.apply(0x0002);  // 10 quick stop from Switched on
  EXPECT_EQ(m.state(), PowerState::kSwitchOnDisabled);
  m.apply(0x0006);
  m.apply(0x000F);
  m.apply(0x0002);  // 11 quick stop
  EXPECT_EQ(m.state(), PowerState::kQuickStopActive);
  EXPECT_EQ(m.statusword(), 0x17) << "bit 5 (quick stop) is active low";
  m.apply(0x0006);  // shutdown does not leave Quick stop active
  EXPECT_EQ(m.state(), PowerState::kQuickStopActive);
  m.apply(0x000F);  // 16 enable operation
  EXPECT_EQ(m.state(), PowerState::kOperationEnabled);
  m.apply(0x0002);
  m.apply(0x0000);  // 12 disable voltage
  EXPECT_EQ(m.state(), PowerState::kSwitchOnDisabled);
}

TEST(Cia402PowerStateMachine, AFaultIsLeftOnlyByTheRisingEdgeOfBit7) {
  co::cia402::PowerStateMachine m;
  m.reset();
  m.apply(0x0006);
  m.apply(0x000F);
  m.fault();  // 13 + 14
  EXPECT_EQ(m.state(), PowerState::kFault);
  EXPECT_EQ(m.statusword(), 0x18);
  EXPECT_FALSE(m.apply(0x000F));
  EXPECT_FALSE(m.apply(0x0000));
  EXPECT_EQ(m.state(), PowerState::kFault);
  EXPECT_TRUE(m.apply(0x0080));  // 15 fault reset
  EXPECT_EQ(m.state(), PowerState::kSwitchOnDisabled);
  m.fault();
  EXPECT_FALSE(m.apply(0x0080)) << "bit 7 held high is not an edge";
  EXPECT_EQ(m.state(), PowerState::kFault);
  m.apply(0x0000);
  EXPECT_TRUE(m.apply(0x0080));
}

TEST(Cia402PowerStateMachine, CommandsAreDecodedFromTheirBitPatterns) {
  using co::cia402::Command;
  using co::cia402::command_of;
  EXPECT_EQ(command_of(0x0006), Command::kShutdown);
  EXPECT_EQ(command_of(0x000E), Command::kShutdown);  // bit 3 is "don't care" for shutdown
  EXPECT_EQ(command_of(0x0007), Command::kSwitchOn);
  EXPECT_EQ(command_of(0x000F), Command::kEnableOperation);
  EXPECT_EQ(command_of(0x010F), Command::kEnableOperation) << "halt (bit 8) is not a command";
  EXPECT_EQ(command_of(0x0000), Command::kDisableVoltage);
  EXPECT_EQ(command_of(0x000D), Command::kDisableVoltage);  // bit 1 low
  EXPECT_EQ(command_of(0x0002), Command::kQuickStop);
  EXPECT_EQ(command_of(0x000B), Command::kQuickStop);
}

// ------------------------------------------------------------------ the drive over SDO

namespace {

constexpr std::uint8_t kDrive = 3;

struct DriveFixture : ::testing::Test {
  hal::StaticMedium<128, 2> medium{{"master", "drive"}};
  co::Transmitter master_tx{medium.endpoint(0)};
  co::Transmitter drive_tx{medium.endpoint(1)};
  co::DriveSlave drive{kDrive, co::DriveSlaveConfig{}};
  co::SdoClient client;
  std::vector<hal::CanFrame> other;  // what the drive sent besides SDO responses

  void SetUp() override {
    drive.reset_application();
    drive.nmt().boot(0);
    pump();
    other.clear();
  }
  void nmt(dict::NmtCommand c) { (void)drive.nmt().apply({c, kDrive}); }
  void pump() {
    for (int i = 0; i < 50; ++i) {
      bool any = false;
      hal::ReceivedFrame rx;
      while (medium.endpoint(1).receive(rx, 0) == hal::Status::kOk) {
        any = true;
        if (rx.frame.id() == 0x600U + kDrive) drive.on_sdo_request(rx, drive_tx);
      }
      while (medium.endpoint(0).receive(rx, 0) == hal::Status::kOk) {
        any = true;
        if (!client.on_frame(rx, master_tx)) other.push_back(rx.frame);
      }
      if (!any) return;
    }
  }
  // An upload's value, or the abort.
  std::int64_t upload(std::uint16_t index, std::uint8_t sub, co::DataType t, SdoAbort* abort = nullptr) {
    client.acknowledge();
    EXPECT_TRUE(client.start_upload(kDrive, index, sub, medium.now(), master_tx));
    pump();
    if (abort != nullptr) *abort = client.abort();
    if (client.state() != co::SdoTransferState::kDone) return -1;
    return co::decode_integer(t, client.data());
  }
  SdoAbort download(std::uint16_t index, std::uint8_t sub, std::int64_t value, std::size_t size) {
    client.acknowledge();
    std::array<std::uint8_t, 4> b{};
    co::encode_integer(value, std::span<std::uint8_t>(b.data(), size));
    EXPECT_TRUE(client.start_download(kDrive, index, sub, std::span<const std::uint8_t>(b.data(), size),
                                      medium.now(), master_tx));
    pump();
    if (client.state() == co::SdoTransferState::kBusy) return SdoAbort::kProtocolTimedOut;
    return client.abort();
  }
  std::vector<hal::Emcy> emcys() {
    std::vector<hal::Emcy> out;
    for (const hal::CanFrame& f : other)
      if (const auto e = hal::decode_emcy(f)) out.push_back(e.value());
    other.clear();
    return out;
  }
  // Operational, enabled through a set-point of the project's layout, moving at 1 rad/s.
  void run_enabled() {
    nmt(dict::NmtCommand::Start);
    (void)drive.on_sync(sc(1), milliseconds(1), drive_tx);
    const auto sp = hal::encode_drive_setpoint(kDrive, {1.0, sc(1), {true, false, false, false}});
    drive.on_setpoint({sp.value(), milliseconds(2)});
    EXPECT_DOUBLE_EQ(drive.on_sync(sc(2), milliseconds(20), drive_tx), 1.0);
    EXPECT_EQ(drive.statusword(), 0x37);
  }
};

}  // namespace

TEST_F(DriveFixture, IdentityAndProfileObjects) {
  EXPECT_EQ(upload(0x1000, 0, co::DataType::kUnsigned32), 0x00020192) << "CiA 402, servo drive";
  EXPECT_EQ(upload(0x1018, 0, co::DataType::kUnsigned8), 4);
  EXPECT_EQ(upload(0x1018, 4, co::DataType::kUnsigned32), kDrive) << "serial number = node id";
  EXPECT_EQ(upload(0x1014, 0, co::DataType::kUnsigned32), 0x80 + kDrive);
  EXPECT_EQ(upload(0x1400, 1, co::DataType::kUnsigned32), 0x200 + kDrive);
  EXPECT_EQ(upload(0x1800, 1, co::DataType::kUnsigned32), 0x180 + kDrive);
  EXPECT_EQ(upload(0x1A00, 1, co::DataType::kUnsigned32), 0x60640020) << "position actual, 32 bits";
  EXPECT_EQ(upload(0x1600, 1, co::DataType::kUnsigned32), 0x60FF0020) << "target velocity, 32 bits";
  EXPECT_EQ(upload(0x6502, 0, co::DataType::kUnsigned32), 0x100) << "bit 8: cyclic synchronous velocity";
  EXPECT_EQ(upload(0x6061, 0, co::DataType::kInteger8), 9);
  EXPECT_EQ(upload(0x1017, 0, co::DataType::kUnsigned16), 50);
  EXPECT_EQ(upload(0x1016, 1, co::DataType::kUnsigned32), 0x007F0096) << "master 0x7F, 150 ms";
  EXPECT_EQ(upload(0x1400, 5, co::DataType::kUnsigned16), 60);
  EXPECT_EQ(upload(0x6041, 0, co::DataType::kUnsigned16), 0x0250) << "switch on disabled, remote";
  client.acknowledge();
  ASSERT_TRUE(client.start_upload(kDrive, 0x1008, 0, 0, master_tx));
  pump();
  ASSERT_EQ(client.state(), co::SdoTransferState::kDone);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(client.data().data()), client.data().size()),
            "ilc-servo joint drive");
}

TEST_F(DriveFixture, OnlyCyclicSynchronousVelocityIsAccepted) {
  EXPECT_EQ(download(0x6060, 0, 3, 1), SdoAbort::kInvalidValue);  // profile velocity
  EXPECT_EQ(download(0x6060, 0, 8, 1), SdoAbort::kInvalidValue);  // CSP
  EXPECT_EQ(download(0x6060, 0, 9, 1), SdoAbort::kNone);
  EXPECT_EQ(upload(0x6061, 0, co::DataType::kInteger8), 9);
  EXPECT_EQ(download(0x6064, 0, 0, 4), SdoAbort::kReadOnly);
  EXPECT_EQ(download(0x6041, 0, 0, 2), SdoAbort::kReadOnly);
  EXPECT_EQ(download(0x60FF, 0, 32'000'001, 4), SdoAbort::kValueTooHigh);
  EXPECT_EQ(download(0x6007, 0, 4, 2), SdoAbort::kValueTooHigh);
  EXPECT_EQ(download(0x6007, 0, -1, 2), SdoAbort::kValueTooLow);
  EXPECT_EQ(download(0x6007, 0, 1, 1), SdoAbort::kLengthTooLow);
  EXPECT_EQ(download(0x6500, 0, 1, 1), SdoAbort::kObjectDoesNotExist);
  EXPECT_EQ(download(0x1400, 3, 1, 1), SdoAbort::kSubIndexDoesNotExist);
}

TEST_F(DriveFixture, HeartbeatTimesAreConfigurable) {
  EXPECT_EQ(download(0x1017, 0, 100, 2), SdoAbort::kNone);
  EXPECT_EQ(drive.nmt().heartbeat_period(), milliseconds(100));
  EXPECT_EQ(download(0x1016, 1, 0x00050064, 4), SdoAbort::kInvalidValue) << "only the master's heartbeat is consumed";
  EXPECT_EQ(download(0x1016, 1, 0x007F0000, 4), SdoAbort::kInvalidValue) << "a producer with 0 ms";
  EXPECT_EQ(download(0x1016, 1, 0x007F0064, 4), SdoAbort::kNone);
  EXPECT_EQ(drive.config().master_heartbeat_timeout, milliseconds(100));
  EXPECT_EQ(download(0x1016, 1, 0, 4), SdoAbort::kNone);
  EXPECT_EQ(drive.config().master_heartbeat_timeout, 0);
  // Supervision off: a silent master is never lost (RPDO timeout off too, so only supervision could act).
  EXPECT_EQ(download(0x1400, 5, 0, 2), SdoAbort::kNone);
  run_enabled();
  drive.on_master_heartbeat(milliseconds(20));
  (void)drive.process(hal::seconds(10), drive_tx);
  EXPECT_FALSE(drive.faulted());
  EXPECT_EQ(drive.counters().heartbeat_faults, 0U);
}

TEST_F(DriveFixture, RpdoTimeoutIsTheRpdoEventTimer) {
  EXPECT_EQ(download(0x1400, 5, 0, 2), SdoAbort::kNone);
  run_enabled();
  (void)drive.process(hal::seconds(5), drive_tx);
  EXPECT_FALSE(drive.faulted()) << "0 = no RPDO deadline monitoring";
  EXPECT_EQ(download(0x1400, 5, 40, 2), SdoAbort::kNone);
  const auto sp = hal::encode_drive_setpoint(kDrive, {1.0, sc(2), {true, false, false, false}});
  drive.on_setpoint({sp.value(), hal::seconds(6)});
  (void)drive.process(hal::seconds(6) + milliseconds(40), drive_tx);
  EXPECT_FALSE(drive.faulted());
  (void)drive.process(hal::seconds(6) + milliseconds(41), drive_tx);
  EXPECT_EQ(drive.fault_code(), dict::emcy_code::kRpdoTimeout);
}

namespace {
// The drive's reaction to a lost master for one 0x6007 value: the state it is left in, its velocity, its EMCY.
struct LostMaster {
  PowerState state;
  double velocity;
  std::uint8_t statusword;
  std::uint8_t error_register;
};
}  // namespace

class AbortConnection : public DriveFixture, public ::testing::WithParamInterface<std::pair<int, LostMaster>> {};

TEST_P(AbortConnection, ALostMasterGetsTheConfiguredReaction) {
  const auto [option, expected] = GetParam();
  EXPECT_EQ(download(0x6007, 0, option, 2), SdoAbort::kNone);
  EXPECT_EQ(download(0x1400, 5, 0, 2), SdoAbort::kNone);  // no RPDO timeout: only the master's loss acts
  run_enabled();
  drive.on_master_heartbeat(milliseconds(20));
  (void)emcys();
  (void)drive.process(milliseconds(170), drive_tx);
  EXPECT_EQ(drive.power_state(), PowerState::kOperationEnabled) << "150 ms exactly is not lost";
  (void)drive.process(milliseconds(171), drive_tx);
  EXPECT_EQ(drive.power_state(), expected.state);
  EXPECT_DOUBLE_EQ(drive.commanded_velocity(), expected.velocity);
  EXPECT_EQ(drive.statusword(), expected.statusword);
  pump();
  const auto e = emcys();
  ASSERT_EQ(e.size(), 1U) << "the heartbeat consumer's EMCY, whatever the reaction";
  EXPECT_EQ(e[0].code, dict::emcy_code::kHeartbeatLost);
  EXPECT_EQ(e[0].error_register, expected.error_register);
}

INSTANTIATE_TEST_SUITE_P(
    Options, AbortConnection,
    ::testing::Values(std::pair{0, LostMaster{PowerState::kOperationEnabled, 1.0, 0x37, 0x10}},
                      std::pair{1, LostMaster{PowerState::kFault, 0.0, 0x18, 0x11}},
                      std::pair{2, LostMaster{PowerState::kSwitchOnDisabled, 0.0, 0x50, 0x10}},
                      std::pair{3, LostMaster{PowerState::kQuickStopActive, 0.0, 0x17, 0x10}}));

TEST_F(DriveFixture, TheControlwordRunsThePowerStateMachine) {
  nmt(dict::NmtCommand::Start);
  EXPECT_EQ(download(0x6040, 0, 0x000F, 2), SdoAbort::kNone);
  EXPECT_EQ(upload(0x6041, 0, co::DataType::kUnsigned16), 0x0250) << "enable operation is no step from here";
  EXPECT_EQ(download(0x6040, 0, 0x0006, 2), SdoAbort::kNone);
  EXPECT_EQ(upload(0x6041, 0, co::DataType::kUnsigned16), 0x0231);
  EXPECT_EQ(download(0x6040, 0, 0x0007, 2), SdoAbort::kNone);
  EXPECT_EQ(upload(0x6041, 0, co::DataType::kUnsigned16), 0x0233);
  EXPECT_EQ(download(0x6040, 0, 0x000F, 2), SdoAbort::kNone);
  EXPECT_EQ(upload(0x6041, 0, co::DataType::kUnsigned16), 0x0237);
  EXPECT_EQ(upload(0x6040, 0, co::DataType::kUnsigned16), 0x000F);
  // A target velocity over SDO is commanded from now on (the drive samples it at SYNC).
  EXPECT_EQ(download(0x60FF, 0, 500'000, 4), SdoAbort::kNone);
  EXPECT_DOUBLE_EQ(drive.commanded_velocity(), 0.5);
  EXPECT_EQ(download(0x6040, 0, 0x010F, 2), SdoAbort::kNone);
  EXPECT_DOUBLE_EQ(drive.commanded_velocity(), 0.0) << "halt";
  EXPECT_EQ(download(0x6040, 0, 0x0002, 2), SdoAbort::kNone);
  EXPECT_EQ(upload(0x6041, 0, co::DataType::kUnsigned16), 0x0217);
  // A fault, then its reset by the controlword's bit 7 (EMCY 0x0000).
  drive.report_fault(0x2310, 0x03, drive_tx);
  EXPECT_EQ(upload(0x603F, 0, co::DataType::kUnsigned16), 0x2310);
  EXPECT_EQ(upload(0x1001, 0, co::DataType::kUnsigned8), 0x11);
  (void)emcys();
  EXPECT_EQ(download(0x6040, 0, 0x0080, 2), SdoAbort::kNone);
  EXPECT_FALSE(drive.faulted());
  EXPECT_EQ(upload(0x6041, 0, co::DataType::kUnsigned16), 0x0250);
  const auto e = emcys();
  ASSERT_EQ(e.size(), 1U);
  EXPECT_EQ(e[0].code, dict::emcy_code::kErrorReset);
}

TEST_F(DriveFixture, ActualValuesAreTheLastFeedbacks) {
  run_enabled();
  drive.send_feedback(sc(2), -1.234567, 0.75, milliseconds(21), drive_tx);
  EXPECT_EQ(upload(0x6064, 0, co::DataType::kInteger32), -1'234'567);
  EXPECT_EQ(upload(0x606C, 0, co::DataType::kInteger32), 750'000);
  EXPECT_EQ(upload(0x2001, 1, co::DataType::kInteger16), 750);
  EXPECT_EQ(upload(0x2001, 3, co::DataType::kUnsigned8), 2);
  EXPECT_EQ(upload(0x2000, 1, co::DataType::kUnsigned8), 1) << "the set-point's counter";
  EXPECT_EQ(upload(0x2000, 2, co::DataType::kUnsigned8), 0x01) << "its control byte";
}

TEST_F(DriveFixture, NoSdoWhileStoppedAndResetsRestoreTheConfiguration) {
  EXPECT_EQ(download(0x1017, 0, 200, 2), SdoAbort::kNone);
  EXPECT_EQ(download(0x6007, 0, 3, 2), SdoAbort::kNone);
  nmt(dict::NmtCommand::Stop);
  client.acknowledge();
  ASSERT_TRUE(client.start_upload(kDrive, 0x1000, 0, 0, master_tx));
  pump();
  EXPECT_TRUE(client.busy()) << "a stopped node does not answer SDO";
  EXPECT_EQ(drive.counters().sdo_refused, 1U);
  (void)client.process(hal::seconds(1), master_tx);
  EXPECT_EQ(client.abort(), SdoAbort::kProtocolTimedOut);
  // Reset communication: 0x1017 back to 50 ms, 0x6007 (an application object) kept.
  drive.reset_communication();
  drive.nmt().boot(0);
  EXPECT_EQ(upload(0x1017, 0, co::DataType::kUnsigned16), 50);
  EXPECT_EQ(upload(0x6007, 0, co::DataType::kInteger16), 3);
  drive.reset_application();
  EXPECT_EQ(upload(0x6007, 0, co::DataType::kInteger16), 1);
}

TEST_F(DriveFixture, TheProjectLayoutKeepsItsStatuswordValues) {
  // The set-point layout's control byte through the power state machine gives
  // the values docs/can.md lists: 0x50, 0x37, 0x18 (+0x80 warning).
  EXPECT_EQ(drive.statusword(), 0x50);
  run_enabled();
  const auto halt = hal::encode_drive_setpoint(kDrive, {1.0, sc(2), {true, true, false, false}});
  drive.on_setpoint({halt.value(), milliseconds(21)});
  EXPECT_DOUBLE_EQ(drive.on_sync(sc(3), milliseconds(40), drive_tx), 0.0);
  EXPECT_EQ(drive.statusword(), 0x37) << "halted, still enabled";
  drive.set_velocity_clamped(true);
  EXPECT_EQ(drive.statusword(), 0xB7);
  drive.report_fault(0x2310, 0x03, drive_tx);
  EXPECT_EQ(drive.statusword(), 0x18);
  const auto reset = hal::encode_drive_setpoint(kDrive, {0.0, sc(3), {true, true, true, true}});
  drive.on_setpoint({reset.value(), milliseconds(41)});
  (void)drive.on_sync(sc(4), milliseconds(60), drive_tx);
  EXPECT_FALSE(drive.faulted());
  EXPECT_EQ(drive.statusword(), 0x37) << "fault reset and enable in one set-point";
  const auto off = hal::encode_drive_setpoint(kDrive, {0.0, sc(4), {false, false, false, false}});
  drive.on_setpoint({off.value(), milliseconds(61)});
  (void)drive.on_sync(sc(5), milliseconds(80), drive_tx);
  EXPECT_EQ(drive.statusword(), 0x50);
}

// ------------------------------------------------------------------ the camera over SDO

TEST(CameraDictionary, IdentityMappingAndTheLastPoints) {
  hal::StaticMedium<64, 2> medium{{"master", "camera"}};
  co::Transmitter master_tx{medium.endpoint(0)};
  co::Transmitter camera_tx{medium.endpoint(1)};
  co::CameraSlave camera(milliseconds(50), false);
  camera.nmt().boot(0);
  (void)camera.nmt().apply({dict::NmtCommand::Start, dict::kCameraNode});
  std::array<double, 8> features{1e-3, -2e-3, 0, 0, 0, 0, 0, 0};
  camera.publish(features, true, sc(7), camera_tx);
  co::SdoClient client;
  auto transfer = [&]() {
    for (int i = 0; i < 20; ++i) {
      hal::ReceivedFrame rx;
      while (medium.endpoint(1).receive(rx, 0) == hal::Status::kOk)
        if (rx.frame.id() == 0x610) camera.on_sdo_request(rx, camera_tx);
      while (medium.endpoint(0).receive(rx, 0) == hal::Status::kOk) (void)client.on_frame(rx, master_tx);
    }
  };
  auto upload = [&](std::uint16_t index, std::uint8_t sub, co::DataType t) -> std::int64_t {
    client.acknowledge();
    EXPECT_TRUE(client.start_upload(dict::kCameraNode, index, sub, 0, master_tx));
    transfer();
    EXPECT_EQ(client.state(), co::SdoTransferState::kDone) << co::to_string(client.abort());
    return co::decode_integer(t, client.data());
  };
  EXPECT_EQ(upload(0x1000, 0, co::DataType::kUnsigned32), 0) << "no device profile";
  EXPECT_EQ(upload(0x1800, 1, co::DataType::kUnsigned32), 0x190);
  EXPECT_EQ(upload(0x1803, 1, co::DataType::kUnsigned32), 0x490);
  EXPECT_EQ(upload(0x1A02, 1, co::DataType::kUnsigned32), 0x21020118) << "0x2102:1, 24 bits";
  EXPECT_EQ(upload(0x1A02, 4, co::DataType::kUnsigned32), 0x21020408);
  EXPECT_EQ(upload(0x2100, 1, co::DataType::kInteger24), 1'000'000) << "1 mm in 1e-9 m";
  EXPECT_EQ(upload(0x2100, 2, co::DataType::kInteger24), -2'000'000);
  EXPECT_EQ(upload(0x2100, 3, co::DataType::kUnsigned8), 7);
  EXPECT_EQ(upload(0x2100, 4, co::DataType::kUnsigned8), 0x80);
  EXPECT_EQ(upload(0x2103, 4, co::DataType::kUnsigned8), 0x83);
  client.acknowledge();
  const std::array<std::uint8_t, 2> hb{0x64, 0};
  ASSERT_TRUE(client.start_download(dict::kCameraNode, 0x1017, 0, hb, 0, master_tx));
  transfer();
  EXPECT_EQ(client.state(), co::SdoTransferState::kDone);
  EXPECT_EQ(camera.nmt().heartbeat_period(), milliseconds(100));
  client.acknowledge();
  ASSERT_TRUE(client.start_download(dict::kCameraNode, 0x2100, 1, std::span<const std::uint8_t>(hb.data(), 2), 0,
                                    master_tx));
  transfer();
  EXPECT_EQ(client.abort(), SdoAbort::kReadOnly);
  camera.report_communication_error(dict::emcy_code::kCanErrorPassive, camera_tx);
  EXPECT_EQ(upload(0x1003, 0, co::DataType::kUnsigned8), 1);
  EXPECT_EQ(upload(0x1003, 1, co::DataType::kUnsigned32), 0x8120) << "the EMCY it sent, in its error history";
  camera.reset_communication();
  EXPECT_EQ(camera.nmt().heartbeat_period(), milliseconds(50));
  EXPECT_EQ(upload(0x1003, 0, co::DataType::kUnsigned8), 0);
}

// ------------------------------------------------------------------ PDO mapping over SDO

TEST_F(DriveFixture, RemappingFollowsTheCia301Rules) {
  // While RPDO1 is valid its mapping cannot change.
  EXPECT_EQ(download(0x1600, 0, 0, 1), SdoAbort::kNotInPresentDeviceState);
  EXPECT_EQ(download(0x1600, 1, 0x60400010, 4), SdoAbort::kNotInPresentDeviceState);
  // The CAN-ID is the node's own; only bit 31 changes; no 29-bit ids.
  EXPECT_EQ(download(0x1400, 1, 0x00000210, 4), SdoAbort::kInvalidValue);
  EXPECT_EQ(download(0x1400, 1, 0xA0000203, 4), SdoAbort::kInvalidValue);
  EXPECT_EQ(download(0x1400, 1, 0x80000203, 4), SdoAbort::kNone);
  EXPECT_EQ(upload(0x1400, 1, co::DataType::kUnsigned32), 0x80000203);
  // Entries only while the count is 0.
  EXPECT_EQ(download(0x1600, 1, 0x60400010, 4), SdoAbort::kNotInPresentDeviceState);
  EXPECT_EQ(download(0x1600, 0, 0, 1), SdoAbort::kNone);
  EXPECT_EQ(download(0x1600, 1, 0x70000010, 4), SdoAbort::kObjectDoesNotExist);
  EXPECT_EQ(download(0x1600, 1, 0x60410010, 4), SdoAbort::kNotMappable) << "the statusword is not an RPDO's";
  EXPECT_EQ(download(0x1600, 1, 0x60600008, 4), SdoAbort::kNotMappable) << "0x6060 is not PDO-mappable";
  EXPECT_EQ(download(0x1600, 1, 0x60400008, 4), SdoAbort::kNotMappable) << "not the object's length";
  EXPECT_EQ(download(0x1600, 1, 0x20000108, 4), SdoAbort::kNotMappable) << "the project's counter is read-only";
  EXPECT_EQ(download(0x1600, 9, 0x60400010, 4), SdoAbort::kSubIndexDoesNotExist);
  for (std::uint8_t s = 1; s <= 3; ++s) EXPECT_EQ(download(0x1600, s, 0x60FF0020, 4), SdoAbort::kNone);
  EXPECT_EQ(download(0x1600, 0, 3, 1), SdoAbort::kPdoLengthExceeded) << "96 bits";
  EXPECT_EQ(download(0x1600, 0, 9, 1), SdoAbort::kValueTooHigh);
  EXPECT_EQ(download(0x1600, 1, 0x60400010, 4), SdoAbort::kNone);
  EXPECT_EQ(download(0x1600, 0, 2, 1), SdoAbort::kNone);
  EXPECT_EQ(download(0x1400, 2, 241, 1), SdoAbort::kInvalidValue) << "event-driven RPDOs are not supported";
  EXPECT_EQ(download(0x1400, 1, 0x00000203, 4), SdoAbort::kNone);
  EXPECT_EQ(download(0x1600, 0, 0, 1), SdoAbort::kNotInPresentDeviceState) << "valid again";
  // TPDOs: readable objects only, synchronous transmission types 1..240.
  EXPECT_EQ(download(0x1801, 2, 0, 1), SdoAbort::kInvalidValue);
  EXPECT_EQ(download(0x1801, 2, 255, 1), SdoAbort::kInvalidValue);
  EXPECT_EQ(download(0x1A01, 1, 0x606C0020, 4), SdoAbort::kNone) << "TPDO2 is not valid after a reset";
  EXPECT_EQ(download(0x1A01, 0, 1, 1), SdoAbort::kNone);
  EXPECT_EQ(download(0x1A00, 0, 0, 1), SdoAbort::kNotInPresentDeviceState);
  // A reset restores the power-on (project) layout.
  drive.reset_communication();
  drive.nmt().boot(0);
  EXPECT_EQ(upload(0x1600, 0, co::DataType::kUnsigned8), 3);
  EXPECT_EQ(upload(0x1600, 1, co::DataType::kUnsigned32), 0x60FF0020);
  EXPECT_EQ(upload(0x1801, 1, co::DataType::kUnsigned32), 0x80000283);
  EXPECT_EQ(upload(0x1A01, 0, co::DataType::kUnsigned8), 0);
}

namespace {
// Maps `pdo` (0x1400/0x1800-based communication index, 0x1600/0x1A00-based mapping index) to `entries`, CiA-style.
void map(DriveFixture& f, std::uint16_t comm, std::uint16_t mapping, std::uint32_t cob,
         std::initializer_list<std::uint32_t> entries) {
  EXPECT_EQ(f.download(comm, 1, 0x80000000U | cob, 4), SdoAbort::kNone);
  EXPECT_EQ(f.download(mapping, 0, 0, 1), SdoAbort::kNone);
  std::uint8_t s = 1;
  for (std::uint32_t e : entries) EXPECT_EQ(f.download(mapping, s++, e, 4), SdoAbort::kNone);
  EXPECT_EQ(f.download(mapping, 0, static_cast<std::int64_t>(entries.size()), 1), SdoAbort::kNone);
  EXPECT_EQ(f.download(comm, 1, cob, 4), SdoAbort::kNone);
}
}  // namespace

TEST_F(DriveFixture, TheStandardLayoutRunsTheDriveThroughItsControlword) {
  map(*this, 0x1400, 0x1600, 0x203, {0x60400010, 0x60FF0020});
  map(*this, 0x1800, 0x1A00, 0x183, {0x60410010, 0x60640020});
  map(*this, 0x1801, 0x1A01, 0x283, {0x606C0020});
  nmt(dict::NmtCommand::Start);
  // Controlword and target velocity in one RPDO, effective at the next SYNC.
  auto rpdo = [&](std::uint16_t controlword, std::int32_t velocity, Nanos at) {
    std::array<std::uint8_t, 6> b{};
    co::encode_integer(controlword, std::span<std::uint8_t>(b.data(), 2));
    co::encode_integer(velocity, std::span<std::uint8_t>(b.data() + 2, 4));
    drive.on_setpoint({hal::CanFrame::classic(0x203, b).value(), at});
  };
  Nanos t = milliseconds(20);
  auto sync = [&](std::uint8_t c) {
    const double v = drive.on_sync(sc(c), t, drive_tx);
    drive.send_feedback(sc(c), 0.25 * c, v, t, drive_tx);
    t += milliseconds(20);
    pump();
    return v;
  };
  rpdo(0x0006, 0, t - milliseconds(5));
  EXPECT_EQ(drive.power_state(), PowerState::kSwitchOnDisabled) << "not before the SYNC";
  EXPECT_DOUBLE_EQ(sync(1), 0.0);
  EXPECT_EQ(drive.power_state(), PowerState::kReadyToSwitchOn);
  rpdo(0x0007, 0, t - milliseconds(5));
  (void)sync(2);
  EXPECT_EQ(drive.power_state(), PowerState::kSwitchedOn);
  rpdo(0x000F, 1'500'000, t - milliseconds(5));
  EXPECT_DOUBLE_EQ(sync(3), 1.5);
  EXPECT_EQ(drive.power_state(), PowerState::kOperationEnabled);
  // TPDO1: statusword + position; TPDO2: velocity actual; no counter byte.
  std::optional<hal::CanFrame> tpdo1, tpdo2;
  for (const hal::CanFrame& f : other) {
    if (f.id() == 0x183) tpdo1 = f;
    if (f.id() == 0x283) tpdo2 = f;
  }
  ASSERT_TRUE(tpdo1 && tpdo2);
  ASSERT_EQ(tpdo1->size(), 6U);
  ASSERT_EQ(tpdo2->size(), 4U);
  EXPECT_EQ(co::decode_integer(co::DataType::kUnsigned16, tpdo1->data().first(2)), 0x0237);
  EXPECT_EQ(co::decode_integer(co::DataType::kInteger32, tpdo1->data().subspan(2, 4)), 750'000) << "0.75 rad";
  EXPECT_EQ(co::decode_integer(co::DataType::kInteger32, tpdo2->data()), 1'500'000);
  // Halt (bit 8), then a target beyond the range: refused and counted, the last value held.
  rpdo(0x010F, 1'500'000, t - milliseconds(5));
  EXPECT_DOUBLE_EQ(sync(4), 0.0);
  rpdo(0x000F, 40'000'000, t - milliseconds(5));
  EXPECT_DOUBLE_EQ(sync(5), 1.5);
  EXPECT_EQ(drive.counters().mapped_values_refused, 1U);
  // A PDO shorter than its mapping is not processed.
  drive.on_setpoint({hal::CanFrame::classic(0x203, std::array<std::uint8_t, 3>{0, 0, 0}).value(), t});
  EXPECT_EQ(drive.counters().setpoints_malformed, 1U);
  // The RPDO event timer: no RPDO for 60 ms while enabled -> fault 0x8250.
  (void)drive.process(t + milliseconds(100), drive_tx);
  EXPECT_EQ(drive.fault_code(), dict::emcy_code::kRpdoTimeout);
  EXPECT_EQ(drive.power_state(), PowerState::kFault);
}

TEST_F(DriveFixture, ATransmissionTypeAboveOneSendsAfterEveryNthSync) {
  map(*this, 0x1801, 0x1A01, 0x283, {0x60410010});
  EXPECT_EQ(download(0x1801, 2, 3, 1), SdoAbort::kNone);
  nmt(dict::NmtCommand::Start);
  int sent = 0;
  for (std::uint8_t c = 1; c <= 9; ++c) {
    (void)drive.on_sync(sc(c), milliseconds(20) * c, drive_tx);
    drive.send_feedback(sc(c), 0.0, 0.0, milliseconds(20) * c, drive_tx);
    pump();
    for (const hal::CanFrame& f : other) sent += f.id() == 0x283 ? 1 : 0;
    other.clear();
  }
  EXPECT_EQ(sent, 3);
}

// ------------------------------------------------------------------ CiA 301 objects around the SYNC, 0x1003

TEST_F(DriveFixture, TheErrorHistoryHoldsEveryEmcyNewestFirstAndZeroClearsIt) {
  EXPECT_EQ(upload(0x1003, 0, co::DataType::kUnsigned8), 0);
  EXPECT_EQ(upload(0x1003, 1, co::DataType::kUnsigned32), 0) << "an empty field reads 0";
  nmt(dict::NmtCommand::Start);
  drive.report_fault(0x2310, 0x03, drive_tx);                               // over-current
  EXPECT_EQ(download(0x6040, 0, 0x0080, 2), SdoAbort::kNone);               // its reset: EMCY 0x0000, not an error
  drive.report_communication_error(dict::emcy_code::kCanOverrun, drive_tx);  // the shared controller's event
  EXPECT_EQ(upload(0x1003, 0, co::DataType::kUnsigned8), 2);
  EXPECT_EQ(upload(0x1003, 1, co::DataType::kUnsigned32), 0x8110) << "the newest first";
  EXPECT_EQ(upload(0x1003, 2, co::DataType::kUnsigned32), 0x2310);
  for (int i = 0; i < 9; ++i) drive.report_communication_error(static_cast<std::uint16_t>(0x8120 + i), drive_tx);
  EXPECT_EQ(upload(0x1003, 0, co::DataType::kUnsigned8), 8) << "eight entries, the oldest forgotten";
  EXPECT_EQ(upload(0x1003, 1, co::DataType::kUnsigned32), 0x8128);
  EXPECT_EQ(upload(0x1003, 8, co::DataType::kUnsigned32), 0x8121);
  EXPECT_EQ(download(0x1003, 0, 1, 1), SdoAbort::kInvalidValue) << "only 0 may be written (CiA 301)";
  EXPECT_EQ(download(0x1003, 1, 0, 4), SdoAbort::kReadOnly);
  EXPECT_EQ(download(0x1003, 9, 0, 4), SdoAbort::kSubIndexDoesNotExist);
  EXPECT_EQ(upload(0x1003, 0, co::DataType::kUnsigned8), 8) << "a refused write changes nothing";
  EXPECT_EQ(download(0x1003, 0, 0, 1), SdoAbort::kNone);
  EXPECT_EQ(upload(0x1003, 0, co::DataType::kUnsigned8), 0);
  EXPECT_EQ(upload(0x1003, 1, co::DataType::kUnsigned32), 0);
  drive.report_fault(0x8250, 0x11, drive_tx);
  drive.reset_communication();
  drive.nmt().boot(0);
  EXPECT_EQ(upload(0x1003, 0, co::DataType::kUnsigned8), 0) << "a communication reset empties it";
}

TEST_F(DriveFixture, SyncObjectsFollowCia301AndStayConsistentWithTheCycle) {
  EXPECT_EQ(upload(0x1005, 0, co::DataType::kUnsigned32), 0x80);
  EXPECT_EQ(download(0x1005, 0, 0x80, 4), SdoAbort::kNone) << "a master may write what it is";
  EXPECT_EQ(download(0x1005, 0, 0x40000080, 4), SdoAbort::kInvalidValue) << "the drive produces no SYNC";
  EXPECT_EQ(download(0x1005, 0, 0x81, 4), SdoAbort::kInvalidValue);
  EXPECT_EQ(upload(0x1019, 0, co::DataType::kUnsigned8), 240);
  EXPECT_EQ(download(0x1019, 0, 240, 1), SdoAbort::kNone);
  EXPECT_EQ(download(0x1019, 0, 0, 1), SdoAbort::kInvalidValue) << "the master's SYNC carries a counter 1..240";
  EXPECT_EQ(download(0x1019, 0, 241, 1), SdoAbort::kValueTooHigh);
  EXPECT_EQ(upload(0x1006, 0, co::DataType::kUnsigned32), 0);
  EXPECT_EQ(upload(0x1007, 0, co::DataType::kUnsigned32), 0);
  // The cycle: 20 ms, with the RPDO event timer at its 60 ms (three cycles).
  EXPECT_EQ(download(0x1006, 0, 20'000, 4), SdoAbort::kNone);
  EXPECT_EQ(download(0x1019, 0, 240, 1), SdoAbort::kNotInPresentDeviceState) << "only while 0x1006 is 0";
  EXPECT_EQ(download(0x1400, 5, 20, 2), SdoAbort::kParameterIncompatible) << "an RPDO deadline of one cycle";
  EXPECT_EQ(download(0x1400, 5, 21, 2), SdoAbort::kNone);
  EXPECT_EQ(download(0x1400, 5, 0, 2), SdoAbort::kNone) << "no deadline at all is consistent";
  EXPECT_EQ(download(0x1007, 0, 20'001, 4), SdoAbort::kParameterIncompatible) << "a window longer than the cycle";
  EXPECT_EQ(download(0x1007, 0, 10'000, 4), SdoAbort::kNone);
  EXPECT_EQ(download(0x1006, 0, 9'999, 4), SdoAbort::kParameterIncompatible) << "a cycle shorter than the window";
  EXPECT_EQ(upload(0x1006, 0, co::DataType::kUnsigned32), 20'000) << "the refused write changed nothing";
  EXPECT_EQ(download(0x1400, 5, 60, 2), SdoAbort::kNone);
  EXPECT_EQ(download(0x1006, 0, 60'000, 4), SdoAbort::kParameterIncompatible) << "the event timer is no longer than it";
  EXPECT_EQ(download(0x1006, 0, 0, 4), SdoAbort::kNone) << "no cycle: nothing to be consistent with";
  EXPECT_EQ(download(0x1007, 0, 50'000, 4), SdoAbort::kNone);
  drive.reset_communication();
  drive.nmt().boot(0);
  EXPECT_EQ(upload(0x1007, 0, co::DataType::kUnsigned32), 0) << "reset communication restores 0x1000-0x1FFF";
}

TEST_F(DriveFixture, ATpdoLaterThanTheSynchronousWindowIsNotSent) {
  EXPECT_EQ(download(0x1007, 0, 10'000, 4), SdoAbort::kNone);
  nmt(dict::NmtCommand::Start);
  auto tpdos = [&] {
    pump();
    int n = 0;
    for (const hal::CanFrame& f : other) n += f.id() == 0x183 ? 1 : 0;
    other.clear();
    return n;
  };
  (void)drive.on_sync(sc(1), milliseconds(20), drive_tx);
  drive.send_feedback(sc(1), 0.5, 0.0, milliseconds(30), drive_tx);
  EXPECT_EQ(tpdos(), 1) << "the window's last instant";
  (void)drive.on_sync(sc(2), milliseconds(40), drive_tx);
  drive.send_feedback(sc(2), 0.75, 0.0, milliseconds(50) + 1, drive_tx);
  EXPECT_EQ(tpdos(), 0) << "too late for SYNC 2: the master would take it for SYNC 3's";
  EXPECT_EQ(drive.counters().tpdos_outside_window, 1U);
  EXPECT_EQ(upload(0x6064, 0, co::DataType::kInteger32), 750'000) << "the actual value is current all the same";
  EXPECT_EQ(download(0x1007, 0, 0, 4), SdoAbort::kNone);
  (void)drive.on_sync(sc(3), milliseconds(60), drive_tx);
  drive.send_feedback(sc(3), 0.75, 0.0, hal::seconds(5), drive_tx);
  EXPECT_EQ(tpdos(), 1) << "no window: no limit";
}

// ------------------------------------------------------------------ quick stop by 0x605A

namespace {
struct QuickStopCase {
  int option;
  std::uint16_t deceleration_object;  // the ramp's object (0: none)
  std::vector<double> ramp;           // the commanded velocity at the SYNCs after the quick stop
  std::uint8_t statusword_at_rest;
};
}  // namespace

class QuickStop : public DriveFixture, public ::testing::WithParamInterface<QuickStopCase> {};

TEST_P(QuickStop, TheDriveStopsByItsOptionCode) {
  const QuickStopCase& q = GetParam();
  EXPECT_EQ(download(0x605A, 0, q.option, 2), SdoAbort::kNone);
  EXPECT_EQ(download(0x1400, 5, 0, 2), SdoAbort::kNone);
  // 10 rad/s^2 on whichever ramp the option uses: 0.2 rad/s per 20 ms period.
  if (q.deceleration_object != 0) {
    EXPECT_EQ(download(q.deceleration_object, 0, 10'000'000, 4), SdoAbort::kNone);
  }
  run_enabled();
  drive.send_feedback(sc(2), 0.0, 0.7, milliseconds(21), drive_tx);  // moving at 0.7 rad/s
  EXPECT_EQ(download(0x6040, 0, 0x0002, 2), SdoAbort::kNone);          // quick stop
  Nanos t = milliseconds(40);
  std::uint8_t c = 3;
  for (double v : q.ramp) {
    EXPECT_EQ(drive.statusword(), 0x17) << "Quick stop active while it ramps";
    EXPECT_NEAR(drive.on_sync(sc(c++), t, drive_tx), v, 1e-12);
    t += milliseconds(20);
  }
  EXPECT_EQ(drive.commanded_velocity(), 0.0);
  EXPECT_EQ(drive.statusword(), q.statusword_at_rest);
  EXPECT_EQ(drive.on_sync(sc(c++), t, drive_tx), 0.0) << "at rest it stays there";
  // Enable operation leads back to Operation enabled only from the options that stay in Quick stop active.
  EXPECT_EQ(download(0x6040, 0, 0x000F, 2), SdoAbort::kNone);
  EXPECT_EQ(drive.power_state(), q.statusword_at_rest == 0x17 ? PowerState::kOperationEnabled : PowerState::kSwitchOnDisabled);
}

INSTANTIATE_TEST_SUITE_P(
    Options, QuickStop,
    ::testing::Values(QuickStopCase{0, 0, {}, 0x50},                                        // disable drive function
                      QuickStopCase{1, 0x6084, {0.5, 0.3, 0.1, 0.0}, 0x50},                 // slow down, then off
                      QuickStopCase{2, 0x6085, {0.5, 0.3, 0.1, 0.0}, 0x50},                 // quick stop ramp, then off
                      QuickStopCase{5, 0x6084, {0.5, 0.3, 0.1, 0.0}, 0x17},                 // slow down, stay
                      QuickStopCase{6, 0x6085, {0.5, 0.3, 0.1, 0.0}, 0x17},                 // quick stop ramp, stay
                      QuickStopCase{6, 0, {0.0}, 0x17}));                                   // the default: at the next SYNC

TEST_F(DriveFixture, TheQuickStopObjectsRefuseWhatTheDriveCannotDoAndTheProfileAccelerationIsStoredOnly) {
  EXPECT_EQ(upload(0x605A, 0, co::DataType::kInteger16), 6);
  EXPECT_EQ(upload(0x6083, 0, co::DataType::kUnsigned32), 10'000'000) << "10 rad/s^2";
  EXPECT_EQ(upload(0x6084, 0, co::DataType::kUnsigned32), 10'000'000);
  EXPECT_EQ(upload(0x6085, 0, co::DataType::kUnsigned32), 1'000'000'000) << "1000 rad/s^2";
  for (int current_or_voltage_limit : {3, 4, 7, 8})
    EXPECT_EQ(download(0x605A, 0, current_or_voltage_limit, 2), SdoAbort::kInvalidValue);
  EXPECT_EQ(download(0x605A, 0, 9, 2), SdoAbort::kValueTooHigh);
  EXPECT_EQ(download(0x605A, 0, -1, 2), SdoAbort::kValueTooLow);
  EXPECT_EQ(download(0x6085, 0, 0, 4), SdoAbort::kValueTooLow) << "a ramp that never ends";
  EXPECT_EQ(upload(0x605A, 0, co::DataType::kInteger16), 6) << "refused writes change nothing";
  // Cyclic synchronous velocity follows the set-points as they come: 0x6083 does not shape them.
  EXPECT_EQ(download(0x6083, 0, 1, 4), SdoAbort::kNone);
  EXPECT_EQ(upload(0x6083, 0, co::DataType::kUnsigned32), 1);
  run_enabled();  // a step to 1 rad/s at one SYNC, whatever the profile acceleration
  drive.reset_application();
  EXPECT_EQ(upload(0x6083, 0, co::DataType::kUnsigned32), 10'000'000) << "a reset restores the default";
}
