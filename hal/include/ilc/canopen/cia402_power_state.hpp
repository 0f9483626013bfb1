// The CiA 402 power drive state machine (CiA 402-2, "device control"): the
// states a drive is in, the controlword commands that move it, and the
// statusword bits that report it. Pure logic, constexpr, no I/O: the drive
// (drive_slave.hpp) feeds it controlwords (from an SDO write of 0x6040, or
// from the control byte of the project's set-point layout) and faults, and
// reads the state back.
//
//   Not ready to switch on --(automatic)--> Switch on disabled
//   Switch on disabled --shutdown--> Ready to switch on --switch on--> Switched on
//   Switched on --enable operation--> Operation enabled
//   Ready to switch on --switch on + enable operation--> Operation enabled (3 then 4)
//   Operation enabled --disable operation--> Switched on, --shutdown--> Ready to switch on
//   Operation enabled --quick stop--> Quick stop active --enable operation--> Operation enabled
//                                      (only when the quick stop option code lets the drive stay there)
//   Quick stop active --(standstill, option 0..4)--> Switch on disabled   (end_quick_stop())
//   Ready / Switched on / Operation enabled / Quick stop --disable voltage--> Switch on disabled
//   Ready / Switched on --quick stop--> Switch on disabled
//   Quick stop active --disable voltage--> Switch on disabled
//   any --fault--> Fault reaction active --(reaction done)--> Fault
//   Fault --fault reset (rising edge of bit 7)--> Switch on disabled
// The drive here has no fault reaction to run (it commands zero at once), so
// Fault reaction active is passed through inside fault().
#pragma once

#include <cstdint>

namespace ilc::canopen::cia402 {

enum class PowerState : std::uint8_t {
  kNotReadyToSwitchOn,
  kSwitchOnDisabled,
  kReadyToSwitchOn,
  kSwitchedOn,
  kOperationEnabled,
  kQuickStopActive,
  kFaultReactionActive,
  kFault,
};

// Controlword 0x6040 bits.
namespace controlword {
inline constexpr std::uint16_t kSwitchOn = 0x0001;
inline constexpr std::uint16_t kEnableVoltage = 0x0002;
inline constexpr std::uint16_t kQuickStop = 0x0004;  // active low: 0 commands a quick stop
inline constexpr std::uint16_t kEnableOperation = 0x0008;
inline constexpr std::uint16_t kFaultReset = 0x0080;
inline constexpr std::uint16_t kHalt = 0x0100;
// The commands' usual values.
inline constexpr std::uint16_t kCmdShutdown = 0x0006;
inline constexpr std::uint16_t kCmdSwitchOn = 0x0007;
inline constexpr std::uint16_t kCmdEnableOperation = 0x000F;
inline constexpr std::uint16_t kCmdDisableVoltage = 0x0000;
inline constexpr std::uint16_t kCmdQuickStop = 0x0002;
}  // namespace controlword

// Statusword 0x6041 bits.
namespace statusword {
inline constexpr std::uint16_t kReadyToSwitchOn = 0x0001;
inline constexpr std::uint16_t kSwitchedOn = 0x0002;
inline constexpr std::uint16_t kOperationEnabled = 0x0004;
inline constexpr std::uint16_t kFault = 0x0008;
inline constexpr std::uint16_t kVoltageEnabled = 0x0010;
inline constexpr std::uint16_t kQuickStop = 0x0020;  // active low: 0 while a quick stop is active
inline constexpr std::uint16_t kSwitchOnDisabled = 0x0040;
inline constexpr std::uint16_t kWarning = 0x0080;
inline constexpr std::uint16_t kRemote = 0x0200;
inline constexpr std::uint16_t kTargetReached = 0x0400;
}  // namespace statusword

// The command a controlword carries (CiA 402 device control commands; bit 7
// fault reset is handled on its own, on its rising edge).
enum class Command : std::uint8_t { kNone, kShutdown, kSwitchOn, kEnableOperation, kDisableVoltage, kQuickStop };

[[nodiscard]] constexpr Command command_of(std::uint16_t cw) noexcept {
  namespace c = controlword;
  if ((cw & c::kEnableVoltage) == 0) return Command::kDisableVoltage;                          // xxxx xx0x
  if ((cw & (c::kEnableVoltage | c::kQuickStop)) == c::kEnableVoltage) return Command::kQuickStop;  // xxxx x01x
  if ((cw & (c::kSwitchOn | c::kEnableVoltage | c::kQuickStop)) == 0x0006) return Command::kShutdown;  // xxxx x110
  if ((cw & 0x000F) == 0x0007) return Command::kSwitchOn;                                       // xxxx 0111
  if ((cw & 0x000F) == 0x000F) return Command::kEnableOperation;                                // xxxx 1111
  return Command::kNone;
}

class PowerStateMachine {
 public:
  // After power-on or an application reset: Not ready to switch on, then at
  // once Switch on disabled (the drive's own initialisation has nothing to wait for).
  constexpr void reset() noexcept {
    state_ = PowerState::kSwitchOnDisabled;
    fault_reset_bit_ = false;
  }

  // Switch on disabled, keeping the fault reset's edge memory (the drive left
  // NMT Operational; a fault is not left this way: the caller checks).
  constexpr void reset_keeping_edge() noexcept { state_ = PowerState::kSwitchOnDisabled; }

  // A controlword. Returns true if a fault was reset (its bit 7 rose while in Fault).
  constexpr bool apply(std::uint16_t cw) noexcept {
    const bool rising = (cw & controlword::kFaultReset) != 0 && !fault_reset_bit_;
    fault_reset_bit_ = (cw & controlword::kFaultReset) != 0;
    if (state_ == PowerState::kFault) {
      if (!rising) return false;
      state_ = PowerState::kSwitchOnDisabled;  // transition 15
      return true;
    }
    if (state_ == PowerState::kFaultReactionActive || state_ == PowerState::kNotReadyToSwitchOn) return false;
    switch (command_of(cw)) {
      case Command::kDisableVoltage: state_ = PowerState::kSwitchOnDisabled; break;  // 7, 9, 10, 12
      case Command::kQuickStop:
        if (state_ == PowerState::kOperationEnabled) {
          state_ = PowerState::kQuickStopActive;  // 11
        } else if (state_ != PowerState::kQuickStopActive) {
          state_ = PowerState::kSwitchOnDisabled;  // 7, 10
        }
        break;
      case Command::kShutdown:
        if (state_ == PowerState::kQuickStopActive) break;  // only disable voltage or enable operation leave it
        state_ = PowerState::kReadyToSwitchOn;  // 2, 6, 8
        break;
      case Command::kSwitchOn:
        if (state_ == PowerState::kReadyToSwitchOn || state_ == PowerState::kOperationEnabled)
          state_ = PowerState::kSwitchedOn;  // 3, 5
        break;
      case Command::kEnableOperation:
        if (state_ == PowerState::kReadyToSwitchOn || state_ == PowerState::kSwitchedOn ||
            (state_ == PowerState::kQuickStopActive && quick_stop_returns_))
          state_ = PowerState::kOperationEnabled;  // 3+4, 4, 16
        break;
      case Command::kNone: break;
    }
    return false;
  }

  // A fault: the reaction (zero velocity) is immediate, so straight to Fault (13, 14).
  constexpr void fault() noexcept { state_ = PowerState::kFault; }

  // The quick stop is complete and the option code asks the drive to leave Quick
  // stop active (0x605A 0..4): transition 12 to Switch on disabled.
  constexpr void end_quick_stop() noexcept {
    if (state_ == PowerState::kQuickStopActive) state_ = PowerState::kSwitchOnDisabled;
  }
  // Whether enable operation leads back from Quick stop active (transition 16:
  // CiA 402 allows it for the option codes 5..8, which stay there).
  constexpr void set_quick_stop_returns(bool allowed) noexcept { quick_stop_returns_ = allowed; }

  [[nodiscard]] constexpr PowerState state() const noexcept { return state_; }
  [[nodiscard]] constexpr bool operation_enabled() const noexcept { return state_ == PowerState::kOperationEnabled; }
  [[nodiscard]] constexpr bool faulted() const noexcept {
    return state_ == PowerState::kFault || state_ == PowerState::kFaultReactionActive;
  }

  // The statusword's state bits (0-6) with voltage enabled (bit 4) set, as the
  // drive's power stage is supplied whenever it runs.
  [[nodiscard]] constexpr std::uint16_t statusword() const noexcept {
    namespace s = statusword;
    switch (state_) {
      case PowerState::kNotReadyToSwitchOn: return s::kVoltageEnabled;
      case PowerState::kSwitchOnDisabled: return s::kSwitchOnDisabled | s::kVoltageEnabled;  // 0x50
      case PowerState::kReadyToSwitchOn: return s::kReadyToSwitchOn | s::kQuickStop | s::kVoltageEnabled;  // 0x31
      case PowerState::kSwitchedOn:
        return s::kReadyToSwitchOn | s::kSwitchedOn | s::kQuickStop | s::kVoltageEnabled;  // 0x33
      case PowerState::kOperationEnabled:
        return s::kReadyToSwitchOn | s::kSwitchedOn | s::kOperationEnabled | s::kQuickStop | s::kVoltageEnabled;  // 0x37
      case PowerState::kQuickStopActive:
        return s::kReadyToSwitchOn | s::kSwitchedOn | s::kOperationEnabled | s::kVoltageEnabled;  // 0x17
      case PowerState::kFaultReactionActive:
        return s::kReadyToSwitchOn | s::kSwitchedOn | s::kOperationEnabled | s::kFault | s::kVoltageEnabled;  // 0x1F
      case PowerState::kFault: return s::kFault | s::kVoltageEnabled;  // 0x18
    }
    return 0;
  }

 private:
  PowerState state_ = PowerState::kNotReadyToSwitchOn;
  bool fault_reset_bit_ = false;
  bool quick_stop_returns_ = true;
};

}  // namespace ilc::canopen::cia402
