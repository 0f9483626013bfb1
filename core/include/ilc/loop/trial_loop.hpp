// One trial and what a program takes from it, the same code in every program
// that runs trials: the host's experiment runner (ilc-demo, ilc-train) and the
// firmware images (tools/firmware). run_trial_loop()
//
//   1. runs trial `trial` through the TrialSequencer (return to start, prepare,
//      begin, the cycles, end: trial_sequencer.hpp), the executor pushing one
//      record per cycle into `log`;
//   2. then, outside the loop, pops every record the log holds and gives each,
//      in the order the executor pushed them, to `sink`;
//   3. reports where the trial ended (TrialOutcome), how many records reached
//      the sink, and a copy of the update step's summary (summary(): for
//      TrialStepUpdate the controller's TrialSummary, written by end_trial()).
//
// The log is empty afterwards. The records are those of the trial's cycles
// (the return move logs none), so a caller that lets nothing else push into
// the log gets exactly this trial's records; a trial longer than the log has
// fewer records than outcome.run.cycles (the ring refused the rest and counts
// them, SpscRing::dropped()).
//
// The summary is the one end_trial() wrote when the sequencer reached the
// trial's end (stage kDone, kRunFailed, kEndFailed); after kReturnFailed,
// kPrepareFailed or kBeginFailed end_trial() was not called and it is still
// the previous trial's.
//
// No heap, no exceptions, no I/O, no clock of its own: it runs in the
// bare-metal images as on the host. It is noexcept when the sink is (the
// firmware's sink adds up errors; the host's builds rows in vectors and may
// throw std::bad_alloc, which then leaves run_trial_loop as it would have
// left the caller's own drain loop).
#pragma once

#include <concepts>
#include <cstdint>
#include <type_traits>
#include <utility>

#include "ilc/loop/cycle_executor.hpp"
#include "ilc/loop/trial_sequencer.hpp"

namespace ilc::loop {

// A log the executor pushes into (CycleLog) and the same thread pops from
// after the trial (SpscRing, OverwritingSpscRing).
template <typename L>
concept DrainableCycleLog = CycleLog<L> && requires(L l, typename L::value_type& r) {
  { l.pop(r) } noexcept -> std::same_as<bool>;
};

// A trial's update step that keeps what its end_trial() summarised
// (TrialStepUpdate, or a wrapper that forwards its summary()).
template <typename U>
concept SummarizingTrialUpdate = TrialUpdate<U> && requires(const U& u) {
  typename U::Summary;
  { u.summary() } noexcept -> std::convertible_to<const typename U::Summary&>;
};

template <typename Summary>
struct TrialReport {
  TrialOutcome outcome{};     // where the trial ended (TrialSequencer::run_trial)
  std::uint64_t records = 0;  // records drained from the log into the sink
  Summary summary{};          // the update step's summary() after the trial (see above)
};

// Runs trial `trial` (at most max_cycles cycles, max_move_cycles for the
// return to start), then drains `log` into `sink` (called as
// sink(const Log::value_type&) once per record, in push order).
//
// [[gnu::noinline]]: each program instantiates this once per sequencer, log
// and sink type and keeps it as a function of its own, so that a binary's
// symbols (arm-none-eabi-nm -C of the images, nm -C of ilc-demo/ilc-train)
// show that it runs this trial loop; inlined into its caller it would leave
// no symbol. The cost is one call per trial, outside the cycles.
template <TrialHardware Hardware, SummarizingTrialUpdate Update, ReturnMover Mover, CycleTrigger Trigger,
          std::uint32_t Bins, DrainableCycleLog Log, typename Sink>
  requires std::invocable<Sink&, const typename Log::value_type&>
[[gnu::noinline]] TrialReport<typename Update::Summary> run_trial_loop(
    TrialSequencer<Hardware, Update, Mover, Trigger, Bins>& sequencer, int trial, std::uint64_t max_cycles,
    std::uint64_t max_move_cycles, Log& log,
    Sink&& sink) noexcept(std::is_nothrow_invocable_v<Sink&, const typename Log::value_type&>) {
  TrialReport<typename Update::Summary> report;
  report.outcome = sequencer.run_trial(trial, max_cycles, max_move_cycles, log);
  typename Log::value_type record;
  while (log.pop(record)) {
    sink(std::as_const(record));
    ++report.records;
  }
  report.summary = sequencer.update().summary();
  return report;
}

}  // namespace ilc::loop
