// The camera as a CANopen slave (node 0x10): on every SYNC its owner hands it
// the image features of that instant and it answers that SYNC with the four
// classic TPDOs 0x190 / 0x290 / 0x390 / 0x490 (point p in TPDO p+1) or, when
// configured for an FD bus, with the one 32-byte FD frame on 0x190.
// A point is flagged valid when it was measured (the owner says whether the
// object is in front of the camera) and its coordinates fit the codec
// (+-8.388607 mm on the sensor); a point that cannot be carried is sent as
// (0, 0) and not valid, so the master learns it was lost. PDOs only in
// Operational. The camera does not supervise the master.
#pragma once

#include <array>
#include <cstdint>

#include "ilc/canopen/nmt_slave.hpp"
#include "ilc/canopen/transmitter.hpp"
#include "ilc/hal/camera_codec.hpp"

namespace ilc::canopen {

struct CameraCounters {
  std::uint64_t frames_sent = 0;
  std::uint64_t points_invalid = 0;   // not measured, not finite, or beyond the codec's range
  std::uint64_t encode_failures = 0;  // FD frame could not be built (not on an FD bus)
};

class CameraSlave {
 public:
  static constexpr std::size_t kCoordinates = 2 * hal::dict::kCameraPointCount;  // u1, v1, ..., u4, v4 [m]

  CameraSlave(Nanos heartbeat_period, bool use_fd) noexcept
      : nmt_(hal::dict::kCameraNode, heartbeat_period), use_fd_(use_fd) {}

  NmtSlave& nmt() noexcept { return nmt_; }
  [[nodiscard]] const NmtSlave& nmt() const noexcept { return nmt_; }

  void publish(const std::array<double, kCoordinates>& features, bool measured, hal::SyncCounter counter,
               Transmitter& tx) noexcept;

  [[nodiscard]] const CameraCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] bool uses_fd() const noexcept { return use_fd_; }

 private:
  NmtSlave nmt_;
  bool use_fd_;
  CameraCounters counters_{};
};

}  // namespace ilc::canopen
