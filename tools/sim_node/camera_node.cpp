#include "camera_node.hpp"

#include <cmath>

namespace ilc::sim_node {

CameraNode::CameraNode(hal::Nanos heartbeat_period, bool use_fd)
    : nmt_(hal::dict::kCameraNode, heartbeat_period), use_fd_(use_fd) {}

hal::ImagePoint CameraNode::point(const sim::FeatureVector& f, std::size_t p, bool in_front) const {
  const double u = f(static_cast<Eigen::Index>(2 * p));
  const double v = f(static_cast<Eigen::Index>(2 * p + 1));
  const bool representable = std::isfinite(u) && std::isfinite(v) && std::abs(u) <= hal::dict::kImageCoordinateMax &&
                             std::abs(v) <= hal::dict::kImageCoordinateMax;
  if (!representable || !in_front) return {0.0, 0.0, false};
  return {u, v, true};
}

void CameraNode::publish(const sim::FeatureVector& features, bool in_front, hal::SyncCounter counter,
                         FrameSink& sink) {
  if (!nmt_.operational()) return;
  hal::CameraFeatures cf;
  cf.sync = counter;
  for (std::size_t p = 0; p < hal::dict::kCameraPointCount; ++p) {
    cf.points[p] = point(features, p, in_front);
    if (!cf.points[p].valid) ++counters_.points_invalid;
  }
  if (use_fd_) {
    const auto frame = hal::encode_camera_features_fd(cf);
    if (!frame) {
      ++counters_.encode_failures;
      return;
    }
    sink.emit(frame.value());
    ++counters_.frames_sent;
    return;
  }
  for (std::size_t p = 0; p < hal::dict::kCameraPointCount; ++p) {
    const auto frame = hal::encode_camera_point(p, cf.points[p], counter);
    if (!frame) {  // point() only passes representable values: cannot happen
      ++counters_.encode_failures;
      continue;
    }
    sink.emit(frame.value());
    ++counters_.frames_sent;
  }
}

}  // namespace ilc::sim_node
