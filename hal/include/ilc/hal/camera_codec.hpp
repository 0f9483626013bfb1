// Camera image features. Image points are in METRES on the sensor plane.
// Classic layout (default, always available): image point p (0..3) in the camera's
// TPDO(p+1), COB-ID 0x190 / 0x290 / 0x390 / 0x490, DLC 8:
//   bytes 0-2 u (i24, 1e-9 m), bytes 3-5 v (i24, 1e-9 m), |u|,|v| <= 8.388607e-3 m
//   byte 6 SYNC counter answered, byte 7: bits 0-1 point index (= p), bit 7 valid, bits 2-6 zero.
// CAN FD layout (only when the bus is FD): one 32-byte FD frame on 0x190, see dictionary.hpp.
// A two-camera cell's second camera (node 0x12) sends the same frames on its own
// COB-IDs (0x192 / 0x292 / 0x392 / 0x492, FD 0x192): `camera` (0-based, default
// the first) picks them; nothing else in a frame says which camera sent it.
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

// InvalidNode for point >= 4 (the index names the TPDO) or camera >= 2; NotFinite; OutOfRange.
[[nodiscard]] Result<CanFrame, CodecStatus> encode_camera_point(std::size_t point, const ImagePoint& p, SyncCounter sync,
                                                                std::size_t camera = 0);
// WrongFormat / WrongId (not the COB-ID of `point` of `camera`) / WrongLength / OutOfRange (i24 -2^23,
// point index byte != point, counter) / ReservedBitsSet / WrongSyncCounter / InvalidNode.
[[nodiscard]] Result<ImagePoint, CodecStatus> decode_camera_point(const CanFrame& frame, std::size_t point,
                                                                  SyncCounter expected, std::size_t camera = 0);
// Which point (0..3) a classic COB-ID of camera `camera` carries, or -1.
[[nodiscard]] constexpr int camera_point_of(std::uint32_t cob_id, std::size_t camera = 0) {
  for (std::size_t p = 0; p < dict::kCameraPointCount; ++p) {
    if (cob_id == dict::camera_point_cob(p, camera)) return static_cast<int>(p);
  }
  return -1;
}

// The four points in one CAN FD frame (no BRS by default).
[[nodiscard]] Result<CanFrame, CodecStatus> encode_camera_features_fd(const CameraFeatures& features,
                                                                      bool bit_rate_switch = false);
// The same on camera `camera`'s COB-ID (InvalidNode for camera >= 2).
[[nodiscard]] Result<CanFrame, CodecStatus> encode_camera_features_fd(std::size_t camera, const CameraFeatures& features,
                                                                      bool bit_rate_switch = false);
// WrongFormat (not FD / extended / ...) / WrongId / WrongLength (not 32) / OutOfRange /
// ReservedBitsSet (valid mask bits 4-7, padding bytes) / WrongSyncCounter / InvalidNode.
[[nodiscard]] Result<CameraFeatures, CodecStatus> decode_camera_features_fd(const CanFrame& frame, SyncCounter expected,
                                                                            std::size_t camera = 0);

}  // namespace ilc::hal
