#include "ilc/sim/world.hpp"

#include <stdexcept>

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
      camera_(config_.sampling, config_.camera.pixel_pitch) {
  reset_trial(0);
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
}

void World::start_demonstration() {
  drives_.reset(demonstration_.theta_d(0));
  pending_setpoint_.setZero();
  demonstrating_ = true;
  sample_ = 0;
  time_ = 0.0;
  refresh_pose();
  camera_.reset(truth_, Xoshiro256StarStar::for_stream(config_.seed, 0, kTeachStream));
}

void World::advance_demonstration() {
  const std::size_t last = demonstration_.samples() - 1;
  const std::size_t next = sample_ + 1 < last ? static_cast<std::size_t>(sample_ + 1) : last;
  const bool moving = sample_ + 1 <= last;
  drives_.follow(demonstration_.theta_d(next), moving ? demonstration_.theta_dot_d(next) : JointVector::Zero());
  ++sample_;
  time_ += config_.tau;
  refresh_pose();
  camera_.capture(truth_);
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
  camera_.capture(truth_);
  return report;
}

void World::refresh_pose() {
  corners_ = model_.corners_in_world(drives_.positions());
  truth_ = model_.camera().project(corners_);
}

Vector3 World::point1_cartesian_error(std::size_t k) const {
  return corners_.col(0) - demonstration_.point1(k);
}

CornerMatrix World::cartesian_errors(std::size_t k) const { return corners_ - demonstration_.corners(k); }

}  // namespace ilc::sim
