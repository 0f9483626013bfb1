// The analytic image Jacobian against central finite differences, and the
// prior-knowledge bounds of eq. (23).
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

#include "ilc/sim/image_feature_model.hpp"
#include "ilc/sim/jacobian_bounds.hpp"
#include "ilc/sim/world_config.hpp"

using namespace ilc::sim;  // the simulator's own names, as its code uses them

namespace {

ImageFeatureModel default_model() {
  const WorldConfig c;
  return ImageFeatureModel(ArmKinematics(c.arm), HeldCube(c.cube), PinholeCamera(c.camera));
}

TEST(ImageJacobian, AnalyticMatchesCentralDifferences) {
  const ImageFeatureModel model = default_model();
  const JointVector start = demonstration_preset(DemonstrationPreset::kSweepAndLift).start_joints;
  JointVector offsets[3];
  offsets[0] = JointVector::Zero();
  offsets[1] << 0.2, -0.1, 0.15, 0.3, -0.2, 0.5;
  offsets[2] << -0.3, 0.2, -0.1, -0.4, 0.25, -1.0;
  for (const JointVector& off : offsets) {
    const JointVector q = start + off;
    const ImageJacobian ja = model.jacobian(q);
    const double scale = ja.cwiseAbs().maxCoeff();
    for (double step : {1e-5, 1e-6}) {
      const ImageJacobian jf = model.jacobian_central_difference(q, step);
      const double err = (ja - jf).cwiseAbs().maxCoeff();
      EXPECT_LT(err, 1e-7 * scale) << "step " << step << " max |J| " << scale;
    }
  }
}

TEST(ImageJacobian, PredictsSmallMotion) {
  // x(q + dq) - x(q) ~ J dq to second order.
  const ImageFeatureModel model = default_model();
  const JointVector q = demonstration_preset(DemonstrationPreset::kSweepAndLift).start_joints;
  JointVector dq;
  dq << 1e-4, -2e-4, 1.5e-4, 3e-4, -1e-4, 2e-4;
  const FeatureVector dx = model.features(q + dq).image - model.features(q).image;
  const FeatureVector lin = model.jacobian(q) * dq;
  EXPECT_LT((dx - lin).norm(), 1e-3 * lin.norm());
}

TEST(ImageJacobian, RejectsBadStepAndPointsBehindCamera) {
  const ImageFeatureModel model = default_model();
  const JointVector q = demonstration_preset(DemonstrationPreset::kSweepAndLift).start_joints;
  EXPECT_THROW(static_cast<void>(model.jacobian_central_difference(q, 0.0)), std::invalid_argument);
  EXPECT_THROW(static_cast<void>(model.jacobian_central_difference(q, std::numeric_limits<double>::quiet_NaN())),
               std::invalid_argument);
  // A camera turned away from the robot: the cube is behind it.
  const WorldConfig c;
  CameraParameters away = c.camera;
  away.look_at = away.position + (away.position - c.camera.look_at);
  const ImageFeatureModel turned(ArmKinematics(c.arm), HeldCube(c.cube), PinholeCamera(away));
  ASSERT_FALSE(turned.features(q).in_front);
  EXPECT_THROW(static_cast<void>(turned.jacobian(q)), std::domain_error);
  EXPECT_THROW(static_cast<void>(turned.jacobian_central_difference(q, 1e-6)), std::domain_error);
}

TEST(JacobianBounds, FiftyPercentAroundTheTrueValue) {
  ImageJacobian j = ImageJacobian::Zero();
  j(0, 0) = 2.0;
  j(1, 1) = -4.0;
  j(7, 5) = 1e-3;
  const JacobianBounds b = jacobian_bounds(j, 0.5);
  EXPECT_DOUBLE_EQ(b.lower(0, 0), 1.0);
  EXPECT_DOUBLE_EQ(b.upper(0, 0), 3.0);
  EXPECT_DOUBLE_EQ(b.lower(1, 1), -6.0);
  EXPECT_DOUBLE_EQ(b.upper(1, 1), -2.0);
  EXPECT_DOUBLE_EQ(b.lower(7, 5), 0.5e-3);
  EXPECT_DOUBLE_EQ(b.upper(2, 3), 0.0);
  // Bounds never straddle zero for fraction < 1: signs are known.
  EXPECT_TRUE(((b.lower.array() * b.upper.array()) >= 0.0).all());
  EXPECT_THROW(static_cast<void>(jacobian_bounds(j, 1.0)), std::invalid_argument);
  EXPECT_THROW(static_cast<void>(jacobian_bounds(j, -0.1)), std::invalid_argument);
  j(3, 3) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(static_cast<void>(jacobian_bounds(j, 0.5)), std::invalid_argument);
}

}  // namespace
