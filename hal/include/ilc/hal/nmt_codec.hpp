// NMT node control (COB-ID 0x000, DLC 2): byte 0 command, byte 1 node id (0 = all nodes).
#pragma once

#include <cstdint>

#include "ilc/hal/can_frame.hpp"
#include "ilc/hal/codec_status.hpp"
#include "ilc/hal/dictionary.hpp"
#include "ilc/hal/result.hpp"

namespace ilc::hal {

struct NmtMessage {
  dict::NmtCommand command = dict::NmtCommand::Start;
  std::uint8_t node = dict::kNmtAllNodes;  // 0 = broadcast, else 1..127
  constexpr bool operator==(const NmtMessage&) const = default;
};

[[nodiscard]] constexpr bool is_valid_nmt_command(std::uint8_t raw) {
  return raw == 1 || raw == 2 || raw == 128 || raw == 129 || raw == 130;
}

// InvalidNode for node > 127; OutOfRange for an undefined command value.
[[nodiscard]] Result<CanFrame, CodecStatus> encode_nmt(const NmtMessage& message);
// WrongFormat / WrongId / WrongLength; OutOfRange for an unknown command or node > 127.
[[nodiscard]] Result<NmtMessage, CodecStatus> decode_nmt(const CanFrame& frame);
// True when a decoded command addresses `node` (directly or by broadcast).
[[nodiscard]] constexpr bool nmt_addresses(const NmtMessage& m, std::uint8_t node) {
  return m.node == dict::kNmtAllNodes || m.node == node;
}

}  // namespace ilc::hal
