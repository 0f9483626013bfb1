#include "ilc/canopen/master.hpp"

#include <cmath>

#include "ilc/hal/cia402_pdo_codec.hpp"
#include "ilc/canopen/cia402_power_state.hpp"
#include "ilc/hal/emcy_codec.hpp"
#include "ilc/hal/heartbeat_codec.hpp"
#include "ilc/hal/message_id.hpp"
#include "ilc/hal/sync_codec.hpp"

namespace ilc::canopen {

namespace dict = hal::dict;

namespace {
// At most this many frames per process() call: bounded work even on a
// flooded bus (the rest is read at the next call).
constexpr int kMaxFramesPerProcess = 256;
}  // namespace

Master::Master(hal::CanBus& bus, const MasterConfig& config) noexcept
    : tx_(bus), config_(config), heartbeat_(dict::kMasterNode, config.heartbeat_period), sdo_(config.ack_timeout) {
  if (config_.slave_count > MasterConfig::kMaxSlaves) config_.slave_count = MasterConfig::kMaxSlaves;
  for (std::size_t i = 0; i < config_.slave_count; ++i) slaves_[i].node = config_.slaves[i];
  collector_.set_layout(config_.layout);
  steps_ = &config_.boot;
}

bool Master::manages(std::uint8_t node) const noexcept {
  for (std::size_t i = 0; i < config_.slave_count; ++i)
    if (slaves_[i].node == node) return true;
  return false;
}

Master::Slave* Master::slave(std::uint8_t node) noexcept {
  for (std::size_t i = 0; i < config_.slave_count; ++i)
    if (slaves_[i].node == node) return &slaves_[i];
  return nullptr;
}

NodeSet Master::slaves_where(bool (*pred)(const Slave&)) const noexcept {
  NodeSet s;
  for (std::size_t i = 0; i < config_.slave_count; ++i)
    if (pred(slaves_[i])) s.set(slaves_[i].node);
  return s;
}

void Master::raise(const Fault& f) noexcept {
  ++counters_.faults;
  if (!fault_.any()) fault_ = f;
}

bool Master::send(const hal::CanFrame& frame) noexcept {
  const hal::Status s = tx_.send(frame);
  if (s == hal::Status::kOk) return true;
  ++counters_.send_failures;
  Fault f;
  f.code = FaultCode::kSendFailed;
  f.bus = s;
  f.value = frame.id();
  raise(f);
  return false;
}

bool Master::send_nmt(dict::NmtCommand command, std::uint8_t node) noexcept {
  const hal::NmtMessage m{command, node};
  const auto frame = hal::encode_nmt(m);
  if (!frame || !send(frame.value())) return false;
  dict::NmtState next = dict::NmtState::PreOperational;  // reset node / communication: after the boot-up
  if (command == dict::NmtCommand::Start) next = dict::NmtState::Operational;
  if (command == dict::NmtCommand::Stop) next = dict::NmtState::Stopped;
  for (std::size_t i = 0; i < config_.slave_count; ++i)
    if (hal::nmt_addresses(m, slaves_[i].node)) slaves_[i].expected = next;
  return true;
}

// --------------------------------------------------------------- receiving

void Master::on_receive_status(hal::Status s) noexcept {
  if (s == hal::Status::kErrorFrame || s == hal::Status::kBusOff) {
    ++counters_.error_frames;
    if (s == hal::Status::kBusOff) {
      Fault f;
      f.code = FaultCode::kBusOff;
      f.bus = s;
      raise(f);
    }
    return;
  }
  ++counters_.receive_errors;
  Fault f;
  f.code = FaultCode::kReceiveFailed;
  f.bus = s;
  raise(f);
}

void Master::on_frame(const hal::ReceivedFrame& rx) noexcept {
  const hal::MessageId id = hal::identify(rx.frame);
  switch (id.kind) {
    case hal::MessageKind::Heartbeat: on_heartbeat(rx); return;
    case hal::MessageKind::Emcy: {
      const auto e = hal::decode_emcy(rx.frame);
      if (!e) {
        ++counters_.malformed_frames;
        return;
      }
      ++counters_.emcy_received;
      emcys_.on_emcy(e.value(), rx.timestamp);
      if (e.value().code != dict::emcy_code::kErrorReset) {
        Fault f;
        f.code = FaultCode::kEmcy;
        f.node = e.value().node;
        f.value = e.value().code;
        raise(f);
      }
      return;
    }
    case hal::MessageKind::DriveFeedback:
    case hal::MessageKind::CameraPoint:
    case hal::MessageKind::CameraFeaturesFd:
      switch (collector_.accept(rx, id)) {
        case PdoVerdict::kTaken: break;
        case PdoVerdict::kStale: ++counters_.stale_replies; break;
        case PdoVerdict::kDuplicate: ++counters_.duplicate_replies; break;
        case PdoVerdict::kMalformed: ++counters_.malformed_frames; break;
        case PdoVerdict::kNotAPdo: ++counters_.unexpected_frames; break;
      }
      return;
    case hal::MessageKind::TrialStatus: on_trial_status(rx); return;
    case hal::MessageKind::SdoResponse:
      if (!sdo_.on_frame(rx, tx_)) ++counters_.unexpected_frames;  // not for the transfer in progress
      return;
    default: ++counters_.unexpected_frames; return;
  }
}

void Master::on_heartbeat(const hal::ReceivedFrame& rx) noexcept {
  const auto hb = hal::decode_heartbeat(rx.frame);
  if (!hb) {
    ++counters_.malformed_frames;
    return;
  }
  Slave* s = slave(hb.value().node);
  if (s == nullptr) return;  // another master or tool on the bus
  s->heard = true;
  const bool boot_up = hb.value().state == dict::NmtState::BootUp;
  if (boot_up) s->booted = true;
  // A boot-up message means the node just finished initialising into PreOperational.
  s->reported = boot_up ? dict::NmtState::PreOperational : hb.value().state;
  (void)consumer_.on_heartbeat(hb.value(), rx.timestamp);
  if (state_ == NetworkState::kOperational && boot_up) {
    // The node reset itself: it is pre-operational now, with its power-on
    // values, and would stay silent. Configured again first if it has boot steps.
    ++counters_.nodes_restarted;
    Fault f;
    f.code = FaultCode::kNodeRebooted;
    f.node = s->node;
    raise(f);
    if (config_.boot.has_steps_for(s->node)) {
      reconfigure_.set(s->node);
    } else {
      (void)send_nmt(dict::NmtCommand::Start, s->node);
    }
  }
}

void Master::on_trial_status(const hal::ReceivedFrame& rx) noexcept {
  const auto st = hal::decode_trial_status(rx.frame);
  if (!st) {
    ++counters_.malformed_frames;
    return;
  }
  if (trial_.state == RequestState::kPending && st.value().trial_index == trial_.control.trial_index &&
      st.value().state == trial_.expected) {
    trial_.state = RequestState::kDone;
    trial_.deadline = hal::kNever;
    return;
  }
  ++counters_.stale_replies;  // an answer to an earlier request, or a refusal (the request is retried)
}

// --------------------------------------------------------------- NMT

void Master::enter(NetworkState s, Nanos now) noexcept {
  state_ = s;
  attempts_ = 0;
  if (s != NetworkState::kOperational) {
    // A transfer of another phase is given up (the nodes are reset or stopped supervising).
    sdo_.cancel(SdoAbort::kGeneralError, tx_);
    sdo_.acknowledge();
    reconfiguring_ = 0;
    reconfigure_ = NodeSet{};
    if (enable_state_ == RequestState::kPending) enable_state_ = RequestState::kFailed;
  }
  for (std::size_t i = 0; i < config_.slave_count; ++i) {
    slaves_[i].heard = false;
    slaves_[i].booted = false;
  }
  switch (s) {
    case NetworkState::kWaitingForHeartbeats:
      phase_deadline_ = hal::add_saturating(now, config_.bringup_timeout);
      break;
    case NetworkState::kResetting:
      consumer_.unwatch_all();
      ++attempts_;
      phase_deadline_ = hal::add_saturating(now, config_.ack_timeout);
      (void)send_nmt(dict::NmtCommand::ResetNode, dict::kNmtAllNodes);
      break;
    case NetworkState::kConfiguring:
      phase_deadline_ = hal::kNever;  // each SDO transfer has its own timeout
      begin_steps(config_.boot);
      break;
    case NetworkState::kStarting:
      ++attempts_;
      phase_deadline_ = hal::add_saturating(now, config_.heartbeat_period + config_.ack_timeout);
      (void)send_nmt(dict::NmtCommand::Start, dict::kNmtAllNodes);
      break;
    case NetworkState::kOperational:
      phase_deadline_ = hal::kNever;
      for (std::size_t i = 0; i < config_.slave_count; ++i)
        (void)consumer_.watch(slaves_[i].node, config_.slave_heartbeat_timeout, now);
      break;
    case NetworkState::kPreOperational:
    case NetworkState::kDown:
    case NetworkState::kFailed:
      phase_deadline_ = hal::kNever;
      consumer_.unwatch_all();
      break;
  }
}

void Master::bring_up(Nanos now) noexcept {
  if (config_.produce_heartbeat && heartbeat_.next_due() == hal::kNever) heartbeat_.boot(now);
  enter(NetworkState::kWaitingForHeartbeats, now);
  run_network(now);
}

void Master::start_network(Nanos now) noexcept {
  if (config_.produce_heartbeat && heartbeat_.next_due() == hal::kNever) heartbeat_.boot(now);
  enter(NetworkState::kStarting, now);
  run_network(now);
}

void Master::enter_pre_operational(Nanos now) noexcept {
  (void)send_nmt(dict::NmtCommand::EnterPreOperational, dict::kNmtAllNodes);
  collector_.end();
  enter(NetworkState::kPreOperational, now);
}

void Master::run_network(Nanos now) noexcept {
  auto all = [&](bool (*pred)(const Slave&)) { return slaves_where(pred).count() == config_.slave_count; };
  switch (state_) {
    case NetworkState::kWaitingForHeartbeats:
      if (all([](const Slave& s) { return s.heard; })) {
        enter(NetworkState::kResetting, now);
      } else if (now >= phase_deadline_) {
        Fault f;
        f.code = FaultCode::kBringUpTimeout;
        f.nodes = slaves_where([](const Slave& s) { return !s.heard; });
        raise(f);
        enter(NetworkState::kFailed, now);
      }
      break;
    case NetworkState::kResetting:
    case NetworkState::kStarting: {
      const bool resetting = state_ == NetworkState::kResetting;
      const bool done = resetting ? all([](const Slave& s) { return s.booted; })
                                  : all([](const Slave& s) {
                                      return s.heard && s.reported == dict::NmtState::Operational &&
                                             s.expected == dict::NmtState::Operational;
                                    });
      if (done) {
        if (!resetting) {
          enter(NetworkState::kOperational, now);
        } else if (config_.boot.count > 0) {
          enter(NetworkState::kConfiguring, now);
          configure(now);  // the first step goes out now
        } else {
          enter(NetworkState::kStarting, now);
        }
        break;
      }
      if (now < phase_deadline_) break;
      if (attempts_ < config_.ack_attempts) {
        ++counters_.ack_retries;
        const int a = attempts_;
        enter(state_, now);  // resends the command
        attempts_ = a + 1;
        break;
      }
      ++counters_.ack_timeouts;
      Fault f;
      f.code = FaultCode::kNmtTimeout;
      f.nodes = resetting ? slaves_where([](const Slave& s) { return !s.booted; })
                          : slaves_where([](const Slave& s) { return s.reported != dict::NmtState::Operational; });
      raise(f);
      enter(NetworkState::kFailed, now);
      break;
    }
    case NetworkState::kConfiguring: configure(now); break;
    default: break;
  }
}

// --------------------------------------------------------------- boot configuration (SDO)

void Master::begin_steps(const BootConfiguration& steps) noexcept {
  steps_ = &steps;
  step_ = 0;
  step_attempts_ = 0;
  step_failed_ = false;
}

void Master::configure(Nanos now) noexcept {
  if (run_boot_steps(0, now)) {
    enter(NetworkState::kStarting, now);
  } else if (step_failed_) {
    enter(NetworkState::kFailed, now);
  }
}

bool Master::start_boot_step(Nanos now) noexcept {
  const BootStep& s = steps_->steps[step_];
  ++step_attempts_;
  if (s.kind == BootStepKind::kExpect) return sdo_.start_upload(s.node, s.index, s.sub, now, tx_);
  std::array<std::uint8_t, 4> b{};
  encode_integer(s.value, b);
  return sdo_.start_download(s.node, s.index, s.sub, std::span<const std::uint8_t>(b.data(), s.size), now, tx_);
}

bool Master::run_boot_steps(std::uint8_t node, Nanos now) noexcept {
  const BootConfiguration& boot = *steps_;
  for (;;) {
    while (step_ < boot.count && node != 0 && boot.steps[step_].node != node) ++step_;
    if (step_ >= boot.count) return true;
    const BootStep& s = boot.steps[step_];
    Fault f;
    f.node = s.node;
    f.object = object_of(s.index, s.sub);
    switch (sdo_.state()) {
      case SdoTransferState::kBusy: return false;
      case SdoTransferState::kIdle:
        if (!start_boot_step(now)) {  // a step the client cannot carry (node 0, ...): a bad configuration
          f.code = FaultCode::kSdoAborted;
          f.value = static_cast<std::uint32_t>(SdoAbort::kGeneralError);
          raise(f);
          step_failed_ = true;
        }
        return false;
      case SdoTransferState::kDone: {
        sdo_.acknowledge();
        if (s.kind == BootStepKind::kExpect) {
          const auto got = static_cast<std::uint32_t>(decode_integer(DataType::kUnsigned32, sdo_.data()));
          const std::uint32_t mask = (s.size >= 4 ? 0xFFFFFFFFU : (1U << (8 * s.size)) - 1) & s.mask;
          if (sdo_.data().size() != s.size || (got & mask) != (s.value & mask)) {
            f.code = FaultCode::kBootCheckFailed;
            f.value = got;
            f.expected = s.value;
            raise(f);
            step_failed_ = true;
            return false;
          }
        }
        ++counters_.boot_steps;
        ++step_;
        step_attempts_ = 0;
        continue;
      }
      case SdoTransferState::kAborted: {
        sdo_.acknowledge();
        const bool timed_out = !sdo_.aborted_by_server() && sdo_.abort() == SdoAbort::kProtocolTimedOut;
        if (timed_out && step_attempts_ < config_.ack_attempts) {
          ++counters_.ack_retries;
          (void)start_boot_step(now);
          return false;
        }
        if (timed_out) ++counters_.ack_timeouts;
        f.code = FaultCode::kSdoAborted;
        f.value = sdo_.abort_code();
        f.expected = sdo_.aborted_by_server() ? 1 : 0;
        raise(f);
        step_failed_ = true;
        return false;
      }
    }
  }
}

void Master::enable_drives(Nanos now, std::uint8_t drive) noexcept {
  namespace cw = cia402::controlword;
  enable_node_ = drive;
  enable_steps_ = BootConfiguration{};
  for (std::uint8_t n = dict::kFirstDriveNode; n <= dict::kLastDriveNode; ++n) {
    // Bit 7 low first, so that the fault reset is a rising edge whatever was written before.
    for (const std::uint16_t word : {cw::kCmdDisableVoltage, cw::kFaultReset, cw::kCmdShutdown, cw::kCmdSwitchOn,
                                     cw::kCmdEnableOperation})
      (void)enable_steps_.write(n, 0x6040, 0, 2, word);
    (void)enable_steps_.expect(n, 0x6041, 0, 2, 0x0027, 0x006F);  // Operation enabled
  }
  enable_state_ = RequestState::kPending;
  if (reconfiguring_ == 0 && !sdo_.busy()) begin_steps(enable_steps_);
  run_enable(now);
}

void Master::run_enable(Nanos now) noexcept {
  if (enable_state_ != RequestState::kPending || state_ != NetworkState::kOperational) return;
  if (steps_ != &enable_steps_) {  // a reconfiguration was running: start once it is done
    if (reconfiguring_ != 0 || sdo_.busy()) return;
    begin_steps(enable_steps_);
  }
  if (run_boot_steps(enable_node_, now)) {
    enable_state_ = RequestState::kDone;
  } else if (step_failed_) {
    enable_state_ = RequestState::kFailed;
    step_failed_ = false;
  } else {
    return;
  }
  steps_ = &config_.boot;
}

void Master::run_reconfiguration(Nanos now) noexcept {
  if (enable_state_ == RequestState::kPending) return;  // one SDO user at a time
  if (reconfiguring_ == 0) {
    if (reconfigure_.none() || sdo_.busy()) return;
    reconfiguring_ = reconfigure_.first();
    reconfigure_.reset(reconfiguring_);
    begin_steps(config_.boot);
  }
  if (run_boot_steps(reconfiguring_, now)) {
    ++counters_.nodes_reconfigured;
    (void)send_nmt(dict::NmtCommand::Start, reconfiguring_);
    const std::uint8_t node = reconfiguring_;
    reconfiguring_ = 0;
    // In the standard layout a rebooted drive is Switch on disabled: the set-points'
    // enable operation alone does not move it (CiA 402), the sequence does.
    if (config_.layout == PdoLayout::kStandard && dict::is_drive_node(node)) enable_drives(now, node);
  } else if (step_failed_) {
    reconfiguring_ = 0;  // the fault is raised; the node stays pre-operational and the cycle fails for it
    step_failed_ = false;
  }
}

NodeSet Master::lost_slaves() const noexcept {
  NodeSet s;
  if (state_ != NetworkState::kOperational) return s;
  for (std::size_t i = 0; i < config_.slave_count; ++i)
    if (consumer_.lost(slaves_[i].node)) s.set(slaves_[i].node);
  return s;
}

void Master::supervise(Nanos at) noexcept {
  if (state_ != NetworkState::kOperational) return;
  const HeartbeatConsumer::Changes c = consumer_.update(at);
  for (std::size_t i = 0; i < config_.slave_count; ++i) {
    if (!c.lost.test(slaves_[i].node)) continue;
    ++counters_.nodes_lost;
    Fault f;
    f.code = FaultCode::kHeartbeatLost;
    f.node = slaves_[i].node;
    raise(f);
  }
}

// --------------------------------------------------------------- cycle

bool Master::send_sync(Nanos now) noexcept {
  (void)now;
  const hal::SyncCounter c = next_counter_;
  if (!send(hal::encode_sync(c))) return false;
  counter_ = c;
  next_counter_ = c.next();
  have_sync_ = true;
  ++counters_.syncs_sent;
  collector_.begin(c, now);
  return true;
}

bool Master::send_setpoints(const std::array<double, dict::kDriveCount>& velocity, hal::DriveControl control,
                            bool saturate) noexcept {
  std::array<hal::CanFrame, dict::kDriveCount> frames;
  std::uint64_t saturated = 0;
  for (std::size_t j = 0; j < dict::kDriveCount; ++j) {
    double v = velocity[j];
    if (saturate && std::isfinite(v) && std::fabs(v) > dict::kTargetVelocityMax) {
      v = std::copysign(dict::kTargetVelocityMax, v);
      ++saturated;
    }
    // The standard layout: the controlword of the enable sequence's end state
    // (enable operation; halt bit 8; enable 0 = shutdown). The control byte's
    // trial and fault reset have no place there: enable_drives() resets faults.
    const std::uint16_t word = !control.enable ? cia402::controlword::kCmdShutdown
                               : control.halt  ? cia402::controlword::kCmdEnableOperation | cia402::controlword::kHalt
                                               : cia402::controlword::kCmdEnableOperation;
    const auto f = config_.layout == PdoLayout::kStandard
                       ? hal::encode_cia402_setpoint(dict::drive_node(j), {word, v})
                       : hal::encode_drive_setpoint(dict::drive_node(j), {v, counter_, control});
    if (!f) {
      ++counters_.setpoints_rejected;
      Fault fault;
      fault.code = FaultCode::kSetpointNotEncodable;
      fault.value = static_cast<std::uint32_t>(j + 1);
      fault.node = dict::drive_node(j);
      fault.sync = counter_.value();
      raise(fault);
      return false;
    }
    frames[j] = f.value();
  }
  counters_.setpoints_saturated += saturated;
  for (const hal::CanFrame& f : frames) {
    if (!send(f)) return false;
    ++counters_.setpoints_sent;
  }
  return true;
}

// --------------------------------------------------------------- trial control

void Master::request_trial(std::uint16_t index, dict::TrialCommand command, dict::TrialState expected,
                           Nanos now) noexcept {
  trial_ = TrialRequest{};
  trial_.state = RequestState::kPending;
  trial_.control = {index, command};
  trial_.expected = expected;
  trial_.deadline = now;  // the first attempt goes out now
  run_trial_request(now);
}

void Master::run_trial_request(Nanos now) noexcept {
  if (trial_.state != RequestState::kPending || now < trial_.deadline) return;
  if (trial_.attempts >= config_.ack_attempts) {
    ++counters_.ack_timeouts;
    trial_.state = RequestState::kFailed;
    trial_.deadline = hal::kNever;
    Fault f;
    f.code = FaultCode::kTrialControlTimeout;
    f.node = dict::kWorldNode;
    f.value = trial_.control.trial_index;
    raise(f);
    return;
  }
  if (trial_.attempts > 0) ++counters_.ack_retries;
  ++trial_.attempts;
  trial_.deadline = hal::add_saturating(now, config_.ack_timeout);
  const auto frame = hal::encode_trial_control(trial_.control);
  if (frame) (void)send(frame.value());
}

// --------------------------------------------------------------- the loop

Nanos Master::process(Nanos now) noexcept {
  hal::ReceivedFrame rx;
  bool drained = false;
  Nanos newest = now;
  for (int i = 0; i < kMaxFramesPerProcess; ++i) {
    const hal::Status s = tx_.bus().receive(rx, 0);
    if (s == hal::Status::kOk) {
      on_frame(rx);
      newest = rx.timestamp;
      continue;
    }
    if (s == hal::Status::kWouldBlock || s == hal::Status::kTimeout) {
      drained = true;
      break;
    }
    on_receive_status(s);
    if (s != hal::Status::kErrorFrame && s != hal::Status::kBusOff) break;  // link down: read again later
  }
  // Frames arrive in order: with the queue read empty, every heartbeat sent
  // before `now` has been seen; otherwise judge at the newest frame read.
  supervise(drained ? now : newest);
  if (config_.produce_heartbeat) {
    hal::CanFrame hb;
    const dict::NmtState own = dict::NmtState::Operational;
    if (heartbeat_.due(now, own, hb) && send(hb)) ++counters_.heartbeats_sent;
  }
  (void)sdo_.process(now, tx_);  // a timed-out transfer is ended before the network acts on it
  run_network(now);
  if (state_ == NetworkState::kOperational) {
    run_enable(now);
    run_reconfiguration(now);
  }
  run_trial_request(now);

  Nanos next = heartbeat_.next_due();
  if (sdo_.next_timer() < next) next = sdo_.next_timer();
  if (state_ == NetworkState::kOperational) {
    const Nanos d = consumer_.next_deadline();
    if (d < next) next = d;
  }
  if (network_busy() && phase_deadline_ < next) next = phase_deadline_;
  if (trial_.state == RequestState::kPending && trial_.deadline < next) next = trial_.deadline;
  return next;
}

}  // namespace ilc::canopen
