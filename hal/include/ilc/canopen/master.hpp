// The CANopen master of the cell, made of non-blocking state machines in the
// style of CANopenNode: nothing here waits. The owner calls process(now) from
// its loop (it reads every frame queued on the bus without waiting, dispatches
// it, and runs the timers due at `now`) and waits on the bus itself until the
// returned instant or until a frame arrives. Parts:
//
//   NMT master        bring_up(): every slave's heartbeat (the cell may start
//                     after the master), NMT reset node to all and every
//                     boot-up (a known state), NMT start and every slave
//                     reporting Operational; start_network() after a safe stop;
//                     enter_pre_operational(). A slave that reboots while
//                     operational (boot-up seen) is counted and started again.
//   SYNC producer     send_sync(): the next counter 1..240 (wrapping to 1).
//   heartbeat         producer (0x77F: one boot-up message, then Operational
//                     (5) every period) and consumer of every slave (from the
//                     moment the network is operational; supervision is judged
//                     at `now` after the queue was read empty, so heartbeats
//                     still queued after a stall of the owner are not taken for
//                     lost nodes).
//   EMCY consumer     emcy_consumer.hpp.
//   PDO collection    pdo_collector.hpp, for the cycle of the last SYNC; a PDO
//                     of another SYNC (in the standard layout: received
//                     outside the SYNC's window), a duplicate or a malformed
//                     one is counted and dropped.
//   RPDO producer     send_setpoints(): all six encoded before any is sent, so
//                     a set-point that cannot be carried (NaN) sends nothing.
//   trial control     request_trial(): TrialControl to the world node and its
//                     TrialStatus acknowledgement, retried (simulator only:
//                     a real cell has no world node).
//   SDO client        sdo_request_queue.hpp: one transfer per node at a time,
//                     the nodes in parallel, a bounded queue of requests that
//                     the owner may use too (submit_sdo()). The boot
//                     configuration (boot_configuration.hpp): after every
//                     boot-up of the reset and before NMT start, each node runs
//                     its steps in turn while the other nodes run theirs (a
//                     timeout is retried ack_attempts times); a slave that
//                     reboots while operational is configured again before it
//                     is started.
//   PDO layout        the project's (counter in every PDO) or CiA 402's
//                     (pdo_layout.hpp): the set-points are encoded, the
//                     feedback decoded, for the one configured; with the
//                     standard layout enable_drives() runs the CiA 402 enable
//                     sequence over SDO (fault reset, shutdown, switch on,
//                     enable operation, then the statusword checked), every
//                     drive its own, in parallel.
//
// Fixed storage, no allocation, no exceptions, no text: what went wrong is a
// Fault (fault.hpp), the first since clear_fault(), and counters.
#pragma once

#include <array>
#include <cstdint>

#include "ilc/canopen/boot_configuration.hpp"
#include "ilc/canopen/emcy_consumer.hpp"
#include "ilc/canopen/fault.hpp"
#include "ilc/canopen/heartbeat_consumer.hpp"
#include "ilc/canopen/heartbeat_producer.hpp"
#include "ilc/canopen/node_set.hpp"
#include "ilc/canopen/pdo_collector.hpp"
#include "ilc/canopen/pdo_layout.hpp"
#include "ilc/canopen/sdo_request_queue.hpp"
#include "ilc/canopen/transmitter.hpp"
#include "ilc/hal/can_bus.hpp"
#include "ilc/hal/cia402_pdo_codec.hpp"
#include "ilc/hal/dictionary.hpp"
#include "ilc/hal/drive_setpoint_codec.hpp"
#include "ilc/hal/nmt_codec.hpp"
#include "ilc/hal/sync_counter.hpp"
#include "ilc/hal/trial_codec.hpp"

namespace ilc::canopen {

struct MasterConfig {
  static constexpr std::size_t kMaxSlaves = 16;
  std::array<std::uint8_t, kMaxSlaves> slaves{};
  std::uint8_t slave_count = 0;
  Nanos heartbeat_period = hal::dict::kHeartbeatPeriod;         // the master's own heartbeat
  Nanos slave_heartbeat_timeout = hal::dict::kHeartbeatTimeout;  // consumer time of every slave
  Nanos bringup_timeout = hal::seconds(10);                     // first heartbeat of every slave
  Nanos ack_timeout = hal::milliseconds(200);                   // NMT and trial-control answers, per attempt
  int ack_attempts = 3;
  bool produce_heartbeat = true;
  // SDO steps between the reset and the start (empty: none).
  BootConfiguration boot{};
  // The drives' PDO layout (the boot configuration maps the standard one).
  PdoLayout layout = PdoLayout::kProject;
  // Standard layout: each drive's units (joint j at j; the default: the
  // project's 1e-6 rad and 1e-6 rad/s, exactly as in the project layout).
  std::array<hal::Cia402Units, hal::dict::kDriveCount> units{};
  // Standard layout: the synchronous window after each SYNC (CiA 301 0x1007
  // on the master's side): a drive TPDO received later (or before the SYNC) is
  // not that SYNC's and is rejected, and the cycle fails when a drive has not
  // answered within it. 0: the window is the reply budget.
  Nanos sync_window = 0;
  // The cameras whose points every SYNC's collection needs (pdo_collector.hpp):
  // 1 (node 0x10) or 2 (also 0x12). The slaves list names the nodes the master
  // brings up and supervises; cell() keeps the two consistent.
  std::uint8_t cameras = 1;

  // The experiment's cell: drives 1..6 and the camera 0x10 (and with
  // `cameras` = 2 the second camera 0x12), plus the world node 0x11 when the
  // simulator's trial supervisor is used. Slaves in that order.
  static constexpr MasterConfig cell(bool with_world_node, std::size_t cameras = 1) noexcept {
    MasterConfig c;
    for (std::uint8_t d = hal::dict::kFirstDriveNode; d <= hal::dict::kLastDriveNode; ++d) c.slaves[c.slave_count++] = d;
    c.slaves[c.slave_count++] = hal::dict::kCameraNode;
    if (cameras >= 2) {
      c.slaves[c.slave_count++] = hal::dict::kCamera2Node;
      c.cameras = 2;
    }
    if (with_world_node) c.slaves[c.slave_count++] = hal::dict::kWorldNode;
    return c;
  }
};

enum class NetworkState : std::uint8_t {
  kDown,                  // nothing done yet
  kWaitingForHeartbeats,  // bring-up: until every slave has been heard
  kResetting,             // NMT reset node sent: until every slave's boot-up
  kConfiguring,           // the boot configuration's SDO steps: each node's in order, the nodes in parallel
  kStarting,              // NMT start sent: until every slave reports Operational
  kOperational,           // supervised; PDOs flow
  kPreOperational,        // after enter_pre_operational() (a safe stop or the end)
  kFailed,                // a bring-up, reset or start step timed out, or a boot step failed (fault() says which)
};

enum class RequestState : std::uint8_t { kIdle, kPending, kDone, kFailed };

struct MasterCounters {
  std::uint64_t syncs_sent = 0;
  std::uint64_t stale_replies = 0;       // PDO answering another SYNC / a trial status of another request
  std::uint64_t replies_outside_window = 0;  // standard layout: a drive TPDO received outside its SYNC's window
  std::uint64_t duplicate_replies = 0;   // a second TPDO of one node for the same SYNC
  std::uint64_t malformed_frames = 0;    // a dictionary id that does not decode
  std::uint64_t unexpected_frames = 0;   // not a message the master consumes
  std::uint64_t error_frames = 0;
  std::uint64_t receive_errors = 0;      // LinkDown, IoError, ...
  std::uint64_t send_failures = 0;
  std::uint64_t setpoints_sent = 0;
  std::uint64_t setpoints_rejected = 0;  // a velocity the codec cannot carry: nothing sent
  std::uint64_t setpoints_saturated = 0; // components sent at +-32 rad/s
  std::uint64_t ack_retries = 0;
  std::uint64_t ack_timeouts = 0;
  std::uint64_t heartbeats_sent = 0;
  std::uint64_t nodes_lost = 0;
  std::uint64_t nodes_restarted = 0;
  std::uint64_t emcy_received = 0;
  std::uint64_t faults = 0;              // every fault raised (the first is kept in fault())
  std::uint64_t boot_steps = 0;          // SDO steps completed (boot configuration and enable sequences)
  std::uint64_t nodes_reconfigured = 0;  // rebooted slaves configured again before their start
};

class Master {
 public:
  Master(hal::CanBus& bus, const MasterConfig& config) noexcept;

  // Reads what is queued, dispatches it, runs the timers due at `now`.
  // Returns the next instant the master has something to do (kNever if none).
  Nanos process(Nanos now) noexcept;
  // One received frame (process() calls it; an owner that waits with
  // receive() hands the frame it got here).
  void on_frame(const hal::ReceivedFrame& rx) noexcept;
  // A receive() status other than kOk / kWouldBlock / kTimeout.
  void on_receive_status(hal::Status s) noexcept;

  // NMT.
  void bring_up(Nanos now) noexcept;
  void start_network(Nanos now) noexcept;
  void enter_pre_operational(Nanos now) noexcept;
  [[nodiscard]] NetworkState network_state() const noexcept { return state_; }
  [[nodiscard]] bool operational() const noexcept { return state_ == NetworkState::kOperational; }
  [[nodiscard]] bool network_busy() const noexcept {
    return state_ == NetworkState::kWaitingForHeartbeats || state_ == NetworkState::kResetting ||
           state_ == NetworkState::kConfiguring || state_ == NetworkState::kStarting;
  }

  // SYNC and the PDOs of its cycle.
  bool send_sync(Nanos now) noexcept;
  [[nodiscard]] const PdoCollector& collector() const noexcept { return collector_; }
  void end_collection() noexcept { collector_.end(); }
  // Six RPDO set-points computed for the last SYNC. A finite velocity beyond
  // +-32 rad/s is sent as +-32 rad/s when `saturate` (counted), refused
  // otherwise; a non-finite one is refused. Refused: nothing is sent.
  bool send_setpoints(const std::array<double, hal::dict::kDriveCount>& velocity, hal::DriveControl control,
                      bool saturate) noexcept;
  [[nodiscard]] hal::SyncCounter last_sync() const noexcept { return counter_; }
  [[nodiscard]] bool sync_sent() const noexcept { return have_sync_; }

  // The CiA 402 enable sequence of every drive over SDO (standard layout): per
  // drive controlword 0x0000, 0x0080 (a fault reset on its rising edge), 0x0006,
  // 0x0007, 0x000F, then the statusword must show Operation enabled; the drives
  // in parallel. Only while operational; kDone, or kFailed with the fault (node,
  // object, abort or value) of the first drive that failed.
  // `drive` 0: every drive; else that drive alone (a rebooted one, after its reconfiguration).
  void enable_drives(Nanos now, std::uint8_t drive = 0) noexcept;
  [[nodiscard]] RequestState drive_enable() const noexcept { return enable_state_; }

  // The owner's own SDO requests (reading a drive's 0x1003 error history, say),
  // queued with the master's: kFull when the queue has no room (nothing queued).
  // The ticket's state and result are in sdo(); release_sdo() frees its slot.
  SdoQueueStatus submit_sdo(const SdoRequest& request, Nanos now, SdoRequestQueue::Ticket& ticket) noexcept {
    return sdo_.submit(request, now, tx_, ticket);
  }
  void release_sdo(SdoRequestQueue::Ticket ticket) noexcept { sdo_.release(ticket, tx_); }

  // Trial control with the world node (simulator only).
  void request_trial(std::uint16_t index, hal::dict::TrialCommand command, hal::dict::TrialState expected,
                     Nanos now) noexcept;
  [[nodiscard]] RequestState trial_request() const noexcept { return trial_.state; }

  [[nodiscard]] const Fault& fault() const noexcept { return fault_; }
  void clear_fault() noexcept { fault_ = Fault{}; }
  void raise(const Fault& f) noexcept;
  [[nodiscard]] const MasterCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const EmcyConsumer& emcys() const noexcept { return emcys_; }
  [[nodiscard]] const HeartbeatConsumer& heartbeats() const noexcept { return consumer_; }
  [[nodiscard]] const SdoRequestQueue& sdo() const noexcept { return sdo_; }
  // The slaves whose heartbeat is overdue (lost, not heard since); empty
  // outside Operational, where no heartbeat is supervised.
  [[nodiscard]] NodeSet lost_slaves() const noexcept;
  [[nodiscard]] const MasterConfig& config() const noexcept { return config_; }
  [[nodiscard]] bool manages(std::uint8_t node) const noexcept;
  Transmitter& transmitter() noexcept { return tx_; }

 private:
  // The list of SDO steps a slave is working through.
  enum class Program : std::uint8_t {
    kNone,
    kBoot,         // its steps of the boot configuration, at bring-up
    kReconfigure,  // the same after it rebooted while operational; then NMT start (and, a drive, kEnable)
    kEnable,       // its CiA 402 enable sequence
  };
  enum class ProgramStatus : std::uint8_t { kRunning, kDone, kFailed };
  struct Slave {
    std::uint8_t node = 0;
    bool heard = false;    // a heartbeat since the current phase began
    bool booted = false;   // a boot-up message since the current phase began
    hal::dict::NmtState reported = hal::dict::NmtState::BootUp;
    hal::dict::NmtState expected = hal::dict::NmtState::PreOperational;
    Program program = Program::kNone;
    std::size_t step = 0;          // the program's step in progress, or the next to look at
    int step_attempts = 0;
    bool step_running = false;     // `ticket` holds the step's transfer
    SdoRequestQueue::Ticket ticket = 0;
    bool reconfigure_due = false;  // rebooted: kReconfigure before anything else
    bool enable_due = false;       // kEnable wanted
  };
  struct TrialRequest {
    RequestState state = RequestState::kIdle;
    hal::TrialControl control{};
    hal::dict::TrialState expected = hal::dict::TrialState::Idle;
    int attempts = 0;
    Nanos deadline = hal::kNever;
  };

  bool send(const hal::CanFrame& frame) noexcept;
  bool send_nmt(hal::dict::NmtCommand command, std::uint8_t node) noexcept;
  void on_heartbeat(const hal::ReceivedFrame& rx) noexcept;
  void on_trial_status(const hal::ReceivedFrame& rx) noexcept;
  void enter(NetworkState s, Nanos now) noexcept;
  void run_network(Nanos now) noexcept;
  void run_trial_request(Nanos now) noexcept;
  [[nodiscard]] const BootConfiguration& steps_of(Program p) const noexcept;
  void begin(Slave& s, Program p) noexcept;
  // Gives up the slave's program (its transfer withdrawn).
  void abandon(Slave& s) noexcept;
  // The slave's program from its current step on, as far as the answers allow.
  ProgramStatus run_program(Slave& s, Nanos now) noexcept;
  // kConfiguring: every slave's boot steps, then the start (or kFailed).
  void configure(Nanos now) noexcept;
  // kOperational: reconfigurations of rebooted slaves and the enable sequences.
  void run_operational_programs(Nanos now) noexcept;
  void supervise(Nanos at) noexcept;
  Slave* slave(std::uint8_t node) noexcept;
  [[nodiscard]] NodeSet slaves_where(bool (*pred)(const Slave&)) const noexcept;

  Transmitter tx_;
  MasterConfig config_;
  std::array<Slave, MasterConfig::kMaxSlaves> slaves_{};
  NetworkState state_ = NetworkState::kDown;
  Nanos phase_deadline_ = hal::kNever;
  int attempts_ = 0;
  HeartbeatProducer heartbeat_;
  HeartbeatConsumer consumer_;
  EmcyConsumer emcys_;
  PdoCollector collector_;
  hal::SyncCounter counter_{};
  hal::SyncCounter next_counter_{};
  bool have_sync_ = false;
  TrialRequest trial_{};
  SdoRequestQueue sdo_;
  RequestState enable_state_ = RequestState::kIdle;
  Fault fault_{};
  MasterCounters counters_{};
};

}  // namespace ilc::canopen
