// Heartbeat (COB-ID 0x700 + node, DLC 1): the producer's NMT state.
#pragma once

#include <cstdint>

#include "ilc/hal/can_frame.hpp"
#include "ilc/hal/codec_status.hpp"
#include "ilc/hal/dictionary.hpp"
#include "ilc/hal/result.hpp"

namespace ilc::hal {

struct Heartbeat {
  std::uint8_t node = 1;
  dict::NmtState state = dict::NmtState::BootUp;
  constexpr bool operator==(const Heartbeat&) const = default;
};

[[nodiscard]] constexpr bool is_valid_nmt_state(std::uint8_t raw) {
  return raw == 0 || raw == 4 || raw == 5 || raw == 127;
}

// InvalidNode unless 1..127; OutOfRange for an undefined state.
[[nodiscard]] Result<CanFrame, CodecStatus> encode_heartbeat(const Heartbeat& heartbeat);
// Any producer 1..127 (the node is taken from the COB-ID). WrongFormat / WrongId
// (not 0x701..0x77F) / WrongLength / OutOfRange (undefined state, incl. the node-guarding toggle bit).
[[nodiscard]] Result<Heartbeat, CodecStatus> decode_heartbeat(const CanFrame& frame);

}  // namespace ilc::hal
