// The simulated world's trial supervisor (node 0x11). Between trials the master
// resets the world through the dictionary's TrialControl RPDO (0x211, trial
// index + command) and the supervisor acknowledges with TrialStatus (0x191):
//   ResetWorld{i}  world.reset_trial(i): arm at rest at trial i's start, camera
//                  frame 0 captured -> Ready{i}. Idempotent (a repeated request
//                  after a lost acknowledgement resets again to the same state).
//   StartTrial{i}  Ready{i} -> Running{i} (repeating it while Running{i} answers
//                  Running{i} again); for any other trial it answers the state
//                  it is in, which the master reports as an error.
//   StopTrial{i}   -> Idle{i}: the world holds still, SYNCs no longer move it.
// While Running, the world integrates one sample period at every SYNC except
// the first one after the reset (that SYNC reports sample 0).
#pragma once

#include <cstdint>

#include "frame_sink.hpp"
#include "ilc/hal/can_bus.hpp"
#include "ilc/hal/trial_codec.hpp"
#include "ilc/sim/world.hpp"
#include "nmt_slave.hpp"

namespace ilc::sim_node {

struct WorldCounters {
  std::uint64_t resets = 0;
  std::uint64_t starts = 0;
  std::uint64_t stops = 0;
  std::uint64_t commands_malformed = 0;
  std::uint64_t commands_not_operational = 0;
  std::uint64_t commands_refused = 0;  // StartTrial for a trial that was not reset
  std::uint64_t steps = 0;             // sample periods integrated
};

class WorldNode {
 public:
  WorldNode(sim::World& world, hal::Nanos heartbeat_period);

  NmtSlave& nmt() { return nmt_; }
  [[nodiscard]] const NmtSlave& nmt() const { return nmt_; }

  // Application reset: Idle, trial 0 (the world back at trial 0's start).
  void reset_application();
  void on_trial_control(const hal::ReceivedFrame& rx, FrameSink& sink);

  // Called at every SYNC before the TPDOs go out: true when the world must
  // integrate one period now (Running and not the first SYNC of the trial).
  bool step_due_at_sync();
  void count_step() { ++counters_.steps; }

  [[nodiscard]] hal::dict::TrialState state() const { return state_; }
  [[nodiscard]] std::uint16_t trial() const { return trial_; }
  [[nodiscard]] const WorldCounters& counters() const { return counters_; }

 private:
  void answer(FrameSink& sink);

  sim::World& world_;
  NmtSlave nmt_;
  hal::dict::TrialState state_ = hal::dict::TrialState::Idle;
  std::uint16_t trial_ = 0;
  bool synced_since_start_ = false;
  WorldCounters counters_{};
};

}  // namespace ilc::sim_node
