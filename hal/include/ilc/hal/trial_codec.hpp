// Trial control between trials of the experiment (see dictionary.hpp for why this
// is a PDO pair with the world node rather than NMT reset-node).
//   TrialControl: RPDO1 of the world node, COB-ID 0x211, DLC 3: u16 trial index, u8 command (1..4)
//   TrialStatus:  TPDO1 of the world node, COB-ID 0x191, DLC 3: u16 trial index, u8 state (0..4)
#pragma once

#include <cstdint>

#include "ilc/hal/can_frame.hpp"
#include "ilc/hal/codec_status.hpp"
#include "ilc/hal/dictionary.hpp"
#include "ilc/hal/result.hpp"

namespace ilc::hal {

struct TrialControl {
  std::uint16_t trial_index = 0;
  dict::TrialCommand command = dict::TrialCommand::ResetWorld;
  constexpr bool operator==(const TrialControl&) const = default;
};

struct TrialStatus {
  std::uint16_t trial_index = 0;
  dict::TrialState state = dict::TrialState::Idle;
  constexpr bool operator==(const TrialStatus&) const = default;
};

// OutOfRange for an undefined command / state value.
[[nodiscard]] Result<CanFrame, CodecStatus> encode_trial_control(const TrialControl& control);
[[nodiscard]] Result<TrialControl, CodecStatus> decode_trial_control(const CanFrame& frame);
[[nodiscard]] Result<CanFrame, CodecStatus> encode_trial_status(const TrialStatus& status);
[[nodiscard]] Result<TrialStatus, CodecStatus> decode_trial_status(const CanFrame& frame);

}  // namespace ilc::hal
