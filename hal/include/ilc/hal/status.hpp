// Status of frame construction and bus operations. One vocabulary for both
// backends, so control code handles a LoopbackBus and a SocketCanBus identically.
#pragma once

#include <cstdint>
#include <string_view>

namespace ilc::hal {

enum class Status : std::uint8_t {
  kOk,
  kTimeout,           // receive(): nothing arrived within a non-zero timeout
  kWouldBlock,        // receive() with timeout 0: nothing queued right now
  kLinkDown,          // interface is down or vanished (ENETDOWN / ENODEV); retry later
  kBusOff,            // controller is bus-off (send refused; or a bus-off error frame was received)
  kNoBuffers,         // ENOBUFS / EAGAIN persisted past the send deadline (frame not sent)
  kInvalidFrame,      // frame cannot be sent/was malformed on receive (e.g. wrong read size)
  kFdNotSupported,    // CAN FD frame on a classic-only bus
  kErrorFrame,        // receive(): an error frame (not bus-off) was received; it is in the output
  kInvalidId,         // frame factory: id does not fit 11/29 bits (or error class out of range)
  kInvalidLength,     // frame factory: payload length not allowed (classic > 8, FD not a valid FD length)
  kNoSuchInterface,   // SocketCAN: interface name does not resolve
  kNotOpen,           // SocketCAN: open() has not succeeded
  kInvalidArgument,   // bad option (e.g. more than 512 kernel filters, empty interface name)
  kPermissionDenied,  // socket(), bind() or setsockopt() refused (EPERM / EACCES)
  kNotSupported,      // the kernel has no SocketCAN (socket(PF_CAN) fails with EAFNOSUPPORT etc.)
  kIoError,           // any other system error
};

[[nodiscard]] constexpr std::string_view to_string(Status s) {
  switch (s) {
    case Status::kOk: return "Ok";
    case Status::kTimeout: return "Timeout";
    case Status::kWouldBlock: return "WouldBlock";
    case Status::kLinkDown: return "LinkDown";
    case Status::kBusOff: return "BusOff";
    case Status::kNoBuffers: return "NoBuffers";
    case Status::kInvalidFrame: return "InvalidFrame";
    case Status::kFdNotSupported: return "FdNotSupported";
    case Status::kErrorFrame: return "ErrorFrame";
    case Status::kInvalidId: return "InvalidId";
    case Status::kInvalidLength: return "InvalidLength";
    case Status::kNoSuchInterface: return "NoSuchInterface";
    case Status::kNotOpen: return "NotOpen";
    case Status::kInvalidArgument: return "InvalidArgument";
    case Status::kPermissionDenied: return "PermissionDenied";
    case Status::kNotSupported: return "NotSupported";
    case Status::kIoError: return "IoError";
  }
  return "Unknown";
}

}  // namespace ilc::hal
