#include "ilc/sim/arm_kinematics.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace ilc::sim {

ArmParameters puma560_parameters() {
  constexpr double pi = std::numbers::pi;
  constexpr double deg = pi / 180.0;
  ArmParameters p;
  p.links[0] = {0.0, 0.0, pi / 2.0};
  p.links[1] = {0.4318, 0.0, 0.0};
  p.links[2] = {0.0203, 0.15005, -pi / 2.0};
  p.links[3] = {0.0, 0.4318, pi / 2.0};
  p.links[4] = {0.0, 0.0, -pi / 2.0};
  p.links[5] = {0.0, 0.0, 0.0};
  p.limits.lower << -160.0 * deg, -45.0 * deg, -225.0 * deg, -110.0 * deg, -100.0 * deg, -266.0 * deg;
  p.limits.upper << 160.0 * deg, 225.0 * deg, 45.0 * deg, 170.0 * deg, 100.0 * deg, 266.0 * deg;
  return p;
}

ArmKinematics::ArmKinematics(const ArmParameters& parameters) : parameters_(parameters) {
  for (int i = 0; i < kJoints; ++i) {
    const DhLink& l = parameters_.links[static_cast<std::size_t>(i)];
    if (!std::isfinite(l.a) || !std::isfinite(l.d) || !std::isfinite(l.alpha)) {
      throw std::invalid_argument("arm: DH parameters of link " + std::to_string(i + 1) + " are not finite");
    }
    const double lo = parameters_.limits.lower(i);
    const double hi = parameters_.limits.upper(i);
    if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi)) {
      throw std::invalid_argument("arm: joint " + std::to_string(i + 1) +
                                  " limits must be finite with lower < upper (got " + std::to_string(lo) + ", " +
                                  std::to_string(hi) + ")");
    }
  }
}

Pose ArmKinematics::link_transform(int i, double theta) const {
  if (i < 0 || i >= kJoints) {
    throw std::out_of_range("arm: link index " + std::to_string(i) + " outside 0..5");
  }
  const DhLink& l = parameters_.links[static_cast<std::size_t>(i)];
  const double ct = std::cos(theta);
  const double st = std::sin(theta);
  const double ca = std::cos(l.alpha);
  const double sa = std::sin(l.alpha);
  // Rz(theta) Tz(d) Tx(a) Rx(alpha), written out so every run evaluates the
  // same expressions in the same order.
  Eigen::Matrix4d m;
  m << ct, -st * ca, st * sa, l.a * ct,  //
      st, ct * ca, -ct * sa, l.a * st,   //
      0.0, sa, ca, l.d,                  //
      0.0, 0.0, 0.0, 1.0;
  Pose t;
  t.matrix() = m;
  return t;
}

ArmFrames ArmKinematics::frames(const JointVector& theta) const {
  ArmFrames f;
  f[0] = Pose::Identity();
  for (int i = 0; i < kJoints; ++i) {
    const auto k = static_cast<std::size_t>(i);
    f[k + 1] = f[k] * link_transform(i, theta(i));
  }
  return f;
}

Pose ArmKinematics::flange_pose(const JointVector& theta) const { return frames(theta)[kJoints]; }

bool ArmKinematics::within_limits(const JointVector& theta) const {
  for (int i = 0; i < kJoints; ++i) {
    if (!(theta(i) >= parameters_.limits.lower(i) && theta(i) <= parameters_.limits.upper(i))) return false;
  }
  return true;
}

}  // namespace ilc::sim
