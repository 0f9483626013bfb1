// The deterministic cycle loop, in the style of ros2_control's
// read -> update -> write:
//
//   release n:  wake = trigger.wait(R_n)                 clock deadline or external tick
//               hardware.read(R_n, period_n)             measurements into the process image
//               controller.update(R_n, period_n)         the controller's per-sample step
//               hardware.write(R_n, period_n)            commands out of the process image
//               log.push(record)                         lock-free ring, drained elsewhere
//                                                        (cycle_record.hpp; hardware and update
//                                                        may annotate the record's payload)
//               R_{n+1} = plan_next_release(...)         overrun policy (overrun_policy.hpp)
//
// period_n = R_n - R_{n-1} (the nominal period for the first cycle of a run()
// or resume(); longer after skipped releases, so a controller that integrates
// over time sees it).
//
// Template parameters (all static: the executor calls its parts without
// virtual dispatch; a part may make virtual calls of its own, e.g.
// canopen::CellHardware's read() and write() go through the virtual
// hal::CanBus send()/receive()):
//   Hardware    read(Nanos time, Nanos period) -> HardwareStatus
//               write(Nanos time, Nanos period) -> HardwareStatus
//               safe_stop() -> HardwareStatus       command zero / hold, brakes, ...
//   Controller  update(Nanos time, Nanos period) -> UpdateResult
//   (both optionally: void annotate(Payload&) noexcept, called before a
//   record with that payload is pushed)
//   Trigger     CycleTrigger (wake.hpp): ClockTrigger, ExternalTrigger or
//               ImmediateTrigger (lockstep)
//   Bins        histogram bins of the statistics (1 us each by default)
// Hardware and controller share the process image (measurements, commands)
// the user wires into both, like ros2_control's state/command interfaces.
//
// Loop rules, which the executor itself keeps and asks of its parts: no heap,
// no exceptions (everything is noexcept), no lock a non-real-time thread can
// hold, bounded work per cycle. The only cross-thread state is the atomic stop
// flags (request_stop(), and ExecutorConfig::stop_flag, which a signal handler
// may set) and the log ring.
//
// Faults (read/update/write error, overrun under kStop, trigger timeout or
// error, a stop request) end the loop after calling hardware.safe_stop(): the
// loop never leaves with a live command after a fault. On kCycleLimit and
// kFinished the hardware keeps its last command (for a finished ILC trial
// that is zero) and the caller may resume() on the same time grid.
#pragma once

#include <atomic>
#include <concepts>
#include <cstdint>
#include <limits>

#include "ilc/loop/cycle_record.hpp"
#include "ilc/loop/cycle_statistics.hpp"
#include "ilc/loop/cycle_status.hpp"
#include "ilc/loop/overrun_policy.hpp"
#include "ilc/loop/wake.hpp"

namespace ilc::loop {

template <typename H>
concept CycleHardware = requires(H h, Nanos t) {
  { h.read(t, t) } noexcept -> std::same_as<HardwareStatus>;
  { h.write(t, t) } noexcept -> std::same_as<HardwareStatus>;
  { h.safe_stop() } noexcept -> std::same_as<HardwareStatus>;
};

template <typename C>
concept CycleController = requires(C c, Nanos t) {
  { c.update(t, t) } noexcept -> std::same_as<UpdateResult>;
};

// A log takes records of its value_type (a CycleRecord<Payload>).
template <typename L>
concept CycleLog = requires(L l, const typename L::value_type& r) {
  { l.push(r) } noexcept;
};

struct ExecutorConfig {
  Nanos period = kNanosPerMilli;
  OverrunPolicy overrun = OverrunPolicy::kCount;
  // Delay of the first release after run() (clock trigger: the first deadline
  // is now() + start_delay; external trigger: the first tick is expected then).
  Nanos start_delay = kNanosPerMilli;
  // Width of a histogram bin of the statistics (Bins of them, then overflow):
  // the wake-up latency's, and the read, update and write times' (0: the same).
  Nanos histogram_bin = kNanosPerMicro;
  Nanos work_histogram_bin = 0;
  // A flag another party (a signal handler, another thread) sets to stop the
  // loop safely, checked like request_stop(). Null: none.
  const std::atomic<bool>* stop_flag = nullptr;
};

struct RunResult {
  LoopExit exit = LoopExit::kCycleLimit;
  std::uint64_t cycles = 0;     // cycles executed by this call
  Nanos next_release = 0;       // where resume() continues the schedule
  bool safe_stopped = false;    // safe_stop() was called ...
  bool safe_stop_ok = false;    // ... and returned kOk
};

template <typename Hardware, typename Controller, typename Trigger, std::uint32_t Bins = 1000>
  requires CycleHardware<Hardware> && CycleController<Controller> && CycleTrigger<Trigger>
class CycleExecutor {
 public:
  using Statistics = CycleStatistics<Bins>;

  CycleExecutor(Hardware& hardware, Controller& controller, Trigger& trigger, const ExecutorConfig& config) noexcept
      : hw_(hardware),
        ctrl_(controller),
        trigger_(trigger),
        config_(config),
        stats_(config.histogram_bin, config.work_histogram_bin) {}

  // Run up to max_cycles cycles, the first released start_delay from now.
  template <CycleLog Log>
  RunResult run(std::uint64_t max_cycles, Log& log) noexcept {
    return resume(trigger_.now() + config_.start_delay, max_cycles, log);
  }
  RunResult run(std::uint64_t max_cycles) noexcept {
    NoCycleLog log;
    return run(max_cycles, log);
  }

  // Continue a schedule: the first release is `first_release` (typically the
  // previous RunResult::next_release; if that is already past, the policy
  // decides as for any late release).
  //
  // [[gnu::noinline]]: the loop keeps a frame of its own. TrialSequencer::run_trial
  // calls two executors' resume() (the return move's, then the trial's); inlined
  // into a small caller such as run_trial_loop, the return move's locals became
  // part of that caller's frame, which lies under every trial cycle (+328 B on
  // the Cortex-M7 image's deepest path). The call costs nothing per cycle.
  template <CycleLog Log>
  [[gnu::noinline]] RunResult resume(Nanos first_release, std::uint64_t max_cycles, Log& log) noexcept {
    RunResult result;
    result.next_release = first_release;
    if (config_.period <= 0 || config_.start_delay < 0) {
      result.exit = LoopExit::kInvalidConfig;
      return result;
    }
    Nanos release = first_release;
    Nanos previous = first_release - config_.period;
    Nanos not_before = std::numeric_limits<Nanos>::min();
    while (result.cycles < max_cycles) {
      if (stop_requested()) return stop(result, LoopExit::kStopRequested);

      const Wake wake = trigger_.wait(release, not_before);
      if (wake.status != WaitStatus::kOk)
        return stop(result, wake.status == WaitStatus::kTimeout ? LoopExit::kTriggerTimeout : LoopExit::kTriggerError);
      release = wake.release;
      stats_.skipped += wake.missed;
      const Nanos period = result.cycles == 0 ? config_.period : release - previous;
      stats_.wake_latency.record(wake.woke - release);

      const Nanos read_start = trigger_.now();
      if (hw_.read(release, period) != HardwareStatus::kOk) return stop(result, LoopExit::kReadError);
      const Nanos update_start = trigger_.now();
      stats_.read_time.record(update_start - read_start);
      const UpdateResult update = ctrl_.update(release, period);
      const Nanos update_end = trigger_.now();
      stats_.update_time.record(update_end - update_start);
      if (update == UpdateResult::kError) return stop(result, LoopExit::kUpdateError);
      if (hw_.write(release, period) != HardwareStatus::kOk) return stop(result, LoopExit::kWriteError);
      const Nanos finished = trigger_.now();
      stats_.write_time.record(finished - update_end);

      const NextRelease next = plan_next_release(release, config_.period, finished, config_.overrun);
      if (next.overrun) {
        ++stats_.overruns;
        const Nanos late = finished - (release + config_.period);
        if (late > stats_.worst_finish_late) stats_.worst_finish_late = late;
      }
      // Releases dropped under kSkip: counted from the schedule when the
      // trigger follows it; an external trigger counts the ticks it really
      // drops (Wake::missed of the next wait) instead.
      if constexpr (Trigger::kReleasesFollowSchedule) stats_.skipped += next.skipped;

      typename Log::value_type record;
      record.cycle = stats_.cycles;
      record.release = release;
      record.wake_latency = wake.woke - release;
      record.read_time = update_start - read_start;
      record.update_time = update_end - update_start;
      record.write_time = finished - update_end;
      record.work_time = finished - wake.woke;
      record.overruns = stats_.overruns;
      record.skipped = stats_.skipped;
      annotate(record.payload);
      if (!push_log(log, record)) ++stats_.log_drops;

      ++stats_.cycles;
      ++result.cycles;
      previous = release;
      release = next.release;
      result.next_release = release;
      // Under kSkip an external trigger must drop ticks that arrived during
      // the overrun; otherwise every tick is served.
      not_before = config_.overrun == OverrunPolicy::kSkip && next.overrun ? finished
                                                                           : std::numeric_limits<Nanos>::min();
      if (next.stop) return stop(result, LoopExit::kOverrun);
      if (update == UpdateResult::kFinished) {
        result.exit = LoopExit::kFinished;
        return result;
      }
    }
    result.exit = LoopExit::kCycleLimit;
    return result;
  }

  // Any thread, any time: the loop stops safely before its next wait.
  void request_stop() noexcept { stop_requested_.store(true, std::memory_order_release); }
  void clear_stop() noexcept { stop_requested_.store(false, std::memory_order_release); }
  bool stop_requested() const noexcept {
    return stop_requested_.load(std::memory_order_acquire) ||
           (config_.stop_flag != nullptr && config_.stop_flag->load(std::memory_order_acquire));
  }

  const Statistics& statistics() const noexcept { return stats_; }
  void reset_statistics() noexcept { stats_.reset(); }
  const ExecutorConfig& config() const noexcept { return config_; }

 private:
  template <typename Payload>
  void annotate(Payload& p) noexcept {
    if constexpr (requires { hw_.annotate(p); }) hw_.annotate(p);
    if constexpr (requires { ctrl_.annotate(p); }) ctrl_.annotate(p);
  }

  template <typename Log>
  static bool push_log(Log& log, const typename Log::value_type& r) noexcept {
    if constexpr (std::same_as<decltype(log.push(r)), bool>) {
      return log.push(r);
    } else {
      log.push(r);  // an overwriting log cannot refuse
      return true;
    }
  }

  RunResult& stop(RunResult& result, LoopExit why) noexcept {
    result.exit = why;
    result.safe_stopped = true;
    result.safe_stop_ok = hw_.safe_stop() == HardwareStatus::kOk;
    return result;
  }

  static_assert(std::atomic<bool>::is_always_lock_free, "the stop flag must be lock-free");

  Hardware& hw_;
  Controller& ctrl_;
  Trigger& trigger_;
  ExecutorConfig config_;
  Statistics stats_;
  std::atomic<bool> stop_requested_{false};
};

}  // namespace ilc::loop
