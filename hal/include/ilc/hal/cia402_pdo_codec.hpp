// The standard CiA 402 PDO layout of a cyclic synchronous velocity drive, as
// the master maps it at boot (cell file `layout = standard`, docs/can.md):
//   RPDO1 0x200 + n, DLC 6: bytes 0-1 controlword 0x6040 (u16), bytes 2-5
//         target velocity 0x60FF (i32, 1e-6 rad/s, |v| <= 32 rad/s);
//   TPDO1 0x180 + n, DLC 6: bytes 0-1 statusword 0x6041 (u16), bytes 2-5
//         position actual 0x6064 (i32, 1e-6 rad).
// No SYNC counter: which SYNC a TPDO answers is the master's reception window
// (pdo_collector.hpp), and a set-point takes effect at the SYNC after it.
// Units: the project's drives count 1e-6 rad and 1e-6 rad/s; a stock drive
// with other units (increments, a gear) is given its own Cia402Units, the
// joint's rad (rad/s) per count of 0x6064 (0x60FF), by the master's cell file.
#pragma once

#include <cstdint>

#include "ilc/hal/can_frame.hpp"
#include "ilc/hal/codec_status.hpp"
#include "ilc/hal/dictionary.hpp"
#include "ilc/hal/result.hpp"

namespace ilc::hal {

inline constexpr std::uint8_t kCia402PdoDlc = 6;

struct Cia402Units {
  double position_resolution = dict::kPositionResolution;        // rad of the joint per count of 0x6064
  double velocity_resolution = dict::kTargetVelocityResolution;  // rad/s of the joint per count of 0x60FF
  // The largest |0x60FF| sent: 32 rad/s in these counts (at most the INTEGER32 range).
  std::int32_t velocity_max_raw = dict::kTargetVelocityMaxRaw;
  constexpr bool operator==(const Cia402Units&) const = default;
};

struct Cia402Setpoint {
  std::uint16_t controlword = 0;
  double target_velocity = 0.0;  // rad/s
  constexpr bool operator==(const Cia402Setpoint&) const = default;
};

struct Cia402Feedback {
  std::uint16_t statusword = 0;
  double position = 0.0;  // rad
  constexpr bool operator==(const Cia402Feedback&) const = default;
};

// InvalidNode, NotFinite, OutOfRange (beyond velocity_max_raw after rounding: +-32 rad/s).
[[nodiscard]] Result<CanFrame, CodecStatus> encode_cia402_setpoint(std::uint8_t drive, const Cia402Setpoint& sp,
                                                                   const Cia402Units& units = {});
// WrongId, WrongLength, NotClassic..., OutOfRange.
[[nodiscard]] Result<Cia402Setpoint, CodecStatus> decode_cia402_setpoint(const CanFrame& f, std::uint8_t drive,
                                                                         const Cia402Units& units = {});
[[nodiscard]] Result<CanFrame, CodecStatus> encode_cia402_feedback(std::uint8_t drive, const Cia402Feedback& fb,
                                                                   const Cia402Units& units = {});
[[nodiscard]] Result<Cia402Feedback, CodecStatus> decode_cia402_feedback(const CanFrame& f, std::uint8_t drive,
                                                                         const Cia402Units& units = {});

}  // namespace ilc::hal
