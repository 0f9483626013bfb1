#include "ilc/canopen/pdo_collector.hpp"

#include "ilc/hal/cia402_pdo_codec.hpp"
#include "ilc/hal/drive_feedback_codec.hpp"

namespace ilc::canopen {

void PdoCollector::begin(hal::SyncCounter counter, Nanos sent_at) noexcept {
  active_ = true;
  counter_ = counter;
  sent_at_ = sent_at;
  last_rx_ = sent_at;
  drives_missing_ = kAllDrives;
  for (hal::CameraFeatureAssembler& c : camera_) c.begin(counter);
}

PdoVerdict PdoCollector::accept(const hal::ReceivedFrame& rx, const hal::MessageId& id) noexcept {
  if (id.kind == hal::MessageKind::DriveFeedback && hal::dict::is_drive_node(id.node)) {
    if (!active_) return layout_ == PdoLayout::kStandard ? PdoVerdict::kOutsideWindow : PdoVerdict::kStale;
    double position = 0.0, velocity = 0.0;
    std::uint8_t statusword = 0;
    if (layout_ == PdoLayout::kStandard) {
      const auto fb = hal::decode_cia402_feedback(rx.frame, id.node, units_[hal::dict::joint_of(id.node)]);
      if (!fb) return PdoVerdict::kMalformed;
      if (rx.timestamp < sent_at_ || rx.timestamp > window_end()) return PdoVerdict::kOutsideWindow;
      position = fb.value().position;
      statusword = static_cast<std::uint8_t>(fb.value().statusword);  // the state bits and the fault bit are in 0-7
    } else {
      const auto fb = hal::decode_drive_feedback(rx.frame, id.node, counter_);
      if (!fb) return fb.status() == hal::CodecStatus::kWrongSyncCounter ? PdoVerdict::kStale : PdoVerdict::kMalformed;
      position = fb.value().position;
      velocity = fb.value().velocity;
      statusword = fb.value().statusword;
    }
    const std::size_t j = hal::dict::joint_of(id.node);
    const auto bit = static_cast<std::uint8_t>(1U << j);
    if ((drives_missing_ & bit) == 0) return PdoVerdict::kDuplicate;
    drives_missing_ = static_cast<std::uint8_t>(drives_missing_ & ~bit);
    positions_[j] = position;
    velocities_[j] = velocity;
    statuswords_[j] = statusword;
    if (rx.timestamp > last_rx_) last_rx_ = rx.timestamp;
    return PdoVerdict::kTaken;
  }
  if (id.kind == hal::MessageKind::CameraPoint || id.kind == hal::MessageKind::CameraFeaturesFd) {
    const int c = hal::dict::camera_of(id.node);
    if (c < 0 || static_cast<std::size_t>(c) >= cameras_) return PdoVerdict::kNotAPdo;  // a camera this cell has not
    if (!active_) return PdoVerdict::kStale;
    hal::CameraFeatureAssembler& camera = camera_[static_cast<std::size_t>(c)];
    const std::uint8_t before = camera.received_mask();
    const hal::CodecStatus cs =
        id.kind == hal::MessageKind::CameraPoint ? camera.accept(rx.frame) : camera.accept_fd(rx.frame);
    if (cs == hal::CodecStatus::kOk) {
      if (rx.timestamp > last_rx_) last_rx_ = rx.timestamp;
      return PdoVerdict::kTaken;
    }
    if (cs == hal::CodecStatus::kWrongSyncCounter) return PdoVerdict::kStale;
    // The assembler reports a point it already has as kOutOfRange.
    if (cs == hal::CodecStatus::kOutOfRange && before != 0) return PdoVerdict::kDuplicate;
    return PdoVerdict::kMalformed;
  }
  return PdoVerdict::kNotAPdo;
}

}  // namespace ilc::canopen
