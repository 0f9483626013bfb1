#include "ilc/canopen/camera_slave.hpp"

#include <cmath>

namespace ilc::canopen {

void CameraSlave::publish(const std::array<double, kCoordinates>& features, bool measured, hal::SyncCounter counter,
                          Transmitter& tx) noexcept {
  if (!nmt_.operational()) return;
  hal::CameraFeatures cf;
  cf.sync = counter;
  for (std::size_t p = 0; p < hal::dict::kCameraPointCount; ++p) {
    const double u = features[2 * p];
    const double v = features[2 * p + 1];
    const bool representable = std::isfinite(u) && std::isfinite(v) &&
                               std::fabs(u) <= hal::dict::kImageCoordinateMax &&
                               std::fabs(v) <= hal::dict::kImageCoordinateMax;
    cf.points[p] = representable && measured ? hal::ImagePoint{u, v, true} : hal::ImagePoint{0.0, 0.0, false};
    if (!cf.points[p].valid) ++counters_.points_invalid;
  }
  if (use_fd_) {
    const auto frame = hal::encode_camera_features_fd(cf);
    if (!frame) {
      ++counters_.encode_failures;
      return;
    }
    if (tx.send(frame.value()) == hal::Status::kOk) ++counters_.frames_sent;
    return;
  }
  for (std::size_t p = 0; p < hal::dict::kCameraPointCount; ++p) {
    const auto frame = hal::encode_camera_point(p, cf.points[p], counter);
    if (!frame) {  // only representable values reach the encoder: cannot happen
      ++counters_.encode_failures;
      continue;
    }
    if (tx.send(frame.value()) == hal::Status::kOk) ++counters_.frames_sent;
  }
}

}  // namespace ilc::canopen
