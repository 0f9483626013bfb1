// Per-cycle timing of the bus plant, the raw data of tools/hil-bench:
//   deadline        the absolute SYNC deadline (period > 0), else the send time
//   sync_sent       just before SYNC(k) was handed to the bus
//   last_reply_rx   receive timestamp of the last TPDO of cycle k (kernel
//                   SO_TIMESTAMP on SocketCAN, medium time on a loopback bus)
//   replies_done    when the plant had all of them (user space)
//   apply_start/end the runner handed u(k) to the plant / the six RPDOs were sent
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ilc/hal/time.hpp"

namespace ilc::train {

struct CycleTiming {
  int trial = 0;   // 0-based trial index of the plant
  int sample = 0;  // k within the trial
  std::uint8_t counter = 0;
  bool complete = false;  // every reply arrived
  bool applied = false;   // set-points were sent for this cycle (not the trial's last sample)
  hal::Nanos deadline{};
  hal::Nanos sync_sent{};
  hal::Nanos last_reply_rx{};
  hal::Nanos replies_done{};
  hal::Nanos apply_start{};
  hal::Nanos apply_end{};
};

// CSV with one row per cycle and the derived figures in microseconds:
//   trial,sample,counter,complete,sync_to_replies_us,sync_to_replies_user_us,
//   compute_us,rpdo_send_us,sync_to_setpoints_us,sync_lateness_us,sync_period_jitter_us
// Figures that do not apply to a row (no set-points, lockstep lateness, the first
// SYNC of a trial for the period) are left empty. Throws std::runtime_error.
void write_cycle_timing_csv(const std::string& path, const std::vector<CycleTiming>& cycles, hal::Nanos period);

}  // namespace ilc::train
