// SYNC (COB-ID 0x080, DLC 1): the counter 1..240. A SYNC without a counter (DLC 0)
// is rejected: every PDO of this dictionary refers to a counter.
#pragma once

#include "ilc/hal/can_frame.hpp"
#include "ilc/hal/codec_status.hpp"
#include "ilc/hal/result.hpp"
#include "ilc/hal/sync_counter.hpp"

namespace ilc::hal {

[[nodiscard]] CanFrame encode_sync(SyncCounter counter);
// WrongFormat / WrongId / WrongLength; OutOfRange for counter 0 or > 240.
[[nodiscard]] Result<SyncCounter, CodecStatus> decode_sync(const CanFrame& frame);

}  // namespace ilc::hal
