// Every dictionary codec: encode/decode round trips at the range boundaries and
// every decoder rejection (wrong id, DLC, format, range, reserved bits, SYNC counter).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "ilc/hal/camera_codec.hpp"
#include "ilc/hal/camera_feature_assembler.hpp"
#include "ilc/hal/cia402_pdo_codec.hpp"
#include "ilc/hal/dictionary.hpp"
#include "ilc/hal/drive_feedback_codec.hpp"
#include "ilc/hal/drive_setpoint_codec.hpp"
#include "ilc/hal/emcy_codec.hpp"
#include "ilc/hal/heartbeat_codec.hpp"
#include "ilc/hal/message_id.hpp"
#include "ilc/hal/nmt_codec.hpp"
#include "ilc/hal/node_filters.hpp"
#include "ilc/hal/sync_codec.hpp"
#include "ilc/hal/trial_codec.hpp"

using namespace ilc::hal;
namespace d = ilc::hal::dict;

namespace {

SyncCounter sc(std::uint8_t v) { return SyncCounter::from_raw(v).value(); }

CanFrame with_byte(CanFrame f, std::size_t i, std::uint8_t v) {
  f.mutable_data()[i] = v;
  return f;
}
CanFrame with_id(const CanFrame& f, std::uint32_t id) {
  return CanFrame::classic(id, f.data()).value();
}
CanFrame with_length(const CanFrame& f, std::size_t n) {
  std::vector<std::uint8_t> data(f.data().begin(), f.data().end());
  data.resize(n, 0);
  return CanFrame::classic(f.id(), data).value();
}
CanFrame as_extended(const CanFrame& f) { return CanFrame::classic(f.id(), f.data(), IdFormat::Extended).value(); }
CanFrame as_fd(const CanFrame& f) { return CanFrame::fd(f.id(), f.data()).value(); }
CanFrame as_remote(const CanFrame& f) { return CanFrame::remote(f.id(), static_cast<std::uint8_t>(f.size())).value(); }

// Checks the three format rejections every classic decoder shares.
template <typename Decode>
void expect_format_rejections(const CanFrame& good, Decode decode) {
  EXPECT_EQ(decode(as_extended(good)), CodecStatus::kWrongFormat);
  EXPECT_EQ(decode(as_remote(good)), CodecStatus::kWrongFormat);
  if (is_valid_fd_length(good.size())) {
    EXPECT_EQ(decode(as_fd(good)), CodecStatus::kWrongFormat);
  }
  EXPECT_EQ(decode(CanFrame::error(0x40, good.data()).value()), CodecStatus::kWrongFormat);
}

}  // namespace

// ------------------------------------------------------------------ dictionary invariants

TEST(Dictionary, CobIdsAreUniqueAndNeverCollideWithSync) {
  std::vector<std::uint32_t> ids{d::kCobNmt, d::kCobSync, d::kCobTrialControl, d::kCobTrialStatus};
  for (std::uint8_t n : d::kAllNodes) {
    ids.push_back(d::emcy_cob(n));
    ids.push_back(d::heartbeat_cob(n));
    EXPECT_NE(d::emcy_cob(n), d::kCobSync);
  }
  for (std::uint8_t n = d::kFirstDriveNode; n <= d::kLastDriveNode; ++n) {
    ids.push_back(d::drive_setpoint_cob(n));
    ids.push_back(d::drive_feedback_cob(n));
  }
  for (std::size_t p = 0; p < d::kCameraPointCount; ++p) ids.push_back(d::camera_point_cob(p));
  std::sort(ids.begin(), ids.end());
  EXPECT_EQ(std::adjacent_find(ids.begin(), ids.end()), ids.end());
  for (std::uint32_t id : ids) EXPECT_LE(id, kMaxStandardId);
  EXPECT_EQ(d::camera_point_cob(0), 0x190);
  EXPECT_EQ(d::camera_point_cob(3), 0x490);
  EXPECT_EQ(d::heartbeat_cob(d::kMasterNode), 0x77F);
}

// ------------------------------------------------------------------ SYNC

TEST(SyncCodec, RoundTripAllCounters) {
  SyncCounter c;
  for (int i = 0; i < 240; ++i, ++c) {
    const CanFrame f = encode_sync(c);
    EXPECT_EQ(f.id(), d::kCobSync);
    ASSERT_EQ(f.size(), 1U);
    auto back = decode_sync(f);
    ASSERT_TRUE(back.ok());
    EXPECT_EQ(back.value(), c);
  }
}

TEST(SyncCodec, Rejections) {
  const CanFrame good = encode_sync(sc(7));
  EXPECT_EQ(decode_sync(with_id(good, 0x81)).status(), CodecStatus::kWrongId);
  EXPECT_EQ(decode_sync(with_length(good, 0)).status(), CodecStatus::kWrongLength);  // SYNC without counter
  EXPECT_EQ(decode_sync(with_length(good, 2)).status(), CodecStatus::kWrongLength);
  EXPECT_EQ(decode_sync(with_byte(good, 0, 0)).status(), CodecStatus::kOutOfRange);
  EXPECT_EQ(decode_sync(with_byte(good, 0, 241)).status(), CodecStatus::kOutOfRange);
  expect_format_rejections(good, [](const CanFrame& f) { return decode_sync(f).status(); });
}

// ------------------------------------------------------------------ NMT

TEST(NmtCodec, RoundTrip) {
  for (auto cmd : {d::NmtCommand::Start, d::NmtCommand::Stop, d::NmtCommand::EnterPreOperational,
                   d::NmtCommand::ResetNode, d::NmtCommand::ResetCommunication}) {
    for (std::uint8_t node : {std::uint8_t{0}, std::uint8_t{1}, std::uint8_t{127}}) {
      auto f = encode_nmt({cmd, node});
      ASSERT_TRUE(f.ok());
      EXPECT_EQ(f.value().id(), 0U);
      auto back = decode_nmt(f.value());
      ASSERT_TRUE(back.ok());
      EXPECT_EQ(back.value(), (NmtMessage{cmd, node}));
    }
  }
  EXPECT_TRUE(nmt_addresses({d::NmtCommand::Start, 0}, 5));
  EXPECT_TRUE(nmt_addresses({d::NmtCommand::Start, 5}, 5));
  EXPECT_FALSE(nmt_addresses({d::NmtCommand::Start, 4}, 5));
}

TEST(NmtCodec, Rejections) {
  EXPECT_EQ(encode_nmt({d::NmtCommand::Start, 128}).status(), CodecStatus::kInvalidNode);
  EXPECT_EQ(encode_nmt({static_cast<d::NmtCommand>(3), 1}).status(), CodecStatus::kOutOfRange);
  const CanFrame good = encode_nmt({d::NmtCommand::Start, 1}).value();
  EXPECT_EQ(decode_nmt(with_id(good, 0x001)).status(), CodecStatus::kWrongId);
  EXPECT_EQ(decode_nmt(with_length(good, 1)).status(), CodecStatus::kWrongLength);
  EXPECT_EQ(decode_nmt(with_length(good, 3)).status(), CodecStatus::kWrongLength);
  EXPECT_EQ(decode_nmt(with_byte(good, 0, 3)).status(), CodecStatus::kOutOfRange);
  EXPECT_EQ(decode_nmt(with_byte(good, 1, 128)).status(), CodecStatus::kOutOfRange);
  expect_format_rejections(good, [](const CanFrame& f) { return decode_nmt(f).status(); });
}

// ------------------------------------------------------------------ heartbeat

TEST(HeartbeatCodec, RoundTrip) {
  for (auto st : {d::NmtState::BootUp, d::NmtState::Stopped, d::NmtState::Operational, d::NmtState::PreOperational}) {
    for (std::uint8_t node : {std::uint8_t{1}, d::kCameraNode, d::kMasterNode}) {
      auto f = encode_heartbeat({node, st});
      ASSERT_TRUE(f.ok());
      EXPECT_EQ(f.value().id(), 0x700U + node);
      auto back = decode_heartbeat(f.value());
      ASSERT_TRUE(back.ok());
      EXPECT_EQ(back.value(), (Heartbeat{node, st}));
    }
  }
}

TEST(HeartbeatCodec, Rejections) {
  EXPECT_EQ(encode_heartbeat({0, d::NmtState::Operational}).status(), CodecStatus::kInvalidNode);
  EXPECT_EQ(encode_heartbeat({128, d::NmtState::Operational}).status(), CodecStatus::kInvalidNode);
  EXPECT_EQ(encode_heartbeat({1, static_cast<d::NmtState>(6)}).status(), CodecStatus::kOutOfRange);
  const CanFrame good = encode_heartbeat({3, d::NmtState::Operational}).value();
  EXPECT_EQ(decode_heartbeat(with_id(good, 0x700)).status(), CodecStatus::kWrongId);  // node 0
  EXPECT_EQ(decode_heartbeat(with_id(good, 0x183)).status(), CodecStatus::kWrongId);
  EXPECT_EQ(decode_heartbeat(with_length(good, 0)).status(), CodecStatus::kWrongLength);
  EXPECT_EQ(decode_heartbeat(with_length(good, 2)).status(), CodecStatus::kWrongLength);
  EXPECT_EQ(decode_heartbeat(with_byte(good, 0, 0x85)).status(), CodecStatus::kOutOfRange);  // toggle bit
  EXPECT_EQ(decode_heartbeat(with_byte(good, 0, 1)).status(), CodecStatus::kOutOfRange);
  expect_format_rejections(good, [](const CanFrame& f) { return decode_heartbeat(f).status(); });
}

// ------------------------------------------------------------------ EMCY

TEST(EmcyCodec, RoundTripEveryDictionaryCode) {
  for (std::uint16_t code : {d::emcy_code::kErrorReset, d::emcy_code::kCanOverrun, d::emcy_code::kCanErrorPassive,
                             d::emcy_code::kHeartbeatLost, d::emcy_code::kBusOffRecovered, d::emcy_code::kRpdoTimeout,
                             std::uint16_t{0xFFFF}}) {
    const Emcy e{6, code, d::error_register::kGeneric | d::error_register::kCommunication, {1, 2, 3, 4, 0xFF}};
    auto f = encode_emcy(e);
    ASSERT_TRUE(f.ok());
    EXPECT_EQ(f.value().id(), 0x86U);
    EXPECT_EQ(f.value().size(), 8U);
    EXPECT_EQ(f.value()[0], code & 0xFF);  // little-endian
    EXPECT_EQ(f.value()[1], code >> 8);
    auto back = decode_emcy(f.value());
    ASSERT_TRUE(back.ok());
    EXPECT_EQ(back.value(), e);
  }
}

TEST(EmcyCodec, Rejections) {
  EXPECT_EQ(encode_emcy(Emcy{0, 0x8110, 0x11, {}}).status(), CodecStatus::kInvalidNode);
  const CanFrame good = encode_emcy(Emcy{1, 0x8110, 0x11, {}}).value();
  EXPECT_EQ(decode_emcy(with_id(good, 0x080)).status(), CodecStatus::kWrongId);  // that is SYNC
  EXPECT_EQ(decode_emcy(with_id(good, 0x100)).status(), CodecStatus::kWrongId);
  EXPECT_EQ(decode_emcy(with_length(good, 7)).status(), CodecStatus::kWrongLength);
  expect_format_rejections(good, [](const CanFrame& f) { return decode_emcy(f).status(); });
}

// ------------------------------------------------------------------ drive set-point

TEST(DriveSetpointCodec, RoundTripBoundaries) {
  const std::array<double, 9> values{0.0, 1e-6, -1e-6, 1.234567, -3.5, d::kTargetVelocityMax, -d::kTargetVelocityMax,
                                     31.9999994, -0.0000004};
  for (std::uint8_t drive = d::kFirstDriveNode; drive <= d::kLastDriveNode; ++drive) {
    for (double v : values) {
      const DriveSetpoint sp{v, sc(240), DriveControl{true, false, true, true}};
      auto f = encode_drive_setpoint(drive, sp);
      ASSERT_TRUE(f.ok()) << v;
      EXPECT_EQ(f.value().id(), 0x200U + drive);
      EXPECT_EQ(f.value().size(), 6U);
      auto back = decode_drive_setpoint(f.value(), drive, sc(240));
      ASSERT_TRUE(back.ok());
      EXPECT_NEAR(back.value().target_velocity, v, d::kTargetVelocityResolution / 2 + 1e-15);
      EXPECT_EQ(back.value().sync, sc(240));
      EXPECT_EQ(back.value().control, sp.control);
    }
  }
  // Raw encoding is exact: 1.5 rad/s = 1'500'000 LSB, little-endian.
  auto f = encode_drive_setpoint(1, {1.5, sc(1), {}}).value();
  EXPECT_EQ(f[0], 0x60);
  EXPECT_EQ(f[1], 0xE3);
  EXPECT_EQ(f[2], 0x16);
  EXPECT_EQ(f[3], 0x00);
  EXPECT_EQ(f[4], 1);
  EXPECT_EQ(f[5], 0);
  EXPECT_EQ((DriveControl{true, true, true, true}.to_byte()), 0x87);
}

TEST(DriveSetpointCodec, EncodeRejectsRatherThanSaturates) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(encode_drive_setpoint(1, {nan, sc(1), {}}).status(), CodecStatus::kNotFinite);
  EXPECT_EQ(encode_drive_setpoint(1, {-inf, sc(1), {}}).status(), CodecStatus::kNotFinite);
  EXPECT_EQ(encode_drive_setpoint(1, {32.0000006, sc(1), {}}).status(), CodecStatus::kOutOfRange);
  EXPECT_EQ(encode_drive_setpoint(1, {-1e300, sc(1), {}}).status(), CodecStatus::kOutOfRange);
  EXPECT_EQ(encode_drive_setpoint(0, {0.0, sc(1), {}}).status(), CodecStatus::kInvalidNode);
  EXPECT_EQ(encode_drive_setpoint(7, {0.0, sc(1), {}}).status(), CodecStatus::kInvalidNode);
}

TEST(DriveSetpointCodec, DecodeRejections) {
  const CanFrame good = encode_drive_setpoint(2, {1.0, sc(9), {true, false, false, false}}).value();
  auto dec = [](const CanFrame& f) { return decode_drive_setpoint(f, 2, sc(9)).status(); };
  EXPECT_EQ(dec(good), CodecStatus::kOk);
  EXPECT_EQ(decode_drive_setpoint(good, 3, sc(9)).status(), CodecStatus::kWrongId);  // another drive's RPDO
  EXPECT_EQ(dec(with_id(good, 0x182)), CodecStatus::kWrongId);
  EXPECT_EQ(dec(with_length(good, 5)), CodecStatus::kWrongLength);
  EXPECT_EQ(dec(with_length(good, 8)), CodecStatus::kWrongLength);
  // 32'000'001 LSB = 0x01E84801
  CanFrame over = good;
  for (auto [i, b] : std::array<std::pair<int, std::uint8_t>, 4>{{{0, 0x01}, {1, 0x48}, {2, 0xE8}, {3, 0x01}}}) {
    over = with_byte(over, static_cast<std::size_t>(i), b);
  }
  EXPECT_EQ(dec(over), CodecStatus::kOutOfRange);
  EXPECT_EQ(dec(with_byte(good, 4, 0)), CodecStatus::kOutOfRange);
  EXPECT_EQ(dec(with_byte(good, 4, 241)), CodecStatus::kOutOfRange);
  EXPECT_EQ(dec(with_byte(good, 5, 0x08)), CodecStatus::kReservedBitsSet);
  EXPECT_EQ(dec(with_byte(good, 5, 0x40)), CodecStatus::kReservedBitsSet);
  EXPECT_EQ(decode_drive_setpoint(good, 2, sc(10)).status(), CodecStatus::kWrongSyncCounter);
  EXPECT_EQ(decode_drive_setpoint(good, 2, sc(8)).status(), CodecStatus::kWrongSyncCounter);
  EXPECT_EQ(decode_drive_setpoint(good, 0, sc(9)).status(), CodecStatus::kInvalidNode);
  expect_format_rejections(good, dec);
}

// ------------------------------------------------------------------ drive feedback

TEST(DriveFeedbackCodec, RoundTripBoundaries) {
  const std::array<std::pair<double, double>, 6> values{{{0.0, 0.0},
                                                          {d::kPositionMax, d::kVelocityActualMax},
                                                          {-d::kPositionMax, -d::kVelocityActualMax},
                                                          {3.14159265, -0.001},
                                                          {-1e-6, 0.0005},
                                                          {12.3456784, 31.9994}}};
  for (auto [q, qd] : values) {
    const DriveFeedback fb{q, qd, d::statusword::kOperationEnabled | d::statusword::kWarning, sc(1)};
    auto f = encode_drive_feedback(6, fb);
    ASSERT_TRUE(f.ok()) << q << " " << qd;
    EXPECT_EQ(f.value().id(), 0x186U);
    auto back = decode_drive_feedback(f.value(), 6, sc(1));
    ASSERT_TRUE(back.ok());
    EXPECT_NEAR(back.value().position, q, d::kPositionResolution / 2 + 1e-12);
    EXPECT_NEAR(back.value().velocity, qd, d::kVelocityActualResolution / 2 + 1e-12);
    EXPECT_EQ(back.value().statusword, fb.statusword);
    EXPECT_EQ(back.value().sync, sc(1));
  }
}

TEST(DriveFeedbackCodec, Rejections) {
  EXPECT_EQ(encode_drive_feedback(1, {100.0000006, 0, 0, sc(1)}).status(), CodecStatus::kOutOfRange);
  EXPECT_EQ(encode_drive_feedback(1, {0, 32.0006, 0, sc(1)}).status(), CodecStatus::kOutOfRange);
  EXPECT_EQ(encode_drive_feedback(1, {0, std::nan(""), 0, sc(1)}).status(), CodecStatus::kNotFinite);
  EXPECT_EQ(encode_drive_feedback(9, {0, 0, 0, sc(1)}).status(), CodecStatus::kInvalidNode);
  const CanFrame good = encode_drive_feedback(4, {1.0, -2.0, 0x27, sc(200)}).value();
  auto dec = [](const CanFrame& f) { return decode_drive_feedback(f, 4, sc(200)).status(); };
  EXPECT_EQ(dec(good), CodecStatus::kOk);
  EXPECT_EQ(decode_drive_feedback(good, 5, sc(200)).status(), CodecStatus::kWrongId);
  EXPECT_EQ(dec(with_id(good, 0x204)), CodecStatus::kWrongId);
  EXPECT_EQ(dec(with_length(good, 7)), CodecStatus::kWrongLength);
  // position raw 0x7FFFFFFF > 100e6
  EXPECT_EQ(dec(with_byte(with_byte(with_byte(with_byte(good, 0, 0xFF), 1, 0xFF), 2, 0xFF), 3, 0x7F)),
            CodecStatus::kOutOfRange);
  // velocity raw -32768
  EXPECT_EQ(dec(with_byte(with_byte(good, 4, 0x00), 5, 0x80)), CodecStatus::kOutOfRange);
  EXPECT_EQ(dec(with_byte(good, 7, 0)), CodecStatus::kOutOfRange);
  EXPECT_EQ(decode_drive_feedback(good, 4, sc(199)).status(), CodecStatus::kWrongSyncCounter);
  expect_format_rejections(good, dec);
}

// ------------------------------------------------------------------ camera

TEST(CameraCodec, ClassicRoundTripBoundaries) {
  const std::array<double, 6> values{0.0, d::kImageCoordinateMax, -d::kImageCoordinateMax, 1e-9, -7.9999996e-3,
                                     2.5e-3};
  for (std::size_t p = 0; p < d::kCameraPointCount; ++p) {
    for (double u : values) {
      const ImagePoint pt{u, -u * 0.5, p % 2 == 0};
      auto f = encode_camera_point(p, pt, sc(77));
      ASSERT_TRUE(f.ok());
      EXPECT_EQ(f.value().id(), d::camera_point_cob(p));
      EXPECT_EQ(f.value().size(), 8U);
      auto back = decode_camera_point(f.value(), p, sc(77));
      ASSERT_TRUE(back.ok());
      EXPECT_NEAR(back.value().u, pt.u, d::kImageCoordinateResolution / 2 + 1e-18);
      EXPECT_NEAR(back.value().v, pt.v, d::kImageCoordinateResolution / 2 + 1e-18);
      EXPECT_EQ(back.value().valid, pt.valid);
    }
  }
  // i24 little-endian two's complement: -1 nm = FF FF FF
  auto f = encode_camera_point(0, {-1e-9, 1e-9, true}, sc(5)).value();
  EXPECT_EQ(f[0], 0xFF);
  EXPECT_EQ(f[1], 0xFF);
  EXPECT_EQ(f[2], 0xFF);
  EXPECT_EQ(f[3], 0x01);
  EXPECT_EQ(f[6], 5);
  EXPECT_EQ(f[7], 0x80);
}

TEST(CameraCodec, ClassicRejections) {
  EXPECT_EQ(encode_camera_point(4, {}, sc(1)).status(), CodecStatus::kInvalidNode);
  EXPECT_EQ(encode_camera_point(0, {8.388608e-3, 0, true}, sc(1)).status(), CodecStatus::kOutOfRange);
  EXPECT_EQ(encode_camera_point(0, {0, std::nan(""), true}, sc(1)).status(), CodecStatus::kNotFinite);
  const CanFrame good = encode_camera_point(2, {1e-3, -2e-3, true}, sc(30)).value();
  auto dec = [](const CanFrame& f) { return decode_camera_point(f, 2, sc(30)).status(); };
  EXPECT_EQ(dec(good), CodecStatus::kOk);
  EXPECT_EQ(decode_camera_point(good, 1, sc(30)).status(), CodecStatus::kWrongId);
  EXPECT_EQ(dec(with_id(good, 0x391)), CodecStatus::kWrongId);
  EXPECT_EQ(dec(with_length(good, 7)), CodecStatus::kWrongLength);
  EXPECT_EQ(dec(with_byte(with_byte(with_byte(good, 0, 0x00), 1, 0x00), 2, 0x80)), CodecStatus::kOutOfRange);  // -2^23
  EXPECT_EQ(dec(with_byte(good, 6, 0)), CodecStatus::kOutOfRange);
  EXPECT_EQ(dec(with_byte(good, 7, 0x81)), CodecStatus::kOutOfRange);  // claims point 1 in TPDO3
  EXPECT_EQ(dec(with_byte(good, 7, 0x86)), CodecStatus::kReservedBitsSet);
  EXPECT_EQ(decode_camera_point(good, 2, sc(31)).status(), CodecStatus::kWrongSyncCounter);
  EXPECT_EQ(decode_camera_point(good, 5, sc(30)).status(), CodecStatus::kInvalidNode);
  expect_format_rejections(good, dec);
}

TEST(CameraCodec, FdRoundTripAndRejections) {
  CameraFeatures in;
  in.sync = sc(240);
  in.points = {ImagePoint{d::kImageCoordinateMax, -d::kImageCoordinateMax, true}, ImagePoint{1e-3, 2e-3, false},
               ImagePoint{-3e-3, 4e-9, true}, ImagePoint{0, 0, true}};
  auto f = encode_camera_features_fd(in, true);
  ASSERT_TRUE(f.ok());
  EXPECT_TRUE(f.value().is_fd());
  EXPECT_TRUE(f.value().fd_flags().bit_rate_switch);
  EXPECT_EQ(f.value().size(), 32U);
  EXPECT_EQ(f.value().id(), 0x190U);
  auto back = decode_camera_features_fd(f.value(), sc(240));
  ASSERT_TRUE(back.ok());
  for (std::size_t p = 0; p < 4; ++p) {
    EXPECT_NEAR(back.value().points[p].u, in.points[p].u, 0.5e-9 + 1e-18);
    EXPECT_NEAR(back.value().points[p].v, in.points[p].v, 0.5e-9 + 1e-18);
    EXPECT_EQ(back.value().points[p].valid, in.points[p].valid);
  }
  EXPECT_EQ(f.value()[25], 0x0D);
  const CanFrame good = f.value();
  auto dec = [](const CanFrame& fr) { return decode_camera_features_fd(fr, sc(240)).status(); };
  EXPECT_EQ(dec(CanFrame::classic(0x190, std::span(good.data().data(), 8)).value()), CodecStatus::kWrongFormat);
  EXPECT_EQ(dec(CanFrame::fd(0x191, good.data()).value()), CodecStatus::kWrongId);
  EXPECT_EQ(dec(CanFrame::fd(0x190, std::span(good.data().data(), 24)).value()), CodecStatus::kWrongLength);
  EXPECT_EQ(dec(with_byte(good, 24, 0)), CodecStatus::kOutOfRange);
  EXPECT_EQ(dec(with_byte(good, 25, 0x1F)), CodecStatus::kReservedBitsSet);
  EXPECT_EQ(dec(with_byte(good, 31, 1)), CodecStatus::kReservedBitsSet);
  EXPECT_EQ(dec(with_byte(with_byte(with_byte(good, 9, 0), 10, 0), 11, 0x80)), CodecStatus::kOutOfRange);
  EXPECT_EQ(decode_camera_features_fd(good, sc(1)).status(), CodecStatus::kWrongSyncCounter);
  in.points[3].u = 1.0;
  EXPECT_EQ(encode_camera_features_fd(in).status(), CodecStatus::kOutOfRange);
}

TEST(CameraFeatureAssembler, CollectsFourPointsOfOneSync) {
  CameraFeatureAssembler a;
  a.begin(sc(12));
  for (std::size_t p : {std::size_t{2}, std::size_t{0}, std::size_t{3}}) {
    EXPECT_EQ(a.accept(encode_camera_point(p, {1e-3 * static_cast<double>(p), 0, true}, sc(12)).value()), CodecStatus::kOk);
  }
  EXPECT_FALSE(a.complete());
  EXPECT_EQ(a.received_mask(), 0x0D);
  EXPECT_EQ(a.accept(encode_camera_point(1, {}, sc(11)).value()), CodecStatus::kWrongSyncCounter);  // stale
  EXPECT_EQ(a.accept(encode_camera_point(2, {}, sc(12)).value()), CodecStatus::kOutOfRange);         // duplicate
  EXPECT_EQ(a.accept(encode_sync(sc(12))), CodecStatus::kWrongId);
  EXPECT_FALSE(a.complete());
  EXPECT_EQ(a.accept(encode_camera_point(1, {5e-4, -5e-4, false}, sc(12)).value()), CodecStatus::kOk);
  ASSERT_TRUE(a.complete());
  EXPECT_NEAR(a.features().points[2].u, 2e-3, 1e-12);
  EXPECT_NEAR(a.features().points[1].v, -5e-4, 1e-12);
  EXPECT_FALSE(a.features().points[1].valid);
  a.begin(sc(13));
  EXPECT_FALSE(a.complete());
  CameraFeatures all;
  all.sync = sc(13);
  EXPECT_EQ(a.accept_fd(encode_camera_features_fd(all).value()), CodecStatus::kOk);
  EXPECT_TRUE(a.complete());
}

// ------------------------------------------------------------------ trial control / status

TEST(TrialCodec, RoundTripAndRejections) {
  for (auto cmd : {d::TrialCommand::ResetWorld, d::TrialCommand::StartTrial, d::TrialCommand::StopTrial,
                   d::TrialCommand::PlayDemonstration}) {
    for (std::uint16_t trial : {std::uint16_t{0}, std::uint16_t{1}, std::uint16_t{65535}}) {
      auto f = encode_trial_control({trial, cmd});
      ASSERT_TRUE(f.ok());
      EXPECT_EQ(f.value().id(), 0x211U);
      EXPECT_EQ(decode_trial_control(f.value()).value(), (TrialControl{trial, cmd}));
    }
  }
  for (auto st : {d::TrialState::Idle, d::TrialState::Resetting, d::TrialState::Ready, d::TrialState::Running,
                  d::TrialState::Demonstrating}) {
    auto f = encode_trial_status({300, st});
    ASSERT_TRUE(f.ok());
    EXPECT_EQ(f.value().id(), 0x191U);
    EXPECT_EQ(decode_trial_status(f.value()).value(), (TrialStatus{300, st}));
  }
  EXPECT_EQ(encode_trial_control({1, static_cast<d::TrialCommand>(0)}).status(), CodecStatus::kOutOfRange);
  EXPECT_EQ(encode_trial_control({1, static_cast<d::TrialCommand>(5)}).status(), CodecStatus::kOutOfRange);
  EXPECT_EQ(encode_trial_status({1, static_cast<d::TrialState>(5)}).status(), CodecStatus::kOutOfRange);
  const CanFrame ctl = encode_trial_control({7, d::TrialCommand::ResetWorld}).value();
  EXPECT_EQ(decode_trial_control(with_id(ctl, 0x210)).status(), CodecStatus::kWrongId);
  EXPECT_EQ(decode_trial_control(with_length(ctl, 2)).status(), CodecStatus::kWrongLength);
  EXPECT_EQ(decode_trial_control(with_byte(ctl, 2, 5)).status(), CodecStatus::kOutOfRange);
  EXPECT_EQ(decode_trial_control(with_byte(ctl, 2, 0)).status(), CodecStatus::kOutOfRange);
  expect_format_rejections(ctl, [](const CanFrame& f) { return decode_trial_control(f).status(); });
  const CanFrame st = encode_trial_status({7, d::TrialState::Ready}).value();
  EXPECT_EQ(decode_trial_status(with_id(st, 0x211)).status(), CodecStatus::kWrongId);
  EXPECT_EQ(decode_trial_status(with_length(st, 4)).status(), CodecStatus::kWrongLength);
  EXPECT_EQ(decode_trial_status(with_byte(st, 2, 9)).status(), CodecStatus::kOutOfRange);
  EXPECT_EQ(decode_trial_status(with_byte(st, 2, 5)).status(), CodecStatus::kOutOfRange);
  expect_format_rejections(st, [](const CanFrame& f) { return decode_trial_status(f).status(); });
}

// ------------------------------------------------------------------ identification and filters

TEST(MessageId, IdentifiesEveryDictionaryMessage) {
  EXPECT_EQ(identify(encode_sync(sc(1))).kind, MessageKind::Sync);
  EXPECT_EQ(identify(encode_nmt({d::NmtCommand::Start, 0}).value()).kind, MessageKind::Nmt);
  EXPECT_EQ(identify(encode_heartbeat({d::kMasterNode, d::NmtState::Operational}).value()),
            (MessageId{MessageKind::Heartbeat, d::kMasterNode, 0}));
  EXPECT_EQ(identify(encode_emcy({3, 0x8130, 0x11, {}}).value()), (MessageId{MessageKind::Emcy, 3, 0}));
  EXPECT_EQ(identify(encode_drive_setpoint(5, {}).value()), (MessageId{MessageKind::DriveSetpoint, 5, 0}));
  EXPECT_EQ(identify(encode_drive_feedback(5, {}).value()), (MessageId{MessageKind::DriveFeedback, 5, 0}));
  EXPECT_EQ(identify(encode_camera_point(3, {}, sc(1)).value()), (MessageId{MessageKind::CameraPoint, d::kCameraNode, 3}));
  EXPECT_EQ(identify(encode_camera_features_fd({}).value()).kind, MessageKind::CameraFeaturesFd);
  EXPECT_EQ(identify(encode_trial_control({}).value()).kind, MessageKind::TrialControl);
  EXPECT_EQ(identify(encode_trial_status({}).value()).kind, MessageKind::TrialStatus);
  EXPECT_EQ(identify(CanFrame::classic(0x207, {}).value()).kind, MessageKind::Unknown);  // no drive 7
  EXPECT_EQ(identify(CanFrame::classic(0x605, {}).value()), (MessageId{MessageKind::SdoRequest, 5, 0}));
  EXPECT_EQ(identify(CanFrame::classic(0x590, {}).value()), (MessageId{MessageKind::SdoResponse, 0x10, 0}));
  EXPECT_EQ(identify(CanFrame::classic(0x600, {}).value()).kind, MessageKind::Unknown);  // no node 0
  EXPECT_EQ(identify(CanFrame::classic(0x181, {}, IdFormat::Extended).value()).kind, MessageKind::Unknown);
  EXPECT_EQ(identify(CanFrame::remote(0x701, 1).value()).kind, MessageKind::Unknown);
  EXPECT_EQ(identify(CanFrame::fd(0x181, {}).value()).kind, MessageKind::Unknown);
}

namespace {
// A role's list, which must have been built whole.
FilterList built(const Result<FilterList, Status>& r) {
  EXPECT_TRUE(r.ok()) << to_string(r.status());
  return r.value_or(FilterList{});
}
}  // namespace

TEST(NodeFilters, EachRoleGetsExactlyItsTraffic) {
  const FilterList drive3 = built(consumed_filters(NodeRole::Drive, 3));
  EXPECT_TRUE(passes_filters(drive3.view(), encode_drive_setpoint(3, {}).value()));
  EXPECT_FALSE(passes_filters(drive3.view(), encode_drive_setpoint(4, {}).value()));
  EXPECT_TRUE(passes_filters(drive3.view(), encode_sync(sc(1))));
  EXPECT_TRUE(passes_filters(drive3.view(), encode_nmt({d::NmtCommand::Stop, 3}).value()));
  EXPECT_TRUE(passes_filters(drive3.view(), encode_heartbeat({d::kMasterNode, d::NmtState::Operational}).value()));
  EXPECT_FALSE(passes_filters(drive3.view(), encode_heartbeat({1, d::NmtState::Operational}).value()));
  EXPECT_FALSE(passes_filters(drive3.view(), encode_drive_feedback(3, {}).value()));
  const std::array<std::uint8_t, 8> sdo{0x40, 0x00, 0x10, 0, 0, 0, 0, 0};
  EXPECT_TRUE(passes_filters(drive3.view(), CanFrame::classic(0x603, sdo).value())) << "its SDO requests";
  EXPECT_FALSE(passes_filters(drive3.view(), CanFrame::classic(0x604, sdo).value()));
  EXPECT_FALSE(passes_filters(drive3.view(), CanFrame::classic(0x583, sdo).value()));
  const FilterList master = built(consumed_filters(NodeRole::Master));
  for (std::uint8_t n = 1; n <= 6; ++n) EXPECT_TRUE(passes_filters(master.view(), encode_drive_feedback(n, {}).value()));
  for (std::size_t p = 0; p < 4; ++p) EXPECT_TRUE(passes_filters(master.view(), encode_camera_point(p, {}, sc(1)).value()));
  EXPECT_TRUE(passes_filters(master.view(), encode_camera_features_fd({}).value()));
  EXPECT_TRUE(passes_filters(master.view(), encode_trial_status({}).value()));
  EXPECT_TRUE(passes_filters(master.view(), encode_emcy({6, 0x8250, 1, {}}).value()));
  EXPECT_TRUE(passes_filters(master.view(), encode_heartbeat({d::kCameraNode, d::NmtState::Operational}).value()));
  EXPECT_FALSE(passes_filters(master.view(), encode_drive_setpoint(1, {}).value()));
  EXPECT_FALSE(passes_filters(master.view(), encode_trial_control({}).value()));
  EXPECT_TRUE(passes_filters(master.view(), CanFrame::classic(0x583, sdo).value())) << "SDO responses";
  EXPECT_TRUE(passes_filters(master.view(), CanFrame::classic(0x590, sdo).value()));
  EXPECT_FALSE(passes_filters(master.view(), CanFrame::classic(0x603, sdo).value()));
  const FilterList world = built(consumed_filters(NodeRole::World));
  EXPECT_TRUE(passes_filters(world.view(), encode_trial_control({}).value()));
  EXPECT_FALSE(passes_filters(world.view(), encode_trial_status({}).value()));
  const FilterList camera = built(consumed_filters(NodeRole::Camera));
  EXPECT_TRUE(passes_filters(camera.view(), encode_sync(sc(3))));
  EXPECT_FALSE(passes_filters(camera.view(), encode_camera_point(0, {}, sc(1)).value()));
  EXPECT_TRUE(passes_filters(camera.view(), CanFrame::classic(0x610, sdo).value()));
  const FilterList cell = built(cell_filters(false));
  for (std::uint32_t id : {0x601U, 0x606U, 0x610U}) EXPECT_TRUE(passes_filters(cell.view(), CanFrame::classic(id, sdo).value()));
  EXPECT_FALSE(passes_filters(cell.view(), CanFrame::classic(0x611, sdo).value())) << "no world node SDO";
}

TEST(NodeFilters, AFullListRefusesAFilterAndKeepsWhatItHad) {
  FilterList list;
  for (std::size_t i = 0; i < FilterList::kCapacity; ++i)
    ASSERT_EQ(list.add(CanFilter::standard(static_cast<std::uint32_t>(0x100 + i))), Status::kOk);
  EXPECT_EQ(list.add(CanFilter::standard(0x200)), Status::kInvalidArgument) << "full: refused, not dropped silently";
  ASSERT_EQ(list.count, FilterList::kCapacity);
  EXPECT_EQ(list.view().back(), CanFilter::standard(0x10F)) << "the list is unchanged";
  EXPECT_FALSE(passes_filters(list.view(), CanFrame::classic(0x200, {}).value()));
  // The roles' lists fit with room to spare (a change that outgrows the list fails here first).
  EXPECT_LT(built(consumed_filters(NodeRole::Master)).count, FilterList::kCapacity);
  EXPECT_LT(built(cell_filters(true)).count, FilterList::kCapacity);
}

// The standard CiA 402 layout (cia402_pdo_codec.hpp): controlword + target velocity, statusword + position.
TEST(Cia402PdoCodec, RoundTripsAndRefusals) {
  const auto sp = encode_cia402_setpoint(3, {0x010F, -1.25});
  ASSERT_TRUE(sp.ok());
  EXPECT_EQ(sp.value().id(), 0x203U);
  ASSERT_EQ(sp.value().size(), 6U);
  const std::array<std::uint8_t, 6> sp_bytes{0x0F, 0x01, 0x30, 0xED, 0xEC, 0xFF};  // -1 250 000 = 0xFFECED30 LE
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(sp.value()[i], sp_bytes[i]) << i;
  EXPECT_EQ(decode_cia402_setpoint(sp.value(), 3).value(), (Cia402Setpoint{0x010F, -1.25}));
  EXPECT_EQ(decode_cia402_setpoint(sp.value(), 4).status(), CodecStatus::kWrongId);
  EXPECT_EQ(encode_cia402_setpoint(3, {0x000F, 32.0000006}).status(), CodecStatus::kOutOfRange);
  EXPECT_EQ(encode_cia402_setpoint(3, {0x000F, std::nan("")}).status(), CodecStatus::kNotFinite);
  EXPECT_EQ(encode_cia402_setpoint(7, {}).status(), CodecStatus::kInvalidNode);
  const std::array<std::uint8_t, 6> too_fast{0x0F, 0x00, 0x01, 0x48, 0xE8, 0x01};  // 32 000 001
  EXPECT_EQ(decode_cia402_setpoint(CanFrame::classic(0x203, too_fast).value(), 3).status(), CodecStatus::kOutOfRange);
  const std::array<std::uint8_t, 8> project{};  // the project layout's 8-byte feedback is not this layout
  EXPECT_EQ(decode_cia402_feedback(CanFrame::classic(0x183, project).value(), 3).status(), CodecStatus::kWrongLength);
  const auto fb = encode_cia402_feedback(6, {0x0237, 123.456789});
  ASSERT_TRUE(fb.ok());
  EXPECT_EQ(fb.value().id(), 0x186U);
  EXPECT_EQ(decode_cia402_feedback(fb.value(), 6).value(), (Cia402Feedback{0x0237, 123.456789}))
      << "a stock drive's position is not limited to the project codec's 100 rad";
  EXPECT_EQ(decode_cia402_feedback(CanFrame::remote(0x186, 6).value(), 6).status(), CodecStatus::kWrongFormat);
}

// ------------------------------------------------------------------ the second camera (node 0x12)

TEST(SecondCamera, ItsCobIdsAreCamera1sOnNode0x12AndCollideWithNothing) {
  EXPECT_EQ(d::camera_node(0), d::kCameraNode);
  EXPECT_EQ(d::camera_node(1), d::kCamera2Node);
  EXPECT_EQ(d::kCamera2Node, 0x12);
  EXPECT_EQ(d::camera_of(d::kCameraNode), 0);
  EXPECT_EQ(d::camera_of(d::kCamera2Node), 1);
  EXPECT_EQ(d::camera_of(d::kWorldNode), -1);
  for (std::size_t p = 0; p < d::kCameraPointCount; ++p) {
    EXPECT_EQ(d::camera_point_cob(p, 1), 0x192 + 0x100 * p);
    EXPECT_EQ(d::camera_point_cob(p, 0), d::camera_point_cob(p)) << "the first camera's are unchanged";
  }
  EXPECT_EQ(d::camera_features_fd_cob(1), 0x192);
  EXPECT_EQ(d::kCobCameraFeaturesFd, 0x190);
  // The dictionary's own compile-time check, at run time: every COB-ID of both cameras, the drives,
  // the world node and every node's EMCY / heartbeat / SDO pair is distinct.
  const auto all = d::detail::every_cob_id();
  std::vector<std::uint16_t> ids(all.begin(), all.end());
  std::sort(ids.begin(), ids.end());
  EXPECT_EQ(std::adjacent_find(ids.begin(), ids.end()), ids.end());
  EXPECT_NE(std::find(ids.begin(), ids.end(), d::heartbeat_cob(d::kCamera2Node)), ids.end());
  EXPECT_NE(std::find(ids.begin(), ids.end(), std::uint16_t{0x492}), ids.end());
}

TEST(SecondCamera, PointsAndTheFdFrameRoundTripOnItsIdsAndAreNotTheFirstCamerasFrames) {
  for (std::size_t p = 0; p < d::kCameraPointCount; ++p) {
    const ImagePoint pt{1.25e-3, -2.5e-3, true};
    const auto f = encode_camera_point(p, pt, sc(9), 1);
    ASSERT_TRUE(f.ok());
    EXPECT_EQ(f.value().id(), d::camera_point_cob(p, 1));
    const auto back = decode_camera_point(f.value(), p, sc(9), 1);
    ASSERT_TRUE(back.ok());
    EXPECT_NEAR(back.value().u, pt.u, d::kImageCoordinateResolution / 2);
    EXPECT_EQ(decode_camera_point(f.value(), p, sc(9)).status(), CodecStatus::kWrongId) << "not camera 1's point";
    EXPECT_EQ(identify(f.value()), (MessageId{MessageKind::CameraPoint, d::kCamera2Node, static_cast<std::uint8_t>(p)}));
    // Byte for byte camera 1's frame but for the COB-ID.
    const auto first = encode_camera_point(p, pt, sc(9)).value();
    for (std::size_t i = 0; i < 8; ++i) EXPECT_EQ(f.value()[i], first[i]);
  }
  EXPECT_EQ(encode_camera_point(0, {}, sc(1), 2).status(), CodecStatus::kInvalidNode);
  CameraFeatures cf;
  cf.sync = sc(33);
  cf.points[2] = {1e-3, 2e-3, true};
  const auto fd = encode_camera_features_fd(1, cf);
  ASSERT_TRUE(fd.ok());
  EXPECT_EQ(fd.value().id(), 0x192U);
  EXPECT_EQ(identify(fd.value()), (MessageId{MessageKind::CameraFeaturesFd, d::kCamera2Node, 0}));
  EXPECT_TRUE(decode_camera_features_fd(fd.value(), sc(33), 1).ok());
  EXPECT_EQ(decode_camera_features_fd(fd.value(), sc(33)).status(), CodecStatus::kWrongId);
  EXPECT_EQ(decode_camera_features_fd(encode_camera_features_fd(cf).value(), sc(33), 1).status(), CodecStatus::kWrongId);
}

TEST(SecondCamera, TheAssemblerOfEachCameraTakesOnlyItsOwnFrames) {
  CameraFeatureAssembler first;
  CameraFeatureAssembler second(1);
  first.begin(sc(4));
  second.begin(sc(4));
  for (std::size_t p = 0; p < d::kCameraPointCount; ++p) {
    const auto f2 = encode_camera_point(p, {1e-6 * static_cast<double>(p), 0.0, true}, sc(4), 1).value();
    EXPECT_EQ(first.accept(f2), CodecStatus::kWrongId);
    EXPECT_EQ(second.accept(f2), CodecStatus::kOk);
  }
  EXPECT_FALSE(first.complete());
  EXPECT_TRUE(second.complete());
  EXPECT_NEAR(second.features().points[3].u, 3e-6, 1e-12);
}

TEST(SecondCamera, FiltersOfATwoCameraMasterAndCellTakeIt) {
  const std::array<std::uint8_t, 8> sdo{0x40, 0x00, 0x10, 0, 0, 0, 0, 0};
  const FilterList one = built(consumed_filters(NodeRole::Master));
  const FilterList two = built(consumed_filters(NodeRole::Master, 0, 2));
  EXPECT_EQ(two.count, one.count) << "TPDO p of both cameras in one filter";
  for (std::size_t p = 0; p < d::kCameraPointCount; ++p) {
    EXPECT_FALSE(passes_filters(one.view(), encode_camera_point(p, {}, sc(1), 1).value()));
    EXPECT_TRUE(passes_filters(two.view(), encode_camera_point(p, {}, sc(1), 1).value()));
    EXPECT_TRUE(passes_filters(two.view(), encode_camera_point(p, {}, sc(1), 0).value()));
    if (p > 0) {  // the filter leaves bit 1 free, not bit 0: 0x291..0x491 are no camera's
      const auto other = CanFrame::classic(static_cast<std::uint32_t>(0x191 + 0x100 * p), sdo).value();
      EXPECT_FALSE(passes_filters(two.view(), other));
    }
  }
  EXPECT_TRUE(passes_filters(two.view(), encode_camera_features_fd(1, {}).value()));
  EXPECT_TRUE(passes_filters(two.view(), encode_trial_status({}).value()));
  const FilterList camera2 = built(consumed_filters(NodeRole::Camera, d::kCamera2Node));
  EXPECT_TRUE(passes_filters(camera2.view(), CanFrame::classic(0x612, sdo).value()));
  EXPECT_FALSE(passes_filters(camera2.view(), CanFrame::classic(0x610, sdo).value()));
  const FilterList cell = built(cell_filters(false, 2));
  EXPECT_TRUE(passes_filters(cell.view(), CanFrame::classic(0x612, sdo).value()));
  EXPECT_FALSE(passes_filters(built(cell_filters(false)).view(), CanFrame::classic(0x612, sdo).value()));
  EXPECT_LT(built(cell_filters(true, 2)).count, FilterList::kCapacity);
}
