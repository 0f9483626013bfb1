// Fakes for the trial-level loop tests (TrialSequencer, run_trial_loop): hardware with the
// trial calls, an update step that finishes after a set number of cycles and summarises its
// trial, and a return mover that arrives after a set number of cycles. Each appends a letter
// per call to a trace, so a test can check the order of everything that happened, and each
// annotates the cycle records it takes part in.
#pragma once

#include <string>

#include "ilc/loop/loop.hpp"
#include "loop_fakes.hpp"

namespace loop_test {

// A cycle record's payload: what the hardware and the update step annotated.
struct Payload {
  int from_hardware = -1;  // reads so far (the return move's included)
  int from_update = -1;    // the update step's cycles in this trial so far
};

// Hardware with the trial-level calls, recording the order as letters:
// M begin_return_move, P prepare_trial, E end_trial (plus R, W, S of the cycles).
class TrialHardwareFake {
 public:
  TrialHardwareFake(FakeClock& clock, std::string& trace) : clock_(clock), trace_(trace) {}
  HardwareStatus read(Nanos, Nanos) noexcept {
    trace_ += 'R';
    clock_.advance(read_cost);
    return fail_read_at == reads_++ ? HardwareStatus::kError : HardwareStatus::kOk;
  }
  HardwareStatus write(Nanos, Nanos) noexcept {
    trace_ += 'W';
    clock_.advance(write_cost);
    return HardwareStatus::kOk;
  }
  HardwareStatus safe_stop() noexcept {
    trace_ += 'S';
    return HardwareStatus::kOk;
  }
  bool needs_return_move() const noexcept { return return_move; }
  HardwareStatus begin_return_move() noexcept {
    trace_ += 'M';
    return HardwareStatus::kOk;
  }
  HardwareStatus prepare_trial(int trial) noexcept {
    trace_ += 'P';
    prepared = trial;
    return fail_prepare ? HardwareStatus::kError : HardwareStatus::kOk;
  }
  HardwareStatus end_trial() noexcept {
    trace_ += 'E';
    return HardwareStatus::kOk;
  }
  void annotate(Payload& p) const noexcept { p.from_hardware = reads_; }

  bool return_move = true;
  bool fail_prepare = false;
  int fail_read_at = -1;  // index of the read() call that fails, counted over all cycles
  int prepared = -1;
  Nanos read_cost = 0;
  Nanos write_cost = 0;

 private:
  FakeClock& clock_;
  std::string& trace_;
  int reads_ = 0;
};

// An update step that finishes after `length` cycles (B begin, F end). Its summary, like
// TrialStepUpdate's, is written by end_trial(): the cycles the trial ran and how many trials
// have ended so far.
class CountingUpdate {
 public:
  struct Summary {
    int cycles = 0;
    int trials_ended = 0;
  };
  CountingUpdate(std::string& trace, int cycles) : length(cycles), trace_(trace) {}
  bool begin_trial() noexcept {
    trace_ += 'B';
    k_ = 0;
    return !refuse;
  }
  bool end_trial() noexcept {
    trace_ += 'F';
    summary_.cycles = k_;
    ++summary_.trials_ended;
    return true;
  }
  UpdateResult update(Nanos, Nanos) noexcept {
    trace_ += 'U';
    return ++k_ >= length ? UpdateResult::kFinished : UpdateResult::kContinue;
  }
  void annotate(Payload& p) const noexcept { p.from_update = k_; }
  const Summary& summary() const noexcept { return summary_; }
  int length;  // cycles of the next trial (the last returns kFinished)
  bool refuse = false;

 private:
  std::string& trace_;
  Summary summary_{};
  int k_ = 0;
};

// A mover that arrives after `cycles` cycles (or never, with -1).
class CountingMover {
 public:
  CountingMover(std::string& trace, int cycles) : trace_(trace), cycles_(cycles) {}
  bool start() noexcept {
    n_ = 0;
    return true;
  }
  UpdateResult update(Nanos, Nanos) noexcept {
    trace_ += 'm';
    return cycles_ >= 0 && ++n_ >= cycles_ ? UpdateResult::kFinished : UpdateResult::kContinue;
  }

 private:
  std::string& trace_;
  int cycles_;
  int n_ = 0;
};

using TrialTrigger = ilc::loop::ClockTrigger<FakeClock>;
using FakeSequencer = ilc::loop::TrialSequencer<TrialHardwareFake, CountingUpdate, CountingMover, TrialTrigger, 100>;

inline ilc::loop::ExecutorConfig trial_config() {
  ilc::loop::ExecutorConfig c;
  c.period = kPeriod;
  c.start_delay = kPeriod;
  return c;
}

// A sequencer over the fakes, with a 16-record log.
struct TrialRig {
  explicit TrialRig(int trial_length = 3, int move_cycles = 2)
      : hw(clock, trace), update(trace, trial_length), mover(trace, move_cycles), trigger(clock),
        seq(hw, update, mover, trigger, trial_config()) {}
  FakeClock clock;
  std::string trace;
  TrialHardwareFake hw;
  CountingUpdate update;
  CountingMover mover;
  TrialTrigger trigger;
  FakeSequencer seq;
  ilc::loop::SpscRing<ilc::loop::CycleRecord<Payload>, 16> ring;
};

}  // namespace loop_test
