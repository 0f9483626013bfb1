// The one time type of the project: signed 64-bit nanoseconds, `Nanos`.
//
// A point in time is a Nanos on a stated clock: the loop, the CAN layer and
// the receive timestamps use the monotonic clock (CLOCK_MONOTONIC on Linux,
// a timer on a microcontroller, or the manual clock of a simulation); candump
// logs carry the wall clock (CLOCK_REALTIME, ns since the Unix epoch), and
// the functions that take or return such a stamp say so in their names
// (hal/clock.hpp: realtime_now, to_monotonic). A duration is a Nanos too.
//
// Signed, so that differences (wake latency, slack) can be negative without
// wrapping; 64-bit, so that a clock read in nanoseconds does not overflow for
// 292 years. kNever is the "no deadline" instant; deadlines computed from a
// time and a duration that may be kNever use add_saturating(). On Cortex-M
// the arithmetic is done by libgcc (__aeabi_ldivmod and friends): bounded,
// no heap.
#pragma once

#include <cstdint>
#include <limits>

namespace ilc::loop {

using Nanos = std::int64_t;

inline constexpr Nanos kNanosPerMicro = 1000;
inline constexpr Nanos kNanosPerMilli = 1000 * kNanosPerMicro;
inline constexpr Nanos kNanosPerSecond = 1000 * kNanosPerMilli;

// The latest and the earliest representable instants ("never", "long ago").
inline constexpr Nanos kNever = std::numeric_limits<Nanos>::max();
inline constexpr Nanos kDawn = std::numeric_limits<Nanos>::min();

// a + b, clamped to [kDawn, kNever] instead of overflowing.
[[nodiscard]] constexpr Nanos add_saturating(Nanos a, Nanos b) noexcept {
  if (b > 0 && a > kNever - b) return kNever;
  if (b < 0 && a < kDawn - b) return kDawn;
  return a + b;
}
// a - b, clamped likewise.
[[nodiscard]] constexpr Nanos sub_saturating(Nanos a, Nanos b) noexcept {
  if (b == kDawn) return a >= 0 ? kNever : a - b;
  return add_saturating(a, -b);
}
// k * unit, clamped likewise (k may be any sign).
[[nodiscard]] constexpr Nanos scale_saturating(Nanos k, Nanos unit) noexcept {
  if (k == 0 || unit == 0) return 0;
  const bool negative = (k < 0) != (unit < 0);
  const bool overflows = k > 0 ? (unit > 0 ? k > kNever / unit : unit < kDawn / k)
                               : (unit > 0 ? k < kDawn / unit : k < kNever / unit);
  if (overflows) return negative ? kDawn : kNever;
  return k * unit;
}

[[nodiscard]] constexpr Nanos nanoseconds(std::int64_t n) noexcept { return n; }
[[nodiscard]] constexpr Nanos microseconds(std::int64_t us) noexcept { return scale_saturating(us, kNanosPerMicro); }
[[nodiscard]] constexpr Nanos milliseconds(std::int64_t ms) noexcept { return scale_saturating(ms, kNanosPerMilli); }
[[nodiscard]] constexpr Nanos seconds(std::int64_t s) noexcept { return scale_saturating(s, kNanosPerSecond); }

// For reports only (never for decisions): the value in seconds / microseconds.
[[nodiscard]] constexpr double to_seconds(Nanos t) noexcept { return static_cast<double>(t) * 1e-9; }
[[nodiscard]] constexpr double to_microseconds(Nanos t) noexcept { return static_cast<double>(t) * 1e-3; }

}  // namespace ilc::loop
