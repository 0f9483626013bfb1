#include "ilc/hal/error_frame.hpp"

#include "ilc/hal/bus_statistics.hpp"

namespace ilc::hal {

std::string_view error_class_name(std::size_t bit_index) {
  constexpr std::array<std::string_view, error_class::kCount> names{
      "tx-timeout", "lost-arbitration", "controller-problem", "protocol-violation", "transceiver-status",
      "no-acknowledgement-on-tx", "bus-off", "bus-error", "restarted-after-bus-off", "error-counter"};
  return bit_index < names.size() ? names[bit_index] : std::string_view("unknown");
}

Result<ErrorFrameInfo, Status> classify_error_frame(const CanFrame& frame) {
  if (!frame.is_error()) return Status::kInvalidFrame;
  ErrorFrameInfo info;
  info.classes = frame.id();
  auto byte = [&frame](std::size_t i) -> std::uint8_t { return i < frame.size() ? frame[i] : 0; };

  if (info.has(error_class::kLostArbitration)) info.lost_arbitration_bit = byte(0);
  if (info.has(error_class::kProtocol)) {
    info.protocol_type = byte(2);
    info.protocol_location = byte(3);
  }
  if (info.has(error_class::kTransceiver)) info.transceiver = byte(4);
  if (info.has(error_class::kCounters)) {
    info.has_counters = true;
    info.tx_error_count = byte(6);
    info.rx_error_count = byte(7);
  }

  bool ctrl_state_known = false;
  ControllerState ctrl_state = ControllerState::ErrorActive;
  if (info.has(error_class::kController)) {
    const std::uint8_t f = byte(1);
    info.controller_flags = f;
    info.rx_overflow = (f & controller_problem::kRxOverflow) != 0;
    info.tx_overflow = (f & controller_problem::kTxOverflow) != 0;
    if ((f & (controller_problem::kRxPassive | controller_problem::kTxPassive)) != 0) {
      ctrl_state = ControllerState::ErrorPassive;
      ctrl_state_known = true;
    } else if ((f & (controller_problem::kRxWarning | controller_problem::kTxWarning)) != 0) {
      ctrl_state = ControllerState::ErrorWarning;
      ctrl_state_known = true;
    } else if ((f & controller_problem::kActive) != 0) {
      ctrl_state = ControllerState::ErrorActive;
      ctrl_state_known = true;
    }
  }

  if (info.has(error_class::kBusOff)) {
    info.has_state = true;
    info.state = ControllerState::BusOff;
  } else if (info.has(error_class::kRestarted)) {
    info.has_state = true;
    info.state = ControllerState::ErrorActive;
  } else if (ctrl_state_known) {
    info.has_state = true;
    info.state = ctrl_state;
  } else if (info.has_counters) {
    const std::uint8_t worst = info.tx_error_count > info.rx_error_count ? info.tx_error_count : info.rx_error_count;
    info.has_state = true;
    info.state = worst >= kErrorPassiveLimit   ? ControllerState::ErrorPassive
                 : worst >= kErrorWarningLimit ? ControllerState::ErrorWarning
                                               : ControllerState::ErrorActive;
  }
  return info;
}

Status account_error_frame(const CanFrame& frame, BusStatistics& stats, ControllerState& state) {
  const auto info = classify_error_frame(frame);
  if (!info.ok()) return Status::kInvalidFrame;
  const ErrorFrameInfo& e = info.value();
  ++stats.error_frames;
  for (std::size_t bit = 0; bit < error_class::kCount; ++bit) {
    if ((e.classes >> bit) & 1U) ++stats.error_frames_by_class[bit];
  }
  if (e.has(error_class::kRestarted)) ++stats.restarts;
  if (e.has_state) state = e.state;
  if (e.has(error_class::kBusOff)) {
    ++stats.bus_off_events;
    return Status::kBusOff;
  }
  return Status::kErrorFrame;
}

}  // namespace ilc::hal
