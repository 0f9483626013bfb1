// The simulated cell on a CAN bus: six joint drives (nodes 1..6) and the
// camera (0x10; with Cameras = 2 also a second camera, 0x12), the slaves of
// ilc::canopen, around a plant that moves the arm and sees it; optionally the
// world node (0x11), the simulator's trial supervisor (a real cell has none:
// the master brings the arm back to the start through the drives). Portable
// (no heap, no exceptions): ilc-sim and ilc-demo run it around sim::World
// (world_plant.hpp), the firmware example around the plant compiled into its
// image.
//
// It is driven by SYNC through the loop parts: canopen::SyncTickSource is the
// trigger's tick source (the cell is its Node: every frame but SYNC, and the
// timers), and the cell is both the hardware and the update step of its
// CycleExecutor, one cycle per SYNC(s):
//   read    each drive: the set-point latched since SYNC(s-1) takes effect
//           (CANopen synchronous RPDO); without one it holds the last
//   update  the plant integrates one period with the velocities the drives
//           now command. With the world node only while a trial runs, and not
//           at the trial's first SYNC (that SYNC reports sample 0); without it
//           at every SYNC (the arm is where the drives put it)
//   write   the TPDOs answering SYNC(s): every drive's feedback (position,
//           velocity, statusword) and the camera's features
// so the TPDOs answering SYNC(s) report the state at the end of the period
// the plant just integrated. (With sim.transport = canopen the plant itself
// holds the handed-over set-point for one more period: world.hpp.)
//
// Plant: std::array<double,6> joints(), joint_velocities(); std::array<double,8>
// features(); bool features_measured() (Cameras = 2 instead: std::array<double,8>
// features(std::size_t camera) and bool features_measured(std::size_t camera),
// camera 0 and 1, each camera's u1 v1 .. u4 v4); std::array<bool,6> step(const
// std::array<double,6>& u) (one period; returns which joints were clamped);
// and, for the world node, void reset_trial(std::uint16_t) and optionally
// void start_demonstration() and void demonstration_step() (the world plays
// the teacher: PlayDemonstration; without them that command is refused).
//
// Both cameras answer the same SYNC (camera 1's TPDOs first, then camera 2's),
// each has its own NMT state, heartbeat and SDO server (0x610 / 0x612); an
// NMT command to all nodes or to a camera's id reaches that camera.
//
// NMT reset node resets each node's application: the drives forget set-points
// and faults, the world node goes Idle and resets the plant to trial 0's start.
// The drives and the camera serve their object dictionaries over SDO
// (0x600 + node); the world node has none.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>

#include "ilc/canopen/camera_slave.hpp"
#include "ilc/canopen/drive_slave.hpp"
#include "ilc/canopen/nmt_slave.hpp"
#include "ilc/canopen/transmitter.hpp"
#include "ilc/hal/can_bus.hpp"
#include "ilc/hal/dictionary.hpp"
#include "ilc/hal/emcy_codec.hpp"
#include "ilc/hal/message_id.hpp"
#include "ilc/hal/nmt_codec.hpp"
#include "ilc/hal/sync_counter.hpp"
#include "ilc/hal/trial_codec.hpp"
#include "ilc/loop/cycle_status.hpp"

namespace ilc::canopen {

using hal::Nanos;

struct SlaveCellConfig {
  Nanos heartbeat_period = hal::dict::kHeartbeatPeriod;
  Nanos master_heartbeat_timeout = hal::dict::kHeartbeatTimeout;
  Nanos rpdo_timeout = hal::dict::kRpdoTimeout;
  bool camera_fd = false;   // the camera's four points in one CAN FD frame (needs an FD bus)
  bool world_node = true;   // the simulator's trial supervisor 0x11
};

struct SlaveCellCounters {
  std::uint64_t frames_received = 0;
  std::uint64_t frames_malformed = 0;  // a dictionary id whose payload does not decode (SYNC with DLC 0 included)
  std::uint64_t frames_ignored = 0;    // not addressed to these nodes
  std::uint64_t error_frames = 0;
  std::uint64_t receive_errors = 0;    // LinkDown, IoError, ... from the bus
  std::uint64_t syncs = 0;
  std::uint64_t nmt_commands = 0;
  std::uint64_t master_heartbeats = 0;
  std::uint64_t steps = 0;             // periods the plant integrated
  std::uint64_t trial_resets = 0;      // world node: ResetWorld
  std::uint64_t demonstrations = 0;    // world node: PlayDemonstration
  std::uint64_t trial_commands_refused = 0;  // world node: StartTrial for a trial that was not reset
  std::uint64_t trial_commands_ignored = 0;  // world node: not Operational, or malformed
};

// The payload of the cell loop's cycle records: the drives' view of a cycle.
struct SlaveCellSample {
  std::uint8_t counter = 0;                  // this SYNC's counter
  Nanos sync_rx = 0;                         // its receive time
  std::uint8_t previous_counter = 0;         // the SYNC before
  std::uint8_t previous_setpoints = 0;       // set-points received for it (6 in a complete cycle)
  Nanos previous_sync_to_last_setpoint = 0;  // its SYNC -> the last of them, as the drives received them
};

template <typename Plant, std::size_t Cameras = 1>
class SlaveCell {
 public:
  static_assert(Cameras >= 1 && Cameras <= hal::dict::kMaxCameras, "a cell has one or two cameras");
  static constexpr std::size_t kDrives = hal::dict::kDriveCount;
  static constexpr std::size_t kCameras = Cameras;

  SlaveCell(Plant& plant, hal::CanBus& bus, const SlaveCellConfig& config, Nanos now) noexcept
      : plant_(plant),
        tx_(bus),
        config_(config),
        drives_{make_drive(1), make_drive(2), make_drive(3), make_drive(4), make_drive(5), make_drive(6)},
        cameras_(make_cameras(config, std::make_index_sequence<Cameras>{})),
        world_(hal::dict::kWorldNode, config.heartbeat_period) {
    for (canopen::DriveSlave& d : drives_) d.reset_application();
    reset_world_node();
    for (canopen::DriveSlave& d : drives_) d.nmt().boot(now);
    for (canopen::CameraSlave& c : cameras_) c.nmt().boot(now);
    if (config_.world_node) world_.boot(now);
    rx_dropped_seen_ = bus.statistics().rx_dropped;
  }

  // ---- the tick source's Node ------------------------------------------

  void on_frame(const hal::ReceivedFrame& rx) noexcept {
    ++counters_.frames_received;
    const hal::MessageId id = hal::identify(rx.frame);
    switch (id.kind) {
      case hal::MessageKind::Nmt: on_nmt(rx); break;
      case hal::MessageKind::DriveSetpoint:
        if (hal::dict::is_drive_node(id.node)) {
          drives_[hal::dict::joint_of(id.node)].on_setpoint(rx);
          note_setpoint(rx);
        } else {
          ++counters_.frames_ignored;
        }
        break;
      case hal::MessageKind::SdoRequest:
        if (hal::dict::is_drive_node(id.node)) {
          drives_[hal::dict::joint_of(id.node)].on_sdo_request(rx, tx_);
        } else if (canopen::CameraSlave* c = camera_at(id.node)) {
          c->on_sdo_request(rx, tx_);
        } else {
          ++counters_.frames_ignored;
        }
        break;
      case hal::MessageKind::TrialControl:
        if (config_.world_node) {
          on_trial_control(rx);
        } else {
          ++counters_.frames_ignored;
        }
        break;
      case hal::MessageKind::Heartbeat:
        if (id.node == hal::dict::kMasterNode && hal::decode_heartbeat(rx.frame)) {
          ++counters_.master_heartbeats;
          for (canopen::DriveSlave& d : drives_) d.on_master_heartbeat(rx.timestamp);
        } else {
          ++counters_.frames_ignored;
        }
        break;
      default: ++counters_.frames_ignored; break;
    }
  }
  void on_malformed_sync() noexcept {
    ++counters_.frames_received;
    ++counters_.frames_malformed;
  }
  void on_receive_status(hal::Status s) noexcept {
    if (s == hal::Status::kErrorFrame || s == hal::Status::kBusOff) {
      ++counters_.error_frames;
    } else {
      ++counters_.receive_errors;
    }
  }

  // Timers at `now`: heartbeats, the drives' RPDO timeout and master
  // supervision, and the shared CAN controller's events as EMCY.
  Nanos process(Nanos now) noexcept {
    watch_controller();
    for (canopen::DriveSlave& d : drives_) (void)d.process(now, tx_);
    for (canopen::CameraSlave& c : cameras_) (void)c.process(now, tx_);
    hal::CanFrame hb;
    for (canopen::DriveSlave& d : drives_)
      if (d.nmt().heartbeat_due(now, hb)) (void)tx_.send(hb);
    for (canopen::CameraSlave& c : cameras_)
      if (c.nmt().heartbeat_due(now, hb)) (void)tx_.send(hb);
    if (config_.world_node && world_.heartbeat_due(now, hb)) (void)tx_.send(hb);
    return next_timer();
  }

  [[nodiscard]] Nanos next_timer() const noexcept {
    Nanos t = cameras_[0].nmt().next_heartbeat();
    for (const canopen::CameraSlave& c : cameras_) {
      if (c.nmt().next_heartbeat() < t) t = c.nmt().next_heartbeat();
      if (c.next_timer() < t) t = c.next_timer();
    }
    for (const canopen::DriveSlave& d : drives_) {
      if (d.next_timer() < t) t = d.next_timer();
      if (d.nmt().next_heartbeat() < t) t = d.nmt().next_heartbeat();
    }
    if (config_.world_node && world_.next_heartbeat() < t) t = world_.next_heartbeat();
    return t;
  }

  // ---- the cell loop: hardware and update step, one cycle per SYNC -------

  // The SYNC the tick source is about to return as the tick (the cycle's
  // read() then acts on it), received at `at` and handled at `now`: the
  // cycle's TPDOs go out microseconds after `now`, and the drives judge by it
  // whether they are still within their synchronous window (0x1007).
  void on_sync(hal::SyncCounter counter, Nanos at, Nanos now) noexcept {
    sync_ = counter;
    sync_rx_ = at;
    sync_handled_ = now;
  }

  loop::HardwareStatus read(Nanos, Nanos) noexcept {
    ++counters_.syncs;
    // The drives' view of the cycle before (set-points that arrived for it).
    sample_ = SlaveCellSample{};
    sample_.counter = sync_.value();
    sample_.sync_rx = sync_rx_;
    sample_.previous_counter = tracked_.value();
    sample_.previous_setpoints = setpoints_for_tracked_;
    sample_.previous_sync_to_last_setpoint = setpoints_for_tracked_ > 0 ? last_setpoint_rx_ - tracked_rx_ : 0;
    tracked_ = sync_;
    tracked_rx_ = sync_rx_;
    setpoints_for_tracked_ = 0;
    last_setpoint_rx_ = sync_rx_;
    for (std::size_t j = 0; j < kDrives; ++j) velocity_[j] = drives_[j].on_sync(sync_, sync_rx_, tx_);
    return loop::HardwareStatus::kOk;
  }

  loop::UpdateResult update(Nanos, Nanos) noexcept {
    if constexpr (requires(Plant p) { p.demonstration_step(); }) {
      // Playing the teacher: the drives' set-points do not move the arm, the
      // teacher does, one sample per SYNC (not at the first: it reports sample 0).
      if (config_.world_node && trial_state_ == hal::dict::TrialState::Demonstrating) {
        if (synced_since_start_) {
          plant_.demonstration_step();
          ++counters_.steps;
        }
        synced_since_start_ = true;
        return loop::UpdateResult::kContinue;
      }
    }
    if (step_due()) {
      const std::array<bool, kDrives> clamped = plant_.step(velocity_);
      ++counters_.steps;
      for (std::size_t j = 0; j < kDrives; ++j) drives_[j].set_velocity_clamped(clamped[j]);
    }
    return loop::UpdateResult::kContinue;
  }

  loop::HardwareStatus write(Nanos, Nanos) noexcept {
    // Drives first: lower COB-IDs win arbitration on a real bus too.
    const std::array<double, kDrives> q = plant_.joints();
    const std::array<double, kDrives> qd = plant_.joint_velocities();
    for (std::size_t j = 0; j < kDrives; ++j) drives_[j].send_feedback(sync_, q[j], qd[j], sync_handled_, tx_);
    if constexpr (Cameras == 1) {
      cameras_[0].publish(plant_.features(), plant_.features_measured(), sync_, tx_);
    } else {
      for (std::size_t k = 0; k < Cameras; ++k)
        cameras_[k].publish(plant_.features(k), plant_.features_measured(k), sync_, tx_);
    }
    return loop::HardwareStatus::kOk;
  }

  // The cell has nothing to stop when its loop ends: the drives react to a
  // lost master by themselves (EMCY 0x8130).
  loop::HardwareStatus safe_stop() noexcept { return loop::HardwareStatus::kOk; }

  void annotate(SlaveCellSample& p) const noexcept { p = sample_; }

  // Drive `joint` detects a fault of its own (canopen::DriveSlave::report_fault).
  void fault_drive(std::size_t joint, std::uint16_t emcy_code, std::uint8_t error_register) noexcept {
    if (joint < kDrives) drives_[joint].report_fault(emcy_code, error_register, tx_);
  }

  // ---- state ------------------------------------------------------------

  [[nodiscard]] const canopen::DriveSlave& drive(std::size_t joint) const noexcept { return drives_[joint]; }
  [[nodiscard]] canopen::DriveSlave& drive(std::size_t joint) noexcept { return drives_[joint]; }
  // Camera k (0-based: 0 is node 0x10, 1 is 0x12).
  [[nodiscard]] const canopen::CameraSlave& camera(std::size_t k = 0) const noexcept { return cameras_[k]; }
  [[nodiscard]] const canopen::NmtSlave& world_node() const noexcept { return world_; }
  [[nodiscard]] hal::dict::TrialState trial_state() const noexcept { return trial_state_; }
  [[nodiscard]] std::uint16_t trial() const noexcept { return trial_; }
  [[nodiscard]] const SlaveCellCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const SlaveCellConfig& config() const noexcept { return config_; }
  [[nodiscard]] canopen::Transmitter& transmitter() noexcept { return tx_; }
  [[nodiscard]] bool all_operational() const noexcept {
    bool ok = !config_.world_node || world_.operational();
    for (const canopen::CameraSlave& c : cameras_) ok = ok && c.nmt().operational();
    for (const canopen::DriveSlave& d : drives_) ok = ok && d.nmt().operational();
    return ok;
  }

 private:
  canopen::DriveSlave make_drive(std::uint8_t n) const noexcept {
    return canopen::DriveSlave(n, {config_.heartbeat_period, config_.master_heartbeat_timeout, config_.rpdo_timeout});
  }

  template <std::size_t... K>
  static std::array<canopen::CameraSlave, Cameras> make_cameras(const SlaveCellConfig& c,
                                                                std::index_sequence<K...>) noexcept {
    return {canopen::CameraSlave(c.heartbeat_period, c.camera_fd, hal::dict::camera_node(K))...};
  }
  // The camera at `node`, or nullptr (0x12 is no node of a one-camera cell).
  canopen::CameraSlave* camera_at(std::uint8_t node) noexcept {
    const int k = hal::dict::camera_of(node);
    return k >= 0 && static_cast<std::size_t>(k) < Cameras ? &cameras_[static_cast<std::size_t>(k)] : nullptr;
  }

  bool step_due() noexcept {
    if (!config_.world_node) return true;
    if (trial_state_ != hal::dict::TrialState::Running) return false;
    const bool due = synced_since_start_;
    synced_since_start_ = true;
    return due;
  }

  void reset_world_node() noexcept {
    if constexpr (requires(Plant p) { p.reset_trial(std::uint16_t{0}); }) {
      if (config_.world_node) plant_.reset_trial(0);
    }
    trial_state_ = hal::dict::TrialState::Idle;
    trial_ = 0;
    synced_since_start_ = false;
  }

  void on_nmt(const hal::ReceivedFrame& rx) noexcept {
    const auto m = hal::decode_nmt(rx.frame);
    if (!m) {
      ++counters_.frames_malformed;
      return;
    }
    ++counters_.nmt_commands;
    const Nanos now = rx.timestamp;
    for (canopen::DriveSlave& d : drives_) {
      const canopen::NmtEffect e = d.nmt().apply(m.value());
      if (e == canopen::NmtEffect::kStateChanged && !d.nmt().operational()) d.on_left_operational();
      if (e == canopen::NmtEffect::kResetApplication) d.reset_application();
      if (e == canopen::NmtEffect::kResetCommunication) d.reset_communication();
      if (e == canopen::NmtEffect::kResetApplication || e == canopen::NmtEffect::kResetCommunication) d.nmt().boot(now);
    }
    for (canopen::CameraSlave& cam : cameras_) {
      const canopen::NmtEffect c = cam.nmt().apply(m.value());
      if (c == canopen::NmtEffect::kResetApplication || c == canopen::NmtEffect::kResetCommunication) {
        cam.reset_communication();
        cam.nmt().boot(now);
      }
    }
    if (config_.world_node) {
      const canopen::NmtEffect w = world_.apply(m.value());
      if (w == canopen::NmtEffect::kResetApplication) reset_world_node();
      if (w == canopen::NmtEffect::kResetApplication || w == canopen::NmtEffect::kResetCommunication) world_.boot(now);
    }
  }

  // The world node (0x11), simulator only:
  //   ResetWorld{i}  plant.reset_trial(i) -> Ready{i}; idempotent (a repeated
  //                  request after a lost acknowledgement resets again)
  //   StartTrial{i}  Ready{i} -> Running{i}; repeated while Running{i} answers
  //                  Running{i} again; for any other trial (or without a
  //                  reset) it is refused and answered with the state it is in
  //   StopTrial{i}   -> Idle, answered with the index of the trial it was in
  //                  (not the request's); SYNCs no longer move the plant
  //   PlayDemonstration{i}  plant.start_demonstration() -> Demonstrating{i}:
  //                  the first SYNC after it reports the teacher's sample 0,
  //                  each later one moves the plant one sample along the
  //                  teacher's motion (the drives' set-points do not act);
  //                  idempotent like ResetWorld (restarts the demonstration).
  //                  A plant without a teacher refuses it (answered with the
  //                  state it is in)
  // Any trial index 0..65535 is accepted: the world does not know how many
  // trials the master will run. Outside Operational nothing is answered.
  void on_trial_control(const hal::ReceivedFrame& rx) noexcept {
    if (!world_.operational()) {
      ++counters_.trial_commands_ignored;
      return;
    }
    const auto c = hal::decode_trial_control(rx.frame);
    if (!c) {
      ++counters_.frames_malformed;
      return;
    }
    const std::uint16_t i = c.value().trial_index;
    switch (c.value().command) {
      case hal::dict::TrialCommand::ResetWorld:
        if constexpr (requires(Plant p) { p.reset_trial(std::uint16_t{0}); }) plant_.reset_trial(i);
        trial_ = i;
        trial_state_ = hal::dict::TrialState::Ready;
        synced_since_start_ = false;
        ++counters_.trial_resets;
        break;
      case hal::dict::TrialCommand::StartTrial:
        if ((trial_state_ == hal::dict::TrialState::Ready || trial_state_ == hal::dict::TrialState::Running) &&
            trial_ == i) {
          trial_state_ = hal::dict::TrialState::Running;
        } else {
          ++counters_.trial_commands_refused;
        }
        break;
      case hal::dict::TrialCommand::StopTrial: trial_state_ = hal::dict::TrialState::Idle; break;
      case hal::dict::TrialCommand::PlayDemonstration:
        if constexpr (requires(Plant p) { p.start_demonstration(); }) {
          plant_.start_demonstration();
          trial_ = i;
          trial_state_ = hal::dict::TrialState::Demonstrating;
          synced_since_start_ = false;
          ++counters_.demonstrations;
        } else {
          ++counters_.trial_commands_refused;
        }
        break;
    }
    const auto frame = hal::encode_trial_status({trial_, trial_state_});
    if (frame) (void)tx_.send(frame.value());
  }

  void note_setpoint(const hal::ReceivedFrame& rx) noexcept {
    // Set-points carry the counter they were computed for (byte 4).
    if (rx.frame.size() != hal::dict::kDriveSetpointDlc || rx.frame[4] != tracked_.value()) return;
    ++setpoints_for_tracked_;
    if (rx.timestamp > last_setpoint_rx_) last_setpoint_rx_ = rx.timestamp;
  }

  // The nodes of this cell share one CAN controller, so each reports its events.
  void watch_controller() noexcept {
    const hal::BusStatistics st = tx_.bus().statistics();
    if (st.rx_dropped > rx_dropped_seen_) {
      rx_dropped_seen_ = st.rx_dropped;
      emcy_from_all(hal::dict::emcy_code::kCanOverrun);
    }
    const hal::ControllerState cs = tx_.bus().controller_state();
    if (cs != controller_state_) {
      if (cs == hal::ControllerState::ErrorPassive) emcy_from_all(hal::dict::emcy_code::kCanErrorPassive);
      if (controller_state_ == hal::ControllerState::BusOff && cs != hal::ControllerState::BusOff)
        emcy_from_all(hal::dict::emcy_code::kBusOffRecovered);
      controller_state_ = cs;
    }
  }
  // Through the drives and the camera, so that their 0x1003 error history holds it too.
  void emcy_from_all(std::uint16_t code) noexcept {
    for (canopen::DriveSlave& d : drives_) d.report_communication_error(code, tx_);
    for (canopen::CameraSlave& c : cameras_) c.report_communication_error(code, tx_);
    if (config_.world_node && world_.emcy_allowed()) {
      hal::Emcy e;
      e.node = world_.node();
      e.code = code;
      e.error_register = hal::dict::error_register::kCommunication;
      if (const auto f = hal::encode_emcy(e)) (void)tx_.send(f.value());
    }
  }

  Plant& plant_;
  canopen::Transmitter tx_;
  SlaveCellConfig config_;
  std::array<canopen::DriveSlave, kDrives> drives_;
  std::array<canopen::CameraSlave, Cameras> cameras_;
  canopen::NmtSlave world_;
  hal::dict::TrialState trial_state_ = hal::dict::TrialState::Idle;
  std::uint16_t trial_ = 0;
  bool synced_since_start_ = false;
  std::array<double, kDrives> velocity_{};
  hal::SyncCounter sync_{};
  Nanos sync_rx_ = 0;
  Nanos sync_handled_ = 0;
  hal::SyncCounter tracked_{};
  Nanos tracked_rx_ = 0;
  std::uint8_t setpoints_for_tracked_ = 0;
  Nanos last_setpoint_rx_ = 0;
  SlaveCellSample sample_{};
  std::uint64_t rx_dropped_seen_ = 0;
  hal::ControllerState controller_state_ = hal::ControllerState::ErrorActive;
  SlaveCellCounters counters_{};
};

}  // namespace ilc::canopen
