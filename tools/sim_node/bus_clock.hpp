// The time base of a bus node: "now", waiting until a deadline, and the wall
// clock a candump log line carries. Two implementations:
//   SystemBusClock  CLOCK_MONOTONIC, waits with clock_nanosleep(TIMER_ABSTIME),
//                   which is what absolute SYNC deadlines need (no drift);
//   ManualBusClock  the manual clock of a hal::LoopbackMedium: waiting advances
//                   the medium's time, so a single-threaded in-process run is
//                   exactly reproducible and still shows real-time spacing
//                   (20 ms SYNC period, 50 ms heartbeats) in its log.
#pragma once

#include <memory>

#include "ilc/hal/loopback_bus.hpp"
#include "ilc/hal/time.hpp"

namespace ilc::sim_node {

class BusClock {
 public:
  virtual ~BusClock() = default;
  [[nodiscard]] virtual hal::Nanos now() const = 0;
  // Returns at (or, for the system clock, just after) `deadline`; at once if it has passed.
  virtual void sleep_until(hal::Nanos deadline) = 0;
  // Wall-clock time of a monotonic instant, for log lines.
  [[nodiscard]] virtual hal::Nanos wall_time(hal::Nanos t) const = 0;
  // True when time only moves through sleep_until() (nothing happens "meanwhile").
  [[nodiscard]] virtual bool manual() const = 0;
};

class SystemBusClock final : public BusClock {
 public:
  SystemBusClock();
  [[nodiscard]] hal::Nanos now() const override;
  void sleep_until(hal::Nanos deadline) override;
  // Uses the realtime-monotonic offset sampled at construction, so all lines of
  // one log share one offset (a wall-clock step during a run does not reorder them).
  [[nodiscard]] hal::Nanos wall_time(hal::Nanos t) const override;
  [[nodiscard]] bool manual() const override { return false; }

 private:
  hal::Nanos realtime_minus_monotonic_{};
};

class ManualBusClock final : public BusClock {
 public:
  // The medium must have been created with manual_clock = true.
  explicit ManualBusClock(std::shared_ptr<hal::LoopbackMedium> medium);
  [[nodiscard]] hal::Nanos now() const override { return medium_->now(); }
  void sleep_until(hal::Nanos deadline) override;
  // Medium time counted from the Unix epoch: deterministic log timestamps.
  [[nodiscard]] hal::Nanos wall_time(hal::Nanos t) const override {
    return hal::Nanos(t);
  }
  [[nodiscard]] bool manual() const override { return true; }

 private:
  std::shared_ptr<hal::LoopbackMedium> medium_;
};

}  // namespace ilc::sim_node
