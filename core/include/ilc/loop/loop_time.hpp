// Time in the cycle loop: signed 64-bit nanoseconds on a monotonic clock.
//
// Signed, so that differences (wake latency, slack) can be negative without
// wrapping; 64-bit, so that a monotonic clock read in nanoseconds does not
// overflow for 292 years. On Cortex-M the arithmetic is done by libgcc
// (__aeabi_ldivmod and friends): bounded, no heap.
#pragma once

#include <cstdint>

namespace ilc::loop {

using Nanos = std::int64_t;

inline constexpr Nanos kNanosPerMicro = 1000;
inline constexpr Nanos kNanosPerMilli = 1000 * kNanosPerMicro;
inline constexpr Nanos kNanosPerSecond = 1000 * kNanosPerMilli;

}  // namespace ilc::loop
