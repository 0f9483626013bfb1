// Status of frame construction and bus operations. One vocabulary for both
// backends, so control code handles a LoopbackBus and a SocketCanBus identically.
#pragma once

#include <cstdint>
#include <string_view>

namespace ilc::hal {

enum class Status : std::uint8_t {
  Ok,
  Timeout,           // receive(): nothing arrived within a non-zero timeout
  WouldBlock,        // receive() with timeout 0: nothing queued right now
  LinkDown,          // interface is down or vanished (ENETDOWN / ENODEV); retry later
  BusOff,            // controller is bus-off (send refused; or a bus-off error frame was received)
  NoBuffers,         // ENOBUFS / EAGAIN persisted past the send deadline (frame not sent)
  InvalidFrame,      // frame cannot be sent/was malformed on receive (e.g. wrong read size)
  FdNotSupported,    // CAN FD frame on a classic-only bus
  ErrorFrame,        // receive(): an error frame (not bus-off) was received; it is in the output
  InvalidId,         // frame factory: id does not fit 11/29 bits (or error class out of range)
  InvalidLength,     // frame factory: payload length not allowed (classic > 8, FD not a valid FD length)
  NoSuchInterface,   // SocketCAN: interface name does not resolve
  NotOpen,           // SocketCAN: open() has not succeeded
  InvalidArgument,   // bad option (e.g. more than 512 kernel filters, empty interface name)
  PermissionDenied,  // socket(), bind() or setsockopt() refused (EPERM / EACCES)
  NotSupported,      // the kernel has no SocketCAN (socket(PF_CAN) fails with EAFNOSUPPORT etc.)
  IoError,           // any other system error
};

[[nodiscard]] constexpr std::string_view to_string(Status s) {
  switch (s) {
    case Status::Ok: return "Ok";
    case Status::Timeout: return "Timeout";
    case Status::WouldBlock: return "WouldBlock";
    case Status::LinkDown: return "LinkDown";
    case Status::BusOff: return "BusOff";
    case Status::NoBuffers: return "NoBuffers";
    case Status::InvalidFrame: return "InvalidFrame";
    case Status::FdNotSupported: return "FdNotSupported";
    case Status::ErrorFrame: return "ErrorFrame";
    case Status::InvalidId: return "InvalidId";
    case Status::InvalidLength: return "InvalidLength";
    case Status::NoSuchInterface: return "NoSuchInterface";
    case Status::NotOpen: return "NotOpen";
    case Status::InvalidArgument: return "InvalidArgument";
    case Status::PermissionDenied: return "PermissionDenied";
    case Status::NotSupported: return "NotSupported";
    case Status::IoError: return "IoError";
  }
  return "Unknown";
}

}  // namespace ilc::hal
