// Where a CANopen node's frames go: a bus, with the sends counted. Every
// master and slave part sends through one, so a failed send is counted (and
// its status kept) instead of being lost silently.
#pragma once

#include <cstdint>

#include "ilc/hal/can_bus.hpp"

namespace ilc::canopen {

class Transmitter {
 public:
  explicit Transmitter(hal::CanBus& bus) noexcept : bus_(bus) {}

  hal::Status send(const hal::CanFrame& frame) noexcept {
    const hal::Status s = bus_.send(frame);
    if (s == hal::Status::kOk) {
      ++sent_;
    } else {
      ++failures_;
      last_failure_ = s;
    }
    return s;
  }

  [[nodiscard]] hal::CanBus& bus() noexcept { return bus_; }
  [[nodiscard]] std::uint64_t sent() const noexcept { return sent_; }
  [[nodiscard]] std::uint64_t failures() const noexcept { return failures_; }
  [[nodiscard]] hal::Status last_failure() const noexcept { return last_failure_; }

 private:
  hal::CanBus& bus_;
  std::uint64_t sent_ = 0;
  std::uint64_t failures_ = 0;
  hal::Status last_failure_ = hal::Status::kOk;
};

}  // namespace ilc::canopen
