// Forward kinematics of a 6-joint revolute arm described by standard
// (distal) Denavit-Hartenberg parameters.
//
// Link i transforms frame i-1 to frame i as Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i).
// Frame 0 is the robot base and is also the world frame of the simulation
// (z up). Frame 6 is the flange; the held cube is attached to it (held_cube.hpp).
#pragma once

#include <array>

#include "ilc/sim/types.hpp"

namespace ilc::sim {

struct DhLink {
  double a = 0.0;      // link length [m]
  double d = 0.0;      // link offset [m]
  double alpha = 0.0;  // link twist [rad]
};

struct JointLimits {
  JointVector lower = JointVector::Constant(-3.14159);
  JointVector upper = JointVector::Constant(3.14159);
};

struct ArmParameters {
  std::array<DhLink, kJoints> links{};
  JointLimits limits{};
};

// PUMA 560 in standard DH form (Corke, Robotics Toolbox mdl_puma560): a, d, alpha
// as in the toolbox, base at the shoulder (no pedestal offset), joint limits
// [-160 160], [-45 225], [-225 45], [-110 170], [-100 100], [-266 266] degrees.
ArmParameters puma560_parameters();

// Poses of all frames for one joint configuration: frames[0] is the base
// (identity), frames[i] is frame i expressed in the base frame, frames[6] the flange.
using ArmFrames = std::array<Pose, kJoints + 1>;

class ArmKinematics {
 public:
  // Throws std::invalid_argument if a parameter is not finite or a lower
  // joint limit is not below the upper one.
  explicit ArmKinematics(const ArmParameters& parameters);

  const ArmParameters& parameters() const { return parameters_; }

  // Transform of link i (0-based) from frame i to frame i+1 for angle theta_i.
  Pose link_transform(int i, double theta) const;

  ArmFrames frames(const JointVector& theta) const;
  Pose flange_pose(const JointVector& theta) const;

  bool within_limits(const JointVector& theta) const;

 private:
  ArmParameters parameters_;
};

}  // namespace ilc::sim
