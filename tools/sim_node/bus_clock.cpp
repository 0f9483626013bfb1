#include "bus_clock.hpp"

#include <cerrno>
#include <ctime>
#include <stdexcept>

#include "ilc/hal/clock.hpp"

namespace ilc::sim_node {

SystemBusClock::SystemBusClock() {
  const hal::Nanos before = hal::monotonic_now();
  const hal::Nanos real = hal::realtime_now();
  const hal::Nanos after = hal::monotonic_now();
  const std::int64_t mid = before + (after - before) / 2;
  realtime_minus_monotonic_ = hal::nanoseconds(real - mid);
}

hal::Nanos SystemBusClock::now() const { return hal::monotonic_now(); }

void SystemBusClock::sleep_until(hal::Nanos deadline) {
  const std::int64_t ns = deadline;
  if (ns <= 0) return;
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(ns % 1'000'000'000);
  // hal::monotonic_now() is steady_clock, which is CLOCK_MONOTONIC on Linux/glibc.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

hal::Nanos SystemBusClock::wall_time(hal::Nanos t) const {
  return hal::Nanos(t + realtime_minus_monotonic_);
}

ManualBusClock::ManualBusClock(std::shared_ptr<hal::LoopbackMedium> medium) : medium_(std::move(medium)) {
  if (!medium_) throw std::invalid_argument("ManualBusClock: no medium");
}

void ManualBusClock::sleep_until(hal::Nanos deadline) {
  const hal::Nanos d = deadline - medium_->now();
  if (d > hal::Nanos{0}) medium_->advance(d);
}

}  // namespace ilc::sim_node
