#include "ilc/sim/world.hpp"

#include <stdexcept>
#include <string>
#include <utility>

namespace ilc::sim {

namespace {

// Validates before any member is built, so a bad config fails with a
// ConfigError rather than with whatever the first component throws.
const WorldConfig& validated(const WorldConfig& config) {
  validate(config);
  return config;
}

}  // namespace

World::World(const WorldConfig& config)
    : config_(validated(config)),
      model_(ArmKinematics(config_.arm), HeldCube(config_.cube), PinholeCamera(config_.camera)),
      demonstration_(Demonstration::record(config_.demonstration, model_, config_.tau, config_.samples,
                                           config_.jacobian_bound_fraction, recording_latency_frames(config_))),
      drives_(config_.drives, config_.arm.limits),
      camera_(config_.sampling, config_.camera.pixel_pitch),
      second_(make_second_camera(config_)) {
  reset_trial(0);
}

std::optional<World::SecondCamera> World::make_second_camera(const WorldConfig& config) {
  if (!config.camera2) return std::nullopt;
  ImageFeatureModel model(ArmKinematics(config.arm), HeldCube(config.cube), PinholeCamera(*config.camera2));
  Demonstration demonstration = Demonstration::record(config.demonstration, model, config.tau, config.samples,
                                                      config.jacobian_bound_fraction, recording_latency_frames(config));
  return SecondCamera{std::move(model), std::move(demonstration),
                      CameraSampler(config.sampling, config.camera2->pixel_pitch), FeatureFrame{}};
}

void World::check_camera(std::size_t c) const {
  if (c >= camera_count()) {
    throw std::out_of_range("world: camera index " + std::to_string(c) + " outside 0.." +
                            std::to_string(camera_count() - 1) + " (0 is camera 1)");
  }
}

const CameraSampler& World::sampler(std::size_t c) const {
  check_camera(c);
  return c == 0 ? camera_ : second_->sampler;
}

const Demonstration& World::demonstration(std::size_t c) const {
  check_camera(c);
  return c == 0 ? demonstration_ : second_->demonstration;
}

const ImageFeatureModel& World::model(std::size_t c) const {
  check_camera(c);
  return c == 0 ? model_ : second_->model;
}

const FeatureFrame& World::true_features(std::size_t c) const {
  check_camera(c);
  return c == 0 ? truth_ : second_->truth;
}

bool World::features_visible() const {
  for (std::size_t c = 0; c < camera_count(); ++c) {
    const CameraMeasurement& m = sampler(c).reported();
    if (!(m.inside_sensor && m.facing_camera)) return false;
  }
  return true;
}

void World::reset_trial(std::uint64_t trial_index) {
  const JointVector start = perturbed_start(config_.reset, model_, demonstration_.theta_d(0),
                                            Xoshiro256StarStar::for_stream(config_.seed, trial_index, kResetStream));
  drives_.reset(start);
  pending_setpoint_.setZero();  // the drives latched nothing before the trial: they stand still
  trial_ = trial_index;
  demonstrating_ = false;
  sample_ = 0;
  time_ = 0.0;
  refresh_pose();
  camera_.reset(truth_, Xoshiro256StarStar::for_stream(config_.seed, trial_index, kNoiseStream));
  if (second_) {
    second_->sampler.reset(second_->truth,
                           Xoshiro256StarStar::for_stream(config_.seed, trial_index, kCamera2NoiseStream));
  }
}

void World::start_demonstration() {
  drives_.reset(demonstration_.theta_d(0));
  pending_setpoint_.setZero();
  demonstrating_ = true;
  sample_ = 0;
  time_ = 0.0;
  refresh_pose();
  camera_.reset(truth_, Xoshiro256StarStar::for_stream(config_.seed, 0, kTeachStream));
  if (second_) {
    second_->sampler.reset(second_->truth, Xoshiro256StarStar::for_stream(config_.seed, 0, kCamera2TeachStream));
  }
}

void World::advance_demonstration() {
  const std::size_t last = demonstration_.samples() - 1;
  const std::size_t next = sample_ + 1 < last ? static_cast<std::size_t>(sample_ + 1) : last;
  const bool moving = sample_ + 1 <= last;
  drives_.follow(demonstration_.theta_d(next), moving ? demonstration_.theta_dot_d(next) : JointVector::Zero());
  ++sample_;
  time_ += config_.tau;
  refresh_pose();
  capture_frames();
}

DriveStepReport World::apply_joint_velocity(const JointVector& u) { return apply_joint_velocity(u, config_.tau); }

DriveStepReport World::apply_joint_velocity(const JointVector& u, double dt) {
  if (config_.transport == Transport::kIdeal) return advance(u, dt);
  // CANopen: u is latched now and acts over the next period; the one latched
  // at the previous call acts over this one.
  if (!u.allFinite()) throw std::invalid_argument("drives: velocity set-point is not finite");
  const DriveStepReport report = advance(pending_setpoint_, dt);  // throws (state unchanged) for a bad dt
  pending_setpoint_ = u;
  return report;
}

DriveStepReport World::advance(const JointVector& u, double dt) {
  const DriveStepReport report = drives_.step(u, dt);  // throws before changing anything on bad input
  ++sample_;
  time_ += dt;
  refresh_pose();
  capture_frames();
  return report;
}

void World::refresh_pose() {
  corners_ = model_.corners_in_world(drives_.positions());
  truth_ = model_.camera().project(corners_);
  if (second_) second_->truth = second_->model.camera().project(corners_);
}

void World::capture_frames() {
  camera_.capture(truth_);
  if (second_) second_->sampler.capture(second_->truth);
}

Vector3 World::point1_cartesian_error(std::size_t k) const {
  return corners_.col(0) - demonstration_.point1(k);
}

CornerMatrix World::cartesian_errors(std::size_t k) const { return corners_ - demonstration_.corners(k); }

}  // namespace ilc::sim
