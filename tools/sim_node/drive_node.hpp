// One simulated joint drive (node 1..6): CiA 402-style cyclic synchronous
// velocity drive as the dictionary defines it (hal/include/ilc/hal/dictionary.hpp).
//
//  - RPDO1 (0x200 + n) set-point: accepted only in Operational and only when it
//    carries the counter of the last SYNC (it was computed for that cycle);
//    anything else is counted and dropped. An accepted set-point is latched and
//    takes effect at the NEXT SYNC, velocity and control byte together (CANopen
//    synchronous RPDO). Without a new one the drive holds the previous set-point.
//  - Control byte: enable (follow the set-point), halt (zero velocity, stay
//    enabled), trial reset (drop the held set-point), fault reset (rising edge
//    clears a fault; an EMCY 0x0000 "error reset" reports it).
//  - Faults, each reported once by EMCY and answered by zero velocity until a
//    fault reset: RPDO timeout (0x8250: enabled, not halted and no set-point for
//    the timeout), master heartbeat lost (0x8130, while Operational).
//  - TPDO1 (0x180 + n) feedback answering each SYNC: position, velocity, the
//    statusword (operation enabled / fault / warning = velocity was clamped).
//  - Outside Operational the drive commands zero velocity (quick stop), sends no PDOs.
//
// The joint's motion itself is simulated by the world (SimNodes integrates all
// six joints together); the drive decides which velocity it commands.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "frame_sink.hpp"
#include "ilc/hal/can_bus.hpp"
#include "ilc/hal/drive_setpoint_codec.hpp"
#include "ilc/hal/sync_counter.hpp"
#include "nmt_slave.hpp"

namespace ilc::sim_node {

struct DriveCounters {
  std::uint64_t setpoints_accepted = 0;
  std::uint64_t setpoints_stale = 0;        // counter of another SYNC (late or early)
  std::uint64_t setpoints_malformed = 0;    // wrong length, range, reserved bits, ...
  std::uint64_t setpoints_not_operational = 0;
  std::uint64_t setpoints_replaced = 0;     // a second set-point for the same SYNC (the newer one wins)
  std::uint64_t setpoints_applied = 0;      // took effect at a SYNC
  std::uint64_t feedback_sent = 0;
  std::uint64_t feedback_encode_failures = 0;
  std::uint64_t rpdo_timeouts = 0;
  std::uint64_t heartbeat_faults = 0;
  std::uint64_t fault_resets = 0;
};

class DriveNode {
 public:
  DriveNode(std::uint8_t node, hal::Nanos heartbeat_period, hal::Nanos rpdo_timeout);

  [[nodiscard]] std::uint8_t node() const { return nmt_.node(); }
  NmtSlave& nmt() { return nmt_; }
  [[nodiscard]] const NmtSlave& nmt() const { return nmt_; }

  // Application reset (NMT reset node, start-up): disabled, no fault, nothing latched.
  void reset_application();

  void on_setpoint(const hal::ReceivedFrame& rx);
  // SYNC `counter` at `now`: the latched set-point takes effect. Returns the
  // joint velocity the drive commands from this SYNC on [rad/s].
  double on_sync(hal::SyncCounter counter, hal::Nanos now, FrameSink& sink);
  // The world clamped this joint's set-point in the last step (statusword warning).
  void set_velocity_clamped(bool clamped) { clamped_ = clamped; }
  // TPDO1 answering `counter` (Operational only).
  void send_feedback(hal::SyncCounter counter, double position, double velocity, FrameSink& sink);

  // Timers: the RPDO timeout.
  void poll(hal::Nanos now, FrameSink& sink);
  [[nodiscard]] hal::Nanos next_deadline() const;
  // The master's heartbeat is overdue.
  void on_master_lost(FrameSink& sink);

  [[nodiscard]] double commanded_velocity() const;
  [[nodiscard]] bool enabled() const { return enabled_; }
  [[nodiscard]] bool faulted() const { return fault_code_ != 0; }
  [[nodiscard]] std::uint16_t fault_code() const { return fault_code_; }
  [[nodiscard]] std::uint8_t statusword() const;
  [[nodiscard]] const DriveCounters& counters() const { return counters_; }

 private:
  void enter_fault(std::uint16_t code, FrameSink& sink);
  void send_emcy(std::uint16_t code, std::uint8_t error_register, FrameSink& sink);
  void take_effect(const hal::DriveSetpoint& sp, FrameSink& sink);

  NmtSlave nmt_;
  hal::Nanos rpdo_timeout_{};
  std::optional<hal::SyncCounter> last_sync_;
  std::optional<hal::DriveSetpoint> pending_;
  double held_velocity_ = 0.0;
  bool enabled_ = false;
  bool halted_ = false;
  bool clamped_ = false;
  bool fault_reset_bit_ = false;  // last control byte's fault reset bit (edge detection)
  std::uint16_t fault_code_ = 0;  // 0 = no fault
  hal::Nanos rpdo_deadline_{hal::kNever};
  DriveCounters counters_{};
};

}  // namespace ilc::sim_node
