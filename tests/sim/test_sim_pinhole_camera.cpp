// Pinhole projection against hand-computed points.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "ilc/sim/pinhole_camera.hpp"

using namespace ilc::sim;  // the simulator's own names, as its code uses them

namespace {

// A camera whose frame equals the world frame: at the origin, looking along
// +z, image "up" = world -y (so image y = world +y, down).
CameraParameters aligned_camera() {
  CameraParameters p;
  p.position = Vector3(0.0, 0.0, 0.0);
  p.look_at = Vector3(0.0, 0.0, 1.0);
  p.up = Vector3(0.0, -1.0, 0.0);
  return p;
}

CornerMatrix square_at(double x, double y, double z, double h) {
  CornerMatrix c;
  c.col(0) = Vector3(x + h, y + h, z);
  c.col(1) = Vector3(x - h, y + h, z);
  c.col(2) = Vector3(x - h, y - h, z);
  c.col(3) = Vector3(x + h, y - h, z);
  return c;
}

TEST(PinholeCamera, AlignedFrameIsIdentity) {
  const PinholeCamera cam(aligned_camera());
  EXPECT_LT((cam.rotation_world_to_camera() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(PinholeCamera, ProjectsHandComputedPoint) {
  const PinholeCamera cam(aligned_camera());
  CornerMatrix c = square_at(0.0, 0.0, 2.0, 0.0);
  c.col(0) = Vector3(0.1, -0.05, 2.0);  // u = 0.016 * 0.1 / 2 = 8e-4, v = 0.016 * -0.05 / 2 = -4e-4
  const FeatureFrame f = cam.project(c);
  EXPECT_TRUE(f.in_front);
  EXPECT_TRUE(f.inside_sensor);
  EXPECT_NEAR(f.image(0), 8e-4, 1e-18);
  EXPECT_NEAR(f.image(1), -4e-4, 1e-18);
  EXPECT_DOUBLE_EQ(f.depth(0), 2.0);
  // 10 um pixels, principal point at the sensor centre (320, 240).
  const FeatureVector px = cam.to_pixels(f.image);
  EXPECT_NEAR(px(0), 400.0, 1e-9);
  EXPECT_NEAR(px(1), 200.0, 1e-9);
  EXPECT_NEAR(px(2), 320.0, 1e-9);  // point on the optical axis
  EXPECT_NEAR(px(3), 240.0, 1e-9);
  EXPECT_LT((cam.from_pixels(px) - f.image).cwiseAbs().maxCoeff(), 1e-18);
}

TEST(PinholeCamera, DefaultCameraLooksAlongItsAxis) {
  const PinholeCamera cam{CameraParameters{}};
  const CameraParameters& p = cam.parameters();
  EXPECT_DOUBLE_EQ(p.focal_length, 0.016);
  // A point on the optical axis projects to the principal point; one 0.1 m
  // to the camera's right at depth Z projects to u = f 0.1 / Z.
  const Vector3 axis = (p.look_at - p.position).normalized();
  const Vector3 right = cam.rotation_world_to_camera().row(0).transpose();
  const double z = (p.look_at - p.position).norm();
  CornerMatrix c;
  c.col(0) = p.look_at;
  c.col(1) = p.look_at + 0.1 * right;
  c.col(2) = p.position + 3.0 * axis;
  c.col(3) = p.look_at;
  const FeatureFrame f = cam.project(c);
  EXPECT_NEAR(f.image(0), 0.0, 1e-15);
  EXPECT_NEAR(f.image(1), 0.0, 1e-15);
  EXPECT_NEAR(f.image(2), 0.016 * 0.1 / z, 1e-15);
  EXPECT_NEAR(f.image(3), 0.0, 1e-15);
  // Image "up" (-y) must have a positive world z component.
  EXPECT_LT(cam.rotation_world_to_camera()(1, 2), 0.0);
  // The sensor: 6.4 x 4.8 mm.
  EXPECT_DOUBLE_EQ(cam.half_width(), 3.2e-3);
  EXPECT_DOUBLE_EQ(cam.half_height(), 2.4e-3);
}

TEST(PinholeCamera, TellsFrontFromBackOfTheFace) {
  const PinholeCamera cam(aligned_camera());
  // square_at orders the corners counter-clockwise about world +z, i.e. its
  // outward normal points away from the camera at the origin: the back is seen.
  EXPECT_FALSE(cam.project(square_at(0.0, 0.0, 2.0, 0.05)).facing_camera);
  CornerMatrix c = square_at(0.0, 0.0, 2.0, 0.05);
  c.col(1).swap(c.col(3));  // clockwise about +z: outward normal toward the camera
  EXPECT_TRUE(cam.project(c).facing_camera);
}

TEST(PinholeCamera, ReportsPointsOffSensorAndBehind) {
  const PinholeCamera cam(aligned_camera());
  // u = 0.016 * 0.5 / 2 = 4 mm > 3.2 mm half width.
  FeatureFrame f = cam.project(square_at(0.5, 0.0, 2.0, 0.01));
  EXPECT_TRUE(f.in_front);
  EXPECT_FALSE(f.inside_sensor);
  f = cam.project(square_at(0.0, 0.0, -1.0, 0.01));
  EXPECT_FALSE(f.in_front);
  EXPECT_FALSE(f.inside_sensor);
  EXPECT_TRUE(std::isnan(f.image(0)));
  // Margin: a point 5 px inside the edge is inside with margin 4 px, outside with 6 px.
  FeatureVector x = FeatureVector::Zero();
  x(0) = 3.2e-3 - 5e-5;
  EXPECT_TRUE(cam.inside_sensor(x, 4.0));
  EXPECT_FALSE(cam.inside_sensor(x, 6.0));
  x(5) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(cam.inside_sensor(x));
}

TEST(PinholeCamera, RejectsBadParameters) {
  CameraParameters p;
  p.focal_length = 0.0;
  EXPECT_THROW(PinholeCamera{p}, std::invalid_argument);
  p = CameraParameters{};
  p.pixel_pitch = -1e-5;
  EXPECT_THROW(PinholeCamera{p}, std::invalid_argument);
  p = CameraParameters{};
  p.width_px = 0;
  EXPECT_THROW(PinholeCamera{p}, std::invalid_argument);
  p = CameraParameters{};
  p.look_at = p.position;
  EXPECT_THROW(PinholeCamera{p}, std::invalid_argument);
  p = CameraParameters{};
  p.up = p.look_at - p.position;  // parallel to the optical axis
  EXPECT_THROW(PinholeCamera{p}, std::invalid_argument);
  p = CameraParameters{};
  p.position.y() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(PinholeCamera{p}, std::invalid_argument);
}

TEST(PinholeCamera, MovesAlongItsOpticalAxis) {
  const CameraParameters p;
  const double built_in = (p.position - p.look_at).norm();
  EXPECT_NEAR(built_in, 1.685, 1e-3);
  for (double distance : {0.9, 1.2, 2.25, 4.0}) {
    const CameraParameters q = camera_at_distance(p, distance);
    EXPECT_NEAR((q.position - q.look_at).norm(), distance, 1e-12);
    EXPECT_LT(((q.position - q.look_at).normalized() - (p.position - p.look_at).normalized()).norm(), 1e-15);
    EXPECT_EQ(q.look_at, p.look_at);
    EXPECT_EQ(q.up, p.up);
    EXPECT_EQ(q.focal_length, p.focal_length);
    EXPECT_EQ(q.pixel_pitch, p.pixel_pitch);
    // The look-at point stays at the image centre.
    CornerMatrix pts;
    for (int i = 0; i < kFeaturePoints; ++i) pts.col(i) = q.look_at;
    EXPECT_LT(PinholeCamera(q).project(pts).image.cwiseAbs().maxCoeff(), 1e-15);
  }
  for (double bad : {0.0, 0.3, -1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    EXPECT_THROW(camera_at_distance(p, bad), std::invalid_argument) << bad;
  }
  CameraParameters degenerate = p;
  degenerate.look_at = degenerate.position;
  EXPECT_THROW(camera_at_distance(degenerate, 1.0), std::invalid_argument);
}

}  // namespace
