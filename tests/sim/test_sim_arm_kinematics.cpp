// Forward kinematics of the PUMA 560 (standard DH) against known poses.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "ilc/sim/arm_kinematics.hpp"
#include "ilc/sim/held_cube.hpp"

using namespace ilc::sim;  // the simulator's own names, as its code uses them

namespace {

constexpr double pi = std::numbers::pi;

void expect_pose(const Pose& t, const Eigen::Matrix3d& r, const Vector3& p, double tol = 1e-12) {
  EXPECT_LT((t.linear() - r).cwiseAbs().maxCoeff(), tol)
      << "rotation\n" << t.linear() << "\nexpected\n" << r;
  EXPECT_LT((t.translation() - p).cwiseAbs().maxCoeff(), tol) << "position " << t.translation().transpose()
                                                               << " expected " << p.transpose();
}

TEST(ArmKinematics, ZeroPoseMatchesDhTable) {
  // Corke's qz: upper arm along x (a2), elbow offset a3, forearm d4 up, the
  // shoulder offset d3 along -y (Robotics Toolbox: fkine(qz) = [I, (0.4521, -0.15005, 0.4318)]).
  const ArmKinematics arm(puma560_parameters());
  expect_pose(arm.flange_pose(JointVector::Zero()), Eigen::Matrix3d::Identity(), Vector3(0.4521, -0.15005, 0.4318));
}

TEST(ArmKinematics, ReadyPosePointsStraightUp) {
  // Corke's qr = [0 pi/2 -pi/2 0 0 0]: upper arm vertical, forearm vertical,
  // flange at (a3, -d3, a2 + d4) with the identity orientation.
  const ArmKinematics arm(puma560_parameters());
  JointVector q;
  q << 0, pi / 2, -pi / 2, 0, 0, 0;
  expect_pose(arm.flange_pose(q), Eigen::Matrix3d::Identity(), Vector3(0.0203, -0.15005, 0.8636));
}

TEST(ArmKinematics, StretchPoseHandDerived) {
  // qs = [0 0 -pi/2 0 0 0]: forearm continues the upper arm along x, so the
  // wrist is at a2 + d4 = 0.8636 forward; the elbow offset a3 now points down
  // and the flange z axis points forward (+x), its x axis down.
  const ArmKinematics arm(puma560_parameters());
  JointVector q;
  q << 0, 0, -pi / 2, 0, 0, 0;
  Eigen::Matrix3d r;
  r << 0, 0, 1, 0, 1, 0, -1, 0, 0;
  expect_pose(arm.flange_pose(q), r, Vector3(0.8636, -0.15005, -0.0203));
}

TEST(ArmKinematics, WaistRotatesWholeArmAboutBaseZ) {
  const ArmKinematics arm(puma560_parameters());
  JointVector q;
  q << 0.0, 0.7, -2.9, 0.4, 0.8, -0.3;
  const Pose t0 = arm.flange_pose(q);
  q(0) = 0.6;
  const Pose t1 = arm.flange_pose(q);
  const Eigen::Matrix3d rz = Eigen::AngleAxisd(0.6, Vector3::UnitZ()).toRotationMatrix();
  EXPECT_LT((t1.linear() - rz * t0.linear()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((t1.translation() - rz * t0.translation()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(ArmKinematics, FramesChainLinkTransforms) {
  const ArmKinematics arm(puma560_parameters());
  JointVector q;
  q << 0.1, 0.9, -3.0, 0.2, 0.5, 0.3;
  const ArmFrames f = arm.frames(q);
  EXPECT_TRUE(f[0].matrix().isIdentity(0.0));
  for (int i = 0; i < kJoints; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Pose expect = f[k] * arm.link_transform(i, q(i));
    EXPECT_LT((f[k + 1].matrix() - expect.matrix()).cwiseAbs().maxCoeff(), 1e-15);
    // Rotations stay orthonormal.
    EXPECT_LT((f[k + 1].linear() * f[k + 1].linear().transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-14);
  }
  EXPECT_THROW(static_cast<void>(arm.link_transform(6, 0.0)), std::out_of_range);
}

TEST(ArmKinematics, JointLimits) {
  const ArmKinematics arm(puma560_parameters());
  EXPECT_TRUE(arm.within_limits(JointVector::Zero()));
  JointVector q = JointVector::Zero();
  q(1) = -50.0 * pi / 180.0;  // joint 2 lower limit is -45 deg
  EXPECT_FALSE(arm.within_limits(q));
  q(1) = 0.0;
  q(2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(arm.within_limits(q));
}

TEST(ArmKinematics, RejectsBadParameters) {
  ArmParameters p = puma560_parameters();
  p.links[2].d = std::numeric_limits<double>::infinity();
  EXPECT_THROW(ArmKinematics{p}, std::invalid_argument);
  p = puma560_parameters();
  p.limits.lower(3) = p.limits.upper(3);
  EXPECT_THROW(ArmKinematics{p}, std::invalid_argument);
}

TEST(HeldCube, CornersOfTheFeatureFace) {
  CubeParameters c;
  c.edge = 0.1;
  c.centre_in_flange = Vector3(0.0, 0.0, 0.15);
  const HeldCube cube(c);
  const CornerMatrix& k = cube.corners_in_flange();
  // Face at z = 0.15 + 0.05; corners counter-clockwise about +z starting at (+h, +h).
  EXPECT_EQ(k.col(0), Vector3(0.05, 0.05, 0.2));
  EXPECT_EQ(k.col(1), Vector3(-0.05, 0.05, 0.2));
  EXPECT_EQ(k.col(2), Vector3(-0.05, -0.05, 0.2));
  EXPECT_EQ(k.col(3), Vector3(0.05, -0.05, 0.2));
  Pose t = Pose::Identity();
  t.translate(Vector3(1.0, 2.0, 3.0));
  EXPECT_EQ(cube.corners_in_world(t).col(2), Vector3(0.95, 1.95, 3.2));
  c.edge = 0.0;
  EXPECT_THROW(HeldCube{c}, std::invalid_argument);
  c.edge = 0.1;
  c.centre_in_flange.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(HeldCube{c}, std::invalid_argument);
}

}  // namespace
