// The true camera-robot model x = h(theta): joint angles -> flange pose ->
// cube-face corners -> image features, and its image Jacobian
// J(theta) = dh/dtheta (8 x 6), eq. (21) of the paper. The controllers never
// see this model; the simulation uses it to render images and to provide the
// rough prior knowledge of eq. (23).
#pragma once

#include "ilc/sim/arm_kinematics.hpp"
#include "ilc/sim/held_cube.hpp"
#include "ilc/sim/pinhole_camera.hpp"

namespace ilc::sim {

class ImageFeatureModel {
 public:
  ImageFeatureModel(ArmKinematics arm, HeldCube cube, PinholeCamera camera);

  const ArmKinematics& arm() const { return arm_; }
  const HeldCube& cube() const { return cube_; }
  const PinholeCamera& camera() const { return camera_; }

  CornerMatrix corners_in_world(const JointVector& theta) const;
  FeatureFrame features(const JointVector& theta) const;

  // Analytic Jacobian: for revolute joint j the corner velocity is
  // z_{j-1} x (p - o_{j-1}), mapped through the projection derivative
  // (f / Z) [1 0 -X/Z; 0 1 -Y/Z] R_cw. Throws std::domain_error if a corner is
  // not in front of the camera (the projection has no derivative there).
  ImageJacobian jacobian(const JointVector& theta) const;

  // Central finite differences with a fixed step [rad] (deterministic); used to
  // cross-check the analytic Jacobian. Throws std::invalid_argument for a
  // non-positive or non-finite step, std::domain_error as jacobian().
  ImageJacobian jacobian_central_difference(const JointVector& theta, double step) const;

 private:
  ArmKinematics arm_;
  HeldCube cube_;
  PinholeCamera camera_;
};

}  // namespace ilc::sim
