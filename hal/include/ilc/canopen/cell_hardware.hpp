// The cell (six drives and a camera, and in the simulator optionally the
// world node) seen through the CANopen master as the cycle executor's
// hardware (loop::CycleHardware, loop::TrialHardware):
//
//   read(t)         SYNC, then the master collects the ten TPDOs answering it
//                   (six drive feedbacks, four camera points, or the FD frame;
//                   four more, or a second FD frame, per further camera)
//                   within the reply budget (the drives' within the
//                   synchronous window, when one is set), serving every other frame and
//                   its own timers (heartbeat) meanwhile; fills the process
//                   image. Fails (and the executor stops safely) when a reply
//                   is missing, a slave's heartbeat is overdue (before the
//                   SYNC or while waiting for the replies), a drive reports a
//                   fault, the camera lost a point, the SYNC cannot be sent or
//                   the network is not operational.
//   write(t)        the six RPDO set-points computed for that SYNC (enable;
//                   the first of a trial or a return move also trial reset +
//                   fault reset; `halt` in the image: zero velocity with halt).
//   safe_stop()     halt set-points for the last SYNC if its set-points were
//                   not sent yet (one set per SYNC, as the cycle requires),
//                   then NMT enter pre-operational to all nodes: the drives
//                   command zero from then on (a set-point latched for the
//                   next SYNC never takes effect: no SYNC follows) and stop
//                   supervising the master.
//   between trials  begin_return_move() or prepare_trial(i): restart the
//                   network if a safe stop left it pre-operational, and after a
//                   fault reset the drives (recover_drives: one SYNC, halt
//                   set-points with the fault-reset bit, one more SYNC; in the
//                   standard PDO layout instead, every time, the CiA 402 enable
//                   sequence over SDO, Master::enable_drives); with the
//                   world node prepare_trial(i) then sends TrialControl
//                   ResetWorld{i} -> Ready{i}, StartTrial{i} -> Running{i}, and
//                   end_trial() StopTrial{i} -> Idle (world node only);
//                   prepare_demonstration(i) instead starts a recording of
//                   the teacher (PlayDemonstration{i} -> Demonstrating{i}).
//
// Waiting is the bus's: receive() with a timeout up to the master's next timer
// (a socket's ppoll, or a simulated bus that advances simulated time), so the
// same code runs in real time and in a deterministic simulation. Clock gives
// now() on the bus's clock and sleep_until() (used only to back off while the
// link is down). Nothing here allocates or throws.
//
// Cameras (1 or 2, a compile-time count: the image's size follows it): with 2
// the cycle needs both cameras' points for the same SYNC (the master's
// collector waits for both: MasterConfig::cell(world, 2)), and the image's
// features are stacked [camera 1's u1 v1 .. u4 v4; camera 2's]. A point of
// either camera missing, answering another SYNC (stale: dropped by the
// collector, so missing) or flagged not valid fails the cycle exactly as
// with one camera; the fault names that camera's node (0x10 or 0x12).
#pragma once

#include <array>
#include <cstdint>

#include "ilc/canopen/master.hpp"
#include "ilc/hal/can_bus.hpp"
#include "ilc/hal/dictionary.hpp"
#include "ilc/loop/cycle_status.hpp"
#include "ilc/loop/servo_image.hpp"
#include "ilc/loop/servo_sample.hpp"

namespace ilc::canopen {

// The process image and cycle record of a cell with `Cameras` cameras: 8
// features per camera (u, v of its four points), stacked camera by camera.
template <std::size_t Cameras>
using CellImageOf = loop::ServoImage<2 * hal::dict::kCameraPointCount * Cameras, hal::dict::kDriveCount>;
template <std::size_t Cameras>
using CellSampleOf = loop::ServoSample<2 * hal::dict::kCameraPointCount * Cameras, hal::dict::kDriveCount>;
using CellImage = CellImageOf<1>;
using CellSample = CellSampleOf<1>;

struct CellConfig {
  Nanos reply_budget = hal::milliseconds(200);  // SYNC -> all ten TPDOs (fourteen with two cameras)
  // A finite set-point beyond the dictionary's +-32 rad/s is sent as +-32 rad/s
  // (the drives clamp to their own 2-3 rad/s anyway); false: refused.
  bool saturate_setpoints = true;
  // The simulator's trial supervisor (node 0x11) resets the world between
  // trials; false: a real cell, the return move brings the arm back.
  bool world_node = false;
  Nanos link_down_backoff = hal::milliseconds(1);
};

struct CellCounters {
  std::uint64_t cycles_complete = 0;
  std::uint64_t reply_timeouts = 0;
  std::uint64_t heartbeat_losses = 0;  // SYNC exchanges (a cycle's or a recovery's) failed: a slave's heartbeat was overdue
  std::uint64_t drive_faults = 0;
  std::uint64_t camera_points_lost = 0;
  std::uint64_t safe_stops = 0;
  std::uint64_t trials_prepared = 0;
  std::uint64_t return_moves = 0;
  std::uint64_t recoveries = 0;  // fault resets after a fault (recover_drives; standard layout: the enable sequence)
};

template <typename Clock, std::size_t Cameras = 1>
class CellHardware {
 public:
  static_assert(Cameras >= 1 && Cameras <= hal::dict::kMaxCameras, "a cell has one or two cameras");
  static constexpr std::size_t kDrives = hal::dict::kDriveCount;
  static constexpr std::size_t kCameras = Cameras;
  using Image = CellImageOf<Cameras>;
  using Sample = CellSampleOf<Cameras>;

  // The master's collection must wait for as many cameras as the image holds
  // (MasterConfig::cameras, set by MasterConfig::cell(world, Cameras)): a
  // master that collects only the first camera leaves the second's points
  // not valid, so every read() fails with kCameraPointLost naming 0x12.
  CellHardware(Master& master, Clock& clock, Image& image, const CellConfig& config) noexcept
      : master_(master), clock_(clock), image_(image), config_(config) {}

  // ---- network (outside the cycles) ------------------------------------

  // Brings every slave to Operational (bring_up: heartbeats, reset, start).
  // Blocks while serving the bus; false with the master's fault() on failure.
  bool bring_up() noexcept {
    master_.bring_up(clock_.now());
    return serve_until([&] { return !master_.network_busy(); }, hal::kNever) && master_.operational();
  }
  // NMT enter pre-operational (the end of a run).
  void shut_down() noexcept { master_.enter_pre_operational(clock_.now()); }
  // Serves the bus (heartbeats, supervision) for `d`.
  void idle_for(Nanos d) noexcept {
    const Nanos until = hal::add_saturating(clock_.now(), d);
    (void)serve_until([] { return false; }, until);
  }

  // ---- loop::CycleHardware ---------------------------------------------

  loop::HardwareStatus read(Nanos, Nanos) noexcept {
    if (!sync_and_collect()) return loop::HardwareStatus::kError;
    const PdoCollector& c = master_.collector();
    for (std::size_t j = 0; j < kDrives; ++j) {
      if ((c.statuswords()[j] & hal::dict::statusword::kFault) != 0) {
        ++counters_.drive_faults;
        needs_recovery_ = true;
        Fault f;
        f.code = FaultCode::kDriveFault;
        f.node = hal::dict::drive_node(j);
        f.value = c.statuswords()[j];
        f.sync = counter_;
        master_.raise(f);
        return loop::HardwareStatus::kError;
      }
    }
    for (std::size_t k = 0; k < Cameras; ++k) {
      const hal::CameraFeatures& cam = c.camera(k);
      for (std::size_t p = 0; p < hal::dict::kCameraPointCount; ++p) {
        if (!cam.points[p].valid) {
          ++counters_.camera_points_lost;
          Fault f;
          f.code = FaultCode::kCameraPointLost;
          f.node = hal::dict::camera_node(k);
          f.value = static_cast<std::uint32_t>(p + 1);
          f.sync = counter_;
          master_.raise(f);
          return loop::HardwareStatus::kError;
        }
      }
    }
    for (std::size_t k = 0; k < Cameras; ++k) {
      const hal::CameraFeatures& cam = c.camera(k);
      const std::size_t at = 2 * hal::dict::kCameraPointCount * k;
      for (std::size_t p = 0; p < hal::dict::kCameraPointCount; ++p) {
        image_.features[at + 2 * p] = cam.points[p].u;
        image_.features[at + 2 * p + 1] = cam.points[p].v;
      }
    }
    image_.joints = c.positions();
    ++counters_.cycles_complete;
    return loop::HardwareStatus::kOk;
  }

  loop::HardwareStatus write(Nanos, Nanos) noexcept {
    hal::DriveControl control;
    control.enable = true;
    std::array<double, kDrives> v{};
    if (image_.halt) {
      control.halt = true;
    } else {
      v = image_.command;
      control.trial_reset = first_setpoint_;
      control.fault_reset = first_setpoint_;  // a rising edge once per trial: clears a fault left by an aborted one
    }
    if (!master_.send_setpoints(v, control, config_.saturate_setpoints)) return loop::HardwareStatus::kError;
    if (!image_.halt) first_setpoint_ = false;
    written_ = master_.last_sync();
    have_written_ = true;
    return loop::HardwareStatus::kOk;
  }

  loop::HardwareStatus safe_stop() noexcept {
    ++counters_.safe_stops;
    bool ok = true;
    const bool written = have_written_ && written_ == master_.last_sync();
    if (master_.operational() && master_.sync_sent() && !written) {
      hal::DriveControl halt;
      halt.enable = true;
      halt.halt = true;
      ok = master_.send_setpoints({}, halt, true);
    }
    image_.halt = true;
    needs_recovery_ = true;  // the next trial starts with a fault reset of the drives
    const std::uint64_t failures = master_.counters().send_failures;
    master_.enter_pre_operational(clock_.now());
    return ok && master_.counters().send_failures == failures ? loop::HardwareStatus::kOk
                                                             : loop::HardwareStatus::kError;
  }

  // ---- loop::TrialHardware ---------------------------------------------

  bool needs_return_move() const noexcept { return !config_.world_node; }

  loop::HardwareStatus begin_return_move() noexcept {
    if (!ensure_operational()) return loop::HardwareStatus::kError;
    ++counters_.return_moves;
    first_setpoint_ = true;  // the move's first set-point clears a fault left by an aborted trial
    return loop::HardwareStatus::kOk;
  }

  loop::HardwareStatus prepare_trial(int trial) noexcept {
    if (trial < 0 || trial > 0xFFFF) return loop::HardwareStatus::kError;  // the trial index is a u16 on the bus
    if (!ensure_operational()) return loop::HardwareStatus::kError;
    trial_ = static_cast<std::uint16_t>(trial);
    if (config_.world_node) {
      if (!trial_request(hal::dict::TrialCommand::ResetWorld, hal::dict::TrialState::Ready) ||
          !trial_request(hal::dict::TrialCommand::StartTrial, hal::dict::TrialState::Running))
        return loop::HardwareStatus::kError;
    }
    first_setpoint_ = true;
    ++counters_.trials_prepared;
    return loop::HardwareStatus::kOk;
  }

  // ---- recording a demonstration (docs/teach.md) ------------------------

  // Before the cycles that record the teacher's motion: the network
  // operational and the drives recovered as for a trial; with the world node,
  // TrialControl PlayDemonstration{index} -> Demonstrating{index}: the
  // simulated world plays the teacher from the next SYNC on. Without it
  // nothing is sent (a real cell: the teacher moves the cube in front of the
  // camera while the master records). The recording's set-points are halt
  // (image().halt); end_trial() ends it (StopTrial -> Idle).
  loop::HardwareStatus prepare_demonstration(std::uint16_t index) noexcept {
    if (!ensure_operational()) return loop::HardwareStatus::kError;
    trial_ = index;
    if (config_.world_node &&
        !trial_request(hal::dict::TrialCommand::PlayDemonstration, hal::dict::TrialState::Demonstrating))
      return loop::HardwareStatus::kError;
    first_setpoint_ = true;
    return loop::HardwareStatus::kOk;
  }

  loop::HardwareStatus end_trial() noexcept {
    if (!config_.world_node || !master_.operational()) return loop::HardwareStatus::kOk;
    return trial_request(hal::dict::TrialCommand::StopTrial, hal::dict::TrialState::Idle)
               ? loop::HardwareStatus::kOk
               : loop::HardwareStatus::kError;
  }

  // The cycle record's bus part.
  void annotate(Sample& p) const noexcept {
    p.sync_counter = counter_;
    p.sync_sent = sync_sent_;
    p.last_reply_rx = last_reply_rx_;
  }

  [[nodiscard]] const CellCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const CellConfig& config() const noexcept { return config_; }
  [[nodiscard]] Master& master() noexcept { return master_; }
  [[nodiscard]] Image& image() noexcept { return image_; }

 private:
  // SYNC, then the ten (two cameras: fourteen) TPDOs answering it within the reply budget (serving
  // every other frame and the master's timers meanwhile). False, with the
  // master's fault, when the SYNC cannot be sent or a reply is missing.
  bool sync_and_collect() noexcept {
    Nanos now = clock_.now();
    (void)master_.process(now);
    if (!master_.operational()) {
      Fault f;
      f.code = FaultCode::kNotOperational;
      master_.raise(f);
      return false;
    }
    if (!slaves_supervised()) return false;
    if (!master_.send_sync(now)) return false;
    sync_sent_ = now;
    const Nanos budget_end = hal::add_saturating(now, config_.reply_budget);
    const PdoCollector& c = master_.collector();
    bool complete = false;
    bool lost = false;
    for (;;) {
      now = clock_.now();
      const Nanos next = master_.process(now);
      if (c.complete()) {
        complete = true;
        break;
      }
      if (!slaves_supervised()) {
        lost = true;
        break;
      }
      // A drive that has not answered when the synchronous window closes will not be taken later.
      const Nanos deadline = c.drives_missing() != 0 && c.window_end() < budget_end ? c.window_end() : budget_end;
      if (now >= deadline) break;
      (void)wait_for_frame(now, next < deadline ? next : deadline);
    }
    last_reply_rx_ = c.last_rx();
    counter_ = c.counter().value();
    master_.end_collection();  // anything later for this SYNC is stale
    if (complete) return true;
    if (lost) return false;
    ++counters_.reply_timeouts;
    Fault f;
    f.code = FaultCode::kReplyTimeout;
    f.sync = counter_;
    if (c.drives_missing() != 0 && c.window_end() < budget_end)
      f.expected = static_cast<std::uint32_t>(c.window() / 1000);  // closed by the synchronous window [us]
    for (std::size_t j = 0; j < kDrives; ++j)
      if ((c.drives_missing() & (1U << j)) != 0) f.nodes.set(hal::dict::drive_node(j));
    // Camera k's missing points in bits 4k..4k+3 (one camera: bits 0-3, as ever).
    f.value = 0;
    for (std::size_t k = 0; k < Cameras; ++k) {
      const auto missing = static_cast<std::uint32_t>(~c.camera_received(k) & 0x0FU);
      f.value |= missing << (hal::dict::kCameraPointCount * k);
      if (missing != 0) f.nodes.set(hal::dict::camera_node(k));
    }
    master_.raise(f);
    return false;
  }

  // False, with a kHeartbeatLost fault, when a slave's heartbeat is overdue:
  // its PDOs may still arrive, but the node's own supervision (of the master,
  // of its RPDOs) can no longer be relied on, so the cycle fails and the
  // executor stops safely instead of carrying on without it.
  bool slaves_supervised() noexcept {
    const NodeSet lost = master_.lost_slaves();
    if (!lost.any()) return true;
    ++counters_.heartbeat_losses;
    Fault f;
    f.code = FaultCode::kHeartbeatLost;
    f.node = lost.first();
    f.nodes = lost;
    master_.raise(f);
    return false;
  }

  [[nodiscard]] bool any_drive_faulted() const noexcept {
    for (std::uint8_t sw : master_.collector().statuswords())
      if ((sw & hal::dict::statusword::kFault) != 0) return true;
    return false;
  }

  bool send_halt(bool fault_reset) noexcept {
    hal::DriveControl c;
    c.enable = true;
    c.halt = true;
    c.fault_reset = fault_reset;
    if (!master_.send_setpoints({}, c, true)) return false;
    written_ = master_.last_sync();
    have_written_ = true;
    return true;
  }

  // After a fault (a safe stop, or a drive that reported one): a CiA 402 fault
  // reset before the next trial or return move, outside the trial's cycles.
  // SYNC; if a drive reports a fault, halt set-points with the fault-reset bit
  // (its rising edge clears the fault at the next SYNC), SYNC, halt set-points
  // with the bit low again, so the next rising edge works too.
  bool recover_drives() noexcept {
    ++counters_.recoveries;
    if (!sync_and_collect()) return false;
    if (any_drive_faulted()) {
      if (!send_halt(true) || !sync_and_collect() || !send_halt(false)) return false;
      if (any_drive_faulted()) {
        Fault f;
        f.code = FaultCode::kDriveFault;
        for (std::size_t j = 0; j < kDrives; ++j)
          if ((master_.collector().statuswords()[j] & hal::dict::statusword::kFault) != 0) {
            f.node = hal::dict::drive_node(j);
            f.value = master_.collector().statuswords()[j];
            break;
          }
        f.sync = counter_;
        master_.raise(f);
        return false;
      }
    } else if (!send_halt(false)) {
      return false;
    }
    needs_recovery_ = false;
    return true;
  }

  bool ensure_operational() noexcept {
    if (!master_.operational()) {
      master_.start_network(clock_.now());
      if (!serve_until([&] { return !master_.network_busy(); }, hal::kNever) || !master_.operational()) return false;
    }
    if (master_.config().layout == PdoLayout::kStandard) return enable_drives();
    return !needs_recovery_ || recover_drives();
  }

  // The standard layout: before every trial and return move the CiA 402 enable
  // sequence over SDO (a fault reset included), instead of the control byte's
  // enable and fault reset. No SYNC is sent meanwhile: the plant does not move.
  bool enable_drives() noexcept {
    master_.enable_drives(clock_.now());
    if (!serve_until([&] { return master_.drive_enable() != RequestState::kPending; }, hal::kNever) ||
        master_.drive_enable() != RequestState::kDone)
      return false;
    if (needs_recovery_) ++counters_.recoveries;
    needs_recovery_ = false;
    return true;
  }

  bool trial_request(hal::dict::TrialCommand command, hal::dict::TrialState expected) noexcept {
    master_.request_trial(trial_, command, expected, clock_.now());
    return serve_until([&] { return master_.trial_request() != RequestState::kPending; }, hal::kNever) &&
           master_.trial_request() == RequestState::kDone;
  }

  // Serves the bus until done() or `until` (then false). The master's own
  // timers bound every wait, so its state machines always make progress.
  template <typename Done>
  bool serve_until(Done done, Nanos until) noexcept {
    for (;;) {
      const Nanos now = clock_.now();
      const Nanos next = master_.process(now);
      if (done()) return true;
      if (now >= until) return false;
      (void)wait_for_frame(now, next < until ? next : until);
    }
  }

  // Waits until `until` for one frame and hands it to the master. False when
  // the wait timed out or failed (a link down is backed off).
  bool wait_for_frame(Nanos now, Nanos until) noexcept {
    hal::ReceivedFrame rx;
    const Nanos timeout = until > now ? until - now : 0;
    const hal::Status s = master_.transmitter().bus().receive(rx, timeout);
    if (s == hal::Status::kOk) {
      master_.on_frame(rx);
      return true;
    }
    if (s == hal::Status::kTimeout || s == hal::Status::kWouldBlock) return false;
    master_.on_receive_status(s);
    if (s == hal::Status::kErrorFrame || s == hal::Status::kBusOff) return true;
    // Link down, I/O error: do not spin; the next receive re-checks the link.
    const Nanos later = hal::add_saturating(now, config_.link_down_backoff);
    (void)clock_.sleep_until(later < until ? later : until);
    return false;
  }

  Master& master_;
  Clock& clock_;
  Image& image_;
  CellConfig config_;
  bool first_setpoint_ = true;
  std::uint16_t trial_ = 0;
  std::uint8_t counter_ = 0;
  Nanos sync_sent_ = 0;
  Nanos last_reply_rx_ = 0;
  hal::SyncCounter written_{};  // the SYNC whose set-points were sent last
  bool have_written_ = false;
  bool needs_recovery_ = false;  // a fault reset of the drives is due before the next trial
  CellCounters counters_{};
};

}  // namespace ilc::canopen
