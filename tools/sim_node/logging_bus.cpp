#include "logging_bus.hpp"

namespace ilc::sim_node {

LoggingBus::LoggingBus(hal::CanBus& inner, const BusClock& clock, std::FILE* stream, std::string interface)
    : inner_(inner), clock_(clock), stream_(stream), writer_(stream, interface) {}

void LoggingBus::log(hal::MonotonicTime t, const hal::CanFrame& frame) {
  if (stream_ == nullptr) return;
  if (!writer_.write(clock_.wall_time(t), frame)) ++failures_;
}

hal::Status LoggingBus::send(const hal::CanFrame& frame) {
  const hal::MonotonicTime t = clock_.now();
  const hal::Status s = inner_.send(frame);
  if (s == hal::Status::Ok) log(t, frame);
  return s;
}

hal::Status LoggingBus::receive(hal::ReceivedFrame& out, hal::Duration timeout) {
  const hal::Status s = inner_.receive(out, timeout);
  if (s == hal::Status::Ok || s == hal::Status::ErrorFrame || s == hal::Status::BusOff) log(out.timestamp, out.frame);
  return s;
}

}  // namespace ilc::sim_node
