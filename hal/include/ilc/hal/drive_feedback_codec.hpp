// Joint drive feedback: TPDO1 of drive n (COB-ID 0x180 + n, DLC 8).
//   bytes 0-3  position actual, i32, 1e-6 rad per LSB, |q| <= 100 rad    (0x6064 semantics)
//   bytes 4-5  velocity actual, i16, 1e-3 rad/s per LSB, |qdot| <= 32 rad/s (0x606C semantics)
//   byte  6    statusword bits 0..7 (0x6041)
//   byte  7    SYNC counter this feedback answers (sampled at that SYNC)
#pragma once

#include <cstdint>

#include "ilc/hal/can_frame.hpp"
#include "ilc/hal/codec_status.hpp"
#include "ilc/hal/dictionary.hpp"
#include "ilc/hal/result.hpp"
#include "ilc/hal/sync_counter.hpp"

namespace ilc::hal {

struct DriveFeedback {
  double position = 0.0;  // rad
  double velocity = 0.0;  // rad/s
  std::uint8_t statusword = 0;  // dict::statusword bits
  SyncCounter sync;
};

// InvalidNode unless drive 1..6; NotFinite; OutOfRange.
[[nodiscard]] Result<CanFrame, CodecStatus> encode_drive_feedback(std::uint8_t drive, const DriveFeedback& feedback);
// WrongFormat / WrongId / WrongLength / OutOfRange / WrongSyncCounter / InvalidNode.
[[nodiscard]] Result<DriveFeedback, CodecStatus> decode_drive_feedback(const CanFrame& frame, std::uint8_t drive,
                                                                       SyncCounter expected);

}  // namespace ilc::hal
