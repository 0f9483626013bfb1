// Emergency (COB-ID 0x080 + node, DLC 8): u16 error code, u8 error register,
// 5 manufacturer-specific bytes. Every error code is accepted on decode (an EMCY is
// a report from the field; hiding an unknown code would be worse than passing it on).
#pragma once

#include <array>
#include <cstdint>

#include "ilc/hal/can_frame.hpp"
#include "ilc/hal/codec_status.hpp"
#include "ilc/hal/dictionary.hpp"
#include "ilc/hal/result.hpp"

namespace ilc::hal {

struct Emcy {
  std::uint8_t node = 1;
  std::uint16_t code = dict::emcy_code::kErrorReset;
  std::uint8_t error_register = 0;
  std::array<std::uint8_t, dict::kEmcyManufacturerBytes> manufacturer{};
  constexpr bool operator==(const Emcy&) const = default;
};

// InvalidNode unless 1..127.
[[nodiscard]] Result<CanFrame, CodecStatus> encode_emcy(const Emcy& emcy);
// Any producer 1..127 (node from the COB-ID). WrongFormat / WrongId (not 0x081..0x0FF) / WrongLength.
[[nodiscard]] Result<Emcy, CodecStatus> decode_emcy(const CanFrame& frame);

}  // namespace ilc::hal
