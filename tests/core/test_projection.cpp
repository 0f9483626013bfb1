// Bounded identification: the projection never leaves its bounds, and an
// element on its bound pushed further out stays exactly on it.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "ilc/core/projection.hpp"

TEST(Projection, NeverLeavesItsBounds) {
  std::mt19937 gen(42);
  std::uniform_real_distribution<double> d(-10, 10);
  double w = 0.0;
  const double lo = -1.0, hi = 2.0;
  for (int i = 0; i < 10000; ++i) {
    w = ilc::project_step(w, d(gen), lo, hi);
    ASSERT_GE(w, lo);
    ASSERT_LE(w, hi);
  }
}

TEST(Projection, SaturatedElementPushedOutwardStaysOnItsBound) {
  EXPECT_EQ(ilc::project_step(2.0, 0.5, -1.0, 2.0), 2.0);    // at max, pushed up
  EXPECT_EQ(ilc::project_step(-1.0, -3.0, -1.0, 2.0), -1.0);  // at min, pushed down
  EXPECT_EQ(ilc::project_step(2.0, -0.5, -1.0, 2.0), 1.5);   // at max, pushed in: moves
  EXPECT_EQ(ilc::project_step(1.9, 0.5, -1.0, 2.0), 2.0);    // overshoot lands on the bound
}

TEST(Projection, InfiniteBoundsAreTheIdentity) {
  EXPECT_EQ(ilc::project_step<double>(1.0, 1e300, -INFINITY, INFINITY), 1e300);
  EXPECT_EQ(ilc::project<float>(-5.0f, -INFINITY, INFINITY), -5.0f);
}
