#include "ilc/hal/logging_bus.hpp"

#include "ilc/hal/clock.hpp"

namespace ilc::hal {

void LoggingBus::log(Nanos monotonic, const CanFrame& frame) {
  // A line that cannot be written is counted by the writer (lines_lost()) and
  // reported by the program at the end: a log with gaps is reported, not hidden.
  if (writer_ != nullptr) (void)writer_->write(add_saturating(monotonic, offset_), frame);
}

Status LoggingBus::send(const CanFrame& frame) {
  const Nanos t = monotonic_now();
  const Status s = inner_.send(frame);
  if (s == Status::kOk) log(t, frame);
  return s;
}

Status LoggingBus::receive(ReceivedFrame& out, Nanos timeout) {
  const Status s = inner_.receive(out, timeout);
  if (s == Status::kOk || s == Status::kErrorFrame || s == Status::kBusOff) log(out.timestamp, out.frame);
  return s;
}

}  // namespace ilc::hal
