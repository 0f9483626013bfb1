// Fault plan for the in-process loopback medium. Probabilities are integers in
// parts per million so the decision sequence is exactly reproducible from the seed.
#pragma once

#include <cstdint>

#include "ilc/hal/can_filter.hpp"
#include "ilc/hal/time.hpp"

namespace ilc::hal {

struct LoopbackFaults {
  // Only frames passing this filter are subject to faults (default: every frame).
  CanFilter applies_to = CanFilter::all();
  std::uint32_t drop_ppm = 0;       // frame vanishes (no endpoint receives it)
  std::uint32_t corrupt_ppm = 0;    // one payload bit flipped (frames with data only)
  std::uint32_t duplicate_ppm = 0;  // every receiver gets the frame twice, back to back
  std::uint32_t delay_ppm = 0;      // delivery postponed by `delay`; later frames overtake it
  Nanos delay = milliseconds(25);
};

struct LoopbackMediumStatistics {
  std::uint64_t frames_sent = 0;       // frames accepted by the medium
  std::uint64_t frames_dropped = 0;    // by fault injection
  std::uint64_t frames_corrupted = 0;
  std::uint64_t frames_duplicated = 0;
  std::uint64_t frames_delayed = 0;
  std::uint64_t delay_queue_full = 0;  // a delay was due but the delay queue was full: delivered at once
};

}  // namespace ilc::hal
