#include "ilc/canopen/drive_slave.hpp"

#include <algorithm>
#include <cmath>

#include "ilc/hal/drive_feedback_codec.hpp"
#include "ilc/hal/emcy_codec.hpp"

namespace ilc::canopen {

namespace sw = hal::dict::statusword;
namespace cw = cia402::controlword;

namespace {
// The drive's own supervision faults: generic + communication (0x11).
constexpr std::uint8_t kCommunicationFault =
    hal::dict::error_register::kGeneric | hal::dict::error_register::kCommunication;
constexpr Nanos kMs = hal::milliseconds(1);

std::int32_t to_raw(double v, double resolution) {
  const double r = std::round(v / resolution);
  if (!(r < 2147483647.0)) return 2147483647;  // the actual values are reported, never refused
  if (!(r > -2147483648.0)) return -2147483647 - 1;
  return static_cast<std::int32_t>(r);
}
}  // namespace

DriveSlave::DriveSlave(std::uint8_t node, const DriveSlaveConfig& config) noexcept
    : nmt_(node, config.heartbeat_period), built_(config), config_(config), sdo_(node) {
  power_.reset();
  reset_pdos();
}

void DriveSlave::reset_pdos() noexcept {
  // The power-on mapping: the project layout (RPDO1, TPDO1); TPDO2 not valid.
  rpdo_ = PdoChannel{};
  rpdo_.direction = PdoDirection::kReceive;
  rpdo_.can_id = hal::dict::drive_setpoint_cob(node());
  rpdo_.valid = true;
  rpdo_.count = static_cast<std::uint8_t>(drive_od::kRpdo1Mapping.size());
  std::copy(drive_od::kRpdo1Mapping.begin(), drive_od::kRpdo1Mapping.end(), rpdo_.entries.begin());
  for (std::size_t t = 0; t < tpdo_.size(); ++t) {
    tpdo_[t] = PdoChannel{};
    tpdo_[t].direction = PdoDirection::kTransmit;
    tpdo_[t].can_id = hal::dict::cob_id(t == 0 ? hal::dict::kCobTpdo1Base : hal::dict::kCobTpdo2Base, node());
  }
  tpdo_[0].valid = true;
  tpdo_[0].count = static_cast<std::uint8_t>(drive_od::kTpdo1Mapping.size());
  std::copy(drive_od::kTpdo1Mapping.begin(), drive_od::kTpdo1Mapping.end(), tpdo_[0].entries.begin());
  have_mapped_pending_ = false;
}

bool DriveSlave::project_rpdo() const noexcept { return rpdo_.valid && rpdo_.maps(drive_od::kRpdo1Mapping); }
bool DriveSlave::project_tpdo() const noexcept {
  return tpdo_[0].valid && tpdo_[0].transmission_type == 1 && tpdo_[0].maps(drive_od::kTpdo1Mapping);
}

void DriveSlave::reset_communication() noexcept {
  reset_pdos();
  errors_.clear();
  cycle_period_us_ = 0;
  sync_window_us_ = 0;
  config_.heartbeat_period = built_.heartbeat_period;
  config_.master_heartbeat_timeout = built_.master_heartbeat_timeout;
  config_.rpdo_timeout = built_.rpdo_timeout;
  nmt_.set_heartbeat_period(config_.heartbeat_period);
  sdo_.reset();
}

void DriveSlave::reset_application() noexcept {
  reset_communication();
  config_ = built_;
  have_sync_ = false;
  have_pending_ = false;
  held_velocity_ = 0.0;
  power_.reset();
  halted_ = false;
  clamped_ = false;
  controlword_ = 0;
  mode_ = drive_od::kModeCyclicSynchronousVelocity;
  interpolation_value_ = 20;
  interpolation_index_ = -3;
  quick_stop_option_ = drive_od::kDefaultQuickStopOption;
  power_.set_quick_stop_returns(quick_stop_option_ >= drive_od::kQuickStopSlowDownStay);
  profile_acceleration_ = drive_od::kDefaultProfileAcceleration;
  profile_deceleration_ = drive_od::kDefaultProfileAcceleration;
  quick_stop_deceleration_ = drive_od::kDefaultQuickStopDeceleration;
  actual_velocity_ = 0.0;
  stopping_velocity_ = 0.0;
  fault_code_ = 0;
  rpdo_deadline_ = hal::kNever;
  master_watched_ = false;
  master_lost_ = false;
}

void DriveSlave::on_left_operational() noexcept {
  have_pending_ = false;
  have_mapped_pending_ = false;
  if (!power_.faulted()) {
    // Disable voltage, without touching the fault reset's edge memory: a fault
    // stays until a fault reset, whose edge counts from the last set-point.
    power_.reset_keeping_edge();
  }
  halted_ = false;
  rpdo_deadline_ = hal::kNever;
}

void DriveSlave::on_setpoint(const hal::ReceivedFrame& rx) noexcept {
  if (!nmt_.operational()) {
    ++counters_.setpoints_not_operational;
    return;
  }
  if (!project_rpdo()) {
    on_mapped_rpdo(rx);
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
  setpoint_counter_ = rx.frame[4];
  setpoint_control_ = rx.frame[5];
  const hal::DriveControl& c = sp.value().control;
  rpdo_deadline_ = (c.enable && !c.halt && config_.rpdo_timeout > 0)
                       ? hal::add_saturating(rx.timestamp, config_.rpdo_timeout)
                       : hal::kNever;
}

void DriveSlave::on_master_heartbeat(Nanos at) noexcept {
  ++counters_.master_heartbeats;
  if (!master_watched_ || at > master_last_) master_last_ = at;
  master_watched_ = true;  // CiA 301: consumption starts with the first heartbeat received
  master_lost_ = false;
}

void DriveSlave::apply_controlword(std::uint16_t word, Transmitter& tx) noexcept {
  controlword_ = word;
  const bool stopping = power_.state() == cia402::PowerState::kQuickStopActive;
  if (power_.apply(word)) {  // a fault reset (rising edge of bit 7 while in Fault)
    fault_code_ = 0;
    ++counters_.fault_resets;
    send_emcy(hal::dict::emcy_code::kErrorReset, 0, tx);
  }
  halted_ = (word & cw::kHalt) != 0;
  if (!stopping && power_.state() == cia402::PowerState::kQuickStopActive) begin_quick_stop();
}

void DriveSlave::begin_quick_stop() noexcept {
  stopping_velocity_ = actual_velocity_;
  if (quick_stop_option_ == drive_od::kQuickStopDisable) {
    stopping_velocity_ = 0.0;
    power_.end_quick_stop();  // disable drive function: no ramp
  }
}

double DriveSlave::interpolation_period() const noexcept {
  // value x 10^index s, without libm (the firmware images link none but sqrt and round).
  double p = interpolation_value_;
  for (int i = 0; i < interpolation_index_; ++i) p *= 10.0;
  for (int i = interpolation_index_; i < 0; ++i) p /= 10.0;
  return p;
}

void DriveSlave::ramp_quick_stop() noexcept {
  const bool slow_down = quick_stop_option_ == drive_od::kQuickStopSlowDown ||
                         quick_stop_option_ == drive_od::kQuickStopSlowDownStay;
  const std::uint32_t a = slow_down ? profile_deceleration_ : quick_stop_deceleration_;
  const double step = static_cast<double>(a) * 1e-6 * interpolation_period();
  // A period of 0 s (0x60C2 value 0) leaves no time to ramp in: stop at once.
  if (!(step > 0.0) || std::fabs(stopping_velocity_) <= step) {
    stopping_velocity_ = 0.0;
  } else {
    stopping_velocity_ -= std::copysign(step, stopping_velocity_);
  }
  const bool leaves = quick_stop_option_ == drive_od::kQuickStopSlowDown || quick_stop_option_ == drive_od::kQuickStopRamp;
  if (stopping_velocity_ == 0.0 && leaves) power_.end_quick_stop();
}

void DriveSlave::take_effect(const hal::DriveSetpoint& sp, Transmitter& tx) noexcept {
  const hal::DriveControl& c = sp.control;
  // The control byte as a controlword: enable -> enable operation (passing
  // Ready to switch on at once, as the layout has no separate shutdown step).
  const std::uint16_t common = static_cast<std::uint16_t>((c.fault_reset ? cw::kFaultReset : 0) | (c.halt ? cw::kHalt : 0));
  if (c.enable) {
    apply_controlword(common | cw::kCmdEnableOperation, tx);
    if (power_.state() == cia402::PowerState::kSwitchOnDisabled) {
      apply_controlword(common | cw::kCmdShutdown, tx);
      apply_controlword(common | cw::kCmdEnableOperation, tx);
    }
  } else {
    apply_controlword(common | cw::kCmdDisableVoltage, tx);
  }
  if (c.trial_reset) clamped_ = false;  // trial-local state: the last trial's warning
  held_velocity_ = sp.target_velocity;
  ++counters_.setpoints_applied;
}

void DriveSlave::on_mapped_rpdo(const hal::ReceivedFrame& rx) noexcept {
  const hal::CanFrame& f = rx.frame;
  if (!rpdo_.valid || f.is_extended() || f.is_remote() || f.is_fd() || f.size() < rpdo_.bytes()) {
    ++counters_.setpoints_malformed;  // not a PDO, or shorter than its mapping (CiA 301: not processed)
    return;
  }
  if (have_mapped_pending_) ++counters_.setpoints_replaced;
  for (std::size_t i = 0; i < rpdo_.bytes(); ++i) mapped_rpdo_[i] = f[i];
  have_mapped_pending_ = true;
  ++counters_.setpoints_accepted;
  rpdo_deadline_ = config_.rpdo_timeout > 0 ? hal::add_saturating(rx.timestamp, config_.rpdo_timeout) : hal::kNever;
}

void DriveSlave::apply_mapped_rpdo(Transmitter& tx) noexcept {
  ObjectDictionary od = dictionary();
  sdo_tx_ = &tx;  // a controlword may reset a fault (EMCY)
  std::size_t at = 0;
  for (std::uint32_t e : rpdo_.mapping()) {
    const std::size_t n = mapped_bits(e) / 8U;
    if (od.download(mapped_index(e), mapped_sub(e), std::span<const std::uint8_t>(mapped_rpdo_.data() + at, n)) !=
        SdoAbort::kNone)
      ++counters_.mapped_values_refused;
    at += n;
  }
  sdo_tx_ = nullptr;
  ++counters_.setpoints_applied;
}

void DriveSlave::send_mapped_tpdo(const PdoChannel& pdo, Transmitter& tx) noexcept {
  if (!pdo.valid || pdo.count == 0 || syncs_seen_ % pdo.transmission_type != 0) return;
  std::array<std::uint8_t, hal::kMaxClassicLength> b{};
  ObjectDictionary od = dictionary();
  const std::size_t n = pdo.pack(od, b);
  const auto frame = hal::CanFrame::classic(pdo.can_id, std::span<const std::uint8_t>(b.data(), n));
  if (n == 0 || !frame) {
    ++counters_.feedback_encode_failures;
    return;
  }
  if (tx.send(frame.value()) == hal::Status::kOk) ++counters_.feedback_sent;
}

double DriveSlave::on_sync(hal::SyncCounter counter, Nanos now, Transmitter& tx) noexcept {
  (void)process(now, tx);  // a timeout that expired before this SYNC counts first
  ++syncs_seen_;
  if (have_pending_) {
    take_effect(pending_, tx);
    have_pending_ = false;
  }
  if (have_mapped_pending_) {
    apply_mapped_rpdo(tx);
    have_mapped_pending_ = false;
  }
  if (power_.state() == cia402::PowerState::kQuickStopActive) ramp_quick_stop();
  last_sync_ = counter;
  sync_at_ = now;
  have_sync_ = true;
  return commanded_velocity();
}

double DriveSlave::commanded_velocity() const noexcept {
  if (!nmt_.operational() || faulted()) return 0.0;
  if (power_.state() == cia402::PowerState::kQuickStopActive) return stopping_velocity_;
  if (!power_.operation_enabled() || halted_) return 0.0;
  return held_velocity_;
}

std::uint8_t DriveSlave::statusword() const noexcept {
  if (faulted()) return sw::kFault | sw::kVoltageEnabled;  // 0x18
  auto s = static_cast<std::uint8_t>(power_.statusword());  // 0x37 enabled, 0x50 disabled, 0x17 quick stop, ...
  if (clamped_) s |= sw::kWarning;
  return s;
}

std::uint16_t DriveSlave::statusword_object() const noexcept {
  return static_cast<std::uint16_t>(statusword() | cia402::statusword::kRemote);
}

void DriveSlave::send_feedback(hal::SyncCounter counter, double position, double velocity, Nanos now,
                               Transmitter& tx) noexcept {
  if (!nmt_.operational()) return;
  actual_velocity_ = velocity;
  position_raw_ = to_raw(position, hal::dict::kPositionResolution);
  velocity_raw_ = to_raw(velocity, hal::dict::kTargetVelocityResolution);
  velocity_pdo_raw_ = to_raw(velocity, hal::dict::kVelocityActualResolution);
  feedback_counter_ = counter.value();
  velocity_pdo_raw_ = std::clamp<std::int32_t>(velocity_pdo_raw_, -32768, 32767);  // 0x2001:1 is an INTEGER16
  if (sync_window_us_ != 0 && now > hal::add_saturating(sync_at_, hal::microseconds(sync_window_us_))) {
    // Too late for the SYNC it answers (CiA 301: not sent after the window); the actual values are updated.
    ++counters_.tpdos_outside_window;
    return;
  }
  if (project_tpdo()) {
    const auto frame = hal::encode_drive_feedback(node(), {position, velocity, statusword(), counter});
    if (!frame) {  // |q| > 100 rad or |qdot| > 32 rad/s cannot be reported; the master times out and says so
      ++counters_.feedback_encode_failures;
    } else if (tx.send(frame.value()) == hal::Status::kOk) {
      ++counters_.feedback_sent;
    }
  } else {
    send_mapped_tpdo(tpdo_[0], tx);
  }
  send_mapped_tpdo(tpdo_[1], tx);
}

void DriveSlave::on_master_lost(Transmitter& tx) noexcept {
  // CiA 301: the heartbeat consumer's event is an EMCY; CiA 402 0x6007: the reaction.
  switch (config_.abort_connection) {
    case drive_od::kAbortFault:
      ++counters_.heartbeat_faults;
      enter_fault(hal::dict::emcy_code::kHeartbeatLost, kCommunicationFault, tx);
      return;
    case drive_od::kAbortDisableVoltage:
      apply_controlword(cw::kCmdDisableVoltage, tx);
      break;
    case drive_od::kAbortQuickStop:
      apply_controlword(cw::kCmdQuickStop, tx);
      break;
    default: break;  // no action: the drive goes on with its last set-point
  }
  send_emcy(hal::dict::emcy_code::kHeartbeatLost, hal::dict::error_register::kCommunication, tx);
}

Nanos DriveSlave::process(Nanos now, Transmitter& tx) noexcept {
  if (now > rpdo_deadline_) {
    rpdo_deadline_ = hal::kNever;
    if (nmt_.operational() && power_.operation_enabled() && !halted_ && !faulted()) {
      ++counters_.rpdo_timeouts;
      enter_fault(hal::dict::emcy_code::kRpdoTimeout, kCommunicationFault, tx);
    }
  }
  if (master_watched_ && !master_lost_ && config_.master_heartbeat_timeout > 0 &&
      now - master_last_ > config_.master_heartbeat_timeout) {
    master_lost_ = true;
    if (nmt_.operational() && !faulted()) on_master_lost(tx);
  }
  (void)sdo_.process(now, tx);
  return next_timer();
}

Nanos DriveSlave::next_timer() const noexcept {
  Nanos t = rpdo_deadline_ == hal::kNever ? hal::kNever : hal::add_saturating(rpdo_deadline_, 1);
  if (master_watched_ && !master_lost_ && config_.master_heartbeat_timeout > 0) {
    const Nanos m = hal::add_saturating(hal::add_saturating(master_last_, config_.master_heartbeat_timeout), 1);
    if (m < t) t = m;
  }
  if (sdo_.next_timer() < t) t = sdo_.next_timer();
  return t;
}

void DriveSlave::report_fault(std::uint16_t code, std::uint8_t error_register, Transmitter& tx) noexcept {
  if (code == 0 || faulted()) return;
  enter_fault(code, error_register, tx);
}

void DriveSlave::enter_fault(std::uint16_t code, std::uint8_t error_register, Transmitter& tx) noexcept {
  fault_code_ = code;
  power_.fault();
  have_pending_ = false;
  have_mapped_pending_ = false;
  rpdo_deadline_ = hal::kNever;
  send_emcy(code, error_register, tx);
}

void DriveSlave::report_communication_error(std::uint16_t code, Transmitter& tx) noexcept {
  send_emcy(code, hal::dict::error_register::kCommunication, tx);
}

void DriveSlave::send_emcy(std::uint16_t code, std::uint8_t error_register, Transmitter& tx) noexcept {
  if (!nmt_.emcy_allowed()) return;
  errors_.record(code);  // what the EMCY signals is history (0x1003); an error reset is not recorded
  hal::Emcy e;
  e.node = node();
  e.code = code;
  e.error_register = error_register;
  const auto frame = hal::encode_emcy(e);
  if (frame) (void)tx.send(frame.value());
}

// --------------------------------------------------------------- the dictionary

void DriveSlave::on_sdo_request(const hal::ReceivedFrame& rx, Transmitter& tx) noexcept {
  if (!nmt_.sdo_allowed()) {
    ++counters_.sdo_refused;
    return;
  }
  ObjectDictionary od = dictionary();
  sdo_tx_ = &tx;
  sdo_.on_request(rx, od, tx);
  sdo_tx_ = nullptr;
}

void DriveSlave::read(const ObjectEntry& e, std::span<std::uint8_t> out) const noexcept {
  const std::uint8_t error_register = faulted() ? kCommunicationFault : 0;
  if (read_communication_object(e, out, drive_od::kIdentity, node(), error_register, config_.heartbeat_period)) return;
  auto mapping_entry = [&](const PdoChannel& p) {
    encode_integer(e.sub == 0 ? static_cast<std::int64_t>(p.count) : static_cast<std::int64_t>(p.entries[e.sub - 1U]),
                   out);
  };
  switch (e.index) {
    case 0x1003: errors_.read(e, out); return;
    case 0x1005: encode_integer(hal::dict::kCobSync, out); return;
    case 0x1006: encode_integer(cycle_period_us_, out); return;
    case 0x1007: encode_integer(sync_window_us_, out); return;
    case 0x1016:
      if (e.sub == 0) {
        encode_integer(1, out);
      } else {
        const std::int64_t ms = config_.master_heartbeat_timeout / kMs;
        encode_integer(ms == 0 ? 0 : (std::int64_t{hal::dict::kMasterNode} << 16 | ms), out);
      }
      return;
    case 0x1019: encode_integer(drive_od::kSyncCounterOverflow, out); return;
    case 0x1400:
      if (e.sub == 0) encode_integer(5, out);
      if (e.sub == 1) encode_integer(rpdo_.cob_id(), out);
      if (e.sub == 2) encode_integer(rpdo_.transmission_type, out);
      if (e.sub == 5) encode_integer(config_.rpdo_timeout / kMs, out);
      return;
    case 0x1600: mapping_entry(rpdo_); return;
    case 0x1800:
    case 0x1801: {
      const PdoChannel& t = tpdo_[e.index - 0x1800U];
      if (e.sub == 0) encode_integer(2, out);
      if (e.sub == 1) encode_integer(t.cob_id(), out);
      if (e.sub == 2) encode_integer(t.transmission_type, out);
      return;
    }
    case 0x1A00:
    case 0x1A01: mapping_entry(tpdo_[e.index - 0x1A00U]); return;
    case 0x2000:
      if (e.sub == 0) encode_integer(2, out);
      if (e.sub == 1) encode_integer(setpoint_counter_, out);
      if (e.sub == 2) encode_integer(setpoint_control_, out);
      return;
    case 0x2001:
      if (e.sub == 0) encode_integer(3, out);
      if (e.sub == 1) encode_integer(velocity_pdo_raw_, out);
      if (e.sub == 2) encode_integer(statusword(), out);
      if (e.sub == 3) encode_integer(feedback_counter_, out);
      return;
    case 0x6007: encode_integer(config_.abort_connection, out); return;
    case 0x603F: encode_integer(fault_code_, out); return;
    case 0x6040: encode_integer(controlword_, out); return;
    case 0x6041: encode_integer(statusword_object(), out); return;
    case 0x605A: encode_integer(quick_stop_option_, out); return;
    case 0x6060:
    case 0x6061: encode_integer(mode_, out); return;
    case 0x6064: encode_integer(position_raw_, out); return;
    case 0x606C: encode_integer(velocity_raw_, out); return;
    case 0x6083: encode_integer(profile_acceleration_, out); return;
    case 0x6084: encode_integer(profile_deceleration_, out); return;
    case 0x6085: encode_integer(quick_stop_deceleration_, out); return;
    case 0x60C2:
      if (e.sub == 0) encode_integer(2, out);
      if (e.sub == 1) encode_integer(interpolation_value_, out);
      if (e.sub == 2) encode_integer(interpolation_index_, out);
      return;
    case 0x60FF: encode_integer(to_raw(held_velocity_, hal::dict::kTargetVelocityResolution), out); return;
    case 0x6502: encode_integer(drive_od::kSupportedModes, out); return;
    default: return;
  }
}

SdoAbort DriveSlave::write_pdo_object(const ObjectEntry& e, std::int64_t v) noexcept {
  const auto u32 = static_cast<std::uint32_t>(v);
  const auto u8 = static_cast<std::uint8_t>(v);
  switch (e.index) {
    case 0x1400:
      if (e.sub == 1) return rpdo_.write_cob_id(u32);
      if (e.sub == 2) return rpdo_.write_transmission_type(u8);
      if (const SdoAbort a = check_cycle(v * kMs, cycle_period_us_, sync_window_us_); a != SdoAbort::kNone) return a;
      config_.rpdo_timeout = v * kMs;  // sub 5, the event timer
      if (config_.rpdo_timeout == 0) rpdo_deadline_ = hal::kNever;
      return SdoAbort::kNone;
    case 0x1800:
    case 0x1801: {
      PdoChannel& t = tpdo_[e.index - 0x1800U];
      return e.sub == 1 ? t.write_cob_id(u32) : t.write_transmission_type(u8);
    }
    default: {  // 0x1600, 0x1A00, 0x1A01: the mapping
      PdoChannel& p = e.index == 0x1600 ? rpdo_ : tpdo_[e.index - 0x1A00U];
      const ObjectDictionary od = dictionary();
      if (e.sub == 0) {
        const SdoAbort a = p.write_count(u8, od);
        if (a == SdoAbort::kNone && &p == &rpdo_) have_mapped_pending_ = false;  // a latched PDO of the old mapping
        return a;
      }
      return p.write_entry(e.sub, u32, od);
    }
  }
}

SdoAbort DriveSlave::check_cycle(Nanos rpdo_timeout, std::uint32_t period_us, std::uint32_t window_us) const noexcept {
  if (period_us == 0) return SdoAbort::kNone;  // no cycle given: nothing to be consistent with
  const Nanos period = hal::microseconds(period_us);
  // An RPDO deadline not longer than the cycle expires between two set-points; a window is part of the cycle.
  if ((rpdo_timeout != 0 && rpdo_timeout <= period) || window_us > period_us) return SdoAbort::kParameterIncompatible;
  return SdoAbort::kNone;
}

SdoAbort DriveSlave::write(const ObjectEntry& e, std::span<const std::uint8_t> value) noexcept {
  const std::int64_t v = decode_integer(e.type, value);
  const auto u32 = static_cast<std::uint32_t>(v);
  switch (e.index) {
    case 0x1003: return errors_.write(v);
    case 0x1005:
      // The SYNC this drive consumes is the master's on 0x80; it produces none (bit 30).
      return u32 == hal::dict::kCobSync ? SdoAbort::kNone : SdoAbort::kInvalidValue;
    case 0x1006:
      if (const SdoAbort a = check_cycle(config_.rpdo_timeout, u32, sync_window_us_); a != SdoAbort::kNone) return a;
      cycle_period_us_ = u32;
      return SdoAbort::kNone;
    case 0x1007:
      if (const SdoAbort a = check_cycle(config_.rpdo_timeout, cycle_period_us_, u32); a != SdoAbort::kNone) return a;
      sync_window_us_ = u32;
      return SdoAbort::kNone;
    case 0x1019:
      // CiA 301: changed only while no cycle period is set; the counter the master sends runs to 240.
      if (cycle_period_us_ != 0) return SdoAbort::kNotInPresentDeviceState;
      return v == drive_od::kSyncCounterOverflow ? SdoAbort::kNone : SdoAbort::kInvalidValue;
    case 0x1016: {
      // Only the master's heartbeat is consumed (node 0x7F), or none (0).
      const auto producer = static_cast<std::uint8_t>((v >> 16) & 0xFF);
      const std::int64_t ms = v & 0xFFFF;
      if (v != 0 && (producer != hal::dict::kMasterNode || ms == 0)) return SdoAbort::kInvalidValue;
      config_.master_heartbeat_timeout = ms * kMs;
      master_lost_ = false;
      return SdoAbort::kNone;
    }
    case 0x1017:
      config_.heartbeat_period = v * kMs;
      nmt_.set_heartbeat_period(config_.heartbeat_period);
      return SdoAbort::kNone;
    case 0x1400:
    case 0x1600:
    case 0x1800:
    case 0x1801:
    case 0x1A00:
    case 0x1A01: return write_pdo_object(e, v);
    case 0x6007: config_.abort_connection = static_cast<std::int16_t>(v); return SdoAbort::kNone;
    case 0x605A:
      if (v != drive_od::kQuickStopDisable && v != drive_od::kQuickStopSlowDown && v != drive_od::kQuickStopRamp &&
          v != drive_od::kQuickStopSlowDownStay && v != drive_od::kQuickStopRampStay)
        return SdoAbort::kInvalidValue;  // 3, 4, 7, 8: a current or voltage limit the drive does not model
      quick_stop_option_ = static_cast<std::int16_t>(v);
      power_.set_quick_stop_returns(quick_stop_option_ >= drive_od::kQuickStopSlowDownStay);
      return SdoAbort::kNone;
    case 0x6083: profile_acceleration_ = u32; return SdoAbort::kNone;
    case 0x6084: profile_deceleration_ = u32; return SdoAbort::kNone;
    case 0x6085: quick_stop_deceleration_ = u32; return SdoAbort::kNone;
    case 0x6040:
      if (sdo_tx_ == nullptr) return SdoAbort::kGeneralError;
      apply_controlword(static_cast<std::uint16_t>(v), *sdo_tx_);
      return SdoAbort::kNone;
    case 0x6060:
      if (v != drive_od::kModeCyclicSynchronousVelocity) return SdoAbort::kInvalidValue;  // 0x6502: CSV only
      mode_ = static_cast<std::int8_t>(v);
      return SdoAbort::kNone;
    case 0x60C2:
      if (e.sub == 1) interpolation_value_ = static_cast<std::uint8_t>(v);
      if (e.sub == 2) interpolation_index_ = static_cast<std::int8_t>(v);
      return SdoAbort::kNone;
    case 0x60FF:
      // Held like a set-point's velocity: the commanded velocity from the next SYNC on.
      held_velocity_ = static_cast<double>(v) * hal::dict::kTargetVelocityResolution;
      return SdoAbort::kNone;
    default: return SdoAbort::kReadOnly;
  }
}

}  // namespace ilc::canopen
