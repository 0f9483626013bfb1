// The simulated cell's own loop: a CycleExecutor released by the master's
// SYNC (loop::ExternalTrigger over canopen::SyncTickSource), with the
// SlaveCell as its hardware and update step. One cycle per SYNC; between
// SYNCs the tick source serves every other frame and the slaves' timers.
//
//   run_until_stopped(log)  ilc-sim and the cell on a thread: blocks on the
//                           bus until the stop flag is set
//   service(log)            in-process (co_simulation.hpp): handles what is
//                           queued right now - every SYNC as one cycle, every
//                           other frame, the timers - and returns
// The tick margin decides which: run_until_stopped needs a margin longer than
// any pause of the master (it is a SYNC-driven slave: no SYNC is no fault),
// service() needs 0 (never wait).
#pragma once

#include <atomic>
#include <cstdint>

#include "ilc/canopen/sync_tick_source.hpp"
#include "ilc/loop/cycle_executor.hpp"
#include "ilc/loop/cycle_record.hpp"
#include "ilc/loop/external_trigger.hpp"
#include "ilc/canopen/slave_cell.hpp"

namespace ilc::canopen {

// Cameras: the cell's (SlaveCell's) camera count, 1 or 2.
template <typename Plant, typename Clock, std::uint32_t Bins = 1000, std::size_t Cameras = 1>
class SlaveCellLoop {
 public:
  using Cell = SlaveCell<Plant, Cameras>;
  using Source = canopen::SyncTickSource<Cell, Clock>;
  using Trigger = loop::ExternalTrigger<Clock, Source>;
  using Executor = loop::CycleExecutor<Cell, Cell, Trigger, Bins>;
  using Record = loop::CycleRecord<SlaveCellSample>;

  // The world's period as the executor's nominal period (overruns are cycles
  // longer than it). stop: ends run_until_stopped().
  SlaveCellLoop(Plant& plant, hal::CanBus& bus, Clock& clock, const SlaveCellConfig& config, Nanos tick_margin,
           const std::atomic<bool>* stop = nullptr, Nanos period = hal::dict::kControlPeriod) noexcept
      : clock_(clock),
        cell_(plant, bus, config, clock.now()),
        source_(bus, cell_, clock, stop),
        trigger_(clock, source_, tick_margin),
        executor_(cell_, cell_, trigger_, executor_config(period, stop)) {}

  template <loop::CycleLog Log>
  loop::RunResult run_until_stopped(Log& log) noexcept {
    (void)cell_.process(clock_.now());
    loop::RunResult r;
    while (!executor_.stop_requested()) {
      r = executor_.resume(clock_.now(), UINT64_MAX, log);
      if (r.exit == loop::LoopExit::kStopRequested || r.exit == loop::LoopExit::kTriggerError) break;
    }
    return r;
  }

  // Non-blocking; returns the number of SYNC cycles run.
  template <loop::CycleLog Log>
  std::uint64_t service(Log& log) noexcept {
    std::uint64_t cycles = 0;
    for (;;) {
      const loop::RunResult r = executor_.resume(clock_.now(), 1, log);
      cycles += r.cycles;
      if (r.cycles == 0) break;
    }
    (void)cell_.process(clock_.now());
    return cycles;
  }
  std::uint64_t service() noexcept {
    loop::NoCycleLog none;
    return service(none);
  }

  [[nodiscard]] Nanos next_timer() const noexcept { return cell_.next_timer(); }
  Cell& cell() noexcept { return cell_; }
  [[nodiscard]] const Cell& cell() const noexcept { return cell_; }
  [[nodiscard]] const Executor& executor() const noexcept { return executor_; }
  void request_stop() noexcept { executor_.request_stop(); }

 private:
  static loop::ExecutorConfig executor_config(Nanos period, const std::atomic<bool>* stop) noexcept {
    loop::ExecutorConfig c;
    c.period = period;
    c.start_delay = 0;
    c.histogram_bin = 10 * loop::kNanosPerMicro;
    c.stop_flag = stop;
    return c;
  }

  Clock& clock_;
  Cell cell_;
  Source source_;
  Trigger trigger_;
  Executor executor_;
};

}  // namespace ilc::canopen
