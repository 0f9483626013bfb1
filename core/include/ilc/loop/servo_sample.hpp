// The payload of a cycle record (cycle_record.hpp) of a servo loop: the
// sample the controller saw and what it commanded, plus the hardware's
// timestamps of the cycle. The update step and the hardware fill it in
// through their annotate(); the experiment writes its result files from
// these records after each trial, outside the loop.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "ilc/loop/loop_time.hpp"

namespace ilc::loop {

template <std::size_t N, std::size_t M>
struct ServoSample {
  std::int32_t sample = -1;       // k within the trial (update step)
  std::uint8_t status = 0;        // the controller's ilc::Status of the step (update step)
  std::uint8_t halted = 0;        // 1: the write held zero (the trial's last sample) (update step)
  std::uint8_t sync_counter = 0;  // the SYNC counter of the cycle, 0 = no bus (hardware)
  Nanos sync_sent = 0;            // when the cycle's SYNC was sent (hardware)
  Nanos last_reply_rx = 0;        // receive time of the cycle's last reply (hardware)
  std::array<double, N> features{};
  std::array<double, M> joints{};
  std::array<double, M> command{};
};

}  // namespace ilc::loop
