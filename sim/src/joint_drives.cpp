#include "ilc/sim/joint_drives.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ilc::sim {

namespace {

// Advances one joint by dt with set-point u (already clamped), acceleration
// cap a_max (may be +inf) and lag time constant lag (may be 0), exactly.
void advance_joint(double& theta, double& omega, double u, double dt, double a_max, double lag) {
  if (lag == 0.0 && std::isinf(a_max)) {
    omega = u;
    theta += u * dt;
    return;
  }
  double t_left = dt;
  // Gap below which the lag alone accelerates no faster than a_max.
  const double gap_free = (lag > 0.0) ? a_max * lag : 0.0;
  const double gap = u - omega;
  if (std::fabs(gap) > gap_free) {
    const double a = std::copysign(a_max, gap);
    const double t1 = std::min(t_left, (std::fabs(gap) - gap_free) / a_max);
    theta += omega * t1 + 0.5 * a * t1 * t1;
    omega += a * t1;
    t_left -= t1;
    if (t_left <= 0.0) return;
  }
  if (lag > 0.0) {
    const double decay = std::exp(-t_left / lag);
    const double rise = -std::expm1(-t_left / lag);  // 1 - decay, accurate for small t/lag
    const double d = omega - u;
    theta += u * t_left + d * lag * rise;
    omega = u + d * decay;
  } else {
    omega = u;  // the acceleration-limited ramp reached the set-point
    theta += u * t_left;
  }
}

}  // namespace

bool DriveStepReport::any_velocity_saturated() const {
  return std::any_of(velocity_saturated.begin(), velocity_saturated.end(), [](bool b) { return b; });
}
bool DriveStepReport::any_position_stopped() const {
  return std::any_of(position_stopped.begin(), position_stopped.end(), [](bool b) { return b; });
}

JointDrives::JointDrives(const DriveParameters& parameters, const JointLimits& limits)
    : parameters_(parameters), limits_(limits) {
  for (int j = 0; j < kJoints; ++j) {
    const std::string joint = "drives: joint " + std::to_string(j + 1);
    const double v = parameters_.velocity_limit(j);
    if (!std::isfinite(v) || !(v > 0.0)) throw std::invalid_argument(joint + " velocity_limit must be finite and > 0");
    const double a = parameters_.acceleration_limit(j);
    if (std::isnan(a) || !(a > 0.0)) {
      throw std::invalid_argument(joint + " acceleration_limit must be > 0 (use infinity for no limit)");
    }
    if (!(limits_.lower(j) < limits_.upper(j))) throw std::invalid_argument(joint + " limits need lower < upper");
  }
  if (!std::isfinite(parameters_.lag_time_constant) || parameters_.lag_time_constant < 0.0) {
    throw std::invalid_argument("drives: lag_time_constant must be finite and >= 0 (0 = no lag)");
  }
}

void JointDrives::reset(const JointVector& theta) {
  if (!theta.allFinite()) throw std::invalid_argument("drives: reset angles are not finite");
  for (int j = 0; j < kJoints; ++j) {
    if (theta(j) < limits_.lower(j) || theta(j) > limits_.upper(j)) {
      throw std::invalid_argument("drives: reset angle of joint " + std::to_string(j + 1) + " is outside its limits");
    }
  }
  theta_ = theta;
  omega_.setZero();
}

void JointDrives::follow(const JointVector& theta, const JointVector& omega) {
  if (!omega.allFinite()) throw std::invalid_argument("drives: followed rates are not finite");
  reset(theta);  // checks theta (state unchanged on error)
  omega_ = omega;
}

DriveStepReport JointDrives::step(const JointVector& u, double dt) {
  if (!u.allFinite()) throw std::invalid_argument("drives: velocity set-point is not finite");
  if (!std::isfinite(dt) || !(dt > 0.0)) throw std::invalid_argument("drives: hold time dt must be finite and > 0");
  DriveStepReport report;
  for (int j = 0; j < kJoints; ++j) {
    const auto k = static_cast<std::size_t>(j);
    const double vmax = parameters_.velocity_limit(j);
    const double uc = std::clamp(u(j), -vmax, vmax);
    report.applied_setpoint(j) = uc;
    report.velocity_saturated[k] = (uc != u(j));
    double theta = theta_(j);
    double omega = omega_(j);
    advance_joint(theta, omega, uc, dt, parameters_.acceleration_limit(j), parameters_.lag_time_constant);
    if (theta > limits_.upper(j)) {
      theta = limits_.upper(j);
      omega = 0.0;
      report.position_stopped[k] = true;
    } else if (theta < limits_.lower(j)) {
      theta = limits_.lower(j);
      omega = 0.0;
      report.position_stopped[k] = true;
    }
    theta_(j) = theta;
    omega_(j) = omega;
  }
  return report;
}

}  // namespace ilc::sim
