// The simulated nodes on their own thread, on an endpoint of a real-time
// hal::LoopbackMedium: the "two threads" variant of the cell (ilc-train
// --loopback, tools/hil-bench). Unlike InProcessCell nothing is lockstepped:
// the master's frames wake the node thread through the medium, exactly like
// two processes on a vcan, but without the kernel.
#pragma once

#include <atomic>
#include <memory>
#include <thread>

#include "bus_clock.hpp"
#include "ilc/hal/loopback_bus.hpp"
#include "ilc/sim/world.hpp"
#include "sim_nodes.hpp"

namespace ilc::train {

class ThreadedSim {
 public:
  // Starts the node thread at once. Throws sim::ConfigError for a bad world configuration.
  ThreadedSim(std::shared_ptr<hal::LoopbackMedium> medium, const sim::WorldConfig& world_config,
              sim_node::SimNodesOptions options = {});
  ~ThreadedSim();  // stops and joins the thread
  ThreadedSim(const ThreadedSim&) = delete;
  ThreadedSim& operator=(const ThreadedSim&) = delete;

  void stop();
  // Valid after stop().
  [[nodiscard]] const sim_node::SimNodes& nodes() const { return nodes_; }

 private:
  sim_node::SystemBusClock clock_;
  hal::LoopbackBus bus_;
  sim::World world_;
  sim_node::SimNodes nodes_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace ilc::train
