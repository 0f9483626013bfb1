// Status of encoding/decoding dictionary messages. Decoders return one of these
// instead of a value whenever anything about a frame is off.
#pragma once

#include <cstdint>
#include <string_view>

namespace ilc::hal {

enum class CodecStatus : std::uint8_t {
  Ok,
  WrongId,           // COB-ID is not the expected message / node
  WrongLength,       // DLC differs from the dictionary
  WrongFormat,       // extended id, remote request, error frame, or FD where classic is expected (or vice versa)
  OutOfRange,        // a field lies outside its stated range (or is not a defined enumerator)
  ReservedBitsSet,   // bits the dictionary defines as zero are not
  WrongSyncCounter,  // the PDO answers / was computed for another SYNC
  NotFinite,         // encode: NaN or infinity
  InvalidNode,       // encode/decode argument: node id not valid for this message
};

[[nodiscard]] constexpr std::string_view to_string(CodecStatus s) {
  switch (s) {
    case CodecStatus::Ok: return "Ok";
    case CodecStatus::WrongId: return "WrongId";
    case CodecStatus::WrongLength: return "WrongLength";
    case CodecStatus::WrongFormat: return "WrongFormat";
    case CodecStatus::OutOfRange: return "OutOfRange";
    case CodecStatus::ReservedBitsSet: return "ReservedBitsSet";
    case CodecStatus::WrongSyncCounter: return "WrongSyncCounter";
    case CodecStatus::NotFinite: return "NotFinite";
    case CodecStatus::InvalidNode: return "InvalidNode";
  }
  return "Unknown";
}

}  // namespace ilc::hal
