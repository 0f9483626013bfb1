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
  collector_.set_units(config_.units);
  collector_.set_window(config_.sync_window);
  collector_.set_cameras(config_.cameras);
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
        case PdoVerdict::kOutsideWindow:
          ++counters_.stale_replies;
          ++counters_.replies_outside_window;
          break;
        case PdoVerdict::kDuplicate: ++counters_.duplicate_replies; break;
        case PdoVerdict::kMalformed: ++counters_.malformed_frames; break;
        case PdoVerdict::kNotAPdo: ++counters_.unexpected_frames; break;
      }
      return;
    case hal::MessageKind::TrialStatus: on_trial_status(rx); return;
    case hal::MessageKind::SdoResponse:
      if (!sdo_.on_frame(rx, tx_)) ++counters_.unexpected_frames;  // no transfer of that node is running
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
      // Whatever it was doing over SDO is void: it starts again from its power-on values.
      const bool was_enabling = s->program == Program::kEnable || s->enable_due;
      abandon(*s);
      s->reconfigure_due = true;
      s->enable_due = was_enabling;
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
    // The transfers of another phase are given up (the nodes are reset or stopped supervising).
    for (std::size_t i = 0; i < config_.slave_count; ++i) {
      abandon(slaves_[i]);
      slaves_[i].reconfigure_due = false;
      slaves_[i].enable_due = false;
    }
    sdo_.clear(SdoAbort::kGeneralError, tx_);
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
      for (std::size_t i = 0; i < config_.slave_count; ++i)
        if (config_.boot.has_steps_for(slaves_[i].node)) begin(slaves_[i], Program::kBoot);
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

// --------------------------------------------------------------- SDO programs

namespace {
// Every drive's CiA 402 enable sequence (constant data: a program of each drive
// picks its own steps).
constexpr BootConfiguration make_enable_sequence() noexcept {
  namespace cw = cia402::controlword;
  BootConfiguration b;
  for (std::uint8_t n = dict::kFirstDriveNode; n <= dict::kLastDriveNode; ++n) {
    // Bit 7 low first, so that the fault reset is a rising edge whatever was written before.
    for (const std::uint16_t word : {cw::kCmdDisableVoltage, cw::kFaultReset, cw::kCmdShutdown, cw::kCmdSwitchOn,
                                     cw::kCmdEnableOperation})
      (void)b.write(n, 0x6040, 0, 2, word);
    (void)b.expect(n, 0x6041, 0, 2, 0x0027, 0x006F);  // Operation enabled
  }
  return b;
}
constexpr BootConfiguration kEnableSequence = make_enable_sequence();
static_assert(kEnableSequence.count == 6 * dict::kDriveCount, "six steps a drive");
}  // namespace

const BootConfiguration& Master::steps_of(Program p) const noexcept {
  return p == Program::kEnable ? kEnableSequence : config_.boot;
}

void Master::begin(Slave& s, Program p) noexcept {
  abandon(s);
  s.program = p;
  if (p == Program::kEnable) s.enable_due = false;
  if (p == Program::kReconfigure) s.reconfigure_due = false;
}

void Master::abandon(Slave& s) noexcept {
  if (s.step_running) sdo_.release(s.ticket, tx_);
  s.program = Program::kNone;
  s.step = 0;
  s.step_attempts = 0;
  s.step_running = false;
}

Master::ProgramStatus Master::run_program(Slave& s, Nanos now) noexcept {
  const BootConfiguration& list = steps_of(s.program);
  for (;;) {
    while (s.step < list.count && list.steps[s.step].node != s.node) ++s.step;
    if (s.step >= list.count) {
      s.program = Program::kNone;
      s.step = 0;
      return ProgramStatus::kDone;
    }
    const BootStep& b = list.steps[s.step];
    Fault f;
    f.node = b.node;
    f.object = object_of(b.index, b.sub);
    if (!s.step_running) {
      const SdoRequest r = b.kind == BootStepKind::kExpect ? SdoRequest::read(b.node, b.index, b.sub)
                                                           : SdoRequest::write(b.node, b.index, b.sub, b.size, b.value);
      const SdoQueueStatus q = sdo_.submit(r, now, tx_, s.ticket);
      if (q != SdoQueueStatus::kOk) {
        // kFull: the owner's requests hold every slot; kInvalid: a step no transfer can carry
        // (node 0, ...), a bad configuration. Either way the step cannot run: it fails.
        f.code = q == SdoQueueStatus::kFull ? FaultCode::kSdoQueueFull : FaultCode::kSdoAborted;
        f.value = static_cast<std::uint32_t>(SdoAbort::kGeneralError);
        raise(f);
        abandon(s);
        return ProgramStatus::kFailed;
      }
      s.step_running = true;
      ++s.step_attempts;
    }
    const SdoTransferState state = sdo_.state(s.ticket);
    if (state == SdoTransferState::kBusy) return ProgramStatus::kRunning;
    const SdoResult result = sdo_.result(s.ticket);
    sdo_.release(s.ticket, tx_);
    s.step_running = false;
    if (state == SdoTransferState::kDone) {
      if (b.kind == BootStepKind::kExpect) {
        const auto got = static_cast<std::uint32_t>(decode_integer(DataType::kUnsigned32, result.data()));
        const std::uint32_t mask = (b.size >= 4 ? 0xFFFFFFFFU : (1U << (8 * b.size)) - 1) & b.mask;
        if (result.size != b.size || (got & mask) != (b.value & mask)) {
          f.code = FaultCode::kBootCheckFailed;
          f.value = got;
          f.expected = b.value;
          raise(f);
          abandon(s);
          return ProgramStatus::kFailed;
        }
      }
      ++counters_.boot_steps;
      ++s.step;
      s.step_attempts = 0;
      continue;
    }
    const bool timed_out = !result.aborted_by_server && result.abort == SdoAbort::kProtocolTimedOut;
    if (timed_out && s.step_attempts < config_.ack_attempts) {
      ++counters_.ack_retries;
      continue;  // the same step again
    }
    if (timed_out) ++counters_.ack_timeouts;
    f.code = FaultCode::kSdoAborted;
    f.value = result.abort_code;
    f.expected = result.aborted_by_server ? 1 : 0;
    raise(f);
    abandon(s);
    return ProgramStatus::kFailed;
  }
}

void Master::configure(Nanos now) noexcept {
  bool running = false;
  bool failed = false;
  for (std::size_t i = 0; i < config_.slave_count; ++i) {
    Slave& s = slaves_[i];
    if (s.program != Program::kBoot) continue;
    const ProgramStatus st = run_program(s, now);
    running = running || st == ProgramStatus::kRunning;
    failed = failed || st == ProgramStatus::kFailed;
  }
  if (failed) {
    enter(NetworkState::kFailed, now);  // the other nodes' transfers are given up
  } else if (!running) {
    enter(NetworkState::kStarting, now);
  }
}

void Master::enable_drives(Nanos now, std::uint8_t drive) noexcept {
  for (std::size_t i = 0; i < config_.slave_count; ++i) {
    Slave& s = slaves_[i];
    if (dict::is_drive_node(s.node) && (drive == 0 || s.node == drive)) s.enable_due = true;
  }
  enable_state_ = RequestState::kPending;
  run_operational_programs(now);
}

void Master::run_operational_programs(Nanos now) noexcept {
  if (state_ != NetworkState::kOperational) return;
  bool enabling = false;
  bool enable_failed = false;
  for (std::size_t i = 0; i < config_.slave_count; ++i) {
    Slave& s = slaves_[i];
    for (;;) {
      if (s.program == Program::kNone) {
        // A rebooted node is configured before it is enabled (CiA 402: it is Switch on disabled again).
        if (s.reconfigure_due) {
          begin(s, Program::kReconfigure);
        } else if (s.enable_due && enable_state_ == RequestState::kPending) {
          begin(s, Program::kEnable);
        } else {
          break;
        }
      }
      const Program p = s.program;
      const ProgramStatus st = run_program(s, now);
      if (st == ProgramStatus::kRunning) {
        enabling = enabling || p == Program::kEnable || s.enable_due;
        break;
      }
      if (p == Program::kEnable && st == ProgramStatus::kFailed) enable_failed = true;
      if (p == Program::kReconfigure && st == ProgramStatus::kFailed) {
        // The fault is raised; the node stays pre-operational and the cycle fails for it.
        enable_failed = enable_failed || s.enable_due;
        s.enable_due = false;
      }
      if (p == Program::kReconfigure && st == ProgramStatus::kDone) {
        ++counters_.nodes_reconfigured;
        (void)send_nmt(dict::NmtCommand::Start, s.node);
        if (config_.layout == PdoLayout::kStandard && dict::is_drive_node(s.node)) {
          s.enable_due = true;  // next round of this loop: its enable sequence
          enable_state_ = RequestState::kPending;
        }
      }
    }
  }
  if (enable_state_ != RequestState::kPending) return;
  if (enable_failed) {
    // One drive failed: the sequence as a whole did; the others' are given up.
    for (std::size_t i = 0; i < config_.slave_count; ++i) {
      Slave& s = slaves_[i];
      s.enable_due = false;
      if (s.program == Program::kEnable) abandon(s);
    }
    enable_state_ = RequestState::kFailed;
  } else if (!enabling) {
    enable_state_ = RequestState::kDone;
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
                       ? hal::encode_cia402_setpoint(dict::drive_node(j), {word, v}, config_.units[j])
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
  run_operational_programs(now);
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
