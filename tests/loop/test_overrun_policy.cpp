// plan_next_release: the overrun policies as plain arithmetic.
#include <gtest/gtest.h>

#include "ilc/loop/overrun_policy.hpp"

using ilc::loop::Nanos;
using ilc::loop::OverrunPolicy;
using ilc::loop::plan_next_release;

namespace {
constexpr Nanos P = 1000;
constexpr Nanos R = 50'000;
}  // namespace

TEST(OverrunPolicy, OnTimeCyclesKeepThePeriodUnderEveryPolicy) {
  for (auto p : {OverrunPolicy::kCount, OverrunPolicy::kSkip, OverrunPolicy::kStop}) {
    for (Nanos f : {R, R + 1, R + P - 1, R + P}) {  // finishing at the deadline is on time
      const auto n = plan_next_release(R, P, f, p);
      EXPECT_EQ(n.release, R + P);
      EXPECT_FALSE(n.overrun);
      EXPECT_FALSE(n.stop);
      EXPECT_EQ(n.skipped, 0u);
    }
  }
}

TEST(OverrunPolicy, CountKeepsTheGridWhenLate) {
  const auto n = plan_next_release(R, P, R + 3 * P + 7, OverrunPolicy::kCount);
  EXPECT_TRUE(n.overrun);
  EXPECT_EQ(n.release, R + P);  // already past: run at once and catch up
  EXPECT_EQ(n.skipped, 0u);
  EXPECT_FALSE(n.stop);
}

TEST(OverrunPolicy, SkipRealignsToTheFirstReleaseStrictlyAfterTheFinish) {
  struct Case {
    Nanos finished{};
    Nanos next{};
    std::uint32_t skipped;
  };
  for (const Case c : {Case{R + P + 1, R + 2 * P, 1}, Case{R + 2 * P - 1, R + 2 * P, 1},
                       Case{R + 2 * P, R + 3 * P, 2},  // a release equal to the finish is not in the future
                       Case{R + 2 * P + 1, R + 3 * P, 2}, Case{R + 10 * P + P / 2, R + 11 * P, 10}}) {
    const auto n = plan_next_release(R, P, c.finished, OverrunPolicy::kSkip);
    EXPECT_TRUE(n.overrun);
    EXPECT_EQ(n.release, c.next) << c.finished;
    EXPECT_EQ(n.skipped, c.skipped) << c.finished;
    EXPECT_GT(n.release, c.finished);
    EXPECT_EQ((n.release - R) % P, 0);  // still on the grid
  }
}

TEST(OverrunPolicy, StopAsksToStop) {
  const auto n = plan_next_release(R, P, R + P + 1, OverrunPolicy::kStop);
  EXPECT_TRUE(n.overrun);
  EXPECT_TRUE(n.stop);
}

TEST(OverrunPolicy, WorksWithNegativeAndLargeTimes) {
  const auto n = plan_next_release(-5 * P, P, -2 * P + 1, OverrunPolicy::kSkip);
  EXPECT_EQ(n.release, -P);
  EXPECT_EQ(n.skipped, 3u);
  const Nanos big = Nanos(1) << 62;
  const auto m = plan_next_release(big, P, big + P / 2, OverrunPolicy::kSkip);
  EXPECT_EQ(m.release, big + P);
  EXPECT_FALSE(m.overrun);
}

TEST(OverrunPolicy, Names) {
  EXPECT_STREQ(ilc::loop::to_string(OverrunPolicy::kCount), "count");
  EXPECT_STREQ(ilc::loop::to_string(OverrunPolicy::kSkip), "skip");
  EXPECT_STREQ(ilc::loop::to_string(OverrunPolicy::kStop), "stop");
}
