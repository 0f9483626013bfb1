#include "ilc/hal/message_id.hpp"

#include "ilc/hal/camera_codec.hpp"
#include "ilc/hal/dictionary.hpp"

namespace ilc::hal {

std::string_view to_string(MessageKind k) {
  switch (k) {
    case MessageKind::Unknown: return "Unknown";
    case MessageKind::Nmt: return "Nmt";
    case MessageKind::Sync: return "Sync";
    case MessageKind::Emcy: return "Emcy";
    case MessageKind::Heartbeat: return "Heartbeat";
    case MessageKind::DriveSetpoint: return "DriveSetpoint";
    case MessageKind::DriveFeedback: return "DriveFeedback";
    case MessageKind::CameraPoint: return "CameraPoint";
    case MessageKind::CameraFeaturesFd: return "CameraFeaturesFd";
    case MessageKind::TrialControl: return "TrialControl";
    case MessageKind::TrialStatus: return "TrialStatus";
    case MessageKind::SdoRequest: return "SdoRequest";
    case MessageKind::SdoResponse: return "SdoResponse";
  }
  return "Unknown";
}

MessageId identify(const CanFrame& f) {
  if (f.is_error() || f.is_remote() || f.is_extended()) return {};
  const std::uint32_t id = f.id();
  if (f.is_fd()) {
    for (std::size_t c = 0; c < dict::kMaxCameras; ++c)
      if (id == dict::camera_features_fd_cob(c)) return {MessageKind::CameraFeaturesFd, dict::camera_node(c), 0};
    return {};
  }
  if (id == dict::kCobNmt) return {MessageKind::Nmt, 0, 0};
  if (id == dict::kCobSync) return {MessageKind::Sync, 0, 0};
  const auto node = static_cast<std::uint8_t>(id & 0x7F);
  const std::uint32_t function = id & 0x780;
  if (node == 0) return {};
  if (function == dict::kCobEmcyBase) return {MessageKind::Emcy, node, 0};
  if (function == dict::kCobHeartbeatBase) return {MessageKind::Heartbeat, node, 0};
  for (std::size_t c = 0; c < dict::kMaxCameras; ++c) {
    if (const int p = camera_point_of(id, c); p >= 0) {
      return {MessageKind::CameraPoint, dict::camera_node(c), static_cast<std::uint8_t>(p)};
    }
  }
  if (id == dict::kCobTrialControl) return {MessageKind::TrialControl, dict::kWorldNode, 0};
  if (id == dict::kCobTrialStatus) return {MessageKind::TrialStatus, dict::kWorldNode, 0};
  if (function == dict::kCobSdoRequestBase) return {MessageKind::SdoRequest, node, 0};
  if (function == dict::kCobSdoResponseBase) return {MessageKind::SdoResponse, node, 0};
  if (dict::is_drive_node(node)) {
    if (function == dict::kCobRpdo1Base) return {MessageKind::DriveSetpoint, node, 0};
    if (function == dict::kCobTpdo1Base) return {MessageKind::DriveFeedback, node, 0};
  }
  return {};
}

}  // namespace ilc::hal
