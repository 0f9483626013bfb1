// Camera image features. Image points are in METRES on the sensor plane.
// Classic layout (default, always available): image point p (0..3) in the camera's
// TPDO(p+1), COB-ID 0x190 / 0x290 / 0x390 / 0x490, DLC 8:
//   bytes 0-2 u (i24, 1e-9 m), bytes 3-5 v (i24, 1e-9 m), |u|,|v| <= 8.388607e-3 m
//   byte 6 SYNC counter answered, byte 7: bits 0-1 point index (= p), bit 7 valid, bits 2-6 zero.
// CAN FD layout (only when the bus is FD): one 32-byte FD frame on 0x190, see dictionary.hpp.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "ilc/hal/can_frame.hpp"
#include "ilc/hal/codec_status.hpp"
#include "ilc/hal/dictionary.hpp"
#include "ilc/hal/result.hpp"
#include "ilc/hal/sync_counter.hpp"

namespace ilc::hal {

struct ImagePoint {
  double u = 0.0;  // m
  double v = 0.0;  // m
  bool valid = false;  // the camera detected this corner
};

struct CameraFeatures {
  std::array<ImagePoint, dict::kCameraPointCount> points{};
  SyncCounter sync;
};

// InvalidNode for point >= 4 (the index names the TPDO); NotFinite; OutOfRange.
[[nodiscard]] Result<CanFrame, CodecStatus> encode_camera_point(std::size_t point, const ImagePoint& p, SyncCounter sync);
// WrongFormat / WrongId (not the COB-ID of `point`) / WrongLength / OutOfRange (i24 -2^23,
// point index byte != point, counter) / ReservedBitsSet / WrongSyncCounter / InvalidNode.
[[nodiscard]] Result<ImagePoint, CodecStatus> decode_camera_point(const CanFrame& frame, std::size_t point,
                                                                  SyncCounter expected);
// Which point (0..3) a classic camera COB-ID carries, or -1.
[[nodiscard]] constexpr int camera_point_of(std::uint32_t cob_id) {
  for (std::size_t p = 0; p < dict::kCameraPointCount; ++p) {
    if (cob_id == dict::camera_point_cob(p)) return static_cast<int>(p);
  }
  return -1;
}

// The four points in one CAN FD frame (no BRS by default).
[[nodiscard]] Result<CanFrame, CodecStatus> encode_camera_features_fd(const CameraFeatures& features,
                                                                      bool bit_rate_switch = false);
// WrongFormat (not FD / extended / ...) / WrongId / WrongLength (not 32) / OutOfRange /
// ReservedBitsSet (valid mask bits 4-7, padding bytes) / WrongSyncCounter.
[[nodiscard]] Result<CameraFeatures, CodecStatus> decode_camera_features_fd(const CanFrame& frame, SyncCounter expected);

}  // namespace ilc::hal
