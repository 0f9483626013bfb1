#include "ilc/experiment/trajectory.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace ie = ilc::experiment;

namespace {

std::vector<ie::Features> ramp(int n) {
  std::vector<ie::Features> x(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) x[static_cast<std::size_t>(k)] = ie::Features::Constant(1e-4 * k * k);
  return x;
}
std::vector<ie::ImageJacobian> constant(int n, double v) {
  return std::vector<ie::ImageJacobian>(static_cast<std::size_t>(n), ie::ImageJacobian::Constant(v));
}

}  // namespace

TEST(Trajectory, TheVelocityIsTheForwardDifferenceAndTheLastRepeats) {
  const ie::Trajectory t(0.02, ramp(4), ie::Joints::Constant(0.5), constant(4, -1), constant(4, 1));
  ASSERT_EQ(t.samples(), 4u);
  EXPECT_EQ(t.time(3), 3 * 0.02);
  for (std::size_t k = 0; k + 1 < 4; ++k) EXPECT_EQ(t.xdot_d(k), ((t.x_d(k + 1) - t.x_d(k)) / 0.02).eval());
  EXPECT_EQ(t.xdot_d(3), t.xdot_d(2));
  EXPECT_EQ(t.start_joints(), ie::Joints::Constant(0.5));
  EXPECT_TRUE(t.has_bounds());
  EXPECT_FALSE(t.has_estimate());
  EXPECT_EQ(t.jacobian_start(1), t.lower(1));  // the paper's start without an estimate
  const ie::Trajectory e(0.02, ramp(4), ie::Joints::Zero(), constant(4, -1), constant(4, 1), constant(4, 0.25));
  EXPECT_EQ(e.jacobian_start(2), ie::ImageJacobian::Constant(0.25));
}

TEST(Trajectory, RefusesWhatTheControllersCannotTake) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto z = ie::Joints::Zero();
  EXPECT_THROW(ie::Trajectory(0.0, ramp(4), z, constant(4, -1), constant(4, 1)), std::invalid_argument);
  EXPECT_THROW(ie::Trajectory(nan, ramp(4), z, constant(4, -1), constant(4, 1)), std::invalid_argument);
  EXPECT_THROW(ie::Trajectory(0.02, ramp(1), z, constant(1, -1), constant(1, 1)), std::invalid_argument);
  EXPECT_THROW(ie::Trajectory(0.02, ramp(4), ie::Joints::Constant(nan), constant(4, -1), constant(4, 1)),
               std::invalid_argument);
  auto bad = ramp(4);
  bad[2](5) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(ie::Trajectory(0.02, bad, z, constant(4, -1), constant(4, 1)), std::invalid_argument);
  EXPECT_THROW(ie::Trajectory(0.02, ramp(4), z, constant(3, -1), constant(4, 1)), std::invalid_argument);
  EXPECT_THROW(ie::Trajectory(0.02, ramp(4), z, constant(4, -1), {}), std::invalid_argument);
  EXPECT_THROW(ie::Trajectory(0.02, ramp(4), z, constant(4, 1), constant(4, -1)), std::invalid_argument);
  auto lower = constant(4, -1);
  lower[1](3, 4) = nan;
  EXPECT_THROW(ie::Trajectory(0.02, ramp(4), z, lower, constant(4, 1)), std::invalid_argument);
  EXPECT_THROW(ie::Trajectory(0.02, ramp(4), z, constant(4, -1), constant(4, 1), constant(4, 2)), std::invalid_argument);
  EXPECT_THROW(ie::Trajectory(0.02, ramp(4), z, constant(4, -1), constant(4, 1), constant(2, 0)), std::invalid_argument);
  // An estimate needs its bounds; a path without any is allowed (a probe follows it).
  EXPECT_THROW(ie::Trajectory(0.02, ramp(4), z, {}, {}, constant(4, 0)), std::invalid_argument);
  EXPECT_FALSE(ie::Trajectory(0.02, ramp(4), z, {}, {}).has_bounds());
}
