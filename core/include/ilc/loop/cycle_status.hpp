// The small status vocabulary of the cycle loop (after ros2_control's
// hardware_interface::return_type): what a hardware read/write returns, what
// the update step returns, what a trigger's wait returns, and why the loop
// ended. No I/O here: to_string() gives the caller something to print.
#pragma once

#include <cstdint>

namespace ilc::loop {

// Hardware read(), write() and safe_stop().
enum class HardwareStatus : std::uint8_t { kOk, kError };

// The update step (the controller's per-sample step).
enum class UpdateResult : std::uint8_t {
  kContinue,  // command written, run the next cycle
  kFinished,  // last sample done (e.g. end of a trial): write it, then return
  kError,     // the controller rejected the sample: stop safely
};

// A trigger's wait for the next release.
enum class WaitStatus : std::uint8_t {
  kOk,
  kTimeout,  // an external tick did not come in time
  kError,    // the clock or the tick source failed
};

// Why CycleExecutor::run() / resume() returned.
enum class LoopExit : std::uint8_t {
  kCycleLimit,     // ran the requested number of cycles (hardware keeps its last command)
  kFinished,       // the update step reported kFinished (its last command was written)
  kStopRequested,  // request_stop(), or ExecutorConfig::stop_flag set -> safe_stop()
  kReadError,      // hardware read() failed                        -> safe_stop()
  kUpdateError,    // the update step failed                        -> safe_stop()
  kWriteError,     // hardware write() failed                       -> safe_stop()
  kOverrun,        // a cycle overran under OverrunPolicy::kStop    -> safe_stop()
  kTriggerTimeout, // no tick from an external trigger              -> safe_stop()
  kTriggerError,   // the clock / tick source reported an error     -> safe_stop()
  kInvalidConfig,  // period <= 0 or start_delay < 0: nothing was run
};

constexpr bool is_fault(LoopExit e) noexcept {
  return e != LoopExit::kCycleLimit && e != LoopExit::kFinished && e != LoopExit::kInvalidConfig;
}

constexpr const char* to_string(LoopExit e) noexcept {
  switch (e) {
    case LoopExit::kCycleLimit: return "cycle limit reached";
    case LoopExit::kFinished: return "update step finished";
    case LoopExit::kStopRequested: return "stop requested";
    case LoopExit::kReadError: return "hardware read failed";
    case LoopExit::kUpdateError: return "update step failed";
    case LoopExit::kWriteError: return "hardware write failed";
    case LoopExit::kOverrun: return "cycle overrun (policy: stop)";
    case LoopExit::kTriggerTimeout: return "trigger timed out (no tick)";
    case LoopExit::kTriggerError: return "trigger error";
    case LoopExit::kInvalidConfig: return "invalid executor configuration";
  }
  return "unknown";
}

constexpr const char* to_string(UpdateResult r) noexcept {
  switch (r) {
    case UpdateResult::kContinue: return "continue";
    case UpdateResult::kFinished: return "finished";
    case UpdateResult::kError: return "error";
  }
  return "unknown";
}

}  // namespace ilc::loop
