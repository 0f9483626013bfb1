#include "logging_bus.hpp"

namespace ilc::sim_node {

LoggingBus::LoggingBus(hal::CanBus& inner, const BusClock& clock, hal::CandumpWriter* writer)
    : inner_(inner), clock_(clock), writer_(writer) {}

void LoggingBus::log(hal::Nanos t, const hal::CanFrame& frame) {
  // A line that cannot be written is counted by the writer (lines_lost()) and
  // reported by the program at the end: a log with gaps is reported, not hidden.
  if (writer_ != nullptr) (void)writer_->write(clock_.wall_time(t), frame);
}

hal::Status LoggingBus::send(const hal::CanFrame& frame) {
  const hal::Nanos t = clock_.now();
  const hal::Status s = inner_.send(frame);
  if (s == hal::Status::kOk) log(t, frame);
  return s;
}

hal::Status LoggingBus::receive(hal::ReceivedFrame& out, hal::Nanos timeout) {
  const hal::Status s = inner_.receive(out, timeout);
  if (s == hal::Status::kOk || s == hal::Status::kErrorFrame || s == hal::Status::kBusOff) log(out.timestamp, out.frame);
  return s;
}

}  // namespace ilc::sim_node
