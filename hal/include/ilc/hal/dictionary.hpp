// The ilc-servo CAN message dictionary: every node id, COB-ID, length, scaling and
// range of the experiment, in one place. CANopen conventions (CiA 301 COB-IDs and
// NMT/heartbeat/EMCY/SYNC formats; CiA 402 object semantics for the drives). All
// multi-byte fields are little-endian, as CANopen and hal/dbc/ilc_servo.dbc state.
//
// Nodes
//   1..6   joint drives (CiA 402, cyclic synchronous velocity)
//   0x10   camera: 4 image points of the cube
//   0x12   second camera (a two-camera cell only): the same device, its own 4 points
//   0x11   world: the simulated world's trial supervisor (resets arm + scene between
//          trials; simulator only: a real cell of six drives and a camera has none, and
//          the master returns the arm to the start through the drives)
//   0x7F   controller / NMT master (also sends heartbeat; drives stop when it vanishes)
// No node uses id 0: SYNC is 0x080 and EMCY is 0x080 + n, so n = 0 would collide.
//
// Cycle (tau = 20 ms): SYNC(k) -> every drive's TPDO1 and the camera TPDO1..4
// answering k -> controller computes -> drive RPDO1 carrying k -> applied at
// SYNC(k+1). Every PDO carries the SYNC counter it answers or was computed for,
// and decoders reject a PDO answering another SYNC.
//
// Encoders REJECT out-of-range or non-finite values with a status (they never
// saturate: a clipped velocity set-point would silently change the control law).
// Physical = raw * resolution; encoders round to nearest (ties away from zero).
//
// Trial control (choice, simulator only): NMT reset-node cannot carry a trial
// index, so resetting the simulated world is an RPDO to the world node (0x211)
// with the trial index and a command; the world node acknowledges with its TPDO1
// (0x191) carrying the trial index and its state, so the controller knows when the
// reset has finished. docs/can.md ("The bus contract") gives the edge cases.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "ilc/hal/time.hpp"

namespace ilc::hal::dict {

// ---------------------------------------------------------------- nodes
inline constexpr std::uint8_t kDriveCount = 6;
inline constexpr std::uint8_t kFirstDriveNode = 1;  // drives are nodes 1..6
inline constexpr std::uint8_t kLastDriveNode = kFirstDriveNode + kDriveCount - 1;
inline constexpr std::uint8_t kCameraNode = 0x10;
inline constexpr std::uint8_t kWorldNode = 0x11;
// The second camera of a two-camera cell: 0x11 is the world node's, so the
// next free id. The same device model as 0x10 (hal/eds/ilc_servo_camera.eds).
inline constexpr std::uint8_t kCamera2Node = 0x12;
inline constexpr std::size_t kMaxCameras = 2;
inline constexpr std::uint8_t kMasterNode = 0x7F;
inline constexpr std::uint8_t kMaxNodeId = 127;  // CANopen node ids are 1..127

[[nodiscard]] constexpr bool is_drive_node(std::uint8_t n) { return n >= kFirstDriveNode && n <= kLastDriveNode; }
[[nodiscard]] constexpr bool is_valid_node(std::uint8_t n) { return n >= 1 && n <= kMaxNodeId; }
// Drive node id of joint j (0-based) and back.
[[nodiscard]] constexpr std::uint8_t drive_node(std::size_t joint) { return static_cast<std::uint8_t>(kFirstDriveNode + joint); }
[[nodiscard]] constexpr std::size_t joint_of(std::uint8_t drive) { return static_cast<std::size_t>(drive - kFirstDriveNode); }
// Node id of camera c (0-based: 0 -> 0x10, 1 -> 0x12) and back (-1: not a camera).
[[nodiscard]] constexpr std::uint8_t camera_node(std::size_t camera) { return camera == 0 ? kCameraNode : kCamera2Node; }
[[nodiscard]] constexpr int camera_of(std::uint8_t node) {
  return node == kCameraNode ? 0 : node == kCamera2Node ? 1 : -1;
}

// Every node of the simulated one-camera experiment (heartbeat producers; 0x11 only with
// the world node). A two-camera cell has kCamera2Node too.
inline constexpr std::array<std::uint8_t, 9> kAllNodes{1, 2, 3, 4, 5, 6, kCameraNode, kWorldNode, kMasterNode};

// ---------------------------------------------------------------- COB-IDs (CiA 301 predefined connection set)
inline constexpr std::uint16_t kCobNmt = 0x000;
inline constexpr std::uint16_t kCobSync = 0x080;
inline constexpr std::uint16_t kCobEmcyBase = 0x080;
inline constexpr std::uint16_t kCobTpdo1Base = 0x180;
inline constexpr std::uint16_t kCobRpdo1Base = 0x200;
inline constexpr std::uint16_t kCobTpdo2Base = 0x280;
inline constexpr std::uint16_t kCobRpdo2Base = 0x300;
inline constexpr std::uint16_t kCobTpdo3Base = 0x380;
inline constexpr std::uint16_t kCobRpdo3Base = 0x400;
inline constexpr std::uint16_t kCobTpdo4Base = 0x480;
inline constexpr std::uint16_t kCobRpdo4Base = 0x500;
inline constexpr std::uint16_t kCobSdoResponseBase = 0x580;  // SDO server -> client (CiA 301 default channel)
inline constexpr std::uint16_t kCobSdoRequestBase = 0x600;   // SDO client -> server
inline constexpr std::uint16_t kCobHeartbeatBase = 0x700;
inline constexpr std::array<std::uint16_t, 4> kCobTpdoBases{kCobTpdo1Base, kCobTpdo2Base, kCobTpdo3Base, kCobTpdo4Base};

[[nodiscard]] constexpr std::uint16_t cob_id(std::uint16_t base, std::uint8_t node) {
  return static_cast<std::uint16_t>(base + node);
}
[[nodiscard]] constexpr std::uint16_t emcy_cob(std::uint8_t node) { return cob_id(kCobEmcyBase, node); }
[[nodiscard]] constexpr std::uint16_t heartbeat_cob(std::uint8_t node) { return cob_id(kCobHeartbeatBase, node); }
[[nodiscard]] constexpr std::uint16_t drive_setpoint_cob(std::uint8_t drive) { return cob_id(kCobRpdo1Base, drive); }
[[nodiscard]] constexpr std::uint16_t drive_feedback_cob(std::uint8_t drive) { return cob_id(kCobTpdo1Base, drive); }
// Camera image point p (0..3) travels in the camera's TPDO(p+1); camera c's
// (0-based) in that camera's: 0x190 + 0x100 p for the first, 0x192 + 0x100 p
// for the second.
[[nodiscard]] constexpr std::uint16_t camera_point_cob(std::size_t point, std::size_t camera = 0) {
  return cob_id(kCobTpdoBases[point], camera_node(camera));
}
// FD layout: all four points on the camera's TPDO1 COB-ID (0x190; the second camera's 0x192).
[[nodiscard]] constexpr std::uint16_t camera_features_fd_cob(std::size_t camera) {
  return cob_id(kCobTpdo1Base, camera_node(camera));
}
inline constexpr std::uint16_t kCobCameraFeaturesFd = camera_features_fd_cob(0);  // 0x190
inline constexpr std::uint16_t kCobTrialControl = cob_id(kCobRpdo1Base, kWorldNode);        // 0x211
inline constexpr std::uint16_t kCobTrialStatus = cob_id(kCobTpdo1Base, kWorldNode);         // 0x191


// ---------------------------------------------------------------- timing
inline constexpr Nanos kControlPeriod = milliseconds(20);   // SYNC period tau
inline constexpr Nanos kHeartbeatPeriod = milliseconds(50);  // producer heartbeat time (0x1017)
inline constexpr Nanos kHeartbeatTimeout = milliseconds(150);  // consumer heartbeat time (0x1016)
inline constexpr Nanos kRpdoTimeout = milliseconds(60);      // 3 periods without a set-point -> EMCY 0x8250

// ---------------------------------------------------------------- NMT (0x000, DLC 2: command, node; node 0 = all)
inline constexpr std::uint8_t kNmtDlc = 2;
enum class NmtCommand : std::uint8_t {
  Start = 1,
  Stop = 2,
  EnterPreOperational = 128,
  ResetNode = 129,
  ResetCommunication = 130,
};
inline constexpr std::uint8_t kNmtAllNodes = 0;

// ---------------------------------------------------------------- heartbeat (0x700+n, DLC 1: NMT state)
inline constexpr std::uint8_t kHeartbeatDlc = 1;
enum class NmtState : std::uint8_t {
  BootUp = 0,
  Stopped = 4,
  Operational = 5,
  PreOperational = 127,
};

// ---------------------------------------------------------------- SYNC (0x080, DLC 1: counter 1..240)
inline constexpr std::uint8_t kSyncDlc = 1;
inline constexpr std::uint8_t kSyncCounterMin = 1;
inline constexpr std::uint8_t kSyncCounterMax = 240;  // synchronous counter overflow value (0x1019)

// ---------------------------------------------------------------- EMCY (0x080+n, DLC 8)
// bytes 0-1 error code (u16), byte 2 error register (0x1001), bytes 3-7 manufacturer-specific.
inline constexpr std::uint8_t kEmcyDlc = 8;
inline constexpr std::size_t kEmcyManufacturerBytes = 5;
namespace emcy_code {
inline constexpr std::uint16_t kErrorReset = 0x0000;         // error reset / no error
inline constexpr std::uint16_t kCanOverrun = 0x8110;
inline constexpr std::uint16_t kCanErrorPassive = 0x8120;
inline constexpr std::uint16_t kHeartbeatLost = 0x8130;      // life guard / heartbeat error
inline constexpr std::uint16_t kBusOffRecovered = 0x8140;
inline constexpr std::uint16_t kRpdoTimeout = 0x8250;
}  // namespace emcy_code
namespace error_register {
inline constexpr std::uint8_t kGeneric = 0x01;
inline constexpr std::uint8_t kCommunication = 0x10;
}  // namespace error_register

// ---------------------------------------------------------------- drive set-point: RPDO1 (0x200+n, DLC 6)
// bytes 0-3 target velocity (i32, CiA 402 0x60FF semantics), byte 4 SYNC counter
// it was computed for, byte 5 control byte.
inline constexpr std::uint8_t kDriveSetpointDlc = 6;
inline constexpr double kTargetVelocityResolution = 1e-6;  // rad/s per LSB
inline constexpr std::int32_t kTargetVelocityMaxRaw = 32'000'000;  // |v| <= 32 rad/s
inline constexpr double kTargetVelocityMax = kTargetVelocityMaxRaw * kTargetVelocityResolution;
namespace drive_control {
inline constexpr std::uint8_t kEnable = 0x01;      // power stage on, follow the set-point (CiA 402 enable operation)
inline constexpr std::uint8_t kHalt = 0x02;        // hold zero velocity, stay enabled (controlword bit 8)
inline constexpr std::uint8_t kTrialReset = 0x04;  // discard trial-local drive state before the next trial
inline constexpr std::uint8_t kFaultReset = 0x80;  // CiA 402 controlword bit 7 (acts on the rising edge)
inline constexpr std::uint8_t kReservedMask = 0x78;  // must be zero
}  // namespace drive_control

// ---------------------------------------------------------------- drive feedback: TPDO1 (0x180+n, DLC 8)
// bytes 0-3 position actual (i32, 0x6064), bytes 4-5 velocity actual (i16, 0x606C),
// byte 6 statusword low byte (0x6041 bits 0..7), byte 7 SYNC counter answered.
inline constexpr std::uint8_t kDriveFeedbackDlc = 8;
inline constexpr double kPositionResolution = 1e-6;  // rad per LSB
inline constexpr std::int32_t kPositionMaxRaw = 100'000'000;  // |q| <= 100 rad
inline constexpr double kPositionMax = kPositionMaxRaw * kPositionResolution;
inline constexpr double kVelocityActualResolution = 1e-3;  // rad/s per LSB
inline constexpr std::int16_t kVelocityActualMaxRaw = 32'000;  // |qdot| <= 32 rad/s
inline constexpr double kVelocityActualMax = kVelocityActualMaxRaw * kVelocityActualResolution;
namespace statusword {  // CiA 402 statusword 0x6041, bits 0..7
inline constexpr std::uint8_t kReadyToSwitchOn = 0x01;
inline constexpr std::uint8_t kSwitchedOn = 0x02;
inline constexpr std::uint8_t kOperationEnabled = 0x04;
inline constexpr std::uint8_t kFault = 0x08;
inline constexpr std::uint8_t kVoltageEnabled = 0x10;
inline constexpr std::uint8_t kQuickStop = 0x20;
inline constexpr std::uint8_t kSwitchOnDisabled = 0x40;
inline constexpr std::uint8_t kWarning = 0x80;
}  // namespace statusword

// ---------------------------------------------------------------- camera image point p: TPDO(p+1) of 0x10 (DLC 8)
// 0x190 / 0x290 / 0x390 / 0x490. bytes 0-2 u (i24), bytes 3-5 v (i24), metres on
// the sensor plane; byte 6 SYNC counter; byte 7 point byte: bits 0-1 point index
// (must equal p), bit 7 valid (feature detected), bits 2-6 zero.
inline constexpr std::size_t kCameraPointCount = 4;
inline constexpr std::uint8_t kCameraPointDlc = 8;
inline constexpr double kImageCoordinateResolution = 1e-9;  // metres per LSB
inline constexpr std::int32_t kImageCoordinateMaxRaw = 8'388'607;  // i24 without -2^23: |u|,|v| <= 8.388607 mm
inline constexpr double kImageCoordinateMax = kImageCoordinateMaxRaw * kImageCoordinateResolution;
namespace camera_point_byte {
inline constexpr std::uint8_t kIndexMask = 0x03;
inline constexpr std::uint8_t kValid = 0x80;
inline constexpr std::uint8_t kReservedMask = 0x7C;
}  // namespace camera_point_byte

// ---------------------------------------------------------------- camera, CAN FD alternative (0x190, FD, 32 bytes)
// Used only when the bus is FD-capable: all four points in one frame on the
// camera's TPDO1 COB-ID (CANopen FD style remapping of TPDO1; TPDO2..4 unused).
// bytes 6p..6p+2 u_p (i24), 6p+3..6p+5 v_p (i24) for p = 0..3 (bytes 0-23),
// byte 24 SYNC counter, byte 25 valid mask (bit p = point p valid, bits 4-7 zero),
// bytes 26-31 zero. Same resolution and range as the classic layout.
inline constexpr std::size_t kCameraFdLength = 32;
inline constexpr std::uint8_t kCameraFdValidReservedMask = 0xF0;

// ---------------------------------------------------------------- trial control: RPDO1 of the world node (0x211, DLC 3)
// bytes 0-1 trial index (u16), byte 2 command.
inline constexpr std::uint8_t kTrialControlDlc = 3;
enum class TrialCommand : std::uint8_t {
  ResetWorld = 1,  // put arm, cube and camera back to the trial's initial state
  StartTrial = 2,  // world starts running (the controller begins SYNCing)
  StopTrial = 3,   // world holds still (end of trial / abort)
  // The world plays the teacher: the arm (holding the cube) is put at the
  // demonstration's start and, from the second SYNC on, each SYNC moves it one
  // sample along the teacher's motion, whatever the drives command; the camera
  // reports what it sees (a recording over the bus, docs/teach.md).
  PlayDemonstration = 4,
};

// ---------------------------------------------------------------- trial status: TPDO1 of the world node (0x191, DLC 3)
// bytes 0-1 trial index (u16) the state refers to, byte 2 state.
inline constexpr std::uint8_t kTrialStatusDlc = 3;
enum class TrialState : std::uint8_t {
  Idle = 0,       // no trial yet / stopped
  Resetting = 1,  // reset in progress
  Ready = 2,      // reset done: initial state reached for this trial index
  Running = 3,
  Demonstrating = 4,  // PlayDemonstration acknowledged: the world moves along the teacher's motion
};

// ---------------------------------------------------------------- COB-ID uniqueness
// No two messages of the dictionary share a COB-ID (the FD frame of a camera
// is its TPDO1, so it is not counted twice): every node's EMCY, heartbeat and
// SDO pair, the drives' RPDO1 and TPDO1, both cameras' TPDO1..4, the world
// node's RPDO1 and TPDO1, NMT and SYNC.
namespace detail {
inline constexpr std::size_t kCobCount = 2 + 4 * 10 + 2 * kDriveCount + 4 * kMaxCameras + 2;
[[nodiscard]] constexpr std::array<std::uint16_t, kCobCount> every_cob_id() {
  std::array<std::uint16_t, kCobCount> ids{};
  std::size_t i = 0;
  ids[i++] = kCobNmt;
  ids[i++] = kCobSync;
  constexpr std::array<std::uint8_t, 10> nodes{1, 2, 3, 4, 5, 6, kCameraNode, kWorldNode, kCamera2Node, kMasterNode};
  for (std::uint8_t n : nodes) {
    ids[i++] = emcy_cob(n);
    ids[i++] = heartbeat_cob(n);
    ids[i++] = cob_id(kCobSdoResponseBase, n);
    ids[i++] = cob_id(kCobSdoRequestBase, n);
  }
  for (std::uint8_t d = kFirstDriveNode; d <= kLastDriveNode; ++d) {
    ids[i++] = drive_setpoint_cob(d);
    ids[i++] = drive_feedback_cob(d);
  }
  for (std::size_t c = 0; c < kMaxCameras; ++c)
    for (std::size_t p = 0; p < kCameraPointCount; ++p) ids[i++] = camera_point_cob(p, c);
  ids[i++] = kCobTrialControl;
  ids[i++] = kCobTrialStatus;
  return ids;
}
[[nodiscard]] constexpr bool cob_ids_unique() {
  constexpr auto ids = every_cob_id();
  for (std::size_t a = 0; a < ids.size(); ++a)
    for (std::size_t b = a + 1; b < ids.size(); ++b)
      if (ids[a] == ids[b]) return false;
  return true;
}
}  // namespace detail
static_assert(detail::cob_ids_unique(), "two messages of the dictionary share a COB-ID");
static_assert(camera_point_cob(0, 1) == 0x192 && camera_point_cob(3, 1) == 0x492 && camera_features_fd_cob(1) == 0x192);

}  // namespace ilc::hal::dict
