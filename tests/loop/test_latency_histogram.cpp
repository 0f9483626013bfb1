// The fixed-bin histogram: binning at 1 us, exact min/max/mean, under- and
// overflow, and percentiles read the cyclictest way (lower bin edge of the
// sample of rank ceil(p * n), never below the exact min).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "ilc/loop/latency_histogram.hpp"

using ilc::loop::LatencyHistogram;

TEST(LatencyHistogram, EmptyReportsZeros) {
  LatencyHistogram<10> h;
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.min(), 0);
  EXPECT_EQ(h.max(), 0);
  EXPECT_EQ(h.mean(), 0);
  EXPECT_EQ(h.percentile(99000), 0);
}

TEST(LatencyHistogram, BinsAtOneMicrosecond) {
  LatencyHistogram<10> h;
  h.record(0);
  h.record(999);
  h.record(1000);
  h.record(9999);
  EXPECT_EQ(h.bin(0), 2u);
  EXPECT_EQ(h.bin(1), 1u);
  EXPECT_EQ(h.bin(9), 1u);
  EXPECT_EQ(h.overflow(), 0u);
  h.record(10000);  // first value past the last bin
  h.record(-1);
  EXPECT_EQ(h.overflow(), 1u);
  EXPECT_EQ(h.underflow(), 1u);
  EXPECT_EQ(h.min(), -1);
  EXPECT_EQ(h.max(), 10000);
  EXPECT_EQ(h.count(), 6u);
  EXPECT_EQ(h.sum(), 0 + 999 + 1000 + 9999 + 10000 - 1);
}

TEST(LatencyHistogram, PercentilesOfAKnownDistribution) {
  LatencyHistogram<1000> h;
  // 1000 samples: 1 us .. 1000 us (value i us + 500 ns)
  for (int i = 0; i < 1000; ++i) h.record(static_cast<long long>(i) * 1000 + 500);
  EXPECT_EQ(h.percentile(50000), 499'000);   // rank 500 -> value 499.5 us -> bin 499
  EXPECT_EQ(h.percentile(99000), 989'000);   // rank 990
  EXPECT_EQ(h.percentile(99900), 998'000);   // rank 999
  EXPECT_EQ(h.percentile(100000), 999'500);  // max is exact
  EXPECT_EQ(h.percentile(0), 500);           // rank 1 -> bin 0, whose edge 0 lies below the min: the min
  EXPECT_EQ(h.mean(), 500'000);              // (sum of i * 1000 + 500) / 1000
}

TEST(LatencyHistogram, PercentileInTheOverflowReportsTheExactMax) {
  LatencyHistogram<5> h;
  for (int i = 0; i < 98; ++i) h.record(1000);
  h.record(50'000);
  h.record(70'000);
  EXPECT_EQ(h.percentile(50000), 1000);
  EXPECT_EQ(h.percentile(98000), 1000);    // rank 98: the last sample in bin 1
  EXPECT_EQ(h.percentile(99000), 70'000);  // rank 99 lies in the overflow: reported as the exact max
}

TEST(LatencyHistogram, PercentileInTheUnderflowReportsTheExactMin) {
  LatencyHistogram<5> h;
  h.record(-4000);
  h.record(-10);
  for (int i = 0; i < 8; ++i) h.record(2500);
  EXPECT_EQ(h.percentile(10000), -4000);  // rank 1
  EXPECT_EQ(h.percentile(50000), 2000);
}

TEST(LatencyHistogram, ResetKeepsTheBinWidth) {
  LatencyHistogram<4> h(250);
  h.record(600);
  EXPECT_EQ(h.bin(2), 1u);
  h.reset();
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.bin_width(), 250);
  EXPECT_EQ(h.bin(2), 0u);
  LatencyHistogram<4> z(0);  // a zero width would divide by zero: replaced by 1 ns
  z.record(3);
  EXPECT_EQ(z.bin(3), 1u);
}

// A fast quiet machine: every step takes 0.26-0.9 us, so with 1 us bins all
// samples share bin 0. Its edge (0) lies below the minimum; the percentiles
// must still read min <= p50 <= p99 <= p99.9 <= max (the smoke test of
// tools/timing-bench failed on exactly this: "min 261, p50 0").
TEST(LatencyHistogram, PercentilesStayInsideMinAndMax) {
  LatencyHistogram<1000> h;
  for (int i = 0; i < 2000; ++i) h.record(261 + (i * 37) % 640);  // 261 .. 900 ns
  EXPECT_EQ(h.min(), 261);
  EXPECT_EQ(h.max(), 900);
  for (std::uint32_t p : {0u, 50000u, 99000u, 99900u}) {
    EXPECT_GE(h.percentile(p), h.min()) << p;
    EXPECT_LE(h.percentile(p), h.max()) << p;
  }
  EXPECT_EQ(h.percentile(50000), 261);  // bin 0 holds every sample: its edge is raised to the min
  // A bin of 10 ns resolves them: p50 is the 1000th of the sorted samples, to 10 ns.
  LatencyHistogram<1000> fine(10);
  std::vector<long long> v;
  for (int i = 0; i < 2000; ++i) {
    fine.record(261 + (i * 37) % 640);
    v.push_back(261 + (i * 37) % 640);
  }
  std::sort(v.begin(), v.end());
  EXPECT_EQ(fine.percentile(50000), v[999] / 10 * 10);
  EXPECT_LE(fine.percentile(50000), v[999]);
  EXPECT_GT(fine.percentile(50000) + 10, v[999]);
}
