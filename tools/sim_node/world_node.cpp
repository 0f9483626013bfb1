#include "world_node.hpp"

namespace ilc::sim_node {

using hal::dict::TrialCommand;
using hal::dict::TrialState;

WorldNode::WorldNode(sim::World& world, hal::Nanos heartbeat_period)
    : world_(world), nmt_(hal::dict::kWorldNode, heartbeat_period) {}

void WorldNode::reset_application() {
  world_.reset_trial(0);
  state_ = TrialState::Idle;
  trial_ = 0;
  synced_since_start_ = false;
}

void WorldNode::on_trial_control(const hal::ReceivedFrame& rx, FrameSink& sink) {
  if (!nmt_.operational()) {
    ++counters_.commands_not_operational;
    return;
  }
  const auto c = hal::decode_trial_control(rx.frame);
  if (!c) {
    ++counters_.commands_malformed;
    return;
  }
  const std::uint16_t i = c.value().trial_index;
  switch (c.value().command) {
    case TrialCommand::ResetWorld:
      world_.reset_trial(i);
      trial_ = i;
      state_ = TrialState::Ready;
      synced_since_start_ = false;
      ++counters_.resets;
      break;
    case TrialCommand::StartTrial:
      if ((state_ == TrialState::Ready || state_ == TrialState::Running) && trial_ == i) {
        if (state_ == TrialState::Ready) ++counters_.starts;
        state_ = TrialState::Running;
      } else {
        ++counters_.commands_refused;
      }
      break;
    case TrialCommand::StopTrial:
      state_ = TrialState::Idle;
      ++counters_.stops;
      break;
  }
  answer(sink);
}

bool WorldNode::step_due_at_sync() {
  if (state_ != TrialState::Running) return false;
  const bool due = synced_since_start_;
  synced_since_start_ = true;
  return due;
}

void WorldNode::answer(FrameSink& sink) {
  const auto frame = hal::encode_trial_status({trial_, state_});
  if (frame) sink.emit(frame.value());
}

}  // namespace ilc::sim_node
