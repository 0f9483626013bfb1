// The simulated camera (node 0x10): on every SYNC it reports the image features
// of the current sample (sim::World::camera_features, noise and latency
// included) answering that SYNC, as the four classic TPDOs 0x190/0x290/0x390/
// 0x490 or, when configured on an FD bus, as the one FD frame on 0x190.
// A point is valid when it was measured: in front of the camera and within what
// the codec carries (+-8.388607 mm, 2.6x the sensor's half width). Like the
// in-process experiment's camera the simulated sensor is idealised: a point a
// little beyond the sensor edge is still reported. A point that cannot be
// carried is sent as (0, 0) and not valid, so the master learns it was lost.
#pragma once

#include <cstdint>

#include "frame_sink.hpp"
#include "ilc/hal/camera_codec.hpp"
#include "ilc/sim/types.hpp"
#include "nmt_slave.hpp"

namespace ilc::sim_node {

struct CameraCounters {
  std::uint64_t frames_sent = 0;
  std::uint64_t points_invalid = 0;  // not in front of the camera / beyond the codec's range
  std::uint64_t encode_failures = 0;  // FD frame could not be built (not on an FD bus)
};

class CameraNode {
 public:
  CameraNode(hal::Nanos heartbeat_period, bool use_fd);

  NmtSlave& nmt() { return nmt_; }
  [[nodiscard]] const NmtSlave& nmt() const { return nmt_; }

  void publish(const sim::FeatureVector& features, bool in_front, hal::SyncCounter counter, FrameSink& sink);
  [[nodiscard]] const CameraCounters& counters() const { return counters_; }
  [[nodiscard]] bool uses_fd() const { return use_fd_; }

 private:
  [[nodiscard]] hal::ImagePoint point(const sim::FeatureVector& f, std::size_t p, bool in_front) const;

  NmtSlave nmt_;
  bool use_fd_;
  CameraCounters counters_{};
};

}  // namespace ilc::sim_node
