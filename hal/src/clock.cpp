#include "ilc/hal/clock.hpp"

#include <chrono>

namespace ilc::hal {

MonotonicTime monotonic_now() {
  return MonotonicTime::from_ns(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
          .count());
}

RealtimeTime realtime_now() {
  return RealtimeTime::from_ns(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count());
}

MonotonicTime to_monotonic(RealtimeTime stamp, RealtimeTime realtime_at_sample, MonotonicTime monotonic_at_sample) {
  const Duration age = realtime_at_sample - stamp;  // how long ago the stamp was taken
  if (age <= Duration::zero()) return monotonic_at_sample;  // stamp "from the future": clamp to now
  return monotonic_at_sample - age;
}

MonotonicTime to_monotonic(RealtimeTime stamp) {
  // The realtime read is bracketed by two monotonic reads; the midpoint is off by
  // at most half the bracket. A preemption inside the bracket (common in VMs)
  // widens it, so take the tightest of a few tries.
  constexpr Duration kGoodEnough = Duration::microseconds(5);
  Duration best_gap = Duration::max();
  MonotonicTime best_mid;
  RealtimeTime best_real;
  for (int attempt = 0; attempt < 4 && best_gap > kGoodEnough; ++attempt) {
    const MonotonicTime before = monotonic_now();
    const RealtimeTime real = realtime_now();
    const MonotonicTime after = monotonic_now();
    const Duration gap = after - before;
    if (gap < best_gap) {
      best_gap = gap;
      best_mid = before + Duration::nanoseconds(gap.count_ns() / 2);
      best_real = real;
    }
  }
  return to_monotonic(stamp, best_real, best_mid);
}

}  // namespace ilc::hal
