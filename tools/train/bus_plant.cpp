#include "bus_plant.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ilc/hal/drive_feedback_codec.hpp"
#include "ilc/hal/drive_setpoint_codec.hpp"
#include "ilc/hal/heartbeat_codec.hpp"
#include "ilc/hal/message_id.hpp"
#include "ilc/hal/sync_codec.hpp"

namespace ilc::train {

namespace dict = hal::dict;
using hal::Nanos;
using hal::kNever;
using hal::kDawn;
using hal::nanoseconds;
using hal::milliseconds;
using hal::microseconds;
using hal::Status;

namespace {

// The slaves of the experiment: every node but the master.
constexpr std::array<std::uint8_t, 8> kSlaves{1, 2, 3, 4, 5, 6, dict::kCameraNode, dict::kWorldNode};

std::string node_name(std::uint8_t n) {
  char b[16];
  if (dict::is_drive_node(n)) {
    std::snprintf(b, sizeof b, "drive %u", static_cast<unsigned>(n));
  } else if (n == dict::kCameraNode) {
    std::snprintf(b, sizeof b, "camera");
  } else if (n == dict::kWorldNode) {
    std::snprintf(b, sizeof b, "world");
  } else {
    std::snprintf(b, sizeof b, "node 0x%02X", static_cast<unsigned>(n));
  }
  return b;
}

}  // namespace

BusPlant::BusPlant(hal::CanBus& bus, sim_node::BusClock& clock, BusPlantOptions options, BusPeer* peer)
    : bus_(bus), clock_(clock), options_(options), peer_(peer) {
  if (!options_.send_heartbeat) next_heartbeat_ = kNever;
  for (std::uint8_t n : kSlaves) tracker_.manage(n);
  if (options_.record_timing) timing_.reserve(1 << 16);
}

void BusPlant::fail(std::string message) { last_error_ = std::move(message); }

bool BusPlant::send(const hal::CanFrame& frame) {
  const Status s = bus_.send(frame);
  if (s != Status::kOk) {
    ++counters_.send_failures;
    fail("send of frame 0x" + [&] {
      char b[8];
      std::snprintf(b, sizeof b, "%03X", static_cast<unsigned>(frame.id()));
      return std::string(b);
    }() + " failed: " + std::string(hal::to_string(s)));
    return false;
  }
  return true;
}

void BusPlant::after_send() {
  if (peer_ != nullptr) peer_->service();
}

void BusPlant::background() {
  if (!options_.send_heartbeat) return;
  const Nanos now = clock_.now();
  if (now >= next_heartbeat_) {
    const dict::NmtState state = boot_up_sent_ ? dict::NmtState::Operational : dict::NmtState::BootUp;
    if (const auto f = hal::encode_heartbeat({dict::kMasterNode, state}); f && send(f.value())) {
      ++counters_.heartbeats_sent;
      boot_up_sent_ = true;
      after_send();
    }
    next_heartbeat_ = next_heartbeat_ == kDawn ? now + options_.heartbeat_period
                                                               : next_heartbeat_ + options_.heartbeat_period;
    if (next_heartbeat_ <= now) next_heartbeat_ = now + options_.heartbeat_period;  // after a stall: new grid
  }
}

void BusPlant::supervise(Nanos at) {
  if (network_started_) {
    const hal::HeartbeatMonitor::Changes c = monitor_.update(at);
    for (std::uint8_t n : kSlaves) {
      if (c.lost.test(n)) {
        ++counters_.nodes_lost;
        fail(node_name(n) + ": heartbeat lost");
      }
    }
  }
}

Status BusPlant::wait_frame(hal::ReceivedFrame& rx, Nanos deadline) {
  for (;;) {
    background();
    if (peer_ != nullptr) {
      peer_->service();
      const Status s = bus_.receive(rx, Nanos{0});
      if (s != Status::kWouldBlock) {
        if (s == Status::kOk) supervise(rx.timestamp);
        return s;
      }
      supervise(clock_.now());
      const Nanos now = clock_.now();
      if (now >= deadline) return Status::kTimeout;
      // Nothing queued: time moves to the next instant anyone has work.
      clock_.sleep_until(std::min({deadline, next_heartbeat_, peer_->next_timer()}));
      continue;
    }
    const Nanos now = clock_.now();
    if (now >= deadline) {
      const Status s = bus_.receive(rx, Nanos{0});
      if (s != Status::kWouldBlock) {
        if (s == Status::kOk) supervise(rx.timestamp);
        return s;
      }
      supervise(clock_.now());
      return Status::kTimeout;
    }
    const Nanos wake = std::min(deadline, next_heartbeat_);
    const Status s = bus_.receive(rx, std::max(wake - now, nanoseconds(1)));
    if (s == Status::kTimeout || s == Status::kWouldBlock) {  // a heartbeat was due, or the deadline
      supervise(clock_.now());
      continue;
    }
    if (s == Status::kLinkDown || s == Status::kIoError || s == Status::kNotOpen) {
      ++counters_.receive_errors;
      clock_.sleep_until(std::min(deadline, clock_.now() + milliseconds(1)));  // do not spin
      continue;
    }
    if (s == Status::kOk) supervise(rx.timestamp);
    return s;
  }
}

void BusPlant::handle_other(const hal::ReceivedFrame& rx) {
  const hal::MessageId id = hal::identify(rx.frame);
  switch (id.kind) {
    case hal::MessageKind::Heartbeat: {
      const auto hb = hal::decode_heartbeat(rx.frame);
      if (!hb) {
        ++counters_.malformed_frames;
        return;
      }
      const std::uint8_t n = hb.value().node;
      if (!tracker_.managed(n)) return;  // another master or tool on the bus
      heard_.set(n);
      if (hb.value().state == dict::NmtState::BootUp) booted_.set(n);
      tracker_.on_heartbeat(hb.value());
      (void)monitor_.on_heartbeat(hb.value(), rx.timestamp);
      if (network_started_ && hb.value().state == dict::NmtState::BootUp) {
        // The node reset itself: it is pre-operational now and would stay silent.
        ++counters_.nodes_restarted;
        fail(node_name(n) + " rebooted; started it again");
        (void)send_nmt(dict::NmtCommand::Start, n);
      }
      return;
    }
    case hal::MessageKind::Emcy: {
      const auto e = hal::decode_emcy(rx.frame);
      if (!e) {
        ++counters_.malformed_frames;
        return;
      }
      ++counters_.emcy_received;
      if (emcys_.size() < 1024) emcys_.push_back(e.value());
      if (e.value().code != dict::emcy_code::kErrorReset) {
        char b[64];
        std::snprintf(b, sizeof b, ": EMCY 0x%04X", static_cast<unsigned>(e.value().code));
        fail(node_name(e.value().node) + b);
      }
      return;
    }
    case hal::MessageKind::DriveFeedback:
    case hal::MessageKind::CameraPoint:
    case hal::MessageKind::CameraFeaturesFd:
    case hal::MessageKind::TrialStatus: ++counters_.stale_replies; return;  // late: its exchange is over
    default: ++counters_.unexpected_frames; return;
  }
}

bool BusPlant::send_nmt(dict::NmtCommand command, std::uint8_t node) {
  const hal::NmtMessage m{command, node};
  const auto f = hal::encode_nmt(m);
  if (!f || !send(f.value())) return false;
  tracker_.on_command_sent(m);
  after_send();
  return true;
}

bool BusPlant::all_heard() const {
  return std::all_of(kSlaves.begin(), kSlaves.end(), [&](std::uint8_t n) { return heard_.test(n); });
}
bool BusPlant::all_booted() const {
  return std::all_of(kSlaves.begin(), kSlaves.end(), [&](std::uint8_t n) { return booted_.test(n); });
}
bool BusPlant::all_operational() const { return tracker_.all_in(dict::NmtState::Operational); }

bool BusPlant::wait_nodes(const char* what, Nanos timeout, bool (BusPlant::*done)() const) {
  const Nanos deadline = clock_.now() + timeout;
  hal::ReceivedFrame rx;
  while (!(this->*done)()) {
    const Status s = wait_frame(rx, deadline);
    if (s == Status::kTimeout) {
      std::string missing;
      for (std::uint8_t n : kSlaves) {
        const bool ok = done == &BusPlant::all_heard    ? heard_.test(n)
                        : done == &BusPlant::all_booted ? booted_.test(n)
                                                        : tracker_.in_step(n);
        if (!ok) missing += (missing.empty() ? "" : ", ") + node_name(n);
      }
      fail(std::string("no ") + what + " from " + missing + " within " +
           std::to_string(timeout / 1'000'000) + " ms");
      return false;
    }
    if (s == Status::kOk) {
      handle_other(rx);
    } else if (s == Status::kErrorFrame || s == Status::kBusOff) {
      ++counters_.error_frames;
    }
  }
  return true;
}

bool BusPlant::start_network() {
  network_started_ = false;
  heard_.reset();
  booted_.reset();
  // 1. every slave alive (the simulator may start after us)
  if (!wait_nodes("heartbeat", options_.bringup_timeout, &BusPlant::all_heard)) return false;
  // 2. a known state: reset every node's application, wait for the boot-ups
  bool booted = false;
  for (int attempt = 0; attempt < options_.ack_attempts && !booted; ++attempt) {
    if (attempt > 0) ++counters_.ack_retries;
    booted_.reset();
    if (!send_nmt(dict::NmtCommand::ResetNode, dict::kNmtAllNodes)) return false;
    booted = wait_nodes("boot-up after NMT reset node", options_.ack_timeout, &BusPlant::all_booted);
  }
  if (!booted) {
    ++counters_.ack_timeouts;
    return false;
  }
  // 3. start them; their next heartbeat reports Operational
  bool started = false;
  for (int attempt = 0; attempt < options_.ack_attempts && !started; ++attempt) {
    if (attempt > 0) ++counters_.ack_retries;
    if (!send_nmt(dict::NmtCommand::Start, dict::kNmtAllNodes)) return false;
    started = wait_nodes("operational heartbeat after NMT start",
                         options_.heartbeat_period + options_.ack_timeout, &BusPlant::all_operational);
  }
  if (!started) {
    ++counters_.ack_timeouts;
    return false;
  }
  const Nanos now = clock_.now();
  for (std::uint8_t n : kSlaves) (void)monitor_.watch(n, options_.node_heartbeat_timeout, now);
  network_started_ = true;
  last_error_.clear();
  return true;
}

void BusPlant::stop_network() {
  (void)send_nmt(dict::NmtCommand::EnterPreOperational, dict::kNmtAllNodes);
  network_started_ = false;
  for (std::uint8_t n : kSlaves) monitor_.unwatch(n);
}

bool BusPlant::request_trial_state(const hal::TrialControl& control, dict::TrialState expected) {
  const auto frame = hal::encode_trial_control(control);
  if (!frame) {
    fail("trial control cannot be encoded: " + std::string(hal::to_string(frame.status())));
    return false;
  }
  hal::ReceivedFrame rx;
  for (int attempt = 0; attempt < options_.ack_attempts; ++attempt) {
    if (attempt > 0) ++counters_.ack_retries;
    if (!send(frame.value())) continue;
    after_send();
    const Nanos deadline = clock_.now() + options_.ack_timeout;
    for (;;) {
      const Status s = wait_frame(rx, deadline);
      if (s == Status::kTimeout) break;
      if (s == Status::kErrorFrame || s == Status::kBusOff) {
        ++counters_.error_frames;
        continue;
      }
      if (s != Status::kOk) continue;
      if (hal::identify(rx.frame).kind != hal::MessageKind::TrialStatus) {
        handle_other(rx);
        continue;
      }
      const auto st = hal::decode_trial_status(rx.frame);
      if (!st) {
        ++counters_.malformed_frames;
        continue;
      }
      if (st.value().trial_index == control.trial_index && st.value().state == expected) return true;
      ++counters_.stale_replies;  // an answer to an earlier request, or a refusal (we retry)
    }
  }
  ++counters_.ack_timeouts;
  fail("world node did not acknowledge trial " + std::to_string(control.trial_index) + " command " +
       std::to_string(static_cast<int>(control.command)) + " after " + std::to_string(options_.ack_attempts) +
       " attempts");
  return false;
}

bool BusPlant::reset_trial(int trial) {
  if (trial < 0 || trial > 0xFFFF) {
    fail("trial index " + std::to_string(trial) + " does not fit the trial control message (0..65535)");
    return false;
  }
  if (!network_started_) {
    fail("reset_trial before start_network");
    return false;
  }
  const auto i = static_cast<std::uint16_t>(trial);
  trial_running_ = false;
  if (!request_trial_state({i, dict::TrialCommand::ResetWorld}, dict::TrialState::Ready)) return false;
  if (!request_trial_state({i, dict::TrialCommand::StartTrial}, dict::TrialState::Running)) return false;
  trial_ = trial;
  sample_index_ = 0;
  trial_running_ = true;
  have_sync_ = false;
  first_setpoint_ = true;
  grid_start_ = clock_.now();
  return true;
}

void BusPlant::wait_until(Nanos deadline) {
  // Serve the bus until shortly before the deadline, then sleep to it exactly
  // (an absolute clock_nanosleep: receive timeouts are coarser).
  const Nanos margin = peer_ != nullptr ? Nanos{0} : microseconds(300);
  hal::ReceivedFrame rx;
  for (;;) {
    const Status s = wait_frame(rx, deadline - margin);
    if (s == Status::kTimeout) break;
    if (s == Status::kOk) {
      handle_other(rx);
    } else if (s == Status::kErrorFrame || s == Status::kBusOff) {
      ++counters_.error_frames;
    }
  }
  clock_.sleep_until(deadline);
}

experiment::PlantSample BusPlant::sample() {
  experiment::PlantSample out;
  if (!trial_running_) {
    fail("sample() outside a trial (reset_trial failed or was not called)");
    return out;
  }
  CycleTiming t;
  t.trial = trial_;
  t.sample = sample_index_;
  if (options_.period > Nanos{0}) {
    t.deadline = grid_start_ + options_.period * sample_index_;
    wait_until(t.deadline);
  }
  counter_ = next_counter_;
  next_counter_ = next_counter_.next();
  t.counter = counter_.value();
  const auto sync = hal::encode_sync(counter_);
  t.sync_sent = clock_.now();
  if (options_.period <= Nanos{0}) t.deadline = t.sync_sent;
  if (options_.period > Nanos{0} && t.sync_sent - t.deadline > options_.period) ++counters_.deadline_overruns;
  if (!send(sync)) {
    if (options_.record_timing) timing_.push_back(t);
    return out;
  }
  ++counters_.syncs_sent;
  have_sync_ = true;
  ++sample_index_;
  after_send();

  // Collect the cycle's TPDOs.
  std::uint8_t drives_missing = 0x3F;  // bit j = joint j
  std::array<std::uint8_t, dict::kDriveCount> status{};
  camera_.begin(counter_);
  const Nanos deadline = t.sync_sent + options_.reply_timeout;
  hal::ReceivedFrame rx;
  Nanos last_rx = t.sync_sent;
  while (drives_missing != 0 || !camera_.complete()) {
    const Status s = wait_frame(rx, deadline);
    if (s == Status::kTimeout) break;
    if (s == Status::kErrorFrame || s == Status::kBusOff) {
      ++counters_.error_frames;
      continue;
    }
    if (s != Status::kOk) continue;
    const hal::MessageId id = hal::identify(rx.frame);
    if (id.kind == hal::MessageKind::DriveFeedback && dict::is_drive_node(id.node)) {
      const auto fb = hal::decode_drive_feedback(rx.frame, id.node, counter_);
      if (!fb) {
        if (fb.status() == hal::CodecStatus::kWrongSyncCounter) {
          ++counters_.stale_replies;
        } else {
          ++counters_.malformed_frames;
        }
        continue;
      }
      const std::size_t j = dict::joint_of(id.node);
      if ((drives_missing & (1U << j)) == 0) {
        ++counters_.duplicate_replies;
        continue;
      }
      drives_missing = static_cast<std::uint8_t>(drives_missing & ~(1U << j));
      out.joints(static_cast<Eigen::Index>(j)) = fb.value().position;
      status[j] = fb.value().statusword;
      last_rx = std::max(last_rx, rx.timestamp);
    } else if (id.kind == hal::MessageKind::CameraPoint || id.kind == hal::MessageKind::CameraFeaturesFd) {
      const hal::CodecStatus cs =
          id.kind == hal::MessageKind::CameraPoint ? camera_.accept(rx.frame) : camera_.accept_fd(rx.frame);
      if (cs == hal::CodecStatus::kOk) {
        last_rx = std::max(last_rx, rx.timestamp);
      } else if (cs == hal::CodecStatus::kWrongSyncCounter) {
        ++counters_.stale_replies;
      } else if (cs == hal::CodecStatus::kOutOfRange && camera_.received_mask() != 0) {
        ++counters_.duplicate_replies;  // the assembler reports a repeated point as OutOfRange
      } else {
        ++counters_.malformed_frames;
      }
    } else {
      handle_other(rx);
    }
  }
  t.replies_done = clock_.now();
  t.last_reply_rx = last_rx;
  const bool complete = drives_missing == 0 && camera_.complete();
  t.complete = complete;
  if (options_.record_timing) timing_.push_back(t);

  char where[96];
  std::snprintf(where, sizeof where, "SYNC %u (trial %d, sample %d)", static_cast<unsigned>(counter_.value()),
                trial_, sample_index_ - 1);
  if (!complete) {
    ++counters_.reply_timeouts;
    std::string missing;
    for (std::size_t j = 0; j < dict::kDriveCount; ++j)
      if ((drives_missing & (1U << j)) != 0) missing += (missing.empty() ? "" : ", ") + node_name(dict::drive_node(j));
    for (std::size_t p = 0; p < dict::kCameraPointCount; ++p)
      if ((camera_.received_mask() & (1U << p)) == 0)
        missing += (missing.empty() ? "camera point " : ", camera point ") + std::to_string(p + 1);
    fail(std::string(where) + ": no reply from " + missing + " within " +
         std::to_string(options_.reply_timeout / 1000) + " us");
    return out;
  }
  for (std::size_t j = 0; j < dict::kDriveCount; ++j) {
    if ((status[j] & dict::statusword::kFault) != 0) {
      fail(std::string(where) + ": " + node_name(dict::drive_node(j)) + " reports a fault");
      return out;
    }
  }
  const hal::CameraFeatures& f = camera_.features();
  for (std::size_t p = 0; p < dict::kCameraPointCount; ++p) {
    if (!f.points[p].valid) {
      fail(std::string(where) + ": the camera lost image point " + std::to_string(p + 1));
      return out;
    }
    out.features(static_cast<Eigen::Index>(2 * p)) = f.points[p].u;
    out.features(static_cast<Eigen::Index>(2 * p + 1)) = f.points[p].v;
  }
  ++counters_.cycles_complete;
  out.ok = true;
  return out;
}

bool BusPlant::send_setpoints(const experiment::Joints& u, hal::DriveControl control) {
  std::array<hal::CanFrame, dict::kDriveCount> frames;
  for (std::size_t j = 0; j < dict::kDriveCount; ++j) {
    double v = u(static_cast<Eigen::Index>(j));
    if (options_.saturate_setpoints && std::isfinite(v) && std::abs(v) > dict::kTargetVelocityMax) {
      v = std::copysign(dict::kTargetVelocityMax, v);
      ++counters_.setpoints_saturated;
    }
    const auto f = hal::encode_drive_setpoint(dict::drive_node(j), {v, counter_, control});
    if (!f) {
      ++counters_.setpoints_rejected;
      char b[160];
      std::snprintf(b, sizeof b, "set-point of joint %zu (%.6g rad/s) cannot be sent: %s (|v| <= %g rad/s)", j + 1,
                    v, std::string(hal::to_string(f.status())).c_str(), dict::kTargetVelocityMax);
      fail(b);
      return false;
    }
    frames[j] = f.value();
  }
  for (const hal::CanFrame& f : frames) {
    if (!send(f)) return false;
    ++counters_.setpoints_sent;
  }
  after_send();
  return true;
}

bool BusPlant::apply(const experiment::Joints& u) {
  if (!trial_running_ || !have_sync_) {
    fail("apply() before a sample of this trial");
    return false;
  }
  const Nanos start = clock_.now();
  hal::DriveControl c;
  c.enable = true;
  c.trial_reset = first_setpoint_;
  c.fault_reset = first_setpoint_;  // rising edge once per trial: clears a fault left by an aborted trial
  const bool ok = send_setpoints(u, c);
  if (ok) first_setpoint_ = false;
  if (options_.record_timing && !timing_.empty() && timing_.back().counter == counter_.value()) {
    timing_.back().apply_start = start;
    timing_.back().apply_end = clock_.now();
    timing_.back().applied = ok;
  }
  return ok;
}

void BusPlant::stop() {
  if (!trial_running_) return;
  trial_running_ = false;
  if (have_sync_) {
    hal::DriveControl c;
    c.enable = true;
    c.halt = true;
    (void)send_setpoints(experiment::Joints::Zero(), c);
  }
  (void)request_trial_state({static_cast<std::uint16_t>(trial_), dict::TrialCommand::StopTrial},
                            dict::TrialState::Idle);
}

void BusPlant::idle_for(Nanos d) {
  const Nanos deadline = clock_.now() + d;
  hal::ReceivedFrame rx;
  for (;;) {
    const Status s = wait_frame(rx, deadline);
    if (s == Status::kTimeout) return;
    if (s == Status::kOk) handle_other(rx);
    if (s == Status::kErrorFrame || s == Status::kBusOff) ++counters_.error_frames;
  }
}

}  // namespace ilc::train
