// Counters every CanBus backend keeps. Plain values, copied out by statistics().
#pragma once

#include <array>
#include <cstdint>

#include "ilc/hal/error_frame.hpp"
#include "ilc/hal/status.hpp"

namespace ilc::hal {

struct BusStatistics {
  std::uint64_t tx_frames = 0;          // frames handed to the bus successfully
  std::uint64_t tx_retries = 0;         // attempts repeated after ENOBUFS / EAGAIN
  std::uint64_t tx_failures = 0;        // send() calls that returned anything but Ok
  std::uint64_t rx_frames = 0;          // data/remote frames delivered by receive()
  std::uint64_t rx_dropped = 0;         // lost before the application read them (queue overflow, SO_RXQ_OVFL)
  std::uint64_t rx_invalid = 0;         // reads of the wrong size / malformed frames discarded
  std::uint64_t rx_missing_timestamp = 0;  // frames without a kernel timestamp (stamped on receipt)
  std::uint64_t error_frames = 0;       // error frames received (any class)
  std::array<std::uint64_t, error_class::kCount> error_frames_by_class{};  // indexed by class bit
  std::uint64_t bus_off_events = 0;     // bus-off error frames received
  std::uint64_t restarts = 0;           // "controller restarted" error frames received
  std::uint64_t link_down_events = 0;   // transitions to link down (ENETDOWN / ENODEV) observed
  std::uint64_t rebinds = 0;            // SocketCAN: socket re-created after the interface changed
};

// Counts an error frame into the statistics and updates the tracked controller
// state. Returns the receive() status for it: BusOff for a bus-off class frame,
// ErrorFrame otherwise. Shared by all backends so they classify identically.
Status account_error_frame(const CanFrame& frame, BusStatistics& stats, ControllerState& state);

}  // namespace ilc::hal
