// The hand-written generators against reference values and statistics.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "ilc/sim/prng.hpp"

using namespace ilc::sim;  // the simulator's own names, as its code uses them

namespace {

TEST(Prng, SplitMix64ReferenceValues) {
  // Reference output of splitmix64 seeded with 0 (Vigna's splitmix64.c).
  SplitMix64 s(0);
  EXPECT_EQ(s.next(), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(s.next(), 0x6E789E6AA1B965F4ULL);
  EXPECT_EQ(s.next(), 0x06C45D188009454FULL);
}

TEST(Prng, Xoshiro256StarStarReferenceValues) {
  // State {1, 2, 3, 4}: first output rotl(2 * 5, 7) * 9 = 11520; the next ones
  // follow the xoshiro256** 1.0 reference implementation.
  Xoshiro256StarStar x(1, 2, 3, 4);
  EXPECT_EQ(x.next(), 11520ULL);
  EXPECT_EQ(x.next(), 0ULL);
  EXPECT_EQ(x.next(), 1509978240ULL);
  EXPECT_EQ(x.next(), 1215971899390074240ULL);
  EXPECT_THROW(Xoshiro256StarStar(0, 0, 0, 0), std::invalid_argument);
}

TEST(Prng, StreamsAreRepeatableAndDistinct) {
  Xoshiro256StarStar a = Xoshiro256StarStar::for_stream(7, 3, 1);
  Xoshiro256StarStar b = Xoshiro256StarStar::for_stream(7, 3, 1);
  Xoshiro256StarStar c = Xoshiro256StarStar::for_stream(7, 4, 1);
  Xoshiro256StarStar d = Xoshiro256StarStar::for_stream(7, 3, 2);
  Xoshiro256StarStar e = Xoshiro256StarStar::for_stream(8, 3, 1);
  for (int i = 0; i < 100; ++i) {
    const std::uint64_t va = a.next();
    EXPECT_EQ(va, b.next());
    EXPECT_NE(va, c.next());
    EXPECT_NE(va, d.next());
    EXPECT_NE(va, e.next());
  }
}

TEST(Prng, UniformIsInUnitIntervalWithRightMoments) {
  Xoshiro256StarStar x = Xoshiro256StarStar::for_stream(1, 0, 0);
  const int n = 200000;
  double sum = 0.0;
  double sum2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double u = x.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum2 += u * u;
  }
  const double mean = sum / n;
  const double var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.5, 0.003);        // std error 0.00065
  EXPECT_NEAR(var, 1.0 / 12.0, 0.001);  // std error ~0.0002
}

TEST(Prng, NormalHasGaussianStatistics) {
  NormalGenerator g(Xoshiro256StarStar::for_stream(42, 0, 0));
  const int n = 200000;
  double sum = 0.0;
  double sum2 = 0.0;
  double sum4 = 0.0;
  double lag1 = 0.0;  // consecutive deviates (the two halves of a Box-Muller pair) must be uncorrelated
  double previous = 0.0;
  int within_one = 0;
  for (int i = 0; i < n; ++i) {
    const double z = g.next();
    lag1 += z * previous;
    previous = z;
    ASSERT_TRUE(std::isfinite(z));
    sum += z;
    sum2 += z * z;
    sum4 += z * z * z * z;
    if (std::fabs(z) <= 1.0) ++within_one;
  }
  const double mean = sum / n;
  const double var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.0, 0.01);   // std error 0.0022
  EXPECT_NEAR(var, 1.0, 0.015);   // std error 0.0032
  EXPECT_NEAR(sum4 / n, 3.0, 0.08);  // Gaussian kurtosis; std error ~0.022
  EXPECT_NEAR(static_cast<double>(within_one) / n, 0.682689, 0.005);
  EXPECT_NEAR(lag1 / n, 0.0, 0.012);  // std error 0.0022
}

}  // namespace
