// Velocity-controlled joint drives.
//
// Each sample the controller sends one velocity set-point per joint, held
// constant (zero-order hold) for the sample duration. A drive:
//   1. clamps the set-point to +-velocity_limit;
//   2. moves its actual velocity toward the set-point, either instantly
//      (lag_time_constant = 0, acceleration_limit = inf: the ideal drive), at
//      most at acceleration_limit, and/or as a first-order lag
//      T dw/dt = (u - w), with |dw/dt| capped at acceleration_limit;
//   3. integrates the joint angle. Every case is integrated in closed form
//      (a constant-acceleration phase followed by an exponential or constant
//      phase), so there is no step-size error and results are deterministic;
//   4. stops hard at a joint limit: the angle is clamped and the velocity zeroed.
#pragma once

#include <array>
#include <limits>

#include "ilc/sim/arm_kinematics.hpp"
#include "ilc/sim/types.hpp"

namespace ilc::sim {

struct DriveParameters {
  JointVector velocity_limit = (JointVector() << 2.0, 2.0, 2.0, 3.0, 3.0, 3.0).finished();  // [rad/s]
  // [rad/s^2]; +infinity = no limit.
  JointVector acceleration_limit = JointVector::Constant(std::numeric_limits<double>::infinity());
  double lag_time_constant = 0.0;  // [s]; 0 = ideal (no lag)
};

// What happened to the set-points during one sample.
struct DriveStepReport {
  JointVector applied_setpoint = JointVector::Zero();  // set-point after the velocity clamp
  std::array<bool, kJoints> velocity_saturated{};      // set-point was clamped
  std::array<bool, kJoints> position_stopped{};        // joint ran into a limit and was stopped
  bool any_velocity_saturated() const;
  bool any_position_stopped() const;
};

class JointDrives {
 public:
  // Throws std::invalid_argument for velocity limits that are not finite and
  // > 0, acceleration limits that are not > 0 (infinity allowed) or a lag that
  // is not finite and >= 0.
  JointDrives(const DriveParameters& parameters, const JointLimits& limits);

  const DriveParameters& parameters() const { return parameters_; }

  // Puts the arm at rest at theta (throws std::invalid_argument if theta is
  // not finite or outside the joint limits; state unchanged then).
  void reset(const JointVector& theta);

  // The arm moved from outside (the teacher guiding it, world.hpp "Teaching"):
  // angles theta and rates omega as given. Throws std::invalid_argument as
  // reset() does, and for non-finite rates (state unchanged then).
  void follow(const JointVector& theta, const JointVector& omega);

  // Holds set-point u for dt seconds. Throws std::invalid_argument (state
  // unchanged) if u is not finite or dt is not finite and > 0.
  DriveStepReport step(const JointVector& u, double dt);

  const JointVector& positions() const { return theta_; }
  const JointVector& velocities() const { return omega_; }

 private:
  DriveParameters parameters_;
  JointLimits limits_;
  JointVector theta_ = JointVector::Zero();
  JointVector omega_ = JointVector::Zero();
};

}  // namespace ilc::sim
