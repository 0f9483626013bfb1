// Strong time types. A Duration is a signed span, a MonotonicTime a point on the
// loop's monotonic clock (CLOCK_MONOTONIC / steady_clock), a RealtimeTime a point
// on the wall clock (CLOCK_REALTIME, Unix epoch), as kernel receive timestamps and
// candump logs use. Keeping the two clocks apart in the type system stops a
// realtime stamp being compared with a monotonic deadline by accident.
// All are 64-bit nanosecond counts; arithmetic saturates instead of overflowing,
// so "now + Duration::max()" is a valid "never" deadline.
#pragma once

#include <chrono>
#include <compare>
#include <cstdint>
#include <limits>

namespace ilc::hal {

namespace detail {
[[nodiscard]] constexpr std::int64_t saturating_add(std::int64_t a, std::int64_t b) {
  if (b > 0 && a > std::numeric_limits<std::int64_t>::max() - b) return std::numeric_limits<std::int64_t>::max();
  if (b < 0 && a < std::numeric_limits<std::int64_t>::min() - b) return std::numeric_limits<std::int64_t>::min();
  return a + b;
}
[[nodiscard]] constexpr std::int64_t saturating_sub(std::int64_t a, std::int64_t b) {
  if (b == std::numeric_limits<std::int64_t>::min()) {
    return a >= 0 ? std::numeric_limits<std::int64_t>::max() : a - b;
  }
  return saturating_add(a, -b);
}
}  // namespace detail

class Duration {
 public:
  constexpr Duration() = default;
  [[nodiscard]] static constexpr Duration nanoseconds(std::int64_t ns) { return Duration(ns); }
  [[nodiscard]] static constexpr Duration microseconds(std::int64_t us) { return Duration(mul(us, 1000)); }
  [[nodiscard]] static constexpr Duration milliseconds(std::int64_t ms) { return Duration(mul(ms, 1000000)); }
  [[nodiscard]] static constexpr Duration seconds(std::int64_t s) { return Duration(mul(s, 1000000000)); }
  [[nodiscard]] static constexpr Duration zero() { return Duration(0); }
  [[nodiscard]] static constexpr Duration max() { return Duration(std::numeric_limits<std::int64_t>::max()); }
  template <typename Rep, typename Period>
  [[nodiscard]] static constexpr Duration from_chrono(std::chrono::duration<Rep, Period> d) {
    return Duration(std::chrono::duration_cast<std::chrono::nanoseconds>(d).count());
  }

  [[nodiscard]] constexpr std::int64_t count_ns() const { return ns_; }
  [[nodiscard]] constexpr double seconds_f() const { return static_cast<double>(ns_) * 1e-9; }
  [[nodiscard]] constexpr std::chrono::nanoseconds to_chrono() const { return std::chrono::nanoseconds(ns_); }

  constexpr Duration operator+(Duration o) const { return Duration(detail::saturating_add(ns_, o.ns_)); }
  constexpr Duration operator-(Duration o) const { return Duration(detail::saturating_sub(ns_, o.ns_)); }
  constexpr Duration operator-() const { return Duration(detail::saturating_sub(0, ns_)); }
  constexpr Duration operator*(std::int64_t k) const { return Duration(mul(ns_, k)); }
  constexpr Duration& operator+=(Duration o) { return *this = *this + o; }
  constexpr Duration& operator-=(Duration o) { return *this = *this - o; }
  constexpr auto operator<=>(const Duration&) const = default;

 private:
  constexpr explicit Duration(std::int64_t ns) : ns_(ns) {}
  [[nodiscard]] static constexpr std::int64_t mul(std::int64_t a, std::int64_t b) {
    if (a == 0 || b == 0) return 0;
    const bool negative = (a < 0) != (b < 0);
    if (a > 0 ? (b > 0 ? a > std::numeric_limits<std::int64_t>::max() / b
                       : b < std::numeric_limits<std::int64_t>::min() / a)
              : (b > 0 ? a < std::numeric_limits<std::int64_t>::min() / b
                       : a < std::numeric_limits<std::int64_t>::max() / b)) {
      return negative ? std::numeric_limits<std::int64_t>::min() : std::numeric_limits<std::int64_t>::max();
    }
    return a * b;
  }
  std::int64_t ns_ = 0;
};

// A point in time on one clock, tagged so points of different clocks do not mix.
template <typename ClockTag>
class TimePoint {
 public:
  constexpr TimePoint() = default;
  [[nodiscard]] static constexpr TimePoint from_ns(std::int64_t ns_since_epoch) { return TimePoint(ns_since_epoch); }
  [[nodiscard]] static constexpr TimePoint min() { return TimePoint(std::numeric_limits<std::int64_t>::min()); }
  [[nodiscard]] static constexpr TimePoint max() { return TimePoint(std::numeric_limits<std::int64_t>::max()); }
  [[nodiscard]] constexpr std::int64_t ns_since_epoch() const { return ns_; }

  constexpr TimePoint operator+(Duration d) const { return TimePoint(detail::saturating_add(ns_, d.count_ns())); }
  constexpr TimePoint operator-(Duration d) const { return TimePoint(detail::saturating_sub(ns_, d.count_ns())); }
  constexpr Duration operator-(TimePoint o) const { return Duration::nanoseconds(detail::saturating_sub(ns_, o.ns_)); }
  constexpr TimePoint& operator+=(Duration d) { return *this = *this + d; }
  constexpr auto operator<=>(const TimePoint&) const = default;

 private:
  constexpr explicit TimePoint(std::int64_t ns) : ns_(ns) {}
  std::int64_t ns_ = 0;
};

struct MonotonicClockTag {};
struct RealtimeClockTag {};
using MonotonicTime = TimePoint<MonotonicClockTag>;  // CLOCK_MONOTONIC, arbitrary epoch
using RealtimeTime = TimePoint<RealtimeClockTag>;    // CLOCK_REALTIME, Unix epoch

}  // namespace ilc::hal
