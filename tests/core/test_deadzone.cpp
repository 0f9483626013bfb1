// Deadzone error, eq. (4), against hand-computed values.
#include <gtest/gtest.h>

#include "ilc/core/deadzone.hpp"

TEST(Deadzone, HandComputedValues) {
  Eigen::Vector4d e(0.3, -0.3, 0.05, -2.0);
  Eigen::Vector4d w(0.1, 0.1, 0.1, 0.5);
  const Eigen::Vector4d d = ilc::deadzone_error<double, 4>(e, w);
  EXPECT_DOUBLE_EQ(d(0), 0.2);   // 0.3 - 0.1 * sat(3)
  EXPECT_DOUBLE_EQ(d(1), -0.2);  // -0.3 - 0.1 * sat(-3)
  EXPECT_DOUBLE_EQ(d(2), 0.0);   // inside the band
  EXPECT_DOUBLE_EQ(d(3), -1.5);  // per-component width
}

TEST(Deadzone, BandEdgesAreZeroAndContinuous) {
  Eigen::Vector2d w(5e-7, 5e-7);
  EXPECT_EQ((ilc::deadzone_error<double, 2>(Eigen::Vector2d(5e-7, -5e-7), w)), Eigen::Vector2d::Zero());
  const Eigen::Vector2d just_out = ilc::deadzone_error<double, 2>(Eigen::Vector2d(5e-7 + 1e-12, -5e-7 - 1e-12), w);
  EXPECT_NEAR(just_out(0), 1e-12, 1e-18);
  EXPECT_NEAR(just_out(1), -1e-12, 1e-18);
}

TEST(Deadzone, MatchesTheSaturationFormula) {
  // e - eps * sat(e / eps) evaluated literally, over a sweep.
  for (int i = -100; i <= 100; ++i) {
    const double e = i * 0.013;
    const double w = 0.4;
    const double sat = std::max(-1.0, std::min(1.0, e / w));
    const Eigen::Matrix<double, 1, 1> d =
        ilc::deadzone_error<double, 1>(Eigen::Matrix<double, 1, 1>(e), Eigen::Matrix<double, 1, 1>(w));
    EXPECT_NEAR(d(0), e - w * sat, 1e-15) << e;
  }
}

TEST(Deadzone, FloatWorks) {
  const Eigen::Vector2f d = ilc::deadzone_error<float, 2>(Eigen::Vector2f(1.f, -0.25f), Eigen::Vector2f(0.5f, 0.5f));
  EXPECT_FLOAT_EQ(d(0), 0.5f);
  EXPECT_FLOAT_EQ(d(1), 0.f);
}
