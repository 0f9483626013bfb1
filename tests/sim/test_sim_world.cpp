// The world as a whole: configuration validation, trial reset, the
// per-sample interface, ground truth and bit-identical determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <optional>
#include <string>

#include "ilc/sim/demonstration_check.hpp"
#include "ilc/sim/world.hpp"
#include "sim_test_support.hpp"

using namespace ilc::sim;  // the simulator's own names, as its code uses them

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// Expects validate() and World() to throw a ConfigError whose message contains `needle`.
void expect_config_error(const std::function<void(WorldConfig&)>& edit, const std::string& needle) {
  WorldConfig c;
  edit(c);
  try {
    validate(c);
    ADD_FAILURE() << "no ConfigError; expected one mentioning '" << needle << "'";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << "message: " << e.what();
  }
  EXPECT_THROW(World{c}, ConfigError);
}

TEST(WorldConfig, DefaultsAreValid) { EXPECT_NO_THROW(validate(WorldConfig{})); }

TEST(WorldConfig, RejectsInvalidFields) {
  expect_config_error([](WorldConfig& c) { c.tau = 0.0; }, "tau");
  expect_config_error([](WorldConfig& c) { c.tau = kNan; }, "tau");
  expect_config_error([](WorldConfig& c) { c.samples = 1; }, "samples");
  expect_config_error([](WorldConfig& c) { c.jacobian_bound_fraction = 1.0; }, "jacobian_bound_fraction");
  expect_config_error([](WorldConfig& c) { c.view_margin_px = -1.0; }, "view_margin_px");
  expect_config_error([](WorldConfig& c) { c.arm.limits.lower(0) = 5.0; }, "arm");
  expect_config_error([](WorldConfig& c) { c.cube.edge = -0.1; }, "cube");
  expect_config_error([](WorldConfig& c) { c.camera.focal_length = 0.0; }, "camera");
  expect_config_error([](WorldConfig& c) { c.camera.look_at = c.camera.position; }, "camera");
  expect_config_error([](WorldConfig& c) { c.camera.pixel_pitch = kNan; }, "camera");
  expect_config_error([](WorldConfig& c) { c.sampling.noise_px = -0.5; }, "sampling");
  expect_config_error([](WorldConfig& c) { c.sampling.latency_frames = 99; }, "latency_frames");
  expect_config_error([](WorldConfig& c) { c.drives.velocity_limit(4) = 0.0; }, "velocity_limit");
  expect_config_error([](WorldConfig& c) { c.drives.acceleration_limit(1) = kNan; }, "acceleration_limit");
  expect_config_error([](WorldConfig& c) { c.drives.lag_time_constant = -1.0; }, "lag_time_constant");
  expect_config_error([](WorldConfig& c) { c.reset.joint_perturbation = -0.1; }, "joint_perturbation");
  expect_config_error([](WorldConfig& c) { c.reset.image_deadzone = kNan; }, "image_deadzone");
  expect_config_error([](WorldConfig& c) { c.demonstration.submovements[0].duration = -1.0; }, "duration");
}

// Expects validate() to refuse an unexecutable demonstration for `fault` at
// joint `joint` (-1: none), with a message naming the sample and the reason,
// and find_demonstration_problem() to report the same.
void expect_fault(const std::function<void(WorldConfig&)>& edit, DemonstrationFault fault, int joint,
                  const std::string& needle) {
  WorldConfig c;
  edit(c);
  const std::optional<DemonstrationProblem> p = find_demonstration_problem(c);
  ASSERT_TRUE(p.has_value()) << "expected " << describe(fault);
  EXPECT_EQ(p->fault, fault) << p->message;
  EXPECT_EQ(p->joint, joint) << p->message;
  const std::string sample = "demonstration sample " + std::to_string(p->sample) + " (t = ";
  EXPECT_EQ(p->message.rfind(sample, 0), 0u) << p->message;
  EXPECT_NE(p->message.find(std::string("): ") + describe(fault) + ": "), std::string::npos) << p->message;
  EXPECT_NE(p->message.find(needle), std::string::npos) << p->message;
  if (joint >= 0) {
    EXPECT_NE(p->message.find("joint " + std::to_string(joint + 1) + " "), std::string::npos) << p->message;
  }
  expect_config_error(edit, p->message);
  // The sample reported is the first bad one: the samples before it pass.
  WorldConfig shorter = c;
  shorter.samples = static_cast<int>(p->sample);
  if (shorter.samples >= 2) {
    EXPECT_FALSE(find_demonstration_problem(shorter).has_value()) << p->message;
  }
}

TEST(WorldConfig, RejectsUnexecutableDemonstrationsNamingTheReason) {
  EXPECT_FALSE(find_demonstration_problem(WorldConfig{}).has_value());
  // A pose outside the joint limits: joint 5 starts at 0.6 rad and reaches 0.65 rad near 2.8 s.
  expect_fault([](WorldConfig& c) { c.arm.limits.upper(4) = 0.62; }, DemonstrationFault::kJointLimit, 4,
               "outside its limits [-1.74533, 0.62] rad");
  // Camera turned away from the robot: the cube is behind it.
  expect_fault([](WorldConfig& c) { c.camera.look_at = c.camera.position + (c.camera.position - c.camera.look_at); },
               DemonstrationFault::kNotInFront, -1, "along the optical axis");
  // Camera moved so close that the motion does not fit on the sensor.
  expect_fault([](WorldConfig& c) { c.camera.position = Vector3(1.4, -0.1, 0.1); },
               DemonstrationFault::kOffSensorMargin, -1, "closer than 20 px to the edge of the 640 x 480 px sensor");
  // Camera behind the robot: the points are in view, but it sees the back of the feature face.
  expect_fault(
      [](WorldConfig& c) {
        c.camera.position = Vector3(-2.6, -0.15, 0.3);
        c.camera.look_at = Vector3(0.75, -0.15, 0.1);
      },
      DemonstrationFault::kFaceTurnedAway, -1, "back of the feature face");
  // Drives too slow for the teacher's motion.
  expect_fault([](WorldConfig& c) { c.drives.velocity_limit(0) = 0.2; }, DemonstrationFault::kTooFastVelocity, 0,
               "exceeds the drives' velocity limit 0.2 rad/s");
  // Drives that cannot accelerate like the teacher (joint 3 only).
  expect_fault([](WorldConfig& c) { c.drives.acceleration_limit(2) = 0.3; },
               DemonstrationFault::kTooFastAcceleration, 2, "beyond the drives' acceleration limit 0.3 rad/s^2");
}

TEST(WorldConfig, ProblemValuesAreTheTeachersAtTheReportedSample) {
  WorldConfig c;
  c.drives.acceleration_limit(2) = 0.3;
  const DemonstrationProblem a = find_demonstration_problem(c).value();
  const JointMotion m = evaluate_demonstration(c.demonstration, static_cast<double>(a.sample) * c.tau);
  EXPECT_EQ(a.value, m.theta_ddot(2));
  EXPECT_EQ(a.limit, 0.3);
  EXPECT_GT(std::fabs(a.value), 0.3);
  c = WorldConfig{};
  c.drives.velocity_limit(3) = 0.5;
  const DemonstrationProblem v = find_demonstration_problem(c).value();
  EXPECT_EQ(v.fault, DemonstrationFault::kTooFastVelocity);
  EXPECT_EQ(v.joint, 3);
  EXPECT_EQ(v.value, evaluate_demonstration(c.demonstration, static_cast<double>(v.sample) * c.tau).theta_dot(3));
  // The preset's own peaks, for choosing drive limits (sampled at the K samples).
  World w{WorldConfig{}};
  JointVector vmax = JointVector::Zero(), amax = JointVector::Zero();
  for (std::size_t k = 0; k < w.demonstration().samples(); ++k) {
    vmax = vmax.cwiseMax(w.demonstration().theta_dot_d(k).cwiseAbs());
    amax = amax.cwiseMax(w.demonstration().theta_ddot_d(k).cwiseAbs());
  }
  std::printf("[ measured ] preset peak joint rates [rad/s]: %.3f %.3f %.3f %.3f %.3f %.3f; accelerations [rad/s^2]: "
              "%.3f %.3f %.3f %.3f %.3f %.3f\n",
              vmax(0), vmax(1), vmax(2), vmax(3), vmax(4), vmax(5), amax(0), amax(1), amax(2), amax(3), amax(4),
              amax(5));
  // The limits are exactly the preset's peaks: still executable ("above" the limit is refused).
  c = WorldConfig{};
  c.drives.acceleration_limit = amax;
  c.drives.velocity_limit = vmax;
  EXPECT_FALSE(find_demonstration_problem(c).has_value());
}

TEST(World, TrialStartsAtTheDemonstrationStart) {
  World w{WorldConfig{}};
  const Demonstration& d = w.demonstration();
  for (std::uint64_t trial : {0u, 1u, 17u}) {
    w.reset_trial(trial);
    EXPECT_EQ(w.trial_index(), trial);
    EXPECT_EQ(w.sample_index(), 0u);
    EXPECT_EQ(w.time(), 0.0);
    EXPECT_EQ(w.joint_positions(), d.theta_d(0));
    EXPECT_EQ(w.joint_velocities(), JointVector::Zero());
    EXPECT_EQ(w.camera_features(), d.x_d(0));
    EXPECT_TRUE(w.features_visible());
    EXPECT_EQ(w.point1_cartesian_error(0), Vector3::Zero());
    EXPECT_EQ(w.cartesian_errors(0), CornerMatrix::Zero());
    w.apply_joint_velocity(JointVector::Constant(0.1));
  }
}

TEST(World, StepAdvancesOneSampleAndReportsGroundTruth) {
  World w{WorldConfig{}};
  const Demonstration& d = w.demonstration();
  w.apply_joint_velocity(d.theta_dot_d(0));
  EXPECT_EQ(w.sample_index(), 1u);
  EXPECT_DOUBLE_EQ(w.time(), 0.02);
  // Following the teacher's joint angles exactly (rate = secant slope) reproduces the demonstration.
  for (std::size_t k = 1; k + 1 < d.samples(); ++k) {
    const JointVector secant = (d.theta_d(k + 1) - w.joint_positions()) / d.tau();
    w.apply_joint_velocity(secant);
  }
  const std::size_t last = d.samples() - 1;
  EXPECT_LT(w.point1_cartesian_error(last).norm(), 1e-12);
  EXPECT_LT((w.camera_features() - d.x_d(last)).norm(), 1e-14);
  // Moving the joints moves the cube: ground truth sees the Cartesian offset.
  JointVector u = JointVector::Zero();
  u(0) = 0.5;  // waist: ~0.01 rad in one sample, ~8 mm at the cube
  w.apply_joint_velocity(u);
  const double err_mm = 1e3 * w.point1_cartesian_error(last).norm();
  EXPECT_GT(err_mm, 4.0);
  EXPECT_LT(err_mm, 12.0);
  EXPECT_EQ(w.cartesian_errors(last).col(0), w.point1_cartesian_error(last));
  EXPECT_THROW(static_cast<void>(w.point1_cartesian_error(d.samples())), std::out_of_range);
}

// The world playing the teacher (docs/teach.md): the camera reports exactly
// the simulator's recording x_d(k), bit for bit (the same projection of the
// same poses), also through a camera with latency; after K - 1 the arm rests
// at the last pose; a trial reset ends the demonstration.
TEST(World, PlayingTheDemonstrationShowsTheRecordingBitForBit) {
  for (int latency : {0, 2}) {
    WorldConfig c;
    c.sampling.latency_frames = latency;
    World w(c);
    w.start_demonstration();
    EXPECT_TRUE(w.demonstrating());
    const Demonstration& d = w.demonstration();
    for (std::size_t k = 0; k < d.samples(); ++k) {
      ASSERT_EQ(w.sample_index(), k);
      ASSERT_TRUE(w.camera_features() == d.x_d(k)) << "latency " << latency << ", sample " << k;
      EXPECT_TRUE(w.joint_positions() == d.theta_d(k));
      w.advance_demonstration();
    }
    EXPECT_TRUE(w.joint_positions() == d.theta_d(d.samples() - 1));
    EXPECT_TRUE(w.joint_velocities() == JointVector::Zero());
    w.reset_trial(0);
    EXPECT_FALSE(w.demonstrating());
  }
}

TEST(World, BadSetPointThrowsAndLeavesStateIntact) {
  WorldConfig c;
  c.sampling.noise_px = 0.2;
  World w(c);
  w.apply_joint_velocity(JointVector::Constant(0.05));
  const JointVector q = w.joint_positions();
  const FeatureVector x = w.camera_features();
  const std::uint64_t k = w.sample_index();
  JointVector bad = JointVector::Zero();
  bad(3) = kNan;
  EXPECT_THROW(w.apply_joint_velocity(bad), std::invalid_argument);
  EXPECT_THROW(w.apply_joint_velocity(JointVector::Zero(), -1.0), std::invalid_argument);
  EXPECT_EQ(w.joint_positions(), q);
  EXPECT_EQ(w.camera_features(), x);
  EXPECT_EQ(w.sample_index(), k);
  // The noise stream did not advance either: the next frame equals that of an untouched twin.
  World twin(c);
  twin.apply_joint_velocity(JointVector::Constant(0.05));
  w.apply_joint_velocity(JointVector::Zero());
  twin.apply_joint_velocity(JointVector::Zero());
  EXPECT_EQ(w.camera_features(), twin.camera_features());
}

TEST(World, PerturbedResetStaysInsideTheDeadzone) {
  WorldConfig c;
  c.reset.joint_perturbation = 0.01;
  c.reset.image_deadzone = 5e-7;
  World w(c);
  const Demonstration& d = w.demonstration();
  w.reset_trial(3);
  const JointVector start3 = w.joint_positions();
  for (std::uint64_t trial = 0; trial < 20; ++trial) {
    w.reset_trial(trial);
    const FeatureVector e = w.true_features().image - d.x_d(0);
    EXPECT_LE(e.cwiseAbs().maxCoeff(), 5e-7) << "trial " << trial;
    EXPECT_GT(e.cwiseAbs().maxCoeff(), 0.0) << "trial " << trial;  // it was perturbed
    EXPECT_LE((w.joint_positions() - d.theta_d(0)).cwiseAbs().maxCoeff(), 0.01);
    EXPECT_EQ(w.joint_velocities(), JointVector::Zero());
    if (trial != 3) {
      EXPECT_NE(w.joint_positions(), start3);
    }
  }
  w.reset_trial(3);
  EXPECT_EQ(w.joint_positions(), start3);  // a trial's start does not depend on history

  // Without an image bound the joint offsets use the full range.
  c.reset.image_deadzone = 0.0;
  World free(c);
  double largest = 0.0;
  for (std::uint64_t trial = 0; trial < 20; ++trial) {
    free.reset_trial(trial);
    largest = std::max(largest, (free.joint_positions() - d.theta_d(0)).cwiseAbs().maxCoeff());
  }
  EXPECT_GT(largest, 0.005);
  EXPECT_LE(largest, 0.01);
}

// Runs two trials of an image-feedback controller with every optional effect on
// and hashes everything the world reports.
std::uint64_t run_and_hash(const WorldConfig& c) {
  test::Fnv1a h;
  World w(c);
  const Demonstration& d = w.demonstration();
  for (std::size_t k = 0; k < d.samples(); ++k) {
    h.add(d.x_d(k));
    h.add(d.jacobian_min(k));
  }
  for (std::uint64_t trial = 0; trial < 2; ++trial) {
    w.reset_trial(trial);
    for (std::size_t k = 0; k + 1 < d.samples(); ++k) {
      const FeatureVector e = d.x_d(k) - w.camera_features();
      const JointVector u = d.jacobian_max(k).completeOrthogonalDecomposition().solve(d.xdot_d(k) + 3.0 * e);
      const DriveStepReport r = w.apply_joint_velocity(u);
      h.add(r.applied_setpoint);
      h.add(w.camera_features());
      h.add(w.joint_positions());
      h.add(w.joint_velocities());
      h.add(w.point1_cartesian_error(k + 1));
    }
  }
  return h.value();
}

TEST(World, BitIdenticalForSameConfigAndSeed) {
  WorldConfig c;
  c.sampling.noise_px = 0.2;
  c.sampling.latency_frames = 1;
  c.drives.lag_time_constant = 0.02;
  c.drives.acceleration_limit = JointVector::Constant(15.0);
  c.reset.joint_perturbation = 0.002;
  c.seed = 1234;
  const std::uint64_t a = run_and_hash(c);
  const std::uint64_t b = run_and_hash(c);
  EXPECT_EQ(a, b);
  c.seed = 1235;
  EXPECT_NE(run_and_hash(c), a);  // the seed matters
  std::printf("[ measured ] output hash 0x%016llx (seed 1234)\n", static_cast<unsigned long long>(a));
}

// transport = canopen, by hand: the set-point handed over at sample k acts
// over [k+1, k+2]; the drives stand still over the first period of a trial.
TEST(WorldTransport, CanOpenDelaysActuationByExactlyOneSample) {
  WorldConfig c;
  c.transport = Transport::kCanOpen;
  World w(c);
  const JointVector start = w.joint_positions();
  const FeatureVector x0 = w.camera_features();
  JointVector u1 = JointVector::Zero(), u2 = JointVector::Zero();
  u1(0) = 0.5;
  u2(1) = -0.25;
  // Sample 0 -> 1: u1 is latched, the arm still holds the zero of the reset.
  DriveStepReport r = w.apply_joint_velocity(u1);
  EXPECT_EQ(w.sample_index(), 1u);
  EXPECT_EQ(w.joint_positions(), start);
  EXPECT_EQ(w.joint_velocities(), JointVector::Zero());
  EXPECT_EQ(w.camera_features(), x0);
  EXPECT_EQ(r.applied_setpoint, JointVector::Zero());
  EXPECT_EQ(w.pending_setpoint(), u1);
  // Sample 1 -> 2: u1 acts for one period (ideal drives: exactly u1 * tau).
  r = w.apply_joint_velocity(u2);
  EXPECT_EQ(r.applied_setpoint, u1);
  JointVector expect = start;
  expect(0) += 0.5 * c.tau;
  EXPECT_EQ(w.joint_positions(), expect);
  EXPECT_EQ(w.joint_velocities(), u1);
  EXPECT_EQ(w.pending_setpoint(), u2);
  // Sample 2 -> 3: u2 acts.
  r = w.apply_joint_velocity(JointVector::Zero());
  EXPECT_EQ(r.applied_setpoint, u2);
  expect(1) += -0.25 * c.tau;
  EXPECT_EQ(w.joint_positions(), expect);
  // A reset clears the queue: the next period is at rest again.
  w.apply_joint_velocity(u1);
  w.reset_trial(1);
  EXPECT_EQ(w.pending_setpoint(), JointVector::Zero());
  w.apply_joint_velocity(u2);
  EXPECT_EQ(w.joint_positions(), start);
  // The ideal transport holds u at once and never queues.
  World ideal{WorldConfig{}};
  ideal.apply_joint_velocity(u1);
  EXPECT_EQ(ideal.joint_positions(), start + u1 * c.tau);
  EXPECT_EQ(ideal.pending_setpoint(), JointVector::Zero());
}

// The canopen world fed u(0), u(1), ... is the ideal world fed 0, u(0), u(1), ...
// bit for bit, with every optional effect on (noise, latency, lag, acceleration
// limits, perturbed starts, saturating set-points), over two trials.
TEST(WorldTransport, CanOpenEqualsTheIdealWorldOneSampleLater) {
  WorldConfig c;
  c.sampling.noise_px = 0.2;
  c.sampling.latency_frames = 1;
  c.drives.lag_time_constant = 0.02;
  c.drives.acceleration_limit = JointVector::Constant(15.0);
  c.reset.joint_perturbation = 0.002;
  WorldConfig cc = c;
  cc.transport = Transport::kCanOpen;
  World ideal(c), canopen(cc);
  const Demonstration& d = ideal.demonstration();
  for (std::uint64_t trial : {0u, 3u}) {
    ideal.reset_trial(trial);
    canopen.reset_trial(trial);
    JointVector previous = JointVector::Zero();
    for (std::size_t k = 0; k + 1 < d.samples(); ++k) {
      ASSERT_EQ(canopen.camera_features(), ideal.camera_features()) << "trial " << trial << " sample " << k;
      ASSERT_EQ(canopen.joint_positions(), ideal.joint_positions()) << "trial " << trial << " sample " << k;
      ASSERT_EQ(canopen.joint_velocities(), ideal.joint_velocities()) << "trial " << trial << " sample " << k;
      // A feedback law on the canopen world's own measurement, with saturating spikes.
      JointVector u = d.jacobian_max(k).completeOrthogonalDecomposition().solve(
          d.xdot_d(k) + 3.0 * (d.x_d(k) - canopen.camera_features()));
      if (k % 50 == 7) u(2) = 5.0;
      const DriveStepReport rc = canopen.apply_joint_velocity(u);
      const DriveStepReport ri = ideal.apply_joint_velocity(previous);
      ASSERT_EQ(rc.applied_setpoint, ri.applied_setpoint) << "sample " << k;
      ASSERT_EQ(rc.velocity_saturated, ri.velocity_saturated) << "sample " << k;
      previous = u;
    }
  }
}

TEST(WorldTransport, BadInputLeavesTheQueueIntact) {
  WorldConfig c;
  c.transport = Transport::kCanOpen;
  World w(c);
  JointVector u = JointVector::Constant(0.1);
  w.apply_joint_velocity(u);
  JointVector bad = JointVector::Zero();
  bad(5) = kNan;
  EXPECT_THROW(w.apply_joint_velocity(bad), std::invalid_argument);
  EXPECT_THROW(w.apply_joint_velocity(JointVector::Zero(), 0.0), std::invalid_argument);
  EXPECT_EQ(w.pending_setpoint(), u);
  EXPECT_EQ(w.sample_index(), 1u);
  w.apply_joint_velocity(JointVector::Zero());
  EXPECT_EQ(w.joint_velocities(), u);
}

}  // namespace
