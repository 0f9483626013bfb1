// Velocity drives: zero-order hold, limits, lag, closed-form integration.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "ilc/sim/joint_drives.hpp"

using namespace ilc::sim;  // the simulator's own names, as its code uses them

namespace {

JointLimits wide_limits() {
  JointLimits l;
  l.lower = JointVector::Constant(-10.0);
  l.upper = JointVector::Constant(10.0);
  return l;
}

JointVector v6(double a, double b, double c, double d, double e, double f) {
  JointVector v;
  v << a, b, c, d, e, f;
  return v;
}

TEST(JointDrives, IdealDriveIntegratesHeldSetPoint) {
  JointDrives d(DriveParameters{}, wide_limits());
  d.reset(JointVector::Zero());
  const JointVector u = v6(0.5, -1.0, 0.25, 2.0, -0.1, 0.0);
  const DriveStepReport r = d.step(u, 0.02);
  EXPECT_FALSE(r.any_velocity_saturated());
  EXPECT_FALSE(r.any_position_stopped());
  for (int j = 0; j < kJoints; ++j) {
    EXPECT_DOUBLE_EQ(d.positions()(j), u(j) * 0.02);
    EXPECT_DOUBLE_EQ(d.velocities()(j), u(j));
  }
}

TEST(JointDrives, VelocityLimitClampsSetPoint) {
  DriveParameters p;  // 2 rad/s on joints 1-3, 3 rad/s on 4-6
  JointDrives d(p, wide_limits());
  d.reset(JointVector::Zero());
  const DriveStepReport r = d.step(v6(5.0, -2.5, 1.0, 3.5, -3.0, 0.0), 0.02);
  EXPECT_TRUE(r.velocity_saturated[0]);
  EXPECT_TRUE(r.velocity_saturated[1]);
  EXPECT_FALSE(r.velocity_saturated[2]);
  EXPECT_TRUE(r.velocity_saturated[3]);
  EXPECT_FALSE(r.velocity_saturated[4]);  // exactly at the limit is not saturated
  EXPECT_EQ(r.applied_setpoint, v6(2.0, -2.0, 1.0, 3.0, -3.0, 0.0));
  EXPECT_DOUBLE_EQ(d.positions()(0), 2.0 * 0.02);
  EXPECT_DOUBLE_EQ(d.positions()(1), -2.0 * 0.02);
}

TEST(JointDrives, AccelerationLimitRampsExactly) {
  DriveParameters p;
  p.acceleration_limit = JointVector::Constant(10.0);
  JointDrives d(p, wide_limits());
  d.reset(JointVector::Zero());
  // Joint 1: 1 rad/s needs 0.1 s at 10 rad/s^2; after 0.02 s: w = 0.2, theta = 0.5 a t^2 = 0.002.
  // Joint 2: 0.1 rad/s is reached after 0.01 s: theta = 0.5*10*0.01^2 + 0.1*0.01 = 0.0015.
  d.step(v6(1.0, 0.1, 0.0, 0.0, 0.0, 0.0), 0.02);
  EXPECT_NEAR(d.velocities()(0), 0.2, 1e-15);
  EXPECT_NEAR(d.positions()(0), 0.002, 1e-15);
  EXPECT_DOUBLE_EQ(d.velocities()(1), 0.1);
  EXPECT_NEAR(d.positions()(1), 0.0015, 1e-15);
  // Four more samples: joint 1 reaches 1 rad/s exactly at t = 0.1 s, 0.05 rad.
  for (int i = 0; i < 4; ++i) d.step(v6(1.0, 0.1, 0.0, 0.0, 0.0, 0.0), 0.02);
  EXPECT_NEAR(d.velocities()(0), 1.0, 1e-14);
  EXPECT_NEAR(d.positions()(0), 0.05, 1e-14);
}

// Fine explicit integration of T w' = clamp(u - w, ...) for comparison with
// the closed form.
void reference_lag(double& theta, double& w, double u, double dt, double lag, double amax) {
  const int n = 200000;
  const double h = dt / n;
  for (int i = 0; i < n; ++i) {
    double a = (u - w) / lag;
    a = std::fmax(-amax, std::fmin(amax, a));
    // Midpoint rule on this tiny step.
    const double wm = w + 0.5 * h * a;
    double am = (u - wm) / lag;
    am = std::fmax(-amax, std::fmin(amax, am));
    theta += h * wm;
    w += h * am;
  }
}

TEST(JointDrives, FirstOrderLagMatchesFineIntegration) {
  for (double amax : {std::numeric_limits<double>::infinity(), 20.0}) {
    DriveParameters p;
    p.lag_time_constant = 0.03;
    p.acceleration_limit = JointVector::Constant(amax);
    JointDrives d(p, wide_limits());
    d.reset(JointVector::Zero());
    double theta = 0.0;
    double w = 0.0;
    const double us[] = {1.5, 1.5, -0.5, 0.0, 0.8};
    for (double u : us) {
      d.step(v6(u, 0, 0, 0, 0, 0), 0.02);
      reference_lag(theta, w, u, 0.02, 0.03, amax);
      EXPECT_NEAR(d.velocities()(0), w, 1e-9) << "amax " << amax;
      EXPECT_NEAR(d.positions()(0), theta, 1e-11) << "amax " << amax;
    }
    // A lagging drive is slower than the set-point at first.
    d.reset(JointVector::Zero());
    d.step(v6(1.0, 0, 0, 0, 0, 0), 0.02);
    EXPECT_LT(d.velocities()(0), 1.0);
    EXPECT_GT(d.velocities()(0), 0.0);
  }
}

TEST(JointDrives, StopsHardAtJointLimit) {
  JointLimits l = wide_limits();
  l.upper(2) = 0.01;
  JointDrives d(DriveParameters{}, l);
  d.reset(JointVector::Zero());
  const DriveStepReport r = d.step(v6(0, 0, 1.0, 0, 0, 0), 0.02);  // would reach 0.02
  EXPECT_TRUE(r.position_stopped[2]);
  EXPECT_DOUBLE_EQ(d.positions()(2), 0.01);
  EXPECT_DOUBLE_EQ(d.velocities()(2), 0.0);
  const DriveStepReport back = d.step(v6(0, 0, -0.25, 0, 0, 0), 0.02);
  EXPECT_FALSE(back.position_stopped[2]);
  EXPECT_DOUBLE_EQ(d.positions()(2), 0.01 - 0.005);
}

TEST(JointDrives, BadInputThrowsAndLeavesStateIntact) {
  JointDrives d(DriveParameters{}, wide_limits());
  d.reset(v6(0.1, 0.2, 0.3, 0.4, 0.5, 0.6));
  d.step(v6(0.1, 0.1, 0.1, 0.1, 0.1, 0.1), 0.02);
  const JointVector th = d.positions();
  const JointVector w = d.velocities();
  EXPECT_THROW(d.step(v6(0, std::numeric_limits<double>::quiet_NaN(), 0, 0, 0, 0), 0.02), std::invalid_argument);
  EXPECT_THROW(d.step(v6(0, 0, 0, std::numeric_limits<double>::infinity(), 0, 0), 0.02), std::invalid_argument);
  EXPECT_THROW(d.step(JointVector::Zero(), 0.0), std::invalid_argument);
  EXPECT_THROW(d.step(JointVector::Zero(), -0.02), std::invalid_argument);
  EXPECT_THROW(d.step(JointVector::Zero(), std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  EXPECT_THROW(d.reset(JointVector::Constant(20.0)), std::invalid_argument);
  EXPECT_EQ(d.positions(), th);
  EXPECT_EQ(d.velocities(), w);
}

TEST(JointDrives, RejectsBadParameters) {
  DriveParameters p;
  p.velocity_limit(2) = 0.0;
  EXPECT_THROW(JointDrives(p, wide_limits()), std::invalid_argument);
  p = DriveParameters{};
  p.velocity_limit(2) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(JointDrives(p, wide_limits()), std::invalid_argument);
  p = DriveParameters{};
  p.acceleration_limit(0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(JointDrives(p, wide_limits()), std::invalid_argument);
  p = DriveParameters{};
  p.acceleration_limit(0) = -1.0;
  EXPECT_THROW(JointDrives(p, wide_limits()), std::invalid_argument);
  p = DriveParameters{};
  p.lag_time_constant = -0.01;
  EXPECT_THROW(JointDrives(p, wide_limits()), std::invalid_argument);
}

}  // namespace
