// Collects the four classic camera TPDOs answering one SYNC into CameraFeatures.
// A frame for another SYNC, a duplicate point, or a malformed frame is rejected
// with its CodecStatus and does not disturb the points gathered so far.
#pragma once

#include <cstdint>

#include "ilc/hal/camera_codec.hpp"
#include "ilc/hal/can_frame.hpp"
#include "ilc/hal/codec_status.hpp"
#include "ilc/hal/sync_counter.hpp"

namespace ilc::hal {

class CameraFeatureAssembler {
 public:
  // Starts collecting the points answering `sync` (drops any partial set).
  void begin(SyncCounter sync);
  // Feeds one frame. WrongId if it is no camera point frame; the decoder's status
  // otherwise; OutOfRange for a point already received in this cycle (duplicate).
  CodecStatus accept(const CanFrame& frame);
  // Accepts the single FD frame instead of the four classic ones.
  CodecStatus accept_fd(const CanFrame& frame);
  [[nodiscard]] bool complete() const { return received_ == 0x0F; }
  [[nodiscard]] std::uint8_t received_mask() const { return received_; }
  // Meaningful when complete().
  [[nodiscard]] const CameraFeatures& features() const { return features_; }

 private:
  CameraFeatures features_{};
  std::uint8_t received_ = 0;
};

}  // namespace ilc::hal
