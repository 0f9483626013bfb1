// A joint drive as a CANopen slave (nodes 1..6): CiA 402-style cyclic
// synchronous velocity, as the dictionary (hal/dictionary.hpp) and docs/can.md
// define it. Non-blocking: frames in through on_*(), timers through
// process(now) -> next timer, frames out through a Transmitter.
//
//  - RPDO1 (0x200 + n) set-point: accepted only in Operational and only when it
//    carries the counter of the last SYNC (it was computed for that cycle);
//    anything else is counted and dropped and does not touch the RPDO timeout.
//    An accepted set-point is latched and takes effect at the NEXT SYNC,
//    velocity and control byte together (CANopen synchronous RPDO). A second
//    accepted set-point for the same SYNC replaces the first. Without a new
//    one the drive holds the previous set-point.
//  - Control byte: enable (follow the set-point), halt (zero velocity, stay
//    enabled), trial reset (drop trial-local state: the statusword warning),
//    fault reset (its rising edge clears a fault; EMCY 0x0000 reports it).
//  - Faults, each reported once by EMCY (error register 0x11: generic +
//    communication) and answered by zero velocity until a fault reset:
//    RPDO timeout 0x8250 (enabled, not halted, Operational and no accepted
//    set-point for rpdo_timeout), master heartbeat lost 0x8130 (Operational;
//    consumption starts with the first master heartbeat received; a fault
//    only with 0x6007 = 1, the default: with the other option codes below the
//    drive sends the EMCY with error register 0x10 and reacts as 0x6007 says).
//  - TPDO1 (0x180 + n) answering each SYNC: position, velocity, statusword
//    (0x37 operation enabled, 0x50 switch-on disabled, 0x18 fault; bit 7
//    warning = the velocity was clamped in the last period).
//  - Outside Operational: zero velocity, no PDOs; leaving Operational disables
//    the drive (it needs an enabling set-point again) and stops the RPDO timeout.
//  - Power: the CiA 402 state machine (cia402_power_state.hpp). The control
//    byte of the project's set-point layout is read as a controlword: enable 1
//    is "enable operation" (from Switch on disabled through Ready to switch on
//    at once), enable 0 "disable voltage", halt bit 8, fault reset bit 7. An
//    SDO write of the controlword 0x6040 runs the same machine step by step.
//  - Object dictionary (drive_dictionary.hpp) served by an SDO server in
//    PreOperational and Operational: heartbeat producer time 0x1017, master
//    consumer time 0x1016, RPDO timeout 0x1400:5, abort connection option
//    code 0x6007 (what a lost master does: 0 nothing but the EMCY, 1 fault,
//    2 disable voltage, 3 quick stop), mode 0x6060 (9, cyclic synchronous
//    velocity, only), 0x60C2, 0x60FF; the actual values 0x6041, 0x6064, 0x606C.
//    NMT reset node restores every object to the configuration it was built
//    with, reset communication the 0x1000-0x1FFF ones (CiA 301).
//  - CiA 301 around the SYNC: 0x1005 (the SYNC's COB-ID, 0x80 only), 0x1006
//    communication cycle period and 0x1007 synchronous window length (us,
//    0 = not used), 0x1019 the SYNC counter's overflow (240, the master's;
//    changed only while 0x1006 is 0). The drive keeps its supervision
//    consistent with the cycle: a window longer than the cycle, or an RPDO
//    event timer not longer than it (it would trip every cycle), is refused
//    with 0x06040043. With a window, a synchronous TPDO that would go out
//    later than the window after its SYNC is not sent (CiA 301: the master
//    could not tell it from the next SYNC's answer) and counted.
//  - 0x1003, the pre-defined error field (error_history.hpp): every EMCY with
//    an error code the drive sends, newest first; 0 written to sub 0 clears it.
//  - Quick stop (controlword, or 0x6007 = 3 for a lost master) by 0x605A: 0
//    Switch on disabled at once; 1 / 5 ramp down on 0x6084, 2 / 6 on 0x6085
//    (1e-6 rad/s^2, one step per SYNC over the 0x60C2 interpolation period,
//    from the last actual velocity), then 1 / 2 Switch on disabled, 5 / 6 stay
//    in Quick stop active (enable operation leads back only from these).
//    0x6083 (profile acceleration) is stored only: in cyclic synchronous
//    velocity the master's set-points shape the motion (CiA 402: profile
//    accelerations belong to the profile modes, which this drive does not have).
//  - PDO mapping (pdo_channel.hpp): RPDO1, TPDO1, TPDO2 mapped over SDO. While
//    they hold the project layout (after a reset) the set-point and feedback
//    codecs of hal/ do the work, exactly as above; any other mapping is packed
//    and unpacked through the dictionary: a mapped RPDO is latched whole and
//    its objects are written at the next SYNC (a controlword runs the power
//    state machine, 0x60FF becomes the commanded velocity; a value out of range
//    is counted and dropped), with no counter to check (the master's
//    reception window does that); a TPDO is sent after every n-th SYNC.
// The motion itself is the owner's (a simulated arm, a motor): the drive
// decides the velocity it commands (on_sync) and reports what it is told.
#pragma once

#include <cstdint>

#include "ilc/canopen/cia402_power_state.hpp"
#include "ilc/canopen/drive_dictionary.hpp"
#include "ilc/canopen/error_history.hpp"
#include "ilc/canopen/nmt_slave.hpp"
#include "ilc/canopen/object_dictionary.hpp"
#include "ilc/canopen/pdo_channel.hpp"
#include "ilc/canopen/sdo_server.hpp"
#include "ilc/canopen/transmitter.hpp"
#include "ilc/hal/can_bus.hpp"
#include "ilc/hal/drive_setpoint_codec.hpp"
#include "ilc/hal/sync_counter.hpp"

namespace ilc::canopen {

struct DriveSlaveConfig {
  Nanos heartbeat_period = hal::dict::kHeartbeatPeriod;            // 0x1017
  Nanos master_heartbeat_timeout = hal::dict::kHeartbeatTimeout;   // 0x1016:1 (0 = not supervised)
  Nanos rpdo_timeout = hal::dict::kRpdoTimeout;                    // 0x1400:5 (0 = off)
  std::int16_t abort_connection = drive_od::kAbortFault;           // 0x6007
};

struct DriveCounters {
  std::uint64_t setpoints_accepted = 0;
  std::uint64_t setpoints_stale = 0;         // counter of another SYNC (late or early), or before any SYNC
  std::uint64_t setpoints_malformed = 0;     // wrong length, range, reserved bits, ...
  std::uint64_t setpoints_not_operational = 0;
  std::uint64_t setpoints_replaced = 0;      // a second set-point for the same SYNC (the newer one wins)
  std::uint64_t setpoints_applied = 0;       // took effect at a SYNC
  std::uint64_t feedback_sent = 0;
  std::uint64_t feedback_encode_failures = 0;
  std::uint64_t rpdo_timeouts = 0;
  std::uint64_t heartbeat_faults = 0;
  std::uint64_t fault_resets = 0;
  std::uint64_t master_heartbeats = 0;
  std::uint64_t sdo_refused = 0;             // SDO requests outside PreOperational / Operational
  std::uint64_t mapped_values_refused = 0;   // a mapped RPDO's object value the dictionary refused (range)
  std::uint64_t tpdos_outside_window = 0;    // synchronous TPDOs not sent: the window (0x1007) had passed
};

class DriveSlave final : private ObjectValues {
 public:
  DriveSlave(std::uint8_t node, const DriveSlaveConfig& config) noexcept;

  [[nodiscard]] std::uint8_t node() const noexcept { return nmt_.node(); }
  NmtSlave& nmt() noexcept { return nmt_; }
  [[nodiscard]] const NmtSlave& nmt() const noexcept { return nmt_; }

  // Application reset (NMT reset node, start-up): disabled, no fault, nothing
  // latched, master supervision restarts with the next master heartbeat;
  // every object back to the configuration (a communication reset included).
  void reset_application() noexcept;
  // Communication reset (NMT reset communication): the 0x1000-0x1FFF objects
  // back to the configuration; the drive's state and its fault stay.
  void reset_communication() noexcept;

  // An SDO request (0x600 + node), served from the drive's dictionary.
  void on_sdo_request(const hal::ReceivedFrame& rx, Transmitter& tx) noexcept;
  [[nodiscard]] ObjectDictionary dictionary() noexcept { return ObjectDictionary(drive_od::kTable, *this); }
  [[nodiscard]] const SdoServer& sdo() const noexcept { return sdo_; }

  // NMT moved the node out of Operational (to PreOperational or Stopped): the
  // drive disables (statusword 0x50), drops a latched set-point and stops its
  // RPDO timeout; a fault stays until a fault reset.
  void on_left_operational() noexcept;

  void on_setpoint(const hal::ReceivedFrame& rx) noexcept;
  // A fault of the drive itself that its owner detects (power stage
  // over-current, encoder, ...): the same fault state as the drive's own
  // (EMCY `code` with `error_register` once, zero velocity, statusword 0x18
  // until a fault reset). Ignored while already faulted and for code 0.
  void report_fault(std::uint16_t code, std::uint8_t error_register, Transmitter& tx) noexcept;
  // An event of the CAN controller the drive shares (overrun, error passive, bus-off
  // recovered): EMCY `code` with the communication error register, recorded in 0x1003;
  // the drive's state does not change.
  void report_communication_error(std::uint16_t code, Transmitter& tx) noexcept;
  void on_master_heartbeat(Nanos at) noexcept;
  // SYNC `counter` received at `at`: the latched set-point takes effect (and a
  // quick stop ramps down one step). Returns the joint velocity the drive
  // commands from this SYNC on [rad/s].
  double on_sync(hal::SyncCounter counter, Nanos at, Transmitter& tx) noexcept;
  // The owner clamped this joint's set-point in the last period (statusword warning).
  void set_velocity_clamped(bool clamped) noexcept { clamped_ = clamped; }
  // The TPDOs answering `counter`, sent at `now` (Operational only; not after
  // the synchronous window, when one is set).
  void send_feedback(hal::SyncCounter counter, double position, double velocity, Nanos now, Transmitter& tx) noexcept;

  // Timers at `now`: RPDO timeout, master heartbeat supervision. Returns the
  // next instant it has something to check (kNever if none).
  Nanos process(Nanos now, Transmitter& tx) noexcept;
  [[nodiscard]] Nanos next_timer() const noexcept;

  [[nodiscard]] double commanded_velocity() const noexcept;
  [[nodiscard]] bool enabled() const noexcept { return power_.operation_enabled(); }
  [[nodiscard]] cia402::PowerState power_state() const noexcept { return power_.state(); }
  [[nodiscard]] bool halted() const noexcept { return halted_; }
  [[nodiscard]] bool faulted() const noexcept { return fault_code_ != 0; }
  [[nodiscard]] std::uint16_t fault_code() const noexcept { return fault_code_; }
  // Statusword bits 0-7 as the feedback PDO carries them.
  [[nodiscard]] std::uint8_t statusword() const noexcept;
  // The whole statusword 0x6041 (bit 9 remote: the drive follows the network).
  [[nodiscard]] std::uint16_t statusword_object() const noexcept;
  [[nodiscard]] const DriveSlaveConfig& config() const noexcept { return config_; }
  [[nodiscard]] const ErrorHistory& errors() const noexcept { return errors_; }
  [[nodiscard]] std::int16_t quick_stop_option() const noexcept { return quick_stop_option_; }
  [[nodiscard]] const DriveCounters& counters() const noexcept { return counters_; }

 private:
  void enter_fault(std::uint16_t code, std::uint8_t error_register, Transmitter& tx) noexcept;
  void send_emcy(std::uint16_t code, std::uint8_t error_register, Transmitter& tx) noexcept;
  void take_effect(const hal::DriveSetpoint& sp, Transmitter& tx) noexcept;
  void apply_controlword(std::uint16_t cw, Transmitter& tx) noexcept;
  void begin_quick_stop() noexcept;
  // One SYNC's step of the quick stop ramp.
  void ramp_quick_stop() noexcept;
  [[nodiscard]] double interpolation_period() const noexcept;  // 0x60C2 [s]
  [[nodiscard]] SdoAbort check_cycle(Nanos rpdo_timeout, std::uint32_t period_us, std::uint32_t window_us) const noexcept;
  void reset_pdos() noexcept;
  [[nodiscard]] bool project_rpdo() const noexcept;
  [[nodiscard]] bool project_tpdo() const noexcept;
  void on_mapped_rpdo(const hal::ReceivedFrame& rx) noexcept;
  void apply_mapped_rpdo(Transmitter& tx) noexcept;
  void send_mapped_tpdo(const PdoChannel& pdo, Transmitter& tx) noexcept;
  SdoAbort write_pdo_object(const ObjectEntry& e, std::int64_t v) noexcept;
  void on_master_lost(Transmitter& tx) noexcept;
  // ObjectValues: the dictionary's values.
  void read(const ObjectEntry& e, std::span<std::uint8_t> out) const noexcept override;
  SdoAbort write(const ObjectEntry& e, std::span<const std::uint8_t> value) noexcept override;

  NmtSlave nmt_;
  DriveSlaveConfig built_;   // what resets restore
  DriveSlaveConfig config_;  // in force (SDO writes change it)
  SdoServer sdo_;
  cia402::PowerStateMachine power_;
  Transmitter* sdo_tx_ = nullptr;  // the transmitter of the SDO request being served (a controlword write may send EMCY)
  bool have_sync_ = false;
  hal::SyncCounter last_sync_{};
  bool have_pending_ = false;
  hal::DriveSetpoint pending_{};
  double held_velocity_ = 0.0;
  bool halted_ = false;
  std::uint16_t controlword_ = 0;     // 0x6040 as last applied
  std::int8_t mode_ = drive_od::kModeCyclicSynchronousVelocity;  // 0x6060
  std::uint8_t interpolation_value_ = 20;  // 0x60C2: 20 x 10^-3 s, the SYNC period
  std::int8_t interpolation_index_ = -3;
  std::int32_t position_raw_ = 0;       // 0x6064, the last feedback [1e-6 rad]
  std::int32_t velocity_raw_ = 0;       // 0x606C, the last feedback [1e-6 rad/s]
  std::int32_t velocity_pdo_raw_ = 0;   // 0x2001:1, the same in the feedback PDO's 1e-3 rad/s
  std::uint8_t setpoint_counter_ = 0;   // 0x2000: the last accepted set-point's counter and control byte
  std::uint8_t setpoint_control_ = 0;
  std::uint8_t feedback_counter_ = 0;   // 0x2001:3
  PdoChannel rpdo_{};                   // RPDO1
  std::array<PdoChannel, 2> tpdo_{};    // TPDO1, TPDO2
  std::array<std::uint8_t, hal::kMaxClassicLength> mapped_rpdo_{};  // a mapped RPDO latched for the next SYNC
  bool have_mapped_pending_ = false;
  std::uint32_t syncs_seen_ = 0;        // for TPDO transmission types n > 1
  bool clamped_ = false;
  ErrorHistory errors_;                  // 0x1003
  std::uint32_t cycle_period_us_ = 0;    // 0x1006
  std::uint32_t sync_window_us_ = 0;     // 0x1007
  Nanos sync_at_ = 0;                    // the last SYNC's receive time: its window's start
  std::int16_t quick_stop_option_ = drive_od::kDefaultQuickStopOption;               // 0x605A
  std::uint32_t profile_acceleration_ = drive_od::kDefaultProfileAcceleration;        // 0x6083
  std::uint32_t profile_deceleration_ = drive_od::kDefaultProfileAcceleration;        // 0x6084
  std::uint32_t quick_stop_deceleration_ = drive_od::kDefaultQuickStopDeceleration;   // 0x6085
  double actual_velocity_ = 0.0;    // the last feedback's [rad/s]: where a quick stop ramp starts
  double stopping_velocity_ = 0.0;  // commanded while Quick stop active
  std::uint16_t fault_code_ = 0;  // 0 = no fault
  Nanos rpdo_deadline_ = hal::kNever;
  bool master_watched_ = false;   // a master heartbeat has been received since the reset
  bool master_lost_ = false;      // reported lost, not heard since
  Nanos master_last_ = 0;
  DriveCounters counters_{};
};

}  // namespace ilc::canopen
