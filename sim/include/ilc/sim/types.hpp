// Fixed-size Eigen types shared by the simulated world.
//
// The visual-servoing example has m = 6 joints and n = 8 image coordinates
// (4 cube corners x (u, v)); fixing the sizes at compile time catches a wrong
// vector length at the call site instead of at run time.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ilc::sim {

inline constexpr int kJoints = 6;      // m: joint velocities in, joint angles of the arm
inline constexpr int kFeaturePoints = 4;  // cube-face corners seen by the camera
inline constexpr int kFeatures = 2 * kFeaturePoints;  // n: [u1 v1 u2 v2 u3 v3 u4 v4]

using JointVector = Eigen::Matrix<double, kJoints, 1>;
using FeatureVector = Eigen::Matrix<double, kFeatures, 1>;
using ImageJacobian = Eigen::Matrix<double, kFeatures, kJoints>;
// Columns are the 4 corner points (point 1 .. point 4), rows x, y, z.
using CornerMatrix = Eigen::Matrix<double, 3, kFeaturePoints>;
using Vector3 = Eigen::Vector3d;
using Pose = Eigen::Isometry3d;

}  // namespace ilc::sim
