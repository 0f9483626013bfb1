// One trial of a repetitive task on the cycle executor, from the rest between
// trials to the rest after it:
//
//   1. return to start   if the hardware asks for it (needs_return_move()):
//                        hardware.begin_return_move(), then the mover (an
//                        update step that drives the arm back to the start,
//                        e.g. canopen::ReturnMove) runs on its own executor
//                        over the same hardware and trigger until it reports
//                        kFinished (arrived); a cycle limit is a failure and
//                        stops the hardware safely
//   2. prepare           hardware.prepare_trial(i): e.g. a simulator's world
//                        reset, or arming the first set-point's flags
//   3. begin             update.begin_trial() (the controller's begin_trial)
//   4. run               the trial's cycles: read -> update -> write until the
//                        update reports kFinished (its last sample)
//   5. end               hardware.end_trial(), update.end_trial() (the
//                        controller's end_trial: segment cut / extension)
//
// Both executors keep their statistics (executor(), mover_executor()). Every
// trial's schedule starts start_delay after the trial is prepared (the time
// between trials is not the loop's). A fault in any cycle has already stopped
// the hardware safely (the executor's safe_stop()); the outcome says where
// the trial ended.
#pragma once

#include <concepts>
#include <cstdint>

#include "ilc/loop/cycle_executor.hpp"

namespace ilc::loop {

// What the sequencer needs of the hardware besides the cycle (CycleHardware).
template <typename H>
concept TrialHardware = CycleHardware<H> && requires(H h, int trial) {
  { h.needs_return_move() } noexcept -> std::same_as<bool>;
  { h.begin_return_move() } noexcept -> std::same_as<HardwareStatus>;
  { h.prepare_trial(trial) } noexcept -> std::same_as<HardwareStatus>;
  { h.end_trial() } noexcept -> std::same_as<HardwareStatus>;
};

// What it needs of the trial's update step and of the mover.
template <typename U>
concept TrialUpdate = CycleController<U> && requires(U u) {
  { u.begin_trial() } noexcept -> std::same_as<bool>;
  { u.end_trial() } noexcept -> std::same_as<bool>;
};
template <typename U>
concept ReturnMover = CycleController<U> && requires(U u) {
  { u.start() } noexcept -> std::same_as<bool>;
};

enum class TrialStage : std::uint8_t {
  kDone,           // the trial ran to its last sample and ended
  kReturnFailed,   // the return to start faulted or did not arrive within its cycle limit
  kPrepareFailed,  // hardware.prepare_trial() failed
  kBeginFailed,    // the controller refused begin_trial()
  kRunFailed,      // a cycle of the trial faulted (or hit its cycle limit, or a stop was requested)
  kEndFailed,      // hardware.end_trial() or the controller's end_trial() failed
};

constexpr const char* to_string(TrialStage s) noexcept {
  switch (s) {
    case TrialStage::kDone: return "done";
    case TrialStage::kReturnFailed: return "return to start failed";
    case TrialStage::kPrepareFailed: return "trial preparation failed";
    case TrialStage::kBeginFailed: return "controller refused to begin the trial";
    case TrialStage::kRunFailed: return "trial cycle failed";
    case TrialStage::kEndFailed: return "trial end failed";
  }
  return "unknown";
}

struct TrialOutcome {
  TrialStage stage = TrialStage::kDone;
  RunResult move{};  // the return to start (cycles = 0 when none was needed)
  RunResult run{};   // the trial's cycles
};

template <TrialHardware Hardware, TrialUpdate Update, ReturnMover Mover, CycleTrigger Trigger,
          std::uint32_t Bins = 1000>
class TrialSequencer {
 public:
  using TrialExecutor = CycleExecutor<Hardware, Update, Trigger, Bins>;
  using MoveExecutor = CycleExecutor<Hardware, Mover, Trigger, Bins>;

  TrialSequencer(Hardware& hardware, Update& update, Mover& mover, Trigger& trigger,
                 const ExecutorConfig& config) noexcept
      : hw_(hardware),
        update_(update),
        mover_(mover),
        trigger_(trigger),
        config_(config),
        trial_exec_(hardware, update, trigger, config),
        move_exec_(hardware, mover, trigger, config) {}

  // Runs trial `trial` (at most max_cycles cycles, and max_move_cycles for the
  // return to start), logging the trial's cycles into `log`.
  template <CycleLog Log>
  TrialOutcome run_trial(int trial, std::uint64_t max_cycles, std::uint64_t max_move_cycles, Log& log) noexcept {
    TrialOutcome o;
    if (hw_.needs_return_move()) {
      if (hw_.begin_return_move() != HardwareStatus::kOk || !mover_.start()) {
        o.stage = TrialStage::kReturnFailed;
        return o;
      }
      NoCycleLog none;
      o.move = move_exec_.resume(trigger_.now() + config_.start_delay, max_move_cycles, none);
      if (o.move.exit != LoopExit::kFinished) {
        if (!o.move.safe_stopped) {
          o.move.safe_stopped = true;
          o.move.safe_stop_ok = hw_.safe_stop() == HardwareStatus::kOk;
        }
        o.stage = TrialStage::kReturnFailed;
        return o;
      }
    }
    if (hw_.prepare_trial(trial) != HardwareStatus::kOk) {
      o.stage = TrialStage::kPrepareFailed;
      return o;
    }
    if (!update_.begin_trial()) {
      o.stage = TrialStage::kBeginFailed;
      (void)hw_.end_trial();
      return o;
    }
    o.run = trial_exec_.resume(trigger_.now() + config_.start_delay, max_cycles, log);
    const bool ended = hw_.end_trial() == HardwareStatus::kOk;
    const bool learned = update_.end_trial();
    if (o.run.exit != LoopExit::kFinished) {
      if (!o.run.safe_stopped) {  // the cycle limit: the trial did not end by itself
        o.run.safe_stopped = true;
        o.run.safe_stop_ok = hw_.safe_stop() == HardwareStatus::kOk;
      }
      o.stage = TrialStage::kRunFailed;
    } else if (!ended || !learned) {
      o.stage = TrialStage::kEndFailed;
    }
    return o;
  }

  void request_stop() noexcept {
    trial_exec_.request_stop();
    move_exec_.request_stop();
  }
  [[nodiscard]] bool stop_requested() const noexcept { return trial_exec_.stop_requested(); }
  [[nodiscard]] const TrialExecutor& executor() const noexcept { return trial_exec_; }
  [[nodiscard]] const MoveExecutor& mover_executor() const noexcept { return move_exec_; }
  // The trial's update step, for what it kept of the last trial (e.g. TrialStepUpdate::summary()).
  [[nodiscard]] const Update& update() const noexcept { return update_; }

 private:
  Hardware& hw_;
  Update& update_;
  Mover& mover_;
  Trigger& trigger_;
  ExecutorConfig config_;
  TrialExecutor trial_exec_;
  MoveExecutor move_exec_;
};

}  // namespace ilc::loop
