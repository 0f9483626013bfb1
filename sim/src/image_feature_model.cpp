#include "ilc/sim/image_feature_model.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace ilc::sim {

ImageFeatureModel::ImageFeatureModel(ArmKinematics arm, HeldCube cube, PinholeCamera camera)
    : arm_(std::move(arm)), cube_(std::move(cube)), camera_(std::move(camera)) {}

CornerMatrix ImageFeatureModel::corners_in_world(const JointVector& theta) const {
  return cube_.corners_in_world(arm_.flange_pose(theta));
}

FeatureFrame ImageFeatureModel::features(const JointVector& theta) const {
  return camera_.project(corners_in_world(theta));
}

ImageJacobian ImageFeatureModel::jacobian(const JointVector& theta) const {
  const ArmFrames frames = arm_.frames(theta);
  const CornerMatrix corners = cube_.corners_in_world(frames[kJoints]);
  const Eigen::Matrix3d& r_cw = camera_.rotation_world_to_camera();
  const double focal = camera_.parameters().focal_length;
  ImageJacobian jac;
  for (int i = 0; i < kFeaturePoints; ++i) {
    const Vector3 p = corners.col(i);
    const Vector3 pc = camera_.to_camera_frame(p);
    if (!(pc.z() > focal)) {
      throw std::domain_error("image Jacobian: feature point not in front of the camera");
    }
    const double inv_z = 1.0 / pc.z();
    Eigen::Matrix<double, 2, 3> dproj;
    dproj << focal * inv_z, 0.0, -focal * pc.x() * inv_z * inv_z,  //
        0.0, focal * inv_z, -focal * pc.y() * inv_z * inv_z;
    const Eigen::Matrix<double, 2, 3> dimage_dworld = dproj * r_cw;
    for (int j = 0; j < kJoints; ++j) {
      const Pose& f = frames[static_cast<std::size_t>(j)];  // frame j-1 in 1-based numbering
      const Vector3 axis = f.linear().col(2);
      const Vector3 velocity = axis.cross(p - f.translation());
      jac.block<2, 1>(2 * i, j) = dimage_dworld * velocity;
    }
  }
  return jac;
}

ImageJacobian ImageFeatureModel::jacobian_central_difference(const JointVector& theta, double step) const {
  if (!std::isfinite(step) || !(step > 0.0)) {
    throw std::invalid_argument("image Jacobian: finite-difference step must be finite and > 0");
  }
  ImageJacobian jac;
  for (int j = 0; j < kJoints; ++j) {
    JointVector plus = theta;
    JointVector minus = theta;
    plus(j) += step;
    minus(j) -= step;
    const FeatureFrame fp = features(plus);
    const FeatureFrame fm = features(minus);
    if (!fp.in_front || !fm.in_front) {
      throw std::domain_error("image Jacobian: feature point not in front of the camera");
    }
    // Divide by the step actually taken (theta +- step is rounded).
    jac.col(j) = (fp.image - fm.image) / (plus(j) - minus(j));
  }
  return jac;
}

}  // namespace ilc::sim
