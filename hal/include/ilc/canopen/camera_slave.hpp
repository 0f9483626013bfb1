// The camera as a CANopen slave (node 0x10; the second camera of a two-camera
// cell is the same slave at node 0x12, on its own COB-IDs: TPDOs 0x192 /
// 0x292 / 0x392 / 0x492, FD 0x192, SDO 0x612 / 0x592, heartbeat 0x712,
// EMCY 0x092): on every SYNC its owner hands it
// the image features of that instant and it answers that SYNC with the four
// classic TPDOs 0x190 / 0x290 / 0x390 / 0x490 (point p in TPDO p+1) or, when
// configured for an FD bus, with the one 32-byte FD frame on 0x190.
// A point is flagged valid when it was measured (the owner says whether the
// object is in front of the camera) and its coordinates fit the codec
// (+-8.388607 mm on the sensor); a point that cannot be carried is sent as
// (0, 0) and not valid, so the master learns it was lost. PDOs only in
// Operational. The camera does not supervise the master.
// Its object dictionary (camera_dictionary.hpp) is served by an SDO server in
// PreOperational and Operational: 0x1017 is writable; the last points sent
// can be read from 0x2100 + p; 0x1003 holds the EMCYs it sent (the shared CAN
// controller's events). NMT reset node and reset communication restore 0x1017
// to the configuration and clear 0x1003.
#pragma once

#include <array>
#include <cstdint>

#include "ilc/canopen/camera_dictionary.hpp"
#include "ilc/canopen/error_history.hpp"
#include "ilc/canopen/nmt_slave.hpp"
#include "ilc/canopen/object_dictionary.hpp"
#include "ilc/canopen/sdo_server.hpp"
#include "ilc/canopen/transmitter.hpp"
#include "ilc/hal/camera_codec.hpp"

namespace ilc::canopen {

struct CameraCounters {
  std::uint64_t frames_sent = 0;
  std::uint64_t points_invalid = 0;   // not measured, not finite, or beyond the codec's range
  std::uint64_t encode_failures = 0;  // FD frame could not be built (not on an FD bus)
  std::uint64_t sdo_refused = 0;      // SDO requests outside PreOperational / Operational
};

class CameraSlave final : private ObjectValues {
 public:
  static constexpr std::size_t kCoordinates = 2 * hal::dict::kCameraPointCount;  // u1, v1, ..., u4, v4 [m]

  // `node`: kCameraNode or kCamera2Node (any other id is taken as kCameraNode).
  CameraSlave(Nanos heartbeat_period, bool use_fd, std::uint8_t node = hal::dict::kCameraNode) noexcept
      : nmt_(checked(node), heartbeat_period), built_heartbeat_(heartbeat_period), use_fd_(use_fd),
        camera_(static_cast<std::size_t>(hal::dict::camera_of(checked(node)))), sdo_(checked(node)) {}

  NmtSlave& nmt() noexcept { return nmt_; }
  [[nodiscard]] const NmtSlave& nmt() const noexcept { return nmt_; }

  void publish(const std::array<double, kCoordinates>& features, bool measured, hal::SyncCounter counter,
               Transmitter& tx) noexcept;

  // NMT reset node or reset communication: 0x1017 back to the configuration, 0x1003 empty.
  void reset_communication() noexcept {
    nmt_.set_heartbeat_period(built_heartbeat_);
    errors_.clear();
    sdo_.reset();
  }
  // An event of the CAN controller the camera shares (overrun, error passive, bus-off
  // recovered): EMCY `code` with the communication error register, recorded in 0x1003.
  void report_communication_error(std::uint16_t code, Transmitter& tx) noexcept;
  [[nodiscard]] const ErrorHistory& errors() const noexcept { return errors_; }
  // An SDO request (0x610), served from the camera's dictionary.
  void on_sdo_request(const hal::ReceivedFrame& rx, Transmitter& tx) noexcept;
  [[nodiscard]] ObjectDictionary dictionary() noexcept { return ObjectDictionary(camera_od::kTable, *this); }
  [[nodiscard]] const SdoServer& sdo() const noexcept { return sdo_; }
  Nanos process(Nanos now, Transmitter& tx) noexcept { return sdo_.process(now, tx); }
  [[nodiscard]] Nanos next_timer() const noexcept { return sdo_.next_timer(); }

  [[nodiscard]] const CameraCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] bool uses_fd() const noexcept { return use_fd_; }
  [[nodiscard]] std::uint8_t node() const noexcept { return nmt_.node(); }
  // 0 for node 0x10, 1 for 0x12: which camera's COB-IDs it sends on.
  [[nodiscard]] std::size_t camera_index() const noexcept { return camera_; }

 private:
  static constexpr std::uint8_t checked(std::uint8_t node) noexcept {
    return hal::dict::camera_of(node) < 0 ? hal::dict::kCameraNode : node;
  }

  void read(const ObjectEntry& e, std::span<std::uint8_t> out) const noexcept override;
  SdoAbort write(const ObjectEntry& e, std::span<const std::uint8_t> value) noexcept override;

  NmtSlave nmt_;
  Nanos built_heartbeat_;
  bool use_fd_;
  std::size_t camera_;
  SdoServer sdo_;
  ErrorHistory errors_;  // 0x1003
  // The last classic point frames' payloads (0x2100 + p).
  std::array<std::array<std::uint8_t, hal::dict::kCameraPointDlc>, hal::dict::kCameraPointCount> last_points_{};
  CameraCounters counters_{};
};

}  // namespace ilc::canopen
