// Which dictionary message a frame claims to be, from its COB-ID (and FD flag)
// alone - for dispatching to the right decoder. It does not validate the payload;
// the decoder does.
#pragma once

#include <cstdint>
#include <string_view>

#include "ilc/hal/can_frame.hpp"

namespace ilc::hal {

enum class MessageKind : std::uint8_t {
  Unknown,
  Nmt,
  Sync,
  Emcy,
  Heartbeat,
  DriveSetpoint,
  DriveFeedback,
  CameraPoint,       // index = point 0..3; node = the camera (0x10, or 0x12 in a two-camera cell)
  CameraFeaturesFd,  // FD frame on 0x190 (the second camera's on 0x192)
  TrialControl,
  TrialStatus,
  SdoRequest,   // client -> server, 0x600 + node (node = the server)
  SdoResponse,  // server -> client, 0x580 + node
};
[[nodiscard]] std::string_view to_string(MessageKind k);

struct MessageId {
  MessageKind kind = MessageKind::Unknown;
  std::uint8_t node = 0;   // producer (or for RPDOs: the addressed node)
  std::uint8_t index = 0;  // camera point index
  constexpr bool operator==(const MessageId&) const = default;
};

// Unknown for extended, remote and error frames and for COB-IDs outside the dictionary.
[[nodiscard]] MessageId identify(const CanFrame& frame);

}  // namespace ilc::hal
