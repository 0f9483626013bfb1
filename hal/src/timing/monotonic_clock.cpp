#include "ilc/timing/monotonic_clock.hpp"

#include <cerrno>
#include <ctime>

namespace ilc::timing {

loop::Nanos MonotonicClock::now() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<loop::Nanos>(ts.tv_sec) * loop::kNanosPerSecond + ts.tv_nsec;
}

bool MonotonicClock::sleep_until(loop::Nanos deadline) noexcept {
  if (deadline < 0) return true;  // before the clock's epoch: long past
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline / loop::kNanosPerSecond);
  ts.tv_nsec = static_cast<long>(deadline % loop::kNanosPerSecond);
  for (;;) {
    // clock_nanosleep returns the error number (it does not set errno).
    const int rc = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
    if (rc == 0) return true;
    if (rc != EINTR) return false;
    // interrupted by a signal: the deadline is absolute, sleep again to it
  }
}

}  // namespace ilc::timing
