// Status of encoding/decoding dictionary messages. Decoders return one of these
// instead of a value whenever anything about a frame is off.
#pragma once

#include <cstdint>
#include <string_view>

namespace ilc::hal {

enum class CodecStatus : std::uint8_t {
  kOk,
  kWrongId,           // COB-ID is not the expected message / node
  kWrongLength,       // DLC differs from the dictionary
  kWrongFormat,       // extended id, remote request, error frame, or FD where classic is expected (or vice versa)
  kOutOfRange,        // a field lies outside its stated range (or is not a defined enumerator)
  kReservedBitsSet,   // bits the dictionary defines as zero are not
  kWrongSyncCounter,  // the PDO answers / was computed for another SYNC
  kNotFinite,         // encode: NaN or infinity
  kInvalidNode,       // encode/decode argument: node id not valid for this message
};

[[nodiscard]] constexpr std::string_view to_string(CodecStatus s) {
  switch (s) {
    case CodecStatus::kOk: return "Ok";
    case CodecStatus::kWrongId: return "WrongId";
    case CodecStatus::kWrongLength: return "WrongLength";
    case CodecStatus::kWrongFormat: return "WrongFormat";
    case CodecStatus::kOutOfRange: return "OutOfRange";
    case CodecStatus::kReservedBitsSet: return "ReservedBitsSet";
    case CodecStatus::kWrongSyncCounter: return "WrongSyncCounter";
    case CodecStatus::kNotFinite: return "NotFinite";
    case CodecStatus::kInvalidNode: return "InvalidNode";
  }
  return "Unknown";
}

}  // namespace ilc::hal
