// run_trial_loop (core/include/ilc/loop/trial_loop.hpp): one trial through the sequencer, then
// its records drained from the log into the sink, in order and after the trial's end; the
// report's outcome, record count and summary; failed trials; a trial longer than its log; and
// the log empty after every trial. On the trial fakes (trial_fakes.hpp), whose update step
// summarises each trial as TrialStepUpdate does.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "ilc/loop/trial_loop.hpp"
#include "trial_fakes.hpp"

using namespace loop_test;
using namespace ilc::loop;

namespace {

using Record = CycleRecord<Payload>;
using Ring = SpscRing<Record, 16>;

// What the sink saw: each record, and how long the trace was when it got it.
struct Seen {
  std::vector<Record> records;
  std::vector<std::size_t> trace_length;
};

auto recording_sink(Seen& seen, const std::string& trace) {
  return [&seen, &trace](const Record& r) {
    seen.records.push_back(r);
    seen.trace_length.push_back(trace.size());
  };
}

// The sink's noexcept carries over: the firmware's sink makes a noexcept trial loop, a sink that
// may throw (the host's, which fills vectors) one that lets the exception through.
struct QuietSink {
  void operator()(const Record&) const noexcept {}
};
struct ThrowingSink {
  void operator()(const Record&) const {}
};
template <typename Sink>
constexpr bool kNoexceptWith =
    noexcept(run_trial_loop(std::declval<FakeSequencer&>(), 0, 1, 1, std::declval<Ring&>(), Sink{}));
static_assert(kNoexceptWith<QuietSink>);
static_assert(!kNoexceptWith<ThrowingSink>);

}  // namespace

TEST(TrialLoop, DrainsEveryRecordOfTheTrialIntoTheSinkInOrderAfterTheTrial) {
  TrialRig r(5, 2);
  Seen seen;
  const auto report = run_trial_loop(r.seq, 7, 100, 100, r.ring, recording_sink(seen, r.trace));
  EXPECT_EQ(report.outcome.stage, TrialStage::kDone);
  EXPECT_EQ(report.outcome.move.cycles, 2u);
  EXPECT_EQ(report.outcome.run.cycles, 5u);
  EXPECT_EQ(r.hw.prepared, 7);
  EXPECT_EQ(r.trace, "M" "RmWRmW" "P" "B" "RUWRUWRUWRUWRUW" "E" "F");
  ASSERT_EQ(report.records, 5u);
  ASSERT_EQ(seen.records.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(seen.records[k].cycle, k) << "in the order the executor pushed them";
    EXPECT_EQ(seen.records[k].payload.from_update, static_cast<int>(k) + 1);
    EXPECT_EQ(seen.records[k].payload.from_hardware, 2 + static_cast<int>(k) + 1) << "after the return move's 2 reads";
    EXPECT_EQ(seen.trace_length[k], r.trace.size()) << "drained outside the loop, after the trial ended";
  }
  EXPECT_TRUE(r.ring.empty());

  // The next trial's sink gets that trial's records only; the executor's cycle index goes on.
  r.update.length = 4;
  Seen next;
  const auto second = run_trial_loop(r.seq, 8, 100, 100, r.ring, recording_sink(next, r.trace));
  EXPECT_EQ(second.outcome.stage, TrialStage::kDone);
  ASSERT_EQ(second.records, 4u);
  ASSERT_EQ(next.records.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(next.records[k].cycle, 5 + k);
    EXPECT_EQ(next.records[k].payload.from_update, static_cast<int>(k) + 1);
  }
  EXPECT_TRUE(r.ring.empty());
}

TEST(TrialLoop, ReportsTheSummaryTheUpdateStepEndedTheTrialWith) {
  TrialRig r(3, 2);
  EXPECT_EQ(&r.seq.update(), &r.update);
  Seen seen;
  const auto first = run_trial_loop(r.seq, 0, 100, 100, r.ring, recording_sink(seen, r.trace));
  EXPECT_EQ(first.summary.cycles, 3);
  EXPECT_EQ(first.summary.trials_ended, 1);
  EXPECT_EQ(first.summary.cycles, r.update.summary().cycles);
  EXPECT_EQ(first.summary.trials_ended, r.update.summary().trials_ended);

  r.update.length = 6;
  const auto second = run_trial_loop(r.seq, 1, 100, 100, r.ring, recording_sink(seen, r.trace));
  EXPECT_EQ(second.summary.cycles, 6) << "this trial's summary, not the previous one's";
  EXPECT_EQ(second.summary.trials_ended, 2);
  EXPECT_EQ(second.summary.cycles, r.update.summary().cycles);
  EXPECT_EQ(first.summary.cycles, 3) << "a copy: the first report keeps its trial's summary";
  EXPECT_TRUE(r.ring.empty());
}

TEST(TrialLoop, ReportsAFailedTrialAndDrainsTheCyclesItRan) {
  {
    TrialRig r(5, 2);
    r.hw.fail_read_at = 3;  // the trial's second cycle (reads 0 and 1 are the return move's)
    Seen seen;
    const auto report = run_trial_loop(r.seq, 0, 100, 100, r.ring, recording_sink(seen, r.trace));
    EXPECT_EQ(report.outcome.stage, TrialStage::kRunFailed);
    EXPECT_EQ(report.outcome.run.exit, LoopExit::kReadError);
    EXPECT_TRUE(report.outcome.run.safe_stopped);
    ASSERT_EQ(report.records, 1u) << "the cycle before the fault; the failed one pushes no record";
    ASSERT_EQ(seen.records.size(), 1u);
    EXPECT_EQ(seen.records[0].payload.from_update, 1);
    EXPECT_EQ(report.summary.cycles, 1) << "the update step ended the trial it began";
    EXPECT_EQ(report.summary.trials_ended, 1);
    EXPECT_TRUE(r.ring.empty());
  }
  {
    TrialRig r;
    r.hw.fail_prepare = true;
    Seen seen;
    const auto report = run_trial_loop(r.seq, 0, 100, 100, r.ring, recording_sink(seen, r.trace));
    EXPECT_EQ(report.outcome.stage, TrialStage::kPrepareFailed);
    EXPECT_EQ(report.records, 0u);
    EXPECT_TRUE(seen.records.empty());
    EXPECT_EQ(report.summary.trials_ended, 0) << "no end_trial(): the summary is still the one before";
    EXPECT_TRUE(r.ring.empty());
  }
  {
    TrialRig r(3, -1);  // the return move never arrives
    Seen seen;
    const auto report = run_trial_loop(r.seq, 0, 100, 4, r.ring, recording_sink(seen, r.trace));
    EXPECT_EQ(report.outcome.stage, TrialStage::kReturnFailed);
    EXPECT_EQ(report.outcome.move.exit, LoopExit::kCycleLimit);
    EXPECT_EQ(report.outcome.move.cycles, 4u);
    EXPECT_EQ(report.records, 0u) << "the return move logs no records";
    EXPECT_TRUE(seen.records.empty());
    EXPECT_TRUE(r.ring.empty());
  }
}

TEST(TrialLoop, ATrialLongerThanItsLogReportsFewerRecordsThanCycles) {
  TrialRig r(20, 2);  // 20 cycles into a 16-record ring, which keeps the oldest
  Seen seen;
  const auto report = run_trial_loop(r.seq, 0, 100, 100, r.ring, recording_sink(seen, r.trace));
  EXPECT_EQ(report.outcome.stage, TrialStage::kDone);
  EXPECT_EQ(report.outcome.run.cycles, 20u);
  ASSERT_EQ(report.records, 16u);
  ASSERT_EQ(seen.records.size(), 16u);
  EXPECT_EQ(seen.records.front().payload.from_update, 1);
  EXPECT_EQ(seen.records.back().payload.from_update, 16);
  EXPECT_EQ(r.ring.dropped(), 4u);
  EXPECT_EQ(r.seq.executor().statistics().log_drops, 4u);
  EXPECT_TRUE(r.ring.empty());
}
