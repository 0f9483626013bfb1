// A CanBus decorator that writes every frame a node sends (successfully) and
// receives to a candump log (can-utils `candump -L` format, CandumpWriter),
// so a process records exactly the traffic it saw. Received frames carry
// their receive timestamp (kernel SO_TIMESTAMP via SocketCanBus, or the
// loopback medium's time), sent frames the time of the send; both are on the
// monotonic clock and are shifted to the wall clock by one offset taken at
// construction, so a wall-clock step during a run does not reorder the lines.
// Several LoggingBus (threads) may share one writer: it orders the lines and
// hands the file whole records only (candump_format.hpp).
#pragma once

#include "ilc/hal/can_bus.hpp"
#include "ilc/hal/candump_format.hpp"

namespace ilc::hal {

class LoggingBus final : public CanBus {
 public:
  // `writer` stays owned by the caller; a null writer logs nothing.
  // realtime_minus_monotonic: the offset of the two clocks (wall_clock_offset()).
  LoggingBus(CanBus& inner, CandumpWriter* writer, Nanos realtime_minus_monotonic) noexcept
      : inner_(inner), writer_(writer), offset_(realtime_minus_monotonic) {}

  Status send(const CanFrame& frame) override;
  Status receive(ReceivedFrame& out, Nanos timeout) override;
  [[nodiscard]] BusStatistics statistics() const override { return inner_.statistics(); }
  [[nodiscard]] ControllerState controller_state() const override { return inner_.controller_state(); }
  [[nodiscard]] bool fd_enabled() const override { return inner_.fd_enabled(); }
  [[nodiscard]] std::string_view name() const override { return inner_.name(); }

 private:
  void log(Nanos monotonic, const CanFrame& frame);

  CanBus& inner_;
  CandumpWriter* writer_;
  Nanos offset_;
};

}  // namespace ilc::hal
