// The update step of the cycle executor for one trial of a repetitive
// controller (IlcController; IlcTrainer, a data object training against a
// const model, e.g. one in flash; or BroydenController, which also takes the
// joint positions): one call of the controller's per-sample step per cycle,
// on the process image it shares with the hardware (servo_image.hpp: read()
// fills features and joints, write() sends the command or, once `halt` is
// set, holds zero velocity).
//
//   update.begin_trial();     controller.begin_trial(), sample 0, halt off
//   executor.resume(...)      -> LoopExit::kFinished after the trial's last sample
//   update.end_trial();       controller.end_trial(summary), outside the loop (O(K) work)
//
// The trial's last sample (out.trial_finished: the end of the segment, or the
// cut where the error left Omega_M) is not followed by a command: the step
// sets `halt`, so write() stops the drives there, and returns kFinished. A
// rejected step (non-finite measurement, solver failure, ...) zeroes the
// command, sets `halt` and returns kError, so the executor stops safely; the
// controller's Status is kept (last_status()). After the last sample every
// further update() returns kFinished without stepping.
#pragma once

#include <cstddef>
#include <cstdint>

#include "ilc/core/status.hpp"
#include "ilc/core/types.hpp"
#include "ilc/loop/cycle_status.hpp"
#include "ilc/loop/loop_time.hpp"
#include "ilc/loop/servo_sample.hpp"

namespace ilc::loop {

template <typename Controller, typename Image>
class TrialStepUpdate {
 public:
  using StepOutput = typename Controller::StepOutput;
  using Summary = typename Controller::Summary;
  // Sizes and scalar from the controller's command and the image (both
  // controllers' public API; the controller checks x against its own N).
  using Command = decltype(StepOutput{}.command);
  using S = typename Command::Scalar;
  static constexpr int kM = Command::RowsAtCompileTime;
  static constexpr int kN = static_cast<int>(Image::kFeatures);
  static_assert(Image::kJoints == static_cast<std::size_t>(kM), "the process image must match the controller's command");

  TrialStepUpdate(Controller& controller, Image& image) noexcept : controller_(controller), image_(image) {}

  // controller.begin_trial(), then start_trial(). False (nothing changed) if
  // the controller refuses (last_status() says why).
  bool begin_trial() noexcept {
    status_ = controller_.begin_trial();
    if (!ok(status_)) return false;
    start_trial();
    return true;
  }
  // Restart at sample 0 (for a caller that called controller.begin_trial() itself).
  void start_trial() noexcept {
    k_ = 0;
    finished_ = false;
    status_ = Status::kOk;
    image_.halt = false;
  }
  // controller.end_trial(summary).
  bool end_trial() noexcept {
    status_ = controller_.end_trial(summary_);
    return ok(status_);
  }

  UpdateResult update(Nanos /*time*/, Nanos /*period*/) noexcept {
    if (finished_) return UpdateResult::kFinished;
    Vec<S, kN> x;
    for (int i = 0; i < kN; ++i) x(i) = static_cast<S>(image_.features[static_cast<std::size_t>(i)]);
    if constexpr (requires(Vec<S, kM> q) { controller_.step(0, x, q, out_); }) {
      Vec<S, kM> q;
      for (int j = 0; j < kM; ++j) q(j) = static_cast<S>(image_.joints[static_cast<std::size_t>(j)]);
      status_ = controller_.step(k_, x, q, out_);
    } else {
      status_ = controller_.step(k_, x, out_);
    }
    stepped_ = k_;
    if (!ok(status_)) {
      image_.command.fill(0.0);
      image_.halt = true;
      return UpdateResult::kError;
    }
    ++k_;
    if (out_.trial_finished) {
      finished_ = true;
      image_.command.fill(0.0);
      image_.halt = true;
      return UpdateResult::kFinished;
    }
    for (int j = 0; j < kM; ++j) image_.command[static_cast<std::size_t>(j)] = static_cast<double>(out_.command(j));
    return UpdateResult::kContinue;
  }

  // The cycle record's payload: the sample this cycle stepped and its outcome.
  template <std::size_t N, std::size_t M>
  void annotate(ServoSample<N, M>& p) const noexcept {
    p.sample = stepped_;
    p.status = static_cast<std::uint8_t>(status_);
    p.halted = image_.halt ? 1 : 0;
    p.features = image_.features;
    p.joints = image_.joints;
    p.command = image_.command;
  }

  int next_sample() const noexcept { return k_; }
  bool finished() const noexcept { return finished_; }
  Status last_status() const noexcept { return status_; }
  const StepOutput& last_output() const noexcept { return out_; }
  const Summary& summary() const noexcept { return summary_; }
  Controller& controller() noexcept { return controller_; }

 private:
  Controller& controller_;
  Image& image_;
  StepOutput out_{};
  Summary summary_{};
  int k_ = 0;
  int stepped_ = -1;
  bool finished_ = false;
  Status status_ = Status::kOk;
};

}  // namespace ilc::loop
