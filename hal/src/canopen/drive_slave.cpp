#include "ilc/canopen/drive_slave.hpp"

#include "ilc/hal/drive_feedback_codec.hpp"
#include "ilc/hal/emcy_codec.hpp"

namespace ilc::canopen {

namespace sw = hal::dict::statusword;

namespace {
// The drive's own supervision faults: generic + communication (0x11).
constexpr std::uint8_t kCommunicationFault =
    hal::dict::error_register::kGeneric | hal::dict::error_register::kCommunication;
}  // namespace

DriveSlave::DriveSlave(std::uint8_t node, const DriveSlaveConfig& config) noexcept
    : nmt_(node, config.heartbeat_period), config_(config) {}

void DriveSlave::reset_application() noexcept {
  have_sync_ = false;
  have_pending_ = false;
  held_velocity_ = 0.0;
  enabled_ = false;
  halted_ = false;
  clamped_ = false;
  fault_reset_bit_ = false;
  fault_code_ = 0;
  rpdo_deadline_ = hal::kNever;
  master_watched_ = false;
  master_lost_ = false;
}

void DriveSlave::on_left_operational() noexcept {
  have_pending_ = false;
  enabled_ = false;
  halted_ = false;
  rpdo_deadline_ = hal::kNever;
}

void DriveSlave::on_setpoint(const hal::ReceivedFrame& rx) noexcept {
  if (!nmt_.operational()) {
    ++counters_.setpoints_not_operational;
    return;
  }
  if (!have_sync_) {  // nothing to have been computed for yet
    ++counters_.setpoints_stale;
    return;
  }
  const auto sp = hal::decode_drive_setpoint(rx.frame, node(), last_sync_);
  if (!sp) {
    if (sp.status() == hal::CodecStatus::kWrongSyncCounter) {
      ++counters_.setpoints_stale;
    } else {
      ++counters_.setpoints_malformed;
    }
    return;
  }
  if (have_pending_) ++counters_.setpoints_replaced;
  pending_ = sp.value();
  have_pending_ = true;
  ++counters_.setpoints_accepted;
  const hal::DriveControl& c = sp.value().control;
  rpdo_deadline_ = (c.enable && !c.halt) ? hal::add_saturating(rx.timestamp, config_.rpdo_timeout) : hal::kNever;
}

void DriveSlave::on_master_heartbeat(Nanos at) noexcept {
  ++counters_.master_heartbeats;
  if (!master_watched_ || at > master_last_) master_last_ = at;
  master_watched_ = true;  // CiA 301: consumption starts with the first heartbeat received
  master_lost_ = false;
}

void DriveSlave::take_effect(const hal::DriveSetpoint& sp, Transmitter& tx) noexcept {
  const hal::DriveControl& c = sp.control;
  if (c.fault_reset && !fault_reset_bit_ && faulted()) {  // CiA 402: acts on the rising edge
    fault_code_ = 0;
    ++counters_.fault_resets;
    send_emcy(hal::dict::emcy_code::kErrorReset, 0, tx);
  }
  fault_reset_bit_ = c.fault_reset;
  if (c.trial_reset) clamped_ = false;  // trial-local state: the last trial's warning
  enabled_ = c.enable;
  halted_ = c.halt;
  held_velocity_ = sp.target_velocity;
  ++counters_.setpoints_applied;
}

double DriveSlave::on_sync(hal::SyncCounter counter, Nanos now, Transmitter& tx) noexcept {
  (void)process(now, tx);  // a timeout that expired before this SYNC counts first
  if (have_pending_) {
    take_effect(pending_, tx);
    have_pending_ = false;
  }
  last_sync_ = counter;
  have_sync_ = true;
  return commanded_velocity();
}

double DriveSlave::commanded_velocity() const noexcept {
  if (!nmt_.operational() || !enabled_ || halted_ || faulted()) return 0.0;
  return held_velocity_;
}

std::uint8_t DriveSlave::statusword() const noexcept {
  if (faulted()) return sw::kFault | sw::kVoltageEnabled;  // 0x18
  std::uint8_t s = 0;
  if (enabled_) {
    s = sw::kReadyToSwitchOn | sw::kSwitchedOn | sw::kOperationEnabled | sw::kVoltageEnabled | sw::kQuickStop;  // 0x37
  } else {
    s = sw::kSwitchOnDisabled | sw::kVoltageEnabled;  // 0x50
  }
  if (clamped_) s |= sw::kWarning;
  return s;
}

void DriveSlave::send_feedback(hal::SyncCounter counter, double position, double velocity, Transmitter& tx) noexcept {
  if (!nmt_.operational()) return;
  const auto frame = hal::encode_drive_feedback(node(), {position, velocity, statusword(), counter});
  if (!frame) {  // |q| > 100 rad or |qdot| > 32 rad/s cannot be reported; the master times out and says so
    ++counters_.feedback_encode_failures;
    return;
  }
  if (tx.send(frame.value()) == hal::Status::kOk) ++counters_.feedback_sent;
}

Nanos DriveSlave::process(Nanos now, Transmitter& tx) noexcept {
  if (now > rpdo_deadline_) {
    rpdo_deadline_ = hal::kNever;
    if (nmt_.operational() && enabled_ && !halted_ && !faulted()) {
      ++counters_.rpdo_timeouts;
      enter_fault(hal::dict::emcy_code::kRpdoTimeout, kCommunicationFault, tx);
    }
  }
  if (master_watched_ && !master_lost_ && now - master_last_ > config_.master_heartbeat_timeout) {
    master_lost_ = true;
    if (nmt_.operational() && !faulted()) {
      ++counters_.heartbeat_faults;
      enter_fault(hal::dict::emcy_code::kHeartbeatLost, kCommunicationFault, tx);
    }
  }
  return next_timer();
}

Nanos DriveSlave::next_timer() const noexcept {
  Nanos t = rpdo_deadline_ == hal::kNever ? hal::kNever : hal::add_saturating(rpdo_deadline_, 1);
  if (master_watched_ && !master_lost_) {
    const Nanos m = hal::add_saturating(hal::add_saturating(master_last_, config_.master_heartbeat_timeout), 1);
    if (m < t) t = m;
  }
  return t;
}

void DriveSlave::report_fault(std::uint16_t code, std::uint8_t error_register, Transmitter& tx) noexcept {
  if (code == 0 || faulted()) return;
  enter_fault(code, error_register, tx);
}

void DriveSlave::enter_fault(std::uint16_t code, std::uint8_t error_register, Transmitter& tx) noexcept {
  fault_code_ = code;
  have_pending_ = false;
  rpdo_deadline_ = hal::kNever;
  send_emcy(code, error_register, tx);
}

void DriveSlave::send_emcy(std::uint16_t code, std::uint8_t error_register, Transmitter& tx) noexcept {
  if (!nmt_.emcy_allowed()) return;
  hal::Emcy e;
  e.node = node();
  e.code = code;
  e.error_register = error_register;
  const auto frame = hal::encode_emcy(e);
  if (frame) (void)tx.send(frame.value());
}

}  // namespace ilc::canopen
