// The teacher's demonstration: length, smoothness, reachability, visibility,
// a sizeable multi-joint motion, and consistent ground truth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <iostream>
#include <stdexcept>

#include "ilc/sim/world.hpp"

using namespace ilc::sim;  // the simulator's own names, as its code uses them

namespace {

class DemonstrationTest : public ::testing::Test {
 protected:
  WorldConfig config_{};
  World world_{config_};
  const Demonstration& demo() const { return world_.demonstration(); }
  const PinholeCamera& camera() const { return world_.model().camera(); }
};

TEST_F(DemonstrationTest, FiveSecondsAt20Milliseconds) {
  ASSERT_EQ(demo().samples(), 251u);
  EXPECT_DOUBLE_EQ(demo().tau(), 0.02);
  EXPECT_DOUBLE_EQ(demo().time(0), 0.0);
  EXPECT_NEAR(demo().time(250), 5.0, 1e-12);
  EXPECT_THROW(static_cast<void>(demo().x_d(251)), std::out_of_range);
  EXPECT_THROW(static_cast<void>(demo().jacobian_min(1000)), std::out_of_range);
}

TEST_F(DemonstrationTest, ReachableAndInViewWithMargin) {
  for (std::size_t k = 0; k < demo().samples(); ++k) {
    EXPECT_TRUE(world_.model().arm().within_limits(demo().theta_d(k))) << k;
    EXPECT_TRUE(camera().inside_sensor(demo().x_d(k), config_.view_margin_px)) << k;
    EXPECT_TRUE(camera().project(demo().corners(k)).facing_camera) << k;
    // The recorded image is the projection of the recorded pose.
    EXPECT_EQ(world_.model().features(demo().theta_d(k)).image, demo().x_d(k));
    EXPECT_EQ(world_.model().corners_in_world(demo().theta_d(k)), demo().corners(k));
    EXPECT_EQ(demo().point1(k), demo().corners(k).col(0));
  }
}

TEST_F(DemonstrationTest, SmoothHumanLikeMotion) {
  const std::size_t n = demo().samples();
  const double tau = demo().tau();
  // Starts and ends at rest.
  EXPECT_EQ(demo().theta_dot_d(0), JointVector::Zero());
  EXPECT_LT(demo().theta_dot_d(n - 1).cwiseAbs().maxCoeff(), 1e-12);
  JointVector lo = demo().theta_d(0);
  JointVector hi = lo;
  double max_speed = 0.0;
  double max_accel = 0.0;
  double max_jerk = 0.0;
  std::vector<double> speed(n);
  for (std::size_t k = 0; k < n; ++k) {
    lo = lo.cwiseMin(demo().theta_d(k));
    hi = hi.cwiseMax(demo().theta_d(k));
    speed[k] = demo().theta_dot_d(k).norm();
    max_speed = std::max(max_speed, demo().theta_dot_d(k).cwiseAbs().maxCoeff());
    if (k >= 1 && k + 1 < n) {
      const JointVector acc = (demo().theta_d(k + 1) - 2.0 * demo().theta_d(k) + demo().theta_d(k - 1)) / (tau * tau);
      max_accel = std::max(max_accel, acc.cwiseAbs().maxCoeff());
      // Analytic rates agree with central differences of the angles (C2 motion: O(tau^2) error).
      const JointVector cd = (demo().theta_d(k + 1) - demo().theta_d(k - 1)) / (2.0 * tau);
      EXPECT_LT((cd - demo().theta_dot_d(k)).cwiseAbs().maxCoeff(), 5e-3) << k;
    }
    if (k >= 2 && k + 1 < n) {
      const JointVector jerk = (demo().theta_d(k + 1) - 3.0 * demo().theta_d(k) + 3.0 * demo().theta_d(k - 1) -
                                demo().theta_d(k - 2)) /
                               (tau * tau * tau);
      max_jerk = std::max(max_jerk, jerk.cwiseAbs().maxCoeff());
    }
  }
  // Several joints move substantially.
  int moving = 0;
  for (int j = 0; j < kJoints; ++j) moving += (hi(j) - lo(j) > 0.15) ? 1 : 0;
  EXPECT_GE(moving, 4);
  // Realistic joint speeds and bounded acceleration and jerk (no kinks).
  EXPECT_LT(max_speed, 1.5);
  EXPECT_GT(max_speed, 0.3);
  EXPECT_LT(max_accel, 5.0);
  EXPECT_LT(max_jerk, 60.0);
  // Speed rises and falls several times (overlapping sub-movements), unlike one sinusoid.
  int peaks = 0;
  for (std::size_t k = 1; k + 1 < n; ++k) peaks += (speed[k] > speed[k - 1] && speed[k] >= speed[k + 1]) ? 1 : 0;
  EXPECT_GE(peaks, 3);
  std::cout << "[ measured ] joint ranges [rad]: " << (hi - lo).transpose() << "; max |theta_dot| " << max_speed
            << " rad/s, max |theta_ddot| " << max_accel << " rad/s^2, max jerk " << max_jerk
            << " rad/s^3, speed peaks " << peaks << "\n";
}

TEST_F(DemonstrationTest, SizeableImageAndCartesianMotion) {
  Vector3 plo = demo().point1(0);
  Vector3 phi = plo;
  double umin = 1e9, umax = -1e9, vmin = 1e9, vmax = -1e9;
  double max_step_px = 0.0;
  for (std::size_t k = 0; k < demo().samples(); ++k) {
    plo = plo.cwiseMin(demo().point1(k));
    phi = phi.cwiseMax(demo().point1(k));
    const FeatureVector px = camera().to_pixels(demo().x_d(k));
    for (int i = 0; i < kFeaturePoints; ++i) {
      umin = std::min(umin, px(2 * i));
      umax = std::max(umax, px(2 * i));
      vmin = std::min(vmin, px(2 * i + 1));
      vmax = std::max(vmax, px(2 * i + 1));
    }
    if (k > 0) {
      max_step_px = std::max(max_step_px, (demo().x_d(k) - demo().x_d(k - 1)).cwiseAbs().maxCoeff() / 10e-6);
    }
  }
  EXPECT_GT(umax - umin, 200.0);
  EXPECT_GT(vmax - vmin, 150.0);
  EXPECT_GT((phi - plo).maxCoeff(), 0.3);  // tens of cm
  EXPECT_LT(max_step_px, 15.0);           // continuous: a few pixels per frame
}

TEST_F(DemonstrationTest, VelocityIsForwardDifference) {
  const std::size_t n = demo().samples();
  for (std::size_t k = 0; k + 1 < n; ++k) {
    EXPECT_EQ(demo().xdot_d(k), (demo().x_d(k + 1) - demo().x_d(k)) / demo().tau());
  }
  EXPECT_EQ(demo().xdot_d(n - 1), demo().xdot_d(n - 2));
}

TEST_F(DemonstrationTest, JacobianAndBoundsAlongTrajectory) {
  for (std::size_t k = 0; k < demo().samples(); k += 10) {
    const ImageJacobian& j = demo().jacobian(k);
    EXPECT_EQ(j, world_.model().jacobian(demo().theta_d(k)));
    EXPECT_LT((demo().jacobian_min(k) - (j - 0.5 * j.cwiseAbs())).cwiseAbs().maxCoeff(), 1e-18);
    EXPECT_LT((demo().jacobian_max(k) - (j + 0.5 * j.cwiseAbs())).cwiseAbs().maxCoeff(), 1e-18);
    EXPECT_TRUE((demo().jacobian_min(k).array() <= j.array()).all());
    EXPECT_TRUE((demo().jacobian_max(k).array() >= j.array()).all());
  }
}

TEST(DemonstrationPresets, SmallSlowIsAThirdOfTheDefault) {
  const DemonstrationSpec a = demonstration_preset(DemonstrationPreset::kSweepAndLift);
  const DemonstrationSpec b = demonstration_preset(DemonstrationPreset::kSmallSlow);
  ASSERT_EQ(a.submovements.size(), b.submovements.size());
  EXPECT_EQ(a.start_joints, b.start_joints);
  for (std::size_t i = 0; i < a.submovements.size(); ++i) {
    EXPECT_LT((a.submovements[i].displacement / 3.0 - b.submovements[i].displacement).norm(), 1e-15);
  }
  WorldConfig c;
  c.demonstration = b;
  EXPECT_NO_THROW(validate(c));
}

TEST(DemonstrationPresets, EvaluateRejectsMalformedSpec) {
  DemonstrationSpec s = demonstration_preset(DemonstrationPreset::kSweepAndLift);
  EXPECT_THROW(static_cast<void>(evaluate_demonstration(s, std::nan(""))), std::invalid_argument);
  s.submovements[1].duration = 0.0;
  EXPECT_THROW(static_cast<void>(evaluate_demonstration(s, 1.0)), std::invalid_argument);
  // Minimum-jerk profile: half the displacement at the mid-time, 1.875 D / T peak rate.
  DemonstrationSpec one;
  Submovement m;
  m.start = 1.0;
  m.duration = 2.0;
  m.displacement(2) = 0.4;
  one.submovements.push_back(m);
  const JointMotion mid = evaluate_demonstration(one, 2.0);
  EXPECT_NEAR(mid.theta(2), 0.2, 1e-15);
  EXPECT_NEAR(mid.theta_dot(2), 1.875 * 0.4 / 2.0, 1e-15);
  EXPECT_EQ(evaluate_demonstration(one, 0.5).theta(2), 0.0);
  EXPECT_EQ(evaluate_demonstration(one, 3.5).theta(2), 0.4);
}

TEST_F(DemonstrationTest, AccelerationIsTheDerivativeOfTheRate) {
  const std::size_t n = demo().samples();
  const double tau = demo().tau();
  EXPECT_EQ(demo().theta_ddot_d(0), JointVector::Zero());  // the first sub-movement starts at t = 0
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const JointVector cd = (demo().theta_dot_d(k + 1) - demo().theta_dot_d(k - 1)) / (2.0 * tau);
    EXPECT_LT((cd - demo().theta_ddot_d(k)).cwiseAbs().maxCoeff(), 0.05) << k;
  }
  // Minimum-jerk profile: zero acceleration at mid-time, peak 5.7735 D / T^2 at r = 0.5 -+ sqrt(3)/6.
  DemonstrationSpec one;
  Submovement m;
  m.start = 1.0;
  m.duration = 2.0;
  m.displacement(1) = 0.4;
  one.submovements.push_back(m);
  EXPECT_NEAR(evaluate_demonstration(one, 2.0).theta_ddot(1), 0.0, 1e-15);
  const double r = 0.5 - std::sqrt(3.0) / 6.0;
  EXPECT_NEAR(evaluate_demonstration(one, 1.0 + 2.0 * r).theta_ddot(1), 10.0 * std::sqrt(3.0) / 3.0 * 0.4 / 4.0, 1e-12);
  EXPECT_EQ(evaluate_demonstration(one, 3.5).theta_ddot(1), 0.0);
}

// Recording through a camera of latency L: x_d and the Jacobian rows at the
// seen pose max(0, k-L), the ground truth at k.
TEST_F(DemonstrationTest, RecordingLatencyShiftsTheImageNotTheGroundTruth) {
  const Demonstration& d0 = demo();
  const Demonstration same = Demonstration::record(config_.demonstration, world_.model(), config_.tau, config_.samples,
                                                   config_.jacobian_bound_fraction, 0);
  const Demonstration d2 = Demonstration::record(config_.demonstration, world_.model(), config_.tau, config_.samples,
                                                 config_.jacobian_bound_fraction, 2);
  EXPECT_EQ(d0.recording_latency_frames(), 0);
  EXPECT_EQ(d2.recording_latency_frames(), 2);
  for (std::size_t k = 0; k < d0.samples(); ++k) {
    const std::size_t seen = k >= 2 ? k - 2 : 0;
    ASSERT_EQ(same.x_d(k), d0.x_d(k)) << k;  // latency 0 is the old recording bit for bit
    ASSERT_EQ(same.jacobian_min(k), d0.jacobian_min(k)) << k;
    ASSERT_EQ(d2.x_d(k), d0.x_d(seen)) << k;
    ASSERT_EQ(d2.jacobian(k), d0.jacobian(seen)) << k;
    ASSERT_EQ(d2.jacobian_min(k), d0.jacobian_min(seen)) << k;
    ASSERT_EQ(d2.jacobian_max(k), d0.jacobian_max(seen)) << k;
    ASSERT_EQ(d2.theta_d(k), d0.theta_d(k)) << k;
    ASSERT_EQ(d2.theta_dot_d(k), d0.theta_dot_d(k)) << k;
    ASSERT_EQ(d2.corners(k), d0.corners(k)) << k;
    ASSERT_EQ(d2.point1(k), d0.point1(k)) << k;
    if (k + 1 < d0.samples()) {
      ASSERT_EQ(d2.xdot_d(k), (d2.x_d(k + 1) - d2.x_d(k)) / d2.tau()) << k;
    }
  }
  EXPECT_NE(d2.x_d(100), d0.x_d(100));  // the teacher moves at t = 2 s: the shift shows
  EXPECT_THROW(Demonstration::record(config_.demonstration, world_.model(), config_.tau, config_.samples,
                                     config_.jacobian_bound_fraction, -1),
               std::invalid_argument);
  EXPECT_THROW(Demonstration::record(config_.demonstration, world_.model(), config_.tau, 5,
                                     config_.jacobian_bound_fraction, 5),
               std::invalid_argument);
}

// sim.demonstration_latency in the world: camera (default) records with the
// camera's latency, none without; at latency 0 both are today's recording.
TEST(DemonstrationLatency, WorldRecordsThroughItsCameraUnlessToldOtherwise) {
  const World plain{WorldConfig{}};
  WorldConfig c;
  c.demonstration_latency = DemonstrationLatency::kNone;
  const World none0(c);
  c.sampling.latency_frames = 2;
  const World none2(c);
  c.demonstration_latency = DemonstrationLatency::kCamera;
  const World camera2(c);
  EXPECT_EQ(recording_latency_frames(c), 2);
  EXPECT_EQ(camera2.demonstration().recording_latency_frames(), 2);
  EXPECT_EQ(none2.demonstration().recording_latency_frames(), 0);
  for (std::size_t k = 0; k < plain.demonstration().samples(); ++k) {
    ASSERT_EQ(none0.demonstration().x_d(k), plain.demonstration().x_d(k));
    ASSERT_EQ(none2.demonstration().x_d(k), plain.demonstration().x_d(k));
    ASSERT_EQ(camera2.demonstration().x_d(k), plain.demonstration().x_d(k >= 2 ? k - 2 : 0));
    ASSERT_EQ(camera2.demonstration().point1(k), plain.demonstration().point1(k));
  }
}

// An arm that moves exactly like the teacher (secant rates) in a world whose
// camera lags 2 frames reports x(k) = x_d(k) with the camera-recorded
// demonstration: the image error is the tracking error. With
// demonstration_latency = none the same motion shows an image error of two
// frames of motion, although the arm is where the teacher was.
TEST(DemonstrationLatency, TeacherLikeMotionHasNoImageErrorWhenRecordedThroughTheCamera) {
  auto max_image_error = [](DemonstrationLatency mode, double& max_cartesian) {
    WorldConfig c;
    c.sampling.latency_frames = 2;
    c.demonstration_latency = mode;
    World w(c);
    const Demonstration& d = w.demonstration();
    double e = 0.0;
    max_cartesian = 0.0;
    for (std::size_t k = 0; k + 1 < d.samples(); ++k) {
      e = std::max(e, (w.camera_features() - d.x_d(k)).norm());
      max_cartesian = std::max(max_cartesian, w.point1_cartesian_error(k).norm());
      w.apply_joint_velocity((d.theta_d(k + 1) - w.joint_positions()) / d.tau());
    }
    return e;
  };
  double cart_camera = 0.0, cart_none = 0.0;
  const double camera = max_image_error(DemonstrationLatency::kCamera, cart_camera);
  const double none = max_image_error(DemonstrationLatency::kNone, cart_none);
  std::printf("[ measured ] teacher-like motion, camera latency 2: max image error %.3g m (camera recording), "
              "%.3g m (none); point-1 error %.3g / %.3g m\n",
              camera, none, cart_camera, cart_none);
  EXPECT_LT(camera, 1e-14);
  EXPECT_GT(none, 1e-5);
  EXPECT_LT(cart_camera, 1e-12);  // the ground truth is the teacher at k in both
  EXPECT_LT(cart_none, 1e-12);
}

}  // namespace
