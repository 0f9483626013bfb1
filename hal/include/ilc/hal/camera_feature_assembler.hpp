// Collects the four classic camera TPDOs answering one SYNC into CameraFeatures,
// of one camera: the first (node 0x10) unless constructed for another (a
// two-camera cell has one assembler per camera, each taking only its camera's
// COB-IDs).
// A frame for another SYNC, a duplicate point, or a malformed frame is rejected
// with its CodecStatus and does not disturb the points gathered so far.
#pragma once

#include <cstddef>
#include <cstdint>

#include "ilc/hal/camera_codec.hpp"
#include "ilc/hal/can_frame.hpp"
#include "ilc/hal/codec_status.hpp"
#include "ilc/hal/sync_counter.hpp"

namespace ilc::hal {

class CameraFeatureAssembler {
 public:
  constexpr CameraFeatureAssembler() = default;
  // `camera` 0-based (0: node 0x10, 1: node 0x12).
  constexpr explicit CameraFeatureAssembler(std::size_t camera) : camera_(camera) {}
  // Starts collecting the points answering `sync` (drops any partial set).
  void begin(SyncCounter sync);
  // Feeds one frame. WrongId if it is no point frame of this camera; the decoder's status
  // otherwise; OutOfRange for a point already received in this cycle (duplicate).
  CodecStatus accept(const CanFrame& frame);
  // Accepts the single FD frame instead of the four classic ones.
  CodecStatus accept_fd(const CanFrame& frame);
  [[nodiscard]] bool complete() const { return received_ == 0x0F; }
  [[nodiscard]] std::uint8_t received_mask() const { return received_; }
  // Meaningful when complete().
  [[nodiscard]] const CameraFeatures& features() const { return features_; }
  [[nodiscard]] std::size_t camera() const { return camera_; }

 private:
  std::size_t camera_ = 0;
  CameraFeatures features_{};
  std::uint8_t received_ = 0;
};

}  // namespace ilc::hal
