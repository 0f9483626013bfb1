// experiment::TrialPlant over a CAN bus: the controller's side of the cycle of
// docs/can.md, speaking the dictionary of hal/include/ilc/hal/dictionary.hpp to
// the drives (1..6), the camera (0x10) and the world supervisor (0x11).
//
//   start_network()  waits for every node's heartbeat, NMT reset node, waits for
//                    the boot-ups, NMT start, waits until all report Operational
//   reset_trial(i)   TrialControl{i, ResetWorld} -> TrialStatus{i, Ready}, then
//                    {i, StartTrial} -> {i, Running} (each retried on timeout)
//   sample()         [period > 0: waits for the absolute deadline] SYNC(c), then
//                    collects the six drive TPDOs and the camera's points that
//                    answer c; replies to another SYNC are rejected and counted;
//                    a missing reply after reply_timeout -> ok = false, reason in
//                    last_error()
//   apply(u)         six RPDO set-points computed for c (enable; the first of a
//                    trial also trial reset + fault reset); all encoded before any
//                    is sent, so an unencodable u (NaN) sends nothing; beyond
//                    +-32 rad/s saturated and counted (see saturate_setpoints)
//   stop()           zero-velocity halt set-points for c, TrialControl StopTrial
//   stop_network()   NMT enter pre-operational (drives stop supervising us)
// Throughout it produces the master heartbeat (0x77F; or a HeartbeatThread does),
// supervises every node's heartbeat, restarts a node that rebooted (boot-up
// seen) and counts EMCYs.
//
// Single-threaded. With a BusPeer (in-process nodes) it services the peer after
// every send and while waiting, and never blocks: deterministic with a manual clock.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "bus_clock.hpp"
#include "bus_peer.hpp"
#include "cycle_timing.hpp"
#include "ilc/hal/camera_feature_assembler.hpp"
#include "ilc/hal/can_bus.hpp"
#include "ilc/hal/dictionary.hpp"
#include "ilc/hal/drive_setpoint_codec.hpp"
#include "ilc/hal/emcy_codec.hpp"
#include "ilc/hal/heartbeat_monitor.hpp"
#include "ilc/hal/nmt_codec.hpp"
#include "ilc/hal/nmt_state_tracker.hpp"
#include "ilc/hal/sync_counter.hpp"
#include "ilc/hal/trial_codec.hpp"
#include "trial_plant.hpp"

namespace ilc::train {

struct BusPlantOptions {
  hal::Nanos period = hal::Nanos{0};  // 0 = lockstep: next SYNC as soon as the cycle completes
  hal::Nanos reply_timeout = hal::milliseconds(200);  // SYNC -> all TPDOs
  hal::Nanos ack_timeout = hal::milliseconds(200);    // trial control / NMT answers, per attempt
  int ack_attempts = 3;
  hal::Nanos bringup_timeout = hal::seconds(10);  // first heartbeat of every node
  hal::Nanos heartbeat_period = hal::dict::kHeartbeatPeriod;
  hal::Nanos node_heartbeat_timeout = hal::dict::kHeartbeatTimeout;
  bool record_timing = false;  // keep a CycleTiming per SYNC (timing())
  // The plant sends the master heartbeat itself whenever it is called or waits
  // (single-threaded, deterministic: the in-process cell). false: a
  // HeartbeatThread does it (ilc-train), so the control thread's pauses between
  // plant calls cannot make the drives stop.
  bool send_heartbeat = true;
  // A finite set-point beyond the dictionary's +-32 rad/s is sent as +-32 rad/s
  // (counted in setpoints_saturated) instead of being refused. The drives' own
  // velocity limits (2-3 rad/s) are far below, so the motion is exactly what the
  // drive would do with the unclipped value - as in the in-process experiment,
  // where the drive model clamps. false: such a u makes apply() fail.
  bool saturate_setpoints = true;
};

struct BusPlantCounters {
  std::uint64_t syncs_sent = 0;
  std::uint64_t cycles_complete = 0;
  std::uint64_t reply_timeouts = 0;      // a SYNC whose replies did not all arrive
  std::uint64_t stale_replies = 0;       // PDO answering another SYNC / trial status of another request
  std::uint64_t duplicate_replies = 0;   // a second TPDO of one node for the same SYNC
  std::uint64_t malformed_frames = 0;    // a dictionary id that does not decode
  std::uint64_t unexpected_frames = 0;   // not a message the master consumes
  std::uint64_t error_frames = 0;
  std::uint64_t receive_errors = 0;      // LinkDown, IoError, ...
  std::uint64_t send_failures = 0;
  std::uint64_t setpoints_sent = 0;
  std::uint64_t setpoints_rejected = 0;  // apply() with a u the codec cannot carry
  std::uint64_t setpoints_saturated = 0; // components sent at +-32 rad/s (saturate_setpoints)
  std::uint64_t ack_retries = 0;
  std::uint64_t ack_timeouts = 0;
  std::uint64_t heartbeats_sent = 0;
  std::uint64_t nodes_lost = 0;          // a node's heartbeat went overdue
  std::uint64_t nodes_restarted = 0;     // a node rebooted and was started again
  std::uint64_t emcy_received = 0;
  std::uint64_t deadline_overruns = 0;   // period > 0: a SYNC went out more than one period late
};

class BusPlant final : public experiment::TrialPlant {
 public:
  // bus, clock and peer must outlive the plant; peer may be null (a real bus).
  BusPlant(hal::CanBus& bus, sim_node::BusClock& clock, BusPlantOptions options = {}, BusPeer* peer = nullptr);

  // Brings every node to Operational. False with last_error() on failure.
  bool start_network();
  void stop_network();

  bool reset_trial(int trial) override;
  experiment::PlantSample sample() override;
  bool apply(const experiment::Joints& u) override;
  void stop() override;

  // Keeps the master's duties (heartbeat, supervision) going while the caller is busy elsewhere.
  void idle_for(hal::Nanos d);

  [[nodiscard]] const std::string& last_error() const { return last_error_; }
  void clear_error() { last_error_.clear(); }
  [[nodiscard]] const BusPlantCounters& counters() const { return counters_; }
  [[nodiscard]] const std::vector<CycleTiming>& timing() const { return timing_; }
  [[nodiscard]] const BusPlantOptions& options() const { return options_; }
  [[nodiscard]] const std::vector<hal::Emcy>& emcys() const { return emcys_; }
  [[nodiscard]] hal::SyncCounter last_sync() const { return counter_; }

 private:
  bool send(const hal::CanFrame& frame);
  void after_send();
  // Next frame before `deadline` (Timeout otherwise); runs the background duties meanwhile.
  hal::Status wait_frame(hal::ReceivedFrame& rx, hal::Nanos deadline);
  void wait_until(hal::Nanos deadline);
  // The master's heartbeat, when due.
  void background();
  // Node heartbeat supervision as of `at`: the receive time of the newest frame
  // read (frames arrive in order, so every heartbeat sent before it has been
  // seen), or the clock when the queue was just found empty. A stall of ours
  // with heartbeats still queued is therefore not mistaken for lost nodes.
  void supervise(hal::Nanos at);
  // Heartbeats, EMCY, error frames, late trial status: everything outside the current exchange.
  void handle_other(const hal::ReceivedFrame& rx);
  bool request_trial_state(const hal::TrialControl& control, hal::dict::TrialState expected);
  bool send_nmt(hal::dict::NmtCommand command, std::uint8_t node);
  bool wait_nodes(const char* what, hal::Nanos timeout, bool (BusPlant::*done)() const);
  bool all_heard() const;
  bool all_booted() const;
  bool all_operational() const;
  bool send_setpoints(const experiment::Joints& u, hal::DriveControl control);
  void fail(std::string message);

  hal::CanBus& bus_;
  sim_node::BusClock& clock_;
  BusPlantOptions options_;
  BusPeer* peer_;

  hal::NmtStateTracker tracker_;
  hal::HeartbeatMonitor monitor_;
  hal::NodeSet heard_;
  hal::NodeSet booted_;
  bool network_started_ = false;
  hal::Nanos next_heartbeat_{hal::kDawn};
  bool boot_up_sent_ = false;

  // the current trial and cycle
  int trial_ = -1;
  int sample_index_ = 0;
  bool trial_running_ = false;
  bool have_sync_ = false;       // a SYNC went out in this trial (set-points may refer to it)
  bool first_setpoint_ = true;
  hal::SyncCounter counter_;      // the SYNC of the current cycle
  hal::SyncCounter next_counter_;
  hal::Nanos grid_start_{};
  hal::CameraFeatureAssembler camera_;

  std::string last_error_;
  BusPlantCounters counters_{};
  std::vector<CycleTiming> timing_;
  std::vector<hal::Emcy> emcys_;
};

}  // namespace ilc::train
