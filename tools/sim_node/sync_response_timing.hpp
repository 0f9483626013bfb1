// What the drives see of one control cycle: when SYNC(k) arrived and when the
// last of the six set-points computed for it arrived (receive timestamps: the
// kernel's SO_TIMESTAMP via hal on SocketCAN, the medium's time on a loopback
// bus). The difference is the round trip SYNC -> TPDOs -> controller -> RPDOs
// as the drives experience it; it must stay below the SYNC period.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ilc/hal/time.hpp"

namespace ilc::sim_node {

struct SyncResponse {
  std::uint8_t counter = 0;
  hal::Nanos sync_rx{};
  hal::Nanos last_setpoint_rx{};
  int setpoints = 0;  // set-points received for this SYNC (6 in a complete cycle)
};

// Writes "counter,setpoints,sync_to_last_setpoint_us" rows (complete cycles only
// carry a value; others leave it empty). Throws std::runtime_error if the file
// cannot be written.
void write_sync_responses_csv(const std::string& path, const std::vector<SyncResponse>& rows);

}  // namespace ilc::sim_node
