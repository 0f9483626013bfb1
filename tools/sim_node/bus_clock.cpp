#include "bus_clock.hpp"

#include <cerrno>
#include <ctime>
#include <stdexcept>

#include "ilc/hal/clock.hpp"

namespace ilc::sim_node {

SystemBusClock::SystemBusClock() {
  const hal::MonotonicTime before = hal::monotonic_now();
  const hal::RealtimeTime real = hal::realtime_now();
  const hal::MonotonicTime after = hal::monotonic_now();
  const std::int64_t mid = before.ns_since_epoch() + (after - before).count_ns() / 2;
  realtime_minus_monotonic_ = hal::Duration::nanoseconds(real.ns_since_epoch() - mid);
}

hal::MonotonicTime SystemBusClock::now() const { return hal::monotonic_now(); }

void SystemBusClock::sleep_until(hal::MonotonicTime deadline) {
  const std::int64_t ns = deadline.ns_since_epoch();
  if (ns <= 0) return;
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(ns % 1'000'000'000);
  // hal::monotonic_now() is steady_clock, which is CLOCK_MONOTONIC on Linux/glibc.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

hal::RealtimeTime SystemBusClock::wall_time(hal::MonotonicTime t) const {
  return hal::RealtimeTime::from_ns(t.ns_since_epoch() + realtime_minus_monotonic_.count_ns());
}

ManualBusClock::ManualBusClock(std::shared_ptr<hal::LoopbackMedium> medium) : medium_(std::move(medium)) {
  if (!medium_) throw std::invalid_argument("ManualBusClock: no medium");
}

void ManualBusClock::sleep_until(hal::MonotonicTime deadline) {
  const hal::Duration d = deadline - medium_->now();
  if (d > hal::Duration::zero()) medium_->advance(d);
}

}  // namespace ilc::sim_node
