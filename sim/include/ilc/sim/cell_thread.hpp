// The simulated cell on its own thread, on an endpoint of a real-time
// hal::LoopbackMedium: the "two threads" variant of the cell (ilc-train
// --loopback, tools/hil-bench, tests). Unlike InProcessCell nothing is
// lockstepped: the master's frames wake the cell's thread through the medium,
// as two processes on a vcan would, without the kernel. The thread runs the
// same SlaveCellLoop as ilc-sim (SYNC-driven cycle executor) until stop().
//
// Cameras: 1, or 2 for a world with a second camera (node 0x12 on the bus
// too, camera 1's features then camera 2's). Defined for those two
// (cell_thread.cpp).
#pragma once

#include <atomic>
#include <cstddef>
#include <memory>
#include <thread>
#include <vector>

#include "ilc/hal/loopback_bus.hpp"
#include "ilc/canopen/slave_cell_loop.hpp"
#include "ilc/sim/world.hpp"
#include "ilc/sim/world_plant.hpp"

namespace ilc::sim {

using hal::Nanos;

template <std::size_t Cameras>
class BasicCellThread {
 public:
  static constexpr std::size_t kCameras = Cameras;
  struct SteadyClock {  // the loopback medium's real-time clock (hal::monotonic_now)
    Nanos now() noexcept;
    bool sleep_until(Nanos t) noexcept;
  };
  using Loop = canopen::SlaveCellLoop<WorldPlant, SteadyClock, 1000, Cameras>;

  // Starts the thread at once. Throws sim::ConfigError for a bad world
  // configuration, and std::invalid_argument for one with another number of cameras.
  BasicCellThread(std::shared_ptr<hal::LoopbackMedium> medium, const WorldConfig& world_config,
                  const canopen::SlaveCellConfig& config = {});
  ~BasicCellThread();  // stops and joins the thread
  BasicCellThread(const BasicCellThread&) = delete;
  BasicCellThread& operator=(const BasicCellThread&) = delete;

  void stop();
  // Valid after stop(): the cell, and the drives' view of every cycle.
  [[nodiscard]] const typename Loop::Cell& cell() const { return loop_->cell(); }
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

using CellThread = BasicCellThread<1>;
using TwoCameraCellThread = BasicCellThread<2>;
extern template class BasicCellThread<1>;
extern template class BasicCellThread<2>;

}  // namespace ilc::sim
