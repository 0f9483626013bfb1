#include "ilc/hal/camera_feature_assembler.hpp"

namespace ilc::hal {

void CameraFeatureAssembler::begin(SyncCounter sync) {
  features_ = CameraFeatures{};
  features_.sync = sync;
  received_ = 0;
}

CodecStatus CameraFeatureAssembler::accept(const CanFrame& frame) {
  const int p = frame.is_fd() ? -1 : camera_point_of(frame.id(), camera_);
  if (p < 0) return CodecStatus::kWrongId;
  const auto point = decode_camera_point(frame, static_cast<std::size_t>(p), features_.sync, camera_);
  if (!point.ok()) return point.status();
  const auto bit = static_cast<std::uint8_t>(1U << p);
  if ((received_ & bit) != 0) return CodecStatus::kOutOfRange;  // duplicate for this cycle
  features_.points[static_cast<std::size_t>(p)] = point.value();
  received_ = static_cast<std::uint8_t>(received_ | bit);
  return CodecStatus::kOk;
}

CodecStatus CameraFeatureAssembler::accept_fd(const CanFrame& frame) {
  const auto all = decode_camera_features_fd(frame, features_.sync, camera_);
  if (!all.ok()) return all.status();
  if (received_ != 0) return CodecStatus::kOutOfRange;
  features_ = all.value();
  received_ = 0x0F;
  return CodecStatus::kOk;
}

}  // namespace ilc::hal
