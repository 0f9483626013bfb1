// Joint drive velocity set-point: RPDO1 of drive n (COB-ID 0x200 + n, DLC 6).
//   bytes 0-3  target velocity, i32, 1e-6 rad/s per LSB, |v| <= 32 rad/s  (0x60FF semantics)
//   byte  4    SYNC counter the set-point was computed for (1..240)
//   byte  5    control byte: bit 0 enable, bit 1 halt, bit 2 trial reset, bit 7 fault reset; bits 3-6 zero
#pragma once

#include <cstdint>

#include "ilc/hal/can_frame.hpp"
#include "ilc/hal/codec_status.hpp"
#include "ilc/hal/dictionary.hpp"
#include "ilc/hal/result.hpp"
#include "ilc/hal/sync_counter.hpp"

namespace ilc::hal {

struct DriveControl {
  bool enable = false;
  bool halt = false;
  bool trial_reset = false;
  bool fault_reset = false;
  [[nodiscard]] constexpr std::uint8_t to_byte() const {
    return static_cast<std::uint8_t>((enable ? dict::drive_control::kEnable : 0) |
                                     (halt ? dict::drive_control::kHalt : 0) |
                                     (trial_reset ? dict::drive_control::kTrialReset : 0) |
                                     (fault_reset ? dict::drive_control::kFaultReset : 0));
  }
  // ReservedBitsSet if bits 3-6 are set.
  [[nodiscard]] static constexpr Result<DriveControl, CodecStatus> from_byte(std::uint8_t b) {
    if ((b & dict::drive_control::kReservedMask) != 0) return CodecStatus::kReservedBitsSet;
    return DriveControl{(b & dict::drive_control::kEnable) != 0, (b & dict::drive_control::kHalt) != 0,
                        (b & dict::drive_control::kTrialReset) != 0, (b & dict::drive_control::kFaultReset) != 0};
  }
  constexpr bool operator==(const DriveControl&) const = default;
};

struct DriveSetpoint {
  double target_velocity = 0.0;  // rad/s
  SyncCounter sync;              // the SYNC it was computed for
  DriveControl control;
};

// InvalidNode unless drive 1..6; NotFinite; OutOfRange for |v| > 32 rad/s (after rounding).
[[nodiscard]] Result<CanFrame, CodecStatus> encode_drive_setpoint(std::uint8_t drive, const DriveSetpoint& setpoint);
// WrongFormat / WrongId (not 0x200 + drive) / WrongLength / OutOfRange (|raw| > 32e6, counter
// not 1..240) / ReservedBitsSet / WrongSyncCounter (not `expected`) / InvalidNode.
[[nodiscard]] Result<DriveSetpoint, CodecStatus> decode_drive_setpoint(const CanFrame& frame, std::uint8_t drive,
                                                                       SyncCounter expected);

}  // namespace ilc::hal
