// A CanBus decorator that writes every frame this node sends (successfully) and
// receives to a candump log (can-utils `candump -L` format, hal's CandumpWriter),
// so a process can record exactly the traffic it saw. Received frames carry their
// receive timestamp (kernel SO_TIMESTAMP via hal, or the loopback medium's time),
// sent frames the time of the send, both mapped to the wall clock by the node's
// BusClock. Several LoggingBus (threads) may share one writer: it orders
// the lines and hands the file whole records only (hal/candump_format.hpp).
#pragma once

#include "bus_clock.hpp"
#include "ilc/hal/can_bus.hpp"
#include "ilc/hal/candump_format.hpp"

namespace ilc::sim_node {

class LoggingBus final : public hal::CanBus {
 public:
  // `writer` stays owned by the caller (it names the interface on each line);
  // a null writer logs nothing.
  LoggingBus(hal::CanBus& inner, const BusClock& clock, hal::CandumpWriter* writer);

  hal::Status send(const hal::CanFrame& frame) override;
  hal::Status receive(hal::ReceivedFrame& out, hal::Nanos timeout) override;
  [[nodiscard]] hal::BusStatistics statistics() const override { return inner_.statistics(); }
  [[nodiscard]] hal::ControllerState controller_state() const override { return inner_.controller_state(); }
  [[nodiscard]] bool fd_enabled() const override { return inner_.fd_enabled(); }
  [[nodiscard]] std::string_view name() const override { return inner_.name(); }

 private:
  void log(hal::Nanos t, const hal::CanFrame& frame);

  hal::CanBus& inner_;
  const BusClock& clock_;
  hal::CandumpWriter* writer_;
};

}  // namespace ilc::sim_node
