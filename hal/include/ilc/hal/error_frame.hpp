// Classification of SocketCAN error frames (linux/can/error.h). The constants are
// restated here so the classifier also builds where the kernel headers are absent;
// the SocketCAN backend static_asserts that they equal the kernel's values.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "ilc/hal/can_frame.hpp"
#include "ilc/hal/result.hpp"
#include "ilc/hal/status.hpp"

namespace ilc::hal {

// Error classes: bits of the error frame id.
namespace error_class {
inline constexpr std::uint32_t kTxTimeout = 0x001;  // TX timeout (by netdevice driver)
inline constexpr std::uint32_t kLostArbitration = 0x002;  // data[0]: bit number
inline constexpr std::uint32_t kController = 0x004;  // data[1]: controller problems
inline constexpr std::uint32_t kProtocol = 0x008;    // data[2]: type, data[3]: location
inline constexpr std::uint32_t kTransceiver = 0x010;  // data[4]
inline constexpr std::uint32_t kNoAck = 0x020;        // no ACK on transmission
inline constexpr std::uint32_t kBusOff = 0x040;
inline constexpr std::uint32_t kBusError = 0x080;  // may flood
inline constexpr std::uint32_t kRestarted = 0x100;  // controller restarted (after bus-off)
inline constexpr std::uint32_t kCounters = 0x200;   // data[6]: TX error counter, data[7]: RX error counter
inline constexpr std::uint32_t kAll = 0x1FFFFFFF;   // CAN_ERR_MASK
inline constexpr std::size_t kCount = 10;           // number of defined class bits
}  // namespace error_class

// data[1] bits of a controller-problem (kController) error frame.
namespace controller_problem {
inline constexpr std::uint8_t kRxOverflow = 0x01;
inline constexpr std::uint8_t kTxOverflow = 0x02;
inline constexpr std::uint8_t kRxWarning = 0x04;
inline constexpr std::uint8_t kTxWarning = 0x08;
inline constexpr std::uint8_t kRxPassive = 0x10;
inline constexpr std::uint8_t kTxPassive = 0x20;
inline constexpr std::uint8_t kActive = 0x40;  // recovered to error active
}  // namespace controller_problem

// CAN fault confinement state of the local controller.
enum class ControllerState : std::uint8_t { ErrorActive, ErrorWarning, ErrorPassive, BusOff };
[[nodiscard]] constexpr std::string_view to_string(ControllerState s) {
  switch (s) {
    case ControllerState::ErrorActive: return "ErrorActive";
    case ControllerState::ErrorWarning: return "ErrorWarning";
    case ControllerState::ErrorPassive: return "ErrorPassive";
    case ControllerState::BusOff: return "BusOff";
  }
  return "Unknown";
}

// Error counters: warning at 96, passive at 128 (ISO 11898-1).
inline constexpr std::uint8_t kErrorWarningLimit = 96;
inline constexpr std::uint8_t kErrorPassiveLimit = 128;

struct ErrorFrameInfo {
  std::uint32_t classes = 0;                  // the class mask (id bits)
  bool has_state = false;                     // the frame tells the controller state
  ControllerState state = ControllerState::ErrorActive;  // valid when has_state
  std::uint8_t lost_arbitration_bit = 0;      // data[0] when kLostArbitration
  std::uint8_t controller_flags = 0;          // data[1] when kController
  std::uint8_t protocol_type = 0;             // data[2] when kProtocol
  std::uint8_t protocol_location = 0;         // data[3] when kProtocol
  std::uint8_t transceiver = 0;               // data[4] when kTransceiver
  bool has_counters = false;                  // kCounters set
  std::uint8_t tx_error_count = 0;            // data[6]
  std::uint8_t rx_error_count = 0;            // data[7]
  bool rx_overflow = false;                   // controller lost received frames
  bool tx_overflow = false;

  [[nodiscard]] constexpr bool has(std::uint32_t cls) const { return (classes & cls) != 0; }
};

// Name of one class bit (index 0..9), e.g. "bus-off" (can-utils wording).
[[nodiscard]] std::string_view error_class_name(std::size_t bit_index);

// Decodes an error frame. Precedence for the controller state: a bus-off class
// means BusOff; a restart means ErrorActive; else data[1] of a controller-problem
// frame (passive > warning > active); else the counters of a kCounters frame.
// Returns Status::kInvalidFrame for a frame that is not an error frame.
[[nodiscard]] Result<ErrorFrameInfo, Status> classify_error_frame(const CanFrame& frame);

}  // namespace ilc::hal
