// The simulated cell on its own thread, on an endpoint of a real-time
// hal::LoopbackMedium: the "two threads" variant of the cell (ilc-train
// --loopback, tools/hil-bench, tests). Unlike InProcessCell nothing is
// lockstepped: the master's frames wake the cell's thread through the medium,
// as two processes on a vcan would, without the kernel. The thread runs the
// same SlaveCellLoop as ilc-sim (SYNC-driven cycle executor) until stop().
#pragma once

#include <atomic>
#include <memory>
#include <thread>
#include <vector>

#include "ilc/hal/loopback_bus.hpp"
#include "ilc/canopen/slave_cell_loop.hpp"
#include "ilc/sim/world.hpp"
#include "ilc/sim/world_plant.hpp"

namespace ilc::sim {

using hal::Nanos;

class CellThread {
 public:
  struct SteadyClock {  // the loopback medium's real-time clock (hal::monotonic_now)
    Nanos now() noexcept;
    bool sleep_until(Nanos t) noexcept;
  };
  using Loop = canopen::SlaveCellLoop<WorldPlant, SteadyClock>;

  // Starts the thread at once. Throws sim::ConfigError for a bad world configuration.
  CellThread(std::shared_ptr<hal::LoopbackMedium> medium, const WorldConfig& world_config,
             const canopen::SlaveCellConfig& config = {});
  ~CellThread();  // stops and joins the thread
  CellThread(const CellThread&) = delete;
  CellThread& operator=(const CellThread&) = delete;

  void stop();
  // Valid after stop(): the cell, and the drives' view of every cycle.
  [[nodiscard]] const Loop::Cell& cell() const { return loop_->cell(); }
  [[nodiscard]] const Loop& loop() const { return *loop_; }
  [[nodiscard]] const std::vector<canopen::SlaveCellSample>& records() const { return records_; }

 private:
  struct Records;
  hal::LoopbackBus bus_;
  World world_;
  WorldPlant plant_;
  SteadyClock clock_;
  std::atomic<bool> stop_{false};
  std::unique_ptr<Loop> loop_;
  std::unique_ptr<Records> ring_;
  std::vector<canopen::SlaveCellSample> records_;
  std::thread thread_;
};

}  // namespace ilc::sim
