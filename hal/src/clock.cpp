#include "ilc/hal/clock.hpp"

#include <chrono>

namespace ilc::hal {

Nanos monotonic_now() {
  return Nanos(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
          .count());
}

Nanos realtime_now() {
  return Nanos(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count());
}

Nanos to_monotonic(Nanos stamp, Nanos realtime_at_sample, Nanos monotonic_at_sample) {
  const Nanos age = realtime_at_sample - stamp;  // how long ago the stamp was taken
  if (age <= Nanos{0}) return monotonic_at_sample;  // stamp "from the future": clamp to now
  return monotonic_at_sample - age;
}

Nanos to_monotonic(Nanos stamp) {
  // The realtime read is bracketed by two monotonic reads; the midpoint is off by
  // at most half the bracket. A preemption inside the bracket (common in VMs)
  // widens it, so take the tightest of a few tries.
  constexpr Nanos kGoodEnough = microseconds(5);
  Nanos best_gap = kNever;
  Nanos best_mid{};
  Nanos best_real{};
  for (int attempt = 0; attempt < 4 && best_gap > kGoodEnough; ++attempt) {
    const Nanos before = monotonic_now();
    const Nanos real = realtime_now();
    const Nanos after = monotonic_now();
    const Nanos gap = after - before;
    if (gap < best_gap) {
      best_gap = gap;
      best_mid = before + nanoseconds(gap / 2);
      best_real = real;
    }
  }
  return to_monotonic(stamp, best_real, best_mid);
}

Nanos wall_clock_offset() {
  const Nanos before = monotonic_now();
  const Nanos real = realtime_now();
  const Nanos after = monotonic_now();
  return real - (before + (after - before) / 2);
}

}  // namespace ilc::hal
