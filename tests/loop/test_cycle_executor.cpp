// CycleExecutor with the clock trigger on a fake clock: call order, absolute
// deadlines, the three overrun policies with overruns provoked exactly,
// safe stops on every fault, stop requests, resume on the same grid, logging.
#include <gtest/gtest.h>

#include <string>

#include "ilc/loop/loop.hpp"
#include "loop_fakes.hpp"

using namespace loop_test;
using ilc::loop::ClockTrigger;
using ilc::loop::CycleExecutor;
using ilc::loop::ExecutorConfig;
using ilc::loop::LoopExit;
using ilc::loop::OverrunPolicy;

namespace {

struct Rig {
  using Trigger = ClockTrigger<FakeClock>;
  struct Hook {
    void* executor = nullptr;
    void (*fn)(void*) = nullptr;
    void operator()() const noexcept {
      if (fn) fn(executor);
    }
  };
  using Controller = FakeController<Hook>;
  using Executor = CycleExecutor<FakeHardware, Controller, Trigger, 100>;

  explicit Rig(ExecutorConfig cfg = config(OverrunPolicy::kCount))
      : hw(clock, log, plan), ctrl(clock, log, plan, hook), trigger(clock), exec(hw, ctrl, trigger, cfg) {}
  // The stop hook needs the executor, which is built after the controller.
  void arm_stop_hook() {
    hook.executor = &exec;
    hook.fn = [](void* e) { static_cast<Executor*>(e)->request_stop(); };
  }

  static ExecutorConfig config(OverrunPolicy p) {
    ExecutorConfig c;
    c.period = kPeriod;
    c.overrun = p;
    c.start_delay = kPeriod;
    return c;
  }

  FakeClock clock;
  CallLog log;
  CyclePlan plan;
  Hook hook;
  FakeHardware hw;
  Controller ctrl;
  Trigger trigger;
  Executor exec;
};

}  // namespace

TEST(CycleExecutor, CallsReadUpdateWriteInOrderAtAbsoluteDeadlines) {
  Rig r;
  for (int c = 0; c < 5; ++c) r.plan.update_cost[static_cast<std::size_t>(c)] = 100'000;  // 0.1 ms of work
  const Nanos t0 = r.clock.now();
  const auto res = r.exec.run(5);
  EXPECT_EQ(res.exit, LoopExit::kCycleLimit);
  EXPECT_EQ(res.cycles, 5u);
  EXPECT_FALSE(res.safe_stopped);
  EXPECT_EQ(r.log.sequence<std::string>(), "RUWRUWRUWRUWRUW");
  // Deadlines are absolute: t0 + delay + n * period, whatever the work took.
  ASSERT_EQ(r.clock.sleeps(), 5);
  for (int n = 0; n < 5; ++n) {
    EXPECT_EQ(r.clock.sleep_target(n), t0 + kPeriod + n * kPeriod) << n;
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(r.log.time(static_cast<std::size_t>(3 * n + i)), t0 + kPeriod + n * kPeriod);
      EXPECT_EQ(r.log.period(static_cast<std::size_t>(3 * n + i)), kPeriod);
    }
  }
  EXPECT_EQ(res.next_release, t0 + kPeriod + 5 * kPeriod);
  const auto& st = r.exec.statistics();
  EXPECT_EQ(st.cycles, 5u);
  EXPECT_EQ(st.overruns, 0u);
  EXPECT_EQ(st.update_time.min(), 100'000);
  EXPECT_EQ(st.update_time.max(), 100'000);
  EXPECT_EQ(st.wake_latency.max(), 0);
}

TEST(CycleExecutor, WakeLatencyIsMeasuredFromTheDeadline) {
  Rig r;
  r.clock.set_wake_delay(7'000);  // the fake OS wakes us 7 us late
  r.exec.run(3);
  EXPECT_EQ(r.exec.statistics().wake_latency.min(), 7'000);
  EXPECT_EQ(r.exec.statistics().wake_latency.max(), 7'000);
  EXPECT_EQ(r.exec.statistics().wake_latency.bin(7), 3u);
}

// A sub-microsecond step gets bins of its own width: the wake-up latency keeps
// 1 us bins, read/update/write take ExecutorConfig::work_histogram_bin.
TEST(CycleExecutor, WorkTimesHaveTheirOwnBinWidth) {
  ExecutorConfig c = Rig::config(OverrunPolicy::kCount);
  c.work_histogram_bin = 10;  // ns
  Rig r(c);
  for (int k = 0; k < 3; ++k) r.plan.update_cost[static_cast<std::size_t>(k)] = 370;  // a 0.37 us step
  r.clock.set_wake_delay(7'000);
  r.exec.run(3);
  const auto& st = r.exec.statistics();
  EXPECT_EQ(st.wake_latency.bin_width(), 1000);
  EXPECT_EQ(st.update_time.bin_width(), 10);
  EXPECT_EQ(st.read_time.bin_width(), 10);
  EXPECT_EQ(st.write_time.bin_width(), 10);
  EXPECT_EQ(st.update_time.bin(37), 3u);
  EXPECT_EQ(st.update_time.percentile(50000), 370);
  EXPECT_EQ(st.wake_latency.bin(7), 3u);
  r.exec.reset_statistics();  // keeps both widths
  EXPECT_EQ(r.exec.statistics().update_time.bin_width(), 10);
  EXPECT_EQ(r.exec.statistics().wake_latency.bin_width(), 1000);
}

TEST(CycleExecutor, CountPolicyKeepsTheGridAndCatchesUp) {
  Rig r;
  const Nanos t0 = r.clock.now();
  const Nanos R0 = t0 + kPeriod;
  r.plan.update_cost[2] = 2 * kPeriod + kPeriod / 2;  // cycle 2 finishes at R2 + 2.5 P
  const auto res = r.exec.run(6);
  EXPECT_EQ(res.exit, LoopExit::kCycleLimit);
  const auto& st = r.exec.statistics();
  EXPECT_EQ(st.cycles, 6u);
  // Cycle 2 overran; cycles 3 and 4 start late (at R2 + 2.5P and right after)
  // and are counted as overruns only if they themselves finish late: cycle 3
  // is released at R3 = R2 + P and finishes at R2 + 2.5P > R3 + P -> overrun;
  // cycle 4 (R4 = R2 + 2P) finishes at R2 + 2.5P <= R4 + P -> on time.
  EXPECT_EQ(st.overruns, 2u);
  EXPECT_EQ(st.skipped, 0u);
  EXPECT_EQ(st.worst_finish_late, kPeriod + kPeriod / 2);
  // Every release is still on the grid R0 + n P (times passed to read()).
  for (int n = 0; n < 6; ++n) EXPECT_EQ(r.log.time(static_cast<std::size_t>(3 * n)), R0 + n * kPeriod) << n;
  // The late cycles' wake latency shows the catch-up: 1.5 P and 0.5 P.
  EXPECT_EQ(st.wake_latency.max(), kPeriod + kPeriod / 2);
  EXPECT_EQ(res.next_release, R0 + 6 * kPeriod);
}

TEST(CycleExecutor, SkipPolicyDropsMissedReleasesAndRealigns) {
  Rig r(Rig::config(OverrunPolicy::kSkip));
  const Nanos R0 = r.clock.now() + kPeriod;
  r.plan.update_cost[1] = 2 * kPeriod + kPeriod / 2;  // cycle 1 (R1) finishes at R1 + 2.5 P
  const auto res = r.exec.run(4);
  EXPECT_EQ(res.exit, LoopExit::kCycleLimit);
  const auto& st = r.exec.statistics();
  EXPECT_EQ(st.overruns, 1u);
  EXPECT_EQ(st.skipped, 2u);  // R2 and R3 dropped; the next cycle runs at R4
  EXPECT_EQ(r.log.time(0), R0);
  EXPECT_EQ(r.log.time(3), R0 + kPeriod);
  EXPECT_EQ(r.log.time(6), R0 + 4 * kPeriod);
  EXPECT_EQ(r.log.period(6), 3 * kPeriod);  // the controller sees the longer period
  EXPECT_EQ(r.log.time(9), R0 + 5 * kPeriod);
  EXPECT_EQ(st.wake_latency.max(), 0);  // realigned: nobody woke late
}

TEST(CycleExecutor, StopPolicyStopsSafelyAtTheFirstOverrun) {
  Rig r(Rig::config(OverrunPolicy::kStop));
  r.plan.write_cost[3] = kPeriod + 1;  // 1 ns too late
  const auto res = r.exec.run(10);
  EXPECT_EQ(res.exit, LoopExit::kOverrun);
  EXPECT_EQ(res.cycles, 4u);  // the overrunning cycle completed its write
  EXPECT_TRUE(res.safe_stopped);
  EXPECT_TRUE(res.safe_stop_ok);
  EXPECT_EQ(r.hw.safe_stops(), 1);
  EXPECT_EQ(r.log.sequence<std::string>(), "RUWRUWRUWRUWS");
  EXPECT_TRUE(ilc::loop::is_fault(res.exit));
}

TEST(CycleExecutor, FinishingExactlyAtTheDeadlineIsNotAnOverrun) {
  Rig r(Rig::config(OverrunPolicy::kStop));
  r.plan.update_cost[0] = kPeriod;  // finishes exactly at R0 + P
  const auto res = r.exec.run(3);
  EXPECT_EQ(res.exit, LoopExit::kCycleLimit);
  EXPECT_EQ(r.exec.statistics().overruns, 0u);
}

TEST(CycleExecutor, ReadErrorStopsSafelyWithoutUpdateOrWrite) {
  Rig r;
  r.plan.fail_read_at = 2;
  const auto res = r.exec.run(10);
  EXPECT_EQ(res.exit, LoopExit::kReadError);
  EXPECT_EQ(res.cycles, 2u);
  EXPECT_TRUE(res.safe_stopped);
  EXPECT_EQ(r.log.sequence<std::string>(), "RUWRUWRS");
}

TEST(CycleExecutor, UpdateErrorStopsSafelyWithoutWrite) {
  Rig r;
  r.plan.fail_update_at = 1;
  const auto res = r.exec.run(10);
  EXPECT_EQ(res.exit, LoopExit::kUpdateError);
  EXPECT_EQ(r.log.sequence<std::string>(), "RUWRUS");
  EXPECT_EQ(r.hw.safe_stops(), 1);
}

TEST(CycleExecutor, WriteErrorStopsSafely) {
  Rig r;
  r.plan.fail_write_at = 0;
  const auto res = r.exec.run(10);
  EXPECT_EQ(res.exit, LoopExit::kWriteError);
  EXPECT_EQ(res.cycles, 0u);
  EXPECT_EQ(r.log.sequence<std::string>(), "RUWS");
}

TEST(CycleExecutor, ClockFailureStopsSafely) {
  Rig r;
  r.clock.fail_sleeps(true);
  const auto res = r.exec.run(10);
  EXPECT_EQ(res.exit, LoopExit::kTriggerError);
  EXPECT_EQ(r.log.sequence<std::string>(), "S");
}

TEST(CycleExecutor, FinishedUpdateEndsTheRunAfterItsWriteWithoutSafeStop) {
  Rig r;
  r.plan.finish_at = 3;
  const auto res = r.exec.run(10);
  EXPECT_EQ(res.exit, LoopExit::kFinished);
  EXPECT_EQ(res.cycles, 4u);
  EXPECT_FALSE(res.safe_stopped);
  EXPECT_EQ(r.log.sequence<std::string>(), "RUWRUWRUWRUW");
}

TEST(CycleExecutor, StopRequestEndsTheLoopBeforeTheNextWait) {
  Rig r;
  r.arm_stop_hook();
  r.plan.request_stop_at = 2;
  const auto res = r.exec.run(10);
  EXPECT_EQ(res.exit, LoopExit::kStopRequested);
  EXPECT_EQ(res.cycles, 3u);
  EXPECT_EQ(r.clock.sleeps(), 3);
  EXPECT_EQ(r.log.sequence<std::string>(), "RUWRUWRUWS");
  EXPECT_TRUE(r.exec.stop_requested());
  r.exec.clear_stop();
  EXPECT_FALSE(r.exec.stop_requested());
}

TEST(CycleExecutor, ResumeContinuesTheSameGrid) {
  Rig r;
  r.plan.finish_at = 1;
  const Nanos R0 = r.clock.now() + kPeriod;
  const auto a = r.exec.run(10);
  ASSERT_EQ(a.exit, LoopExit::kFinished);
  EXPECT_EQ(a.next_release, R0 + 2 * kPeriod);
  r.clock.advance(kPeriod / 3);  // work between the two runs, inside the slack
  ilc::loop::NoCycleLog nolog;
  const auto b = r.exec.resume(a.next_release, 2, nolog);
  EXPECT_EQ(b.exit, LoopExit::kCycleLimit);
  EXPECT_EQ(b.cycles, 2u);
  EXPECT_EQ(r.log.time(6), R0 + 2 * kPeriod);
  EXPECT_EQ(r.log.time(9), R0 + 3 * kPeriod);
  EXPECT_EQ(r.exec.statistics().cycles, 4u);  // statistics accumulate over runs
  EXPECT_EQ(r.exec.statistics().overruns, 0u);
  r.exec.reset_statistics();
  EXPECT_EQ(r.exec.statistics().cycles, 0u);
  EXPECT_EQ(r.exec.statistics().wake_latency.count(), 0u);
}

TEST(CycleExecutor, LogsOneRecordPerCycleAndCountsRefusedRecords) {
  Rig r;
  r.clock.set_wake_delay(3'000);
  r.plan.update_cost[1] = 20'000;
  ilc::loop::SpscRing<ilc::loop::CycleRecord<>, 4> ring;
  const Nanos R0 = r.clock.now() + kPeriod;
  const auto res = r.exec.run(6, ring);
  EXPECT_EQ(res.cycles, 6u);
  EXPECT_EQ(ring.size(), 4u);
  EXPECT_EQ(ring.dropped(), 2u);
  EXPECT_EQ(r.exec.statistics().log_drops, 2u);
  ilc::loop::CycleRecord<> rec;
  for (std::uint64_t n = 0; n < 4; ++n) {
    ASSERT_TRUE(ring.pop(rec));
    EXPECT_EQ(rec.cycle, n);
    EXPECT_EQ(rec.release, R0 + static_cast<Nanos>(n) * kPeriod);
    EXPECT_EQ(rec.wake_latency, 3'000);
    EXPECT_EQ(rec.update_time, n == 1 ? 20'000 : 0);
    EXPECT_EQ(rec.work_time, n == 1 ? 20'000 : 0);
  }
  EXPECT_FALSE(ring.pop(rec));
}

TEST(CycleExecutor, AnOverwritingLogNeverCountsAsDropped) {
  Rig r;
  ilc::loop::OverwritingSpscRing<ilc::loop::CycleRecord<>, 4> ring;
  r.exec.run(6, ring);
  EXPECT_EQ(r.exec.statistics().log_drops, 0u);
  ilc::loop::CycleRecord<> rec;
  ASSERT_TRUE(ring.pop(rec));
  EXPECT_EQ(rec.cycle, 2u);  // the 4 newest records survive
  EXPECT_EQ(ring.dropped(), 2u);
}

TEST(CycleExecutor, RejectsANonPositivePeriodWithoutRunning) {
  ExecutorConfig cfg = Rig::config(OverrunPolicy::kCount);
  cfg.period = 0;
  Rig r(cfg);
  const auto res = r.exec.run(3);
  EXPECT_EQ(res.exit, LoopExit::kInvalidConfig);
  EXPECT_EQ(res.cycles, 0u);
  EXPECT_FALSE(res.safe_stopped);
  EXPECT_EQ(r.log.size(), 0u);
  EXPECT_FALSE(ilc::loop::is_fault(res.exit));
}

TEST(CycleExecutor, EveryExitHasAName) {
  for (int e = 0; e <= static_cast<int>(LoopExit::kInvalidConfig); ++e)
    EXPECT_STRNE(ilc::loop::to_string(static_cast<LoopExit>(e)), "unknown");
}
