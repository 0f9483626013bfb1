// The update step of the cycle executor for an ILC trial: one call of the
// controller's per-sample step(k, x, out) per cycle, on the process image
// shared with the hardware (the hardware's read() fills `measurement`, its
// write() sends `command`).
//
//   controller.begin_trial(); update.start_trial();
//   executor.run(...)      -> LoopExit::kFinished after the trial's last sample
//   controller.end_trial(summary);   outside the loop (bounded, but O(K) work)
//
// A rejected step (non-finite measurement, solver failure, ...) zeroes the
// command and returns kError, so the executor stops safely; the controller's
// Status is kept for the caller (last_status()). After the trial's last
// sample every further update() returns kFinished without stepping.
//
// Works with any controller with IlcController's step signature
// (ilc/core/ilc_controller.hpp): Status step(int, const Vec<S,N>&, StepOutput&).
#pragma once

#include "ilc/core/status.hpp"
#include "ilc/core/types.hpp"
#include "ilc/loop/cycle_status.hpp"
#include "ilc/loop/loop_time.hpp"

namespace ilc::loop {

template <typename Controller>
class TrialStepUpdate {
 public:
  using S = typename Controller::Scalar;
  static constexpr int kN = Controller::kN;
  static constexpr int kM = Controller::kM;
  using Measurement = Vec<S, kN>;
  using Command = Vec<S, kM>;
  using StepOutput = typename Controller::StepOutput;

  TrialStepUpdate(Controller& controller, const Measurement& measurement, Command& command) noexcept
      : controller_(controller), x_(measurement), u_(command) {}

  // Restart at sample 0 (after controller.begin_trial()).
  void start_trial() noexcept {
    k_ = 0;
    finished_ = false;
    status_ = Status::kOk;
  }

  UpdateResult update(Nanos /*time*/, Nanos /*period*/) noexcept {
    if (finished_) return UpdateResult::kFinished;
    status_ = controller_.step(k_, x_, out_);
    if (!ok(status_)) {
      u_.setZero();
      return UpdateResult::kError;
    }
    u_ = out_.command;
    ++k_;
    if (out_.trial_finished) {
      finished_ = true;
      return UpdateResult::kFinished;
    }
    return UpdateResult::kContinue;
  }

  int next_sample() const noexcept { return k_; }
  bool finished() const noexcept { return finished_; }
  Status last_status() const noexcept { return status_; }
  const StepOutput& last_output() const noexcept { return out_; }

 private:
  Controller& controller_;
  const Measurement& x_;
  Command& u_;
  StepOutput out_{};
  int k_ = 0;
  bool finished_ = false;
  Status status_ = Status::kOk;
};

}  // namespace ilc::loop
