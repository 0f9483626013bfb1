// Key figures of the simulated experiment, measured and checked against the
// scale the paper's example implies: eps_M = 3e-4 (8-vector image error norm,
// metres on the sensor) ~ 10-40 mm of Cartesian error, eps_D = 3e-5 ~ 1-4 mm.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cstdio>

#include "ilc/sim/world.hpp"

using namespace ilc::sim;  // the simulator's own names, as its code uses them

namespace {

class ScenarioFigures : public ::testing::Test {
 protected:
  World world_{WorldConfig{}};
  const Demonstration& demo() const { return world_.demonstration(); }
  const PinholeCamera& camera() const { return world_.model().camera(); }
};

TEST_F(ScenarioFigures, ImageAndCartesianExtent) {
  FeatureVector lo = demo().x_d(0);
  FeatureVector hi = lo;
  Vector3 plo = demo().point1(0);
  Vector3 phi = plo;
  double zmin = 1e9;
  double zmax = 0.0;
  for (std::size_t k = 0; k < demo().samples(); ++k) {
    lo = lo.cwiseMin(demo().x_d(k));
    hi = hi.cwiseMax(demo().x_d(k));
    plo = plo.cwiseMin(demo().point1(k));
    phi = phi.cwiseMax(demo().point1(k));
    for (int i = 0; i < kFeaturePoints; ++i) {
      const double z = camera().to_camera_frame(demo().corners(k).col(i)).z();
      zmin = std::min(zmin, z);
      zmax = std::max(zmax, z);
    }
  }
  const FeatureVector range = hi - lo;
  std::printf("[ measured ] feature extent u,v per point [mm on sensor]:");
  for (int i = 0; i < kFeatures; ++i) std::printf(" %.2f", 1e3 * range(i));
  std::printf("\n[ measured ] feature extent [px]:");
  for (int i = 0; i < kFeatures; ++i) std::printf(" %.0f", range(i) / camera().parameters().pixel_pitch);
  const FeatureVector plo_px = camera().to_pixels(lo);
  const FeatureVector phi_px = camera().to_pixels(hi);
  double umin = 1e9, umax = -1e9, vmin = 1e9, vmax = -1e9;
  for (int i = 0; i < kFeaturePoints; ++i) {
    umin = std::min(umin, plo_px(2 * i));
    umax = std::max(umax, phi_px(2 * i));
    vmin = std::min(vmin, plo_px(2 * i + 1));
    vmax = std::max(vmax, phi_px(2 * i + 1));
  }
  std::printf("\n[ measured ] all features within u [%.0f, %.0f] px, v [%.0f, %.0f] px of 640 x 480; depth %.3f..%.3f m\n",
              umin, umax, vmin, vmax, zmin, zmax);
  std::printf("[ measured ] cube point 1 extent x %.0f mm, y %.0f mm, z %.0f mm\n", 1e3 * (phi - plo).x(),
              1e3 * (phi - plo).y(), 1e3 * (phi - plo).z());
  EXPECT_GT(range.maxCoeff(), 2e-3);  // several mm on the sensor
  EXPECT_GT((phi - plo).maxCoeff(), 0.3);
  EXPECT_GT(zmin, 1.5);  // the camera stands about 1.7 m from the motion
  EXPECT_LT(zmax, 2.0);
}

TEST_F(ScenarioFigures, ImageErrorToCartesianErrorScale) {
  // Sensitivity of the 8-vector to a pure translation of the cube at sample 0.
  Eigen::Matrix<double, kFeatures, 3> jt;
  const double h = 1e-6;
  for (int a = 0; a < 3; ++a) {
    CornerMatrix p = demo().corners(0);
    CornerMatrix m = demo().corners(0);
    p.row(a).array() += h;
    m.row(a).array() -= h;
    jt.col(a) = (camera().project(p).image - camera().project(m).image) / (2.0 * h);
  }
  const Eigen::Vector3d s = Eigen::JacobiSVD<Eigen::Matrix<double, kFeatures, 3>>(jt).singularValues();
  const double in_plane_m = 3e-4 / s(1);
  const double in_plane_d = 3e-5 / s(1);
  std::printf("[ measured ] translation sensitivity at k=0: %.4g, %.4g (in image plane), %.4g (depth) m/m\n", s(0),
              s(1), s(2));
  std::printf("[ measured ] |e| = 3e-4 <-> %.1f mm in-plane (%.0f mm along depth); |e| = 3e-5 <-> %.2f mm in-plane "
              "(%.0f mm along depth)\n",
              1e3 * in_plane_m, 1e3 * 3e-4 / s(2), 1e3 * in_plane_d, 1e3 * 3e-5 / s(2));
  EXPECT_GT(in_plane_m, 0.010);
  EXPECT_LT(in_plane_m, 0.040);
  EXPECT_GT(in_plane_d, 0.001);
  EXPECT_LT(in_plane_d, 0.004);
}

TEST_F(ScenarioFigures, JacobianMagnitudeAndPriorKnowledge) {
  double max_abs = 0.0;
  double mean_abs = 0.0;
  double cond_min = 1e300;
  double cond_max = 0.0;
  double worst_eig = 1e300;
  for (std::size_t k = 0; k < demo().samples(); ++k) {
    const ImageJacobian& j = demo().jacobian(k);
    max_abs = std::max(max_abs, j.cwiseAbs().maxCoeff());
    mean_abs += j.cwiseAbs().mean();
    const auto sv = Eigen::JacobiSVD<ImageJacobian>(j).singularValues();
    cond_min = std::min(cond_min, sv(0) / sv(kJoints - 1));
    cond_max = std::max(cond_max, sv(0) / sv(kJoints - 1));
    // With the prior lower bound J_min as the model, image feedback
    // u = J_min^+ K e gives e' = -J J_min^+ K e; it converges locally iff the
    // eigenvalues of J_min^+ J have positive real parts.
    const Eigen::Matrix<double, kJoints, kFeatures> pinv =
        demo().jacobian_min(k).completeOrthogonalDecomposition().pseudoInverse();
    const Eigen::Matrix<double, kJoints, kJoints> m = pinv * j;
    const auto eig = Eigen::EigenSolver<Eigen::Matrix<double, kJoints, kJoints>>(m).eigenvalues();
    for (int i = 0; i < kJoints; ++i) worst_eig = std::min(worst_eig, eig(i).real());
  }
  mean_abs /= static_cast<double>(demo().samples());
  const auto sv0 = Eigen::JacobiSVD<ImageJacobian>(demo().jacobian(0)).singularValues();
  std::printf("[ measured ] image Jacobian: max |J_ij| %.4g m/rad, mean |J_ij| %.4g m/rad; singular values at k=0:",
              max_abs, mean_abs);
  for (int i = 0; i < kJoints; ++i) std::printf(" %.3g", sv0(i));
  std::printf("; condition number %.0f..%.0f along the demonstration\n", cond_min, cond_max);
  std::printf("[ measured ] min real eigenvalue of J_min^+ J along the demonstration: %.4f (> 0: J_min feedback is "
              "locally stable)\n",
              worst_eig);
  EXPECT_GT(max_abs, 1e-3);
  EXPECT_LT(max_abs, 2e-2);
  EXPECT_LT(cond_max, 5e3);
  EXPECT_GT(worst_eig, 0.0);
}

TEST_F(ScenarioFigures, JointSpeedMaxima) {
  JointVector vmax = JointVector::Zero();
  for (std::size_t k = 0; k < demo().samples(); ++k) vmax = vmax.cwiseMax(demo().theta_dot_d(k).cwiseAbs());
  std::printf("[ measured ] teacher joint speed maxima [rad/s]:");
  for (int j = 0; j < kJoints; ++j) std::printf(" %.3f", vmax(j));
  std::printf("\n");
  EXPECT_LT(vmax.maxCoeff(), 1.5);
  EXPECT_TRUE((vmax.array() <= world_.config().drives.velocity_limit.array()).all());
}

}  // namespace
