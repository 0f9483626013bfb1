#include "sim_nodes.hpp"

#include <algorithm>

#include "ilc/hal/emcy_codec.hpp"
#include "ilc/hal/message_id.hpp"
#include "ilc/hal/nmt_codec.hpp"
#include "ilc/hal/node_filters.hpp"
#include "ilc/hal/sync_codec.hpp"

namespace ilc::sim_node {

namespace dict = hal::dict;

std::vector<hal::CanFilter> cell_filters() {
  std::vector<hal::CanFilter> all;
  auto add = [&](const hal::FilterList& list) {
    for (const hal::CanFilter& f : list.view())
      if (std::find(all.begin(), all.end(), f) == all.end()) all.push_back(f);
  };
  for (std::uint8_t d = dict::kFirstDriveNode; d <= dict::kLastDriveNode; ++d)
    add(hal::consumed_filters(hal::NodeRole::Drive, d));
  add(hal::consumed_filters(hal::NodeRole::Camera));
  add(hal::consumed_filters(hal::NodeRole::World));
  return all;
}

template <typename F>
void SimNodes::for_each_slave(F&& f) {
  for (DriveNode& d : drives_) f(d.nmt());
  f(camera_.nmt());
  f(world_node_.nmt());
}

SimNodes::SimNodes(sim::World& world, hal::CanBus& bus, BusClock& clock, SimNodesOptions options)
    : world_(world),
      bus_(bus),
      clock_(clock),
      options_(options),
      camera_(options.heartbeat_period, options.camera_fd),
      world_node_(world, options.heartbeat_period) {
  drives_.reserve(dict::kDriveCount);
  for (std::size_t j = 0; j < dict::kDriveCount; ++j)
    drives_.emplace_back(dict::drive_node(j), options.heartbeat_period, options.rpdo_timeout);
  if (options_.record_timing) timing_.reserve(1 << 16);
  const hal::Nanos now = clock_.now();
  for (DriveNode& d : drives_) d.reset_application();
  world_node_.reset_application();
  for_each_slave([&](NmtSlave& n) { n.boot(now); });
  rx_dropped_seen_ = bus_.statistics().rx_dropped;
}

void SimNodes::emit(const hal::CanFrame& frame) {
  const hal::Status s = bus_.send(frame);
  if (s == hal::Status::kOk) {
    ++counters_.frames_sent;
    if (frame.id() > dict::kCobEmcyBase && frame.id() < dict::kCobTpdo1Base) ++counters_.emcy_sent;
  } else {
    ++counters_.send_failures;
  }
}

void SimNodes::handle(const hal::ReceivedFrame& rx) {
  ++counters_.frames_received;
  const hal::MessageId id = hal::identify(rx.frame);
  switch (id.kind) {
    case hal::MessageKind::Nmt: on_nmt(rx); break;
    case hal::MessageKind::Sync: on_sync(rx); break;
    case hal::MessageKind::DriveSetpoint:
      if (dict::is_drive_node(id.node)) {
        drives_[dict::joint_of(id.node)].on_setpoint(rx);
        note_setpoint_timing(rx);
      } else {
        ++counters_.frames_ignored;
      }
      break;
    case hal::MessageKind::TrialControl: world_node_.on_trial_control(rx, *this); break;
    case hal::MessageKind::Heartbeat:
      if (id.node == dict::kMasterNode) {
        on_master_heartbeat(rx);
      } else {
        ++counters_.frames_ignored;
      }
      break;
    default: ++counters_.frames_ignored; break;
  }
}

void SimNodes::on_nmt(const hal::ReceivedFrame& rx) {
  const auto m = hal::decode_nmt(rx.frame);
  if (!m) {
    ++counters_.frames_malformed;
    return;
  }
  ++counters_.nmt_commands;
  const hal::Nanos now = clock_.now();
  auto apply = [&](NmtSlave& n, auto&& reset_application) {
    switch (n.apply(m.value())) {
      case hal::NmtEffect::ResetApplication:
        reset_application();
        n.boot(now);
        break;
      case hal::NmtEffect::ResetCommunication: n.boot(now); break;
      default: break;
    }
  };
  for (DriveNode& d : drives_) apply(d.nmt(), [&] { d.reset_application(); });
  apply(camera_.nmt(), [] {});
  apply(world_node_.nmt(), [&] { world_node_.reset_application(); });
}

void SimNodes::on_sync(const hal::ReceivedFrame& rx) {
  const auto counter = hal::decode_sync(rx.frame);
  if (!counter) {
    ++counters_.frames_malformed;
    return;
  }
  ++counters_.syncs;
  const hal::SyncCounter s = counter.value();
  if (options_.record_timing) timing_.push_back({s.value(), rx.timestamp, rx.timestamp, 0});
  const hal::Nanos now = clock_.now();
  // 1. set-points latched since the previous SYNC take effect
  sim::JointVector u;
  for (std::size_t j = 0; j < dict::kDriveCount; ++j)
    u(static_cast<Eigen::Index>(j)) = drives_[j].on_sync(s, now, *this);
  // 2. the world integrates the period with them (not at a trial's first SYNC)
  if (world_node_.step_due_at_sync()) {
    const sim::DriveStepReport report = world_.apply_joint_velocity(u);
    world_node_.count_step();
    for (std::size_t j = 0; j < dict::kDriveCount; ++j) drives_[j].set_velocity_clamped(report.velocity_saturated[j]);
  }
  // 3. every node's TPDO answering this SYNC (drives first: lower COB-IDs win arbitration)
  const sim::JointVector& q = world_.joint_positions();
  const sim::JointVector& qd = world_.joint_velocities();
  for (std::size_t j = 0; j < dict::kDriveCount; ++j) {
    const auto i = static_cast<Eigen::Index>(j);
    drives_[j].send_feedback(s, q(i), qd(i), *this);
  }
  camera_.publish(world_.camera_features(), world_.camera_measurement().in_front, s, *this);
}

void SimNodes::note_setpoint_timing(const hal::ReceivedFrame& rx) {
  if (!options_.record_timing || timing_.empty()) return;
  SyncResponse& r = timing_.back();
  if (rx.frame.size() != dict::kDriveSetpointDlc || rx.frame[4] != r.counter) return;  // not for this SYNC
  ++r.setpoints;
  r.last_setpoint_rx = std::max(r.last_setpoint_rx, rx.timestamp);
}

void SimNodes::on_master_heartbeat(const hal::ReceivedFrame& rx) {
  // CiA 301: heartbeat consumption starts with the first heartbeat received.
  if (!master_monitor_.watching(dict::kMasterNode))
    (void)master_monitor_.watch(dict::kMasterNode, options_.master_heartbeat_timeout, rx.timestamp);
  if (master_monitor_.on_frame(rx)) {
    ++counters_.master_heartbeats;
    master_lost_ = false;
  } else {
    ++counters_.frames_malformed;
  }
}

void SimNodes::watch_controller() {
  auto emcy_from_all = [&](std::uint16_t code) {
    for_each_slave([&](NmtSlave& n) {
      if (!n.emcy_allowed()) return;
      hal::Emcy e;
      e.node = n.node();
      e.code = code;
      e.error_register = dict::error_register::kCommunication;
      if (const auto f = hal::encode_emcy(e)) emit(f.value());
    });
  };
  // The nodes of this process share one CAN controller, so each reports its events.
  const hal::BusStatistics st = bus_.statistics();
  if (st.rx_dropped > rx_dropped_seen_) {
    rx_dropped_seen_ = st.rx_dropped;
    emcy_from_all(dict::emcy_code::kCanOverrun);
  }
  const hal::ControllerState cs = bus_.controller_state();
  if (cs != controller_state_) {
    if (cs == hal::ControllerState::ErrorPassive) emcy_from_all(dict::emcy_code::kCanErrorPassive);
    if (controller_state_ == hal::ControllerState::BusOff && cs != hal::ControllerState::BusOff)
      emcy_from_all(dict::emcy_code::kBusOffRecovered);
    controller_state_ = cs;
  }
}

void SimNodes::poll() {
  const hal::Nanos now = clock_.now();
  watch_controller();
  if (master_monitor_.update(now).lost.test(dict::kMasterNode)) {
    ++counters_.master_lost;
    master_lost_ = true;
    for (DriveNode& d : drives_) d.on_master_lost(*this);
  }
  for (DriveNode& d : drives_) d.poll(now, *this);
  for_each_slave([&](NmtSlave& n) {
    if (const auto hb = n.heartbeat_due(now)) emit(*hb);
  });
}

void SimNodes::service() {
  hal::ReceivedFrame rx;
  for (;;) {
    const hal::Status s = bus_.receive(rx, hal::Nanos{0});
    if (s == hal::Status::kOk) {
      handle(rx);
    } else if (s == hal::Status::kErrorFrame || s == hal::Status::kBusOff) {
      ++counters_.error_frames;
    } else {
      if (s != hal::Status::kWouldBlock) ++counters_.receive_errors;
      break;
    }
  }
  poll();
}

hal::Nanos SimNodes::next_timer() const {
  hal::Nanos t = hal::kNever;
  for (const DriveNode& d : drives_) t = std::min({t, d.next_deadline(), d.nmt().next_heartbeat()});
  t = std::min({t, camera_.nmt().next_heartbeat(), world_node_.nmt().next_heartbeat()});
  if (const auto seen = master_monitor_.last_seen(dict::kMasterNode); seen && !master_lost_)
    t = std::min(t, *seen + options_.master_heartbeat_timeout + hal::nanoseconds(1));
  return t;
}

void SimNodes::run(const std::atomic<bool>& stop) {
  constexpr hal::Nanos kMaxWait = hal::milliseconds(50);
  hal::ReceivedFrame rx;
  poll();
  while (!stop.load(std::memory_order_relaxed)) {
    const hal::Nanos now = clock_.now();
    const hal::Nanos wait = std::clamp(next_timer() - now, hal::Nanos{0}, kMaxWait);
    const hal::Status s = bus_.receive(rx, wait);
    if (s == hal::Status::kOk) {
      handle(rx);
    } else if (s == hal::Status::kErrorFrame || s == hal::Status::kBusOff) {
      ++counters_.error_frames;
    } else if (s != hal::Status::kTimeout && s != hal::Status::kWouldBlock) {
      ++counters_.receive_errors;
      clock_.sleep_until(clock_.now() + hal::milliseconds(10));  // link down: do not spin
    }
    if (clock_.now() >= next_timer() || s != hal::Status::kOk) poll();
  }
}

bool SimNodes::all_operational() const {
  bool ok = camera_.nmt().operational() && world_node_.nmt().operational();
  for (const DriveNode& d : drives_) ok = ok && d.nmt().operational();
  return ok;
}

}  // namespace ilc::sim_node
