// Reading the two clocks and converting kernel (realtime) stamps to the loop's
// monotonic clock.
#pragma once

#include "ilc/hal/time.hpp"

namespace ilc::hal {

// CLOCK_MONOTONIC (std::chrono::steady_clock on Linux/glibc).
[[nodiscard]] Nanos monotonic_now();
// CLOCK_REALTIME (std::chrono::system_clock), nanoseconds since the Unix epoch.
[[nodiscard]] Nanos realtime_now();

// Maps a realtime stamp to the monotonic clock using the offset between the two
// clocks sampled now (the realtime read is bracketed by two monotonic reads and the
// midpoint is used). Realtime can jump (NTP, settimeofday); sampling the offset at
// conversion time keeps recent stamps right. The result is clamped to "now" so a
// converted stamp never lies in the future of the monotonic clock.
[[nodiscard]] Nanos to_monotonic(Nanos stamp);

// The same mapping with an explicit offset sample, for deterministic tests:
// result = stamp - (realtime_at_sample - monotonic_at_sample), clamped to monotonic_at_sample.
[[nodiscard]] Nanos to_monotonic(Nanos stamp, Nanos realtime_at_sample,
                                         Nanos monotonic_at_sample);

// realtime_now() - monotonic_now(), sampled now (the realtime read bracketed
// by two monotonic reads): add it to a monotonic stamp to get the wall clock.
[[nodiscard]] Nanos wall_clock_offset();

}  // namespace ilc::hal
