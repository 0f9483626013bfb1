#include "drive_node.hpp"

#include "ilc/hal/drive_feedback_codec.hpp"
#include "ilc/hal/emcy_codec.hpp"

namespace ilc::sim_node {

namespace sw = hal::dict::statusword;

DriveNode::DriveNode(std::uint8_t node, hal::Nanos heartbeat_period, hal::Nanos rpdo_timeout)
    : nmt_(node, heartbeat_period), rpdo_timeout_(rpdo_timeout) {}

void DriveNode::reset_application() {
  last_sync_.reset();
  pending_.reset();
  held_velocity_ = 0.0;
  enabled_ = false;
  halted_ = false;
  clamped_ = false;
  fault_reset_bit_ = false;
  fault_code_ = 0;
  rpdo_deadline_ = hal::kNever;
}

void DriveNode::on_setpoint(const hal::ReceivedFrame& rx) {
  if (!nmt_.operational()) {
    ++counters_.setpoints_not_operational;
    return;
  }
  if (!last_sync_) {  // nothing to have been computed for yet
    ++counters_.setpoints_stale;
    return;
  }
  const auto sp = hal::decode_drive_setpoint(rx.frame, node(), *last_sync_);
  if (!sp) {
    if (sp.status() == hal::CodecStatus::kWrongSyncCounter) {
      ++counters_.setpoints_stale;
    } else {
      ++counters_.setpoints_malformed;
    }
    return;
  }
  if (pending_) ++counters_.setpoints_replaced;
  pending_ = sp.value();
  ++counters_.setpoints_accepted;
  const hal::DriveControl& c = sp.value().control;
  rpdo_deadline_ = (c.enable && !c.halt) ? rx.timestamp + rpdo_timeout_ : hal::kNever;
}

void DriveNode::take_effect(const hal::DriveSetpoint& sp, FrameSink& sink) {
  const hal::DriveControl& c = sp.control;
  if (c.fault_reset && !fault_reset_bit_ && faulted()) {  // CiA 402: acts on the rising edge
    fault_code_ = 0;
    ++counters_.fault_resets;
    send_emcy(hal::dict::emcy_code::kErrorReset, 0, sink);
  }
  fault_reset_bit_ = c.fault_reset;
  if (c.trial_reset) clamped_ = false;  // trial-local state: the last trial's warning
  enabled_ = c.enable;
  halted_ = c.halt;
  held_velocity_ = sp.target_velocity;
  ++counters_.setpoints_applied;
}

double DriveNode::on_sync(hal::SyncCounter counter, hal::Nanos now, FrameSink& sink) {
  poll(now, sink);  // a timeout that expired before this SYNC counts first
  if (pending_) {
    take_effect(*pending_, sink);
    pending_.reset();
  }
  last_sync_ = counter;
  return commanded_velocity();
}

double DriveNode::commanded_velocity() const {
  if (!nmt_.operational() || !enabled_ || halted_ || faulted()) return 0.0;
  return held_velocity_;
}

std::uint8_t DriveNode::statusword() const {
  if (faulted()) return sw::kFault | sw::kVoltageEnabled;
  std::uint8_t s = 0;
  if (enabled_) {
    s = sw::kReadyToSwitchOn | sw::kSwitchedOn | sw::kOperationEnabled | sw::kVoltageEnabled | sw::kQuickStop;
  } else {
    s = sw::kSwitchOnDisabled | sw::kVoltageEnabled;
  }
  if (clamped_) s |= sw::kWarning;
  return s;
}

void DriveNode::send_feedback(hal::SyncCounter counter, double position, double velocity, FrameSink& sink) {
  if (!nmt_.operational()) return;
  const auto frame = hal::encode_drive_feedback(node(), {position, velocity, statusword(), counter});
  if (!frame) {  // |q| > 100 rad or |qdot| > 32 rad/s cannot be reported; the master times out and says so
    ++counters_.feedback_encode_failures;
    return;
  }
  sink.emit(frame.value());
  ++counters_.feedback_sent;
}

void DriveNode::poll(hal::Nanos now, FrameSink& sink) {
  if (now <= rpdo_deadline_) return;
  rpdo_deadline_ = hal::kNever;
  if (!nmt_.operational() || !enabled_ || halted_ || faulted()) return;
  ++counters_.rpdo_timeouts;
  enter_fault(hal::dict::emcy_code::kRpdoTimeout, sink);
}

hal::Nanos DriveNode::next_deadline() const {
  return rpdo_deadline_ == hal::kNever ? rpdo_deadline_ : rpdo_deadline_ + hal::nanoseconds(1);
}

void DriveNode::on_master_lost(FrameSink& sink) {
  if (!nmt_.operational() || faulted()) return;
  ++counters_.heartbeat_faults;
  enter_fault(hal::dict::emcy_code::kHeartbeatLost, sink);
}

void DriveNode::enter_fault(std::uint16_t code, FrameSink& sink) {
  fault_code_ = code;
  pending_.reset();
  rpdo_deadline_ = hal::kNever;
  send_emcy(code, hal::dict::error_register::kGeneric | hal::dict::error_register::kCommunication, sink);
}

void DriveNode::send_emcy(std::uint16_t code, std::uint8_t error_register, FrameSink& sink) {
  if (!nmt_.emcy_allowed()) return;
  hal::Emcy e;
  e.node = node();
  e.code = code;
  e.error_register = error_register;
  const auto frame = hal::encode_emcy(e);
  if (frame) sink.emit(frame.value());
}

}  // namespace ilc::sim_node
