// The Linux side (ilc::timing): the absolute-deadline clock, the real-time
// set-up and its reports (granted here, or refused in a child process whose
// privileges were dropped), and the log drain thread. No timing thresholds:
// only guarantees (clock_nanosleep with TIMER_ABSTIME never returns early).
#include <gtest/gtest.h>

#include <linux/capability.h>
#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "ilc/loop/loop.hpp"
#include "ilc/timing/log_drain.hpp"
#include "ilc/timing/monotonic_clock.hpp"
#include "ilc/timing/realtime_setup.hpp"

using ilc::loop::Nanos;
using ilc::timing::MonotonicClock;

TEST(MonotonicClock, IsMonotonic) {
  MonotonicClock c;
  Nanos last = c.now();
  for (int i = 0; i < 10000; ++i) {
    const Nanos t = c.now();
    ASSERT_GE(t, last);
    last = t;
  }
}

TEST(MonotonicClock, AbsoluteSleepNeverReturnsEarly) {
  MonotonicClock c;
  for (int i = 0; i < 20; ++i) {
    const Nanos deadline = c.now() + 200'000 + i * 10'000;
    ASSERT_TRUE(c.sleep_until(deadline));
    EXPECT_GE(c.now(), deadline);
  }
}

TEST(MonotonicClock, APastDeadlineReturnsAtOnce) {
  MonotonicClock c;
  EXPECT_TRUE(c.sleep_until(c.now() - 1'000'000'000));
  EXPECT_TRUE(c.sleep_until(-5));
}

TEST(MonotonicClock, DrivesTheExecutorOnAnAbsoluteGrid) {
  // Wall-clock behaviour is not asserted, only the schedule's arithmetic:
  // every cycle is released on the grid R0 + n P and never runs before it.
  struct Hw {
    MonotonicClock* clock;
    std::vector<Nanos>* releases;
    std::vector<Nanos>* lateness;
    ilc::loop::HardwareStatus read(Nanos t, Nanos) noexcept {
      if (releases->size() < releases->capacity()) {  // capacity reserved up front: no allocation here
        releases->push_back(t);
        lateness->push_back(clock->now() - t);
      }
      return ilc::loop::HardwareStatus::kOk;
    }
    ilc::loop::HardwareStatus write(Nanos, Nanos) noexcept { return ilc::loop::HardwareStatus::kOk; }
    ilc::loop::HardwareStatus safe_stop() noexcept { return ilc::loop::HardwareStatus::kOk; }
  };
  struct Ctrl {
    ilc::loop::UpdateResult update(Nanos, Nanos) noexcept { return ilc::loop::UpdateResult::kContinue; }
  };
  MonotonicClock clock;
  std::vector<Nanos> releases, lateness;
  releases.reserve(50);
  lateness.reserve(50);
  Hw hw{&clock, &releases, &lateness};
  Ctrl ctrl;
  ilc::loop::ClockTrigger<MonotonicClock> trig(clock);
  ilc::loop::ExecutorConfig cfg;
  cfg.period = 500'000;
  cfg.overrun = ilc::loop::OverrunPolicy::kSkip;  // a loaded machine may skip; the grid stays
  ilc::loop::CycleExecutor<Hw, Ctrl, ilc::loop::ClockTrigger<MonotonicClock>> ex(hw, ctrl, trig, cfg);
  const auto r = ex.run(50);
  EXPECT_EQ(r.exit, ilc::loop::LoopExit::kCycleLimit);
  ASSERT_EQ(releases.size(), 50u);
  for (std::size_t i = 1; i < releases.size(); ++i) {
    EXPECT_GT(releases[i], releases[i - 1]);
    EXPECT_EQ((releases[i] - releases[0]) % cfg.period, 0) << i;
  }
  EXPECT_EQ((r.next_release - releases[0]) % cfg.period, 0);
  for (Nanos l : lateness) EXPECT_GE(l, 0);
  EXPECT_GE(ex.statistics().wake_latency.min(), 0);
}

TEST(RealtimeSetup, ReportsEveryRequestedItem) {
  ilc::timing::RealtimeGrant g;
  std::thread t([&] {
    ilc::timing::RealtimeRequest req;
    req.fifo_priority = 10;
    req.cpu = 0;
    g = ilc::timing::apply_realtime(req);
    // What is reported as granted must really be in effect.
    int policy = -1;
    sched_param sp{};
    pthread_getschedparam(pthread_self(), &policy, &sp);
    EXPECT_EQ(g.fifo, policy == SCHED_FIFO);
    if (g.fifo) {
      EXPECT_EQ(sp.sched_priority, 10);
    }
    if (g.pinned) {
      cpu_set_t set;
      pthread_getaffinity_np(pthread_self(), sizeof set, &set);
      EXPECT_TRUE(CPU_ISSET(0, &set));
      EXPECT_EQ(CPU_COUNT(&set), 1);
    }
    ilc::timing::release_realtime(g);
    pthread_getschedparam(pthread_self(), &policy, &sp);
    EXPECT_EQ(policy, SCHED_OTHER);
  });
  t.join();
  EXPECT_NE(g.report.find("mlockall"), std::string::npos);
  EXPECT_NE(g.report.find("SCHED_FIFO priority 10"), std::string::npos);
  EXPECT_NE(g.report.find("affinity"), std::string::npos);
  EXPECT_NE(g.report.find("/dev/cpu_dma_latency"), std::string::npos);
  std::printf("%s", g.report.c_str());
}

TEST(RealtimeSetup, AnInvalidPriorityIsRefusedWithAReason) {
  ilc::timing::RealtimeRequest req;
  req.lock_memory = false;
  req.prefault_stack_bytes = 0;
  req.fifo_priority = 150;
  const auto g = ilc::timing::apply_realtime(req);
  EXPECT_FALSE(g.fifo);
  EXPECT_NE(g.report.find("NOT granted (outside"), std::string::npos) << g.report;
}

namespace {
// What the report says about mlockall when it is refused (sanitizer builds do
// not attempt it, see realtime_setup.hpp).
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr const char* kMlockRefusal = "mlockall(MCL_CURRENT|MCL_FUTURE): NOT attempted (sanitizer build";
#else
constexpr const char* kMlockRefusal = "mlockall(MCL_CURRENT|MCL_FUTURE): NOT granted (EPERM";
#endif

// Drop CAP_SYS_NICE and CAP_IPC_LOCK from this process and set the rlimits
// that would let an unprivileged process have them to zero: what a normal
// user account looks like.
void become_unprivileged() {
  __user_cap_header_struct hdr{_LINUX_CAPABILITY_VERSION_3, 0};
  __user_cap_data_struct data[2] = {};
  if (syscall(SYS_capget, &hdr, data) != 0) std::_Exit(10);
  for (int cap : {CAP_SYS_NICE, CAP_IPC_LOCK, CAP_SYS_RESOURCE}) {
    data[cap / 32].effective &= ~(1u << (cap % 32));
    data[cap / 32].permitted &= ~(1u << (cap % 32));
  }
  if (syscall(SYS_capset, &hdr, data) != 0) std::_Exit(11);
  rlimit zero{0, 0};
  if (setrlimit(RLIMIT_RTPRIO, &zero) != 0) std::_Exit(12);
  if (setrlimit(RLIMIT_MEMLOCK, &zero) != 0) std::_Exit(13);
}
}  // namespace

TEST(RealtimeSetup, WithoutPrivilegesItContinuesAndSaysWhy) {
  EXPECT_EXIT(
      {
        become_unprivileged();
        ilc::timing::RealtimeRequest req;
        req.fifo_priority = 80;
        const auto g = ilc::timing::apply_realtime(req);
        const char* mlock_refusal = kMlockRefusal;
        const bool refused = !g.fifo && !g.memory_locked;
        const bool explained = g.report.find("SCHED_FIFO priority 80: NOT granted (EPERM") != std::string::npos &&
                               g.report.find(mlock_refusal) != std::string::npos &&
                               g.report.find("RLIMIT_RTPRIO") != std::string::npos;
        std::fprintf(stderr, "%s", g.report.c_str());
        std::_Exit(refused && explained ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "NOT granted");
}

TEST(LogDrain, DeliversEveryAcceptedRecordInOrder) {
  using Ring = ilc::loop::SpscRing<ilc::loop::CycleRecord<>, 128>;
  static Ring ring;
  std::vector<std::uint64_t> seen;
  seen.reserve(20000);
  auto sink = [&seen](const ilc::loop::CycleRecord<>& r) { seen.push_back(r.cycle); };
  std::uint32_t accepted = 0;
  {
    ilc::timing::LogDrain<Ring, decltype(sink)> drain(ring, sink, std::chrono::microseconds(100));
    drain.start();
    for (std::uint64_t i = 0; i < 20000; ++i) {
      ilc::loop::CycleRecord<> r;
      r.cycle = i;
      accepted += ring.push(r) ? 1u : 0u;
      if (i % 64 == 0) std::this_thread::yield();
    }
    drain.stop();  // drains what is left
    EXPECT_EQ(drain.drained(), accepted);
  }
  EXPECT_EQ(seen.size(), accepted);
  EXPECT_EQ(accepted + ring.dropped(), 20000u);
  for (std::size_t i = 1; i < seen.size(); ++i) ASSERT_LT(seen[i - 1], seen[i]);
}
