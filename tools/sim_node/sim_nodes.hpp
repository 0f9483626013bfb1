// The simulated cell on a CAN bus: the six joint drives (nodes 1..6), the camera
// (0x10) and the world's trial supervisor (0x11) around one sim::World, talking
// the dictionary of hal/include/ilc/hal/dictionary.hpp. ilc-sim runs it as a
// process on a SocketCAN interface; ilc-demo runs it in-process on a loopback
// bus (SimNodes::service() after every frame the master sends: single-threaded
// and deterministic); ilc-train --loopback runs it on a thread (run()).
//
// The cycle (docs/can.md), per SYNC(s) in the order the nodes act:
//   1. each drive: the set-point latched since SYNC(s-1) (computed for s-1)
//      takes effect (CANopen synchronous RPDO); without one it holds the last;
//   2. the world, while a trial runs, integrates one sample period tau with the
//      velocities the drives now command (not at the trial's first SYNC) - the
//      simulation runs that period at once, so
//   3. the TPDOs answering SYNC(s) report the state at its end: every drive's
//      feedback (position, velocity, statusword) and the camera's features.
// So sample k+1 is measured after u(k) was applied for tau: the in-process
// experiment's order, with the bus between controller and plant. With
// sim.transport = canopen the World itself holds the handed-over set-point for
// the next period (world.hpp), so u(k) acts over [k+1, k+2] on the bus exactly
// as on the direct plant; the nodes do the same in both cases.
#pragma once

#include <atomic>
#include <cstdint>
#include <vector>

#include "bus_clock.hpp"
#include "camera_node.hpp"
#include "drive_node.hpp"
#include "frame_sink.hpp"
#include "ilc/hal/can_bus.hpp"
#include "ilc/hal/dictionary.hpp"
#include "ilc/hal/can_filter.hpp"
#include "ilc/hal/heartbeat_monitor.hpp"
#include "ilc/sim/world.hpp"
#include "sync_response_timing.hpp"
#include "world_node.hpp"

namespace ilc::sim_node {

struct SimNodesOptions {
  hal::Nanos heartbeat_period = hal::dict::kHeartbeatPeriod;
  hal::Nanos master_heartbeat_timeout = hal::dict::kHeartbeatTimeout;
  hal::Nanos rpdo_timeout = hal::dict::kRpdoTimeout;
  bool camera_fd = false;      // camera as one CAN FD frame (needs an FD bus) instead of four classic TPDOs
  bool record_timing = false;  // keep a SyncResponse per SYNC (timing())
};

struct SimNodesCounters {
  std::uint64_t frames_received = 0;
  std::uint64_t frames_malformed = 0;  // a dictionary id whose payload does not decode
  std::uint64_t frames_ignored = 0;    // not addressed to these nodes
  std::uint64_t error_frames = 0;
  std::uint64_t syncs = 0;
  std::uint64_t nmt_commands = 0;
  std::uint64_t master_heartbeats = 0;
  std::uint64_t master_lost = 0;
  std::uint64_t emcy_sent = 0;
  std::uint64_t frames_sent = 0;
  std::uint64_t send_failures = 0;
  std::uint64_t receive_errors = 0;  // LinkDown, IoError, ... from the bus
};

// The acceptance filters of all nodes of the cell together (what the cell's one
// socket must receive): NMT, SYNC, the six drive RPDOs, trial control, master heartbeat.
std::vector<hal::CanFilter> cell_filters();

class SimNodes final : private FrameSink {
 public:
  // The world, bus and clock must outlive this object. Boots every node (the
  // boot-up messages go out at the first poll()/service()).
  SimNodes(sim::World& world, hal::CanBus& bus, BusClock& clock, SimNodesOptions options = {});

  // One received frame.
  void handle(const hal::ReceivedFrame& rx);
  // Timers at clock.now(): heartbeats, master heartbeat supervision, RPDO timeouts.
  void poll();
  // In-process peer: handles every frame queued on the bus (non-blocking), then poll().
  void service();
  // Process loop: receives with a timeout up to the next timer, handles, polls,
  // until `stop` is set (checked at least every 50 ms). Bus errors (link down,
  // ...) are counted and the loop goes on: the nodes recover with the bus.
  void run(const std::atomic<bool>& stop);

  [[nodiscard]] hal::Nanos next_timer() const;
  [[nodiscard]] const SimNodesCounters& counters() const { return counters_; }
  [[nodiscard]] const DriveNode& drive(std::size_t joint) const { return drives_[joint]; }
  [[nodiscard]] const CameraNode& camera() const { return camera_; }
  [[nodiscard]] const WorldNode& world_node() const { return world_node_; }
  [[nodiscard]] const std::vector<SyncResponse>& timing() const { return timing_; }
  // Every node's NMT state (for tests and the exit report).
  [[nodiscard]] bool all_operational() const;

 private:
  void emit(const hal::CanFrame& frame) override;
  void on_nmt(const hal::ReceivedFrame& rx);
  void on_sync(const hal::ReceivedFrame& rx);
  void on_master_heartbeat(const hal::ReceivedFrame& rx);
  void note_setpoint_timing(const hal::ReceivedFrame& rx);
  void watch_controller();
  template <typename F>
  void for_each_slave(F&& f);

  sim::World& world_;
  hal::CanBus& bus_;
  BusClock& clock_;
  SimNodesOptions options_;
  std::vector<DriveNode> drives_;
  CameraNode camera_;
  WorldNode world_node_;
  hal::HeartbeatMonitor master_monitor_;
  bool master_lost_ = false;  // reported lost, not heard since
  hal::ControllerState controller_state_ = hal::ControllerState::ErrorActive;
  std::uint64_t rx_dropped_seen_ = 0;
  std::vector<SyncResponse> timing_;
  SimNodesCounters counters_{};
};

}  // namespace ilc::sim_node
