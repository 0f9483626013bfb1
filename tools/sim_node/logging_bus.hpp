// A CanBus decorator that writes every frame this node sends (successfully) and
// receives to a candump log (can-utils `candump -L` format, hal's CandumpWriter),
// so a process can record exactly the traffic it saw. Received frames carry their
// receive timestamp (kernel SO_TIMESTAMP via hal, or the loopback medium's time),
// sent frames the time of the send, both mapped to the wall clock by the node's
// BusClock.
#pragma once

#include <cstdio>
#include <string>

#include "bus_clock.hpp"
#include "ilc/hal/can_bus.hpp"
#include "ilc/hal/candump_format.hpp"

namespace ilc::sim_node {

class LoggingBus final : public hal::CanBus {
 public:
  // `stream` stays owned by the caller; `interface` is the name written on each
  // line (1..15 characters, no whitespace). A null stream logs nothing.
  LoggingBus(hal::CanBus& inner, const BusClock& clock, std::FILE* stream, std::string interface);

  hal::Status send(const hal::CanFrame& frame) override;
  hal::Status receive(hal::ReceivedFrame& out, hal::Duration timeout) override;
  [[nodiscard]] hal::BusStatistics statistics() const override { return inner_.statistics(); }
  [[nodiscard]] hal::ControllerState controller_state() const override { return inner_.controller_state(); }
  [[nodiscard]] bool fd_enabled() const override { return inner_.fd_enabled(); }
  [[nodiscard]] std::string_view name() const override { return inner_.name(); }

  [[nodiscard]] std::size_t lines_written() const { return writer_.lines_written(); }
  // Lines that could not be written (full disk, ...): a log with gaps is reported, not hidden.
  [[nodiscard]] std::size_t write_failures() const { return failures_; }

 private:
  void log(hal::MonotonicTime t, const hal::CanFrame& frame);

  hal::CanBus& inner_;
  const BusClock& clock_;
  std::FILE* stream_;
  hal::CandumpWriter writer_;
  std::size_t failures_ = 0;
};

}  // namespace ilc::sim_node
