// SDO abort codes (CiA 301, 7.2.4.3.17): why a server or client ended a
// transfer. Both ends send them in an abort frame and keep the last one; the
// name is for reports and tests (no text is sent on the bus).
#pragma once

#include <cstdint>

namespace ilc::canopen {

enum class SdoAbort : std::uint32_t {
  kNone = 0,                              // not an abort: the transfer succeeded
  kToggleBitNotAlternated = 0x05030000,
  kProtocolTimedOut = 0x05040000,
  kCommandSpecifierInvalid = 0x05040001,  // also: a block transfer (not supported), a segment out of turn
  kOutOfMemory = 0x05040005,              // more data than the receiving end can hold
  kUnsupportedAccess = 0x06010000,
  kWriteOnly = 0x06010001,                // an upload (read) of a write-only object
  kReadOnly = 0x06010002,                 // a download (write) to a read-only or constant object
  kObjectDoesNotExist = 0x06020000,
  kNotMappable = 0x06040041,              // the object cannot be mapped to the PDO (or not with this length)
  kPdoLengthExceeded = 0x06040042,        // the number and length of the mapped objects exceed the PDO (64 bits)
  kParameterIncompatible = 0x06040043,    // the value does not fit another parameter (a window longer than the cycle)
  kLengthMismatch = 0x06070010,           // data type does not match: length of the parameter differs
  kLengthTooHigh = 0x06070012,
  kLengthTooLow = 0x06070013,
  kSubIndexDoesNotExist = 0x06090011,
  kInvalidValue = 0x06090030,             // value range of the parameter exceeded (or a value not supported)
  kValueTooHigh = 0x06090031,
  kValueTooLow = 0x06090032,
  kGeneralError = 0x08000000,             // also: a response for another object than the one asked for
  kNotInPresentDeviceState = 0x08000022,
};

[[nodiscard]] constexpr const char* to_string(SdoAbort a) noexcept {
  switch (a) {
    case SdoAbort::kNone: return "no abort";
    case SdoAbort::kToggleBitNotAlternated: return "toggle bit not alternated";
    case SdoAbort::kProtocolTimedOut: return "SDO protocol timed out";
    case SdoAbort::kCommandSpecifierInvalid: return "client/server command specifier not valid or unknown";
    case SdoAbort::kOutOfMemory: return "out of memory";
    case SdoAbort::kUnsupportedAccess: return "unsupported access to an object";
    case SdoAbort::kWriteOnly: return "attempt to read a write only object";
    case SdoAbort::kReadOnly: return "attempt to write a read only object";
    case SdoAbort::kObjectDoesNotExist: return "object does not exist in the object dictionary";
    case SdoAbort::kNotMappable: return "object cannot be mapped to the PDO";
    case SdoAbort::kPdoLengthExceeded: return "the number and length of the objects to be mapped would exceed PDO length";
    case SdoAbort::kParameterIncompatible: return "general parameter incompatibility reason";
    case SdoAbort::kLengthMismatch: return "data type does not match, length of service parameter does not match";
    case SdoAbort::kLengthTooHigh: return "data type does not match, length of service parameter too high";
    case SdoAbort::kLengthTooLow: return "data type does not match, length of service parameter too low";
    case SdoAbort::kSubIndexDoesNotExist: return "sub-index does not exist";
    case SdoAbort::kInvalidValue: return "invalid value for parameter";
    case SdoAbort::kValueTooHigh: return "value of parameter written too high";
    case SdoAbort::kValueTooLow: return "value of parameter written too low";
    case SdoAbort::kGeneralError: return "general error";
    case SdoAbort::kNotInPresentDeviceState: return "data cannot be transferred because of the present device state";
  }
  return "unknown abort code";
}

// The name of a code received from another device, which may send codes this
// project does not produce.
[[nodiscard]] constexpr const char* abort_name(std::uint32_t code) noexcept {
  return to_string(static_cast<SdoAbort>(code));
}

}  // namespace ilc::canopen
