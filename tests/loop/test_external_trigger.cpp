// The externally driven loop ("driven by SYNC"): the executor waits for a
// tick from a tick source instead of sleeping to a clock deadline. A fake
// tick source delivers ticks at scheduled times on the fake clock, so
// timeouts, missed ticks and stale ticks after an overrun are provoked exactly.
#include <gtest/gtest.h>

#include <array>
#include <string>

#include "ilc/loop/loop.hpp"
#include "loop_fakes.hpp"

using namespace loop_test;
using ilc::loop::CycleExecutor;
using ilc::loop::ExecutorConfig;
using ilc::loop::ExternalTrigger;
using ilc::loop::LoopExit;
using ilc::loop::OverrunPolicy;
using ilc::loop::Tick;
using ilc::loop::WaitStatus;

namespace {

// Ticks arrive at scheduled times; waiting for one advances the fake clock to
// its arrival (plus a delivery delay), or by the timeout if none comes in time.
class FakeTickSource {
 public:
  explicit FakeTickSource(FakeClock& clock) : clock_(clock) {}
  void add(Nanos at, std::uint32_t missed = 0, WaitStatus status = WaitStatus::kOk) {
    ticks_[n_++] = Entry{at, missed, status};
  }
  void set_delivery_delay(Nanos d) { delay_ = d; }
  Tick wait_for_tick(Nanos timeout) noexcept {
    ++waits_;
    last_timeout_ = timeout;
    if (next_ >= n_ || ticks_[next_].at > clock_.now() + timeout) {
      clock_.advance(timeout);
      return Tick{WaitStatus::kTimeout, 0, 0};
    }
    const Entry e = ticks_[next_++];
    if (e.at + delay_ > clock_.now()) clock_.set(e.at + delay_);
    return Tick{e.status, e.at, e.missed};
  }
  int waits() const { return waits_; }
  Nanos last_timeout() const { return last_timeout_; }

 private:
  struct Entry {
    Nanos at{};
    std::uint32_t missed;
    WaitStatus status;
  };
  FakeClock& clock_;
  std::array<Entry, 64> ticks_{};
  std::size_t n_ = 0, next_ = 0;
  Nanos delay_ = 0;
  int waits_ = 0;
  Nanos last_timeout_ = 0;
};

struct NoHook {
  void operator()() const noexcept {}
};

struct Rig {
  using Trigger = ExternalTrigger<FakeClock, FakeTickSource>;
  using Executor = CycleExecutor<FakeHardware, FakeController<NoHook>, Trigger, 100>;
  explicit Rig(OverrunPolicy p, Nanos margin = kPeriod, std::uint32_t max_stale = 8)
      : source(clock), hw(clock, log, plan), ctrl(clock, log, plan, hook), trigger(clock, source, margin, max_stale),
        exec(hw, ctrl, trigger, cfg(p)) {}
  static ExecutorConfig cfg(OverrunPolicy p) {
    ExecutorConfig c;
    c.period = kPeriod;
    c.overrun = p;
    c.start_delay = kPeriod;
    return c;
  }
  FakeClock clock;
  FakeTickSource source;
  CallLog log;
  CyclePlan plan;
  NoHook hook;
  FakeHardware hw;
  FakeController<NoHook> ctrl;
  Trigger trigger;
  Executor exec;
};

}  // namespace

TEST(ExternalTrigger, ReleasesAreTheTickTimes) {
  Rig r(OverrunPolicy::kCount);
  const Nanos T = r.clock.now() + kPeriod;
  r.source.set_delivery_delay(4'000);  // the loop thread runs 4 us after the tick
  r.source.add(T + 10'000);             // ticks with bus jitter
  r.source.add(T + kPeriod - 20'000);
  r.source.add(T + 2 * kPeriod + 5'000);
  const auto res = r.exec.run(3);
  EXPECT_EQ(res.exit, LoopExit::kCycleLimit);
  EXPECT_EQ(r.log.sequence<std::string>(), "RUWRUWRUW");
  EXPECT_EQ(r.log.time(0), T + 10'000);
  EXPECT_EQ(r.log.time(3), T + kPeriod - 20'000);
  EXPECT_EQ(r.log.period(3), kPeriod - 30'000);  // measured between ticks
  EXPECT_EQ(r.log.time(6), T + 2 * kPeriod + 5'000);
  EXPECT_EQ(r.exec.statistics().wake_latency.min(), 4'000);
  EXPECT_EQ(r.exec.statistics().wake_latency.max(), 4'000);
  EXPECT_EQ(r.clock.sleeps(), 0);  // never slept on the clock
}

TEST(ExternalTrigger, TicksMissedByTheSourceAreCountedAsSkipped) {
  Rig r(OverrunPolicy::kCount, 4 * kPeriod);  // a margin that lets the late tick come
  const Nanos T = r.clock.now() + kPeriod;
  r.source.add(T);
  r.source.add(T + 3 * kPeriod, 2);  // a SYNC counter jumped by 3
  r.exec.run(2);
  EXPECT_EQ(r.exec.statistics().skipped, 2u);
}

TEST(ExternalTrigger, ASilentBusTimesOutAndStopsSafely) {
  Rig r(OverrunPolicy::kCount, kPeriod / 2);
  const Nanos T = r.clock.now() + kPeriod;
  r.source.add(T);
  r.source.add(T + kPeriod);
  // no third tick
  const auto res = r.exec.run(10);
  EXPECT_EQ(res.exit, LoopExit::kTriggerTimeout);
  EXPECT_EQ(res.cycles, 2u);
  EXPECT_TRUE(res.safe_stopped);
  EXPECT_EQ(r.log.sequence<std::string>(), "RUWRUWS");
  // It waited until the expected release + margin, not longer.
  EXPECT_EQ(r.clock.now(), T + 2 * kPeriod + kPeriod / 2);
}

TEST(ExternalTrigger, ASourceErrorStopsSafely) {
  Rig r(OverrunPolicy::kCount);
  const Nanos T = r.clock.now() + kPeriod;
  r.source.add(T);
  r.source.add(T + kPeriod, 0, WaitStatus::kError);
  const auto res = r.exec.run(10);
  EXPECT_EQ(res.exit, LoopExit::kTriggerError);
  EXPECT_EQ(r.log.sequence<std::string>(), "RUWS");
}

TEST(ExternalTrigger, CountPolicyServesTheTicksQueuedDuringAnOverrun) {
  Rig r(OverrunPolicy::kCount);
  const Nanos T = r.clock.now() + kPeriod;
  for (int i = 0; i < 5; ++i) r.source.add(T + i * kPeriod);
  r.plan.update_cost[0] = 2 * kPeriod + kPeriod / 2;  // cycle 0 finishes at T + 2.5 P
  const auto res = r.exec.run(5);
  EXPECT_EQ(res.cycles, 5u);
  EXPECT_EQ(r.log.time(3), T + kPeriod);  // the stale ticks are served, late
  EXPECT_EQ(r.log.time(6), T + 2 * kPeriod);
  EXPECT_EQ(r.exec.statistics().skipped, 0u);
  EXPECT_EQ(r.exec.statistics().wake_latency.max(), kPeriod + kPeriod / 2);
}

TEST(ExternalTrigger, SkipPolicyDropsTheStaleTicksAndCountsThem) {
  Rig r(OverrunPolicy::kSkip);
  const Nanos T = r.clock.now() + kPeriod;
  for (int i = 0; i < 6; ++i) r.source.add(T + i * kPeriod);
  r.plan.update_cost[0] = 2 * kPeriod + kPeriod / 2;  // ticks at T+P and T+2P arrive during the overrun
  const auto res = r.exec.run(3);
  EXPECT_EQ(res.cycles, 3u);
  EXPECT_EQ(r.log.time(3), T + 3 * kPeriod);  // the first tick after the late finish
  EXPECT_EQ(r.log.time(6), T + 4 * kPeriod);
  EXPECT_EQ(r.exec.statistics().overruns, 1u);
  // The two stale ticks the trigger dropped, counted once (the schedule's
  // prediction of two skipped releases is not added on top).
  EXPECT_EQ(r.exec.statistics().skipped, 2u);
}

TEST(ExternalTrigger, StaleTickDroppingIsBounded) {
  Rig r(OverrunPolicy::kSkip, kPeriod, /*max_stale=*/1);
  const Nanos T = r.clock.now() + kPeriod;
  for (int i = 0; i < 6; ++i) r.source.add(T + i * kPeriod);
  r.plan.update_cost[0] = 3 * kPeriod + kPeriod / 2;  // 3 stale ticks queued
  r.exec.run(2);
  // One stale tick dropped, the next one accepted although stale.
  EXPECT_EQ(r.log.time(3), T + 2 * kPeriod);
  EXPECT_EQ(r.exec.statistics().skipped, 1u);
}
