// Static pinhole camera (no lens distortion) that observes the cube face.
//
// Camera frame: z along the optical axis (forward), x to the right of the
// image, y down. Image coordinates are metres on the sensor plane:
// u = f X / Z, v = f Y / Z, origin at the principal point, which is the sensor
// centre. Pixel coordinates (for display) put (0, 0) at the top-left corner of
// the sensor and (width_px, height_px) at the bottom-right corner:
// px = width_px / 2 + u / pixel_pitch, py = height_px / 2 + v / pixel_pitch.
#pragma once

#include "ilc/sim/types.hpp"

namespace ilc::sim {

struct CameraParameters {
  // Extrinsics: where the camera is, the world point on its optical axis and
  // the world direction that appears "up" in the image.
  Vector3 position = Vector3(2.3625, 0.22125, 0.45);  // 1.68 m from look_at
  Vector3 look_at = Vector3(0.75, -0.165, 0.15);
  Vector3 up = Vector3(0.0, 0.0, 1.0);
  // Intrinsics: 16 mm lens on a 1/2" sensor, 640 x 480 pixels of 10 um.
  double focal_length = 0.016;  // [m]
  double pixel_pitch = 10e-6;   // [m / pixel], square pixels
  int width_px = 640;
  int height_px = 480;
};

// Closest camera distance camera_at_distance() accepts [m]: the 0.1 m cube
// moving some 0.4 m could not stay in a 16 mm camera's view closer than this.
inline constexpr double kMinCameraDistance = 0.3;

// The camera moved along its optical axis to `distance` metres from its
// look-at point: position = look_at + distance * unit(position - look_at);
// look_at, up and the intrinsics are kept. Throws std::invalid_argument for a
// distance that is not finite or not > kMinCameraDistance, and for
// position == look_at. (The built-in camera is used as it is, not through this
// function: a recomputed position could differ in the last bit.)
CameraParameters camera_at_distance(const CameraParameters& parameters, double distance);

// A second static camera placed around the scene of `first` (the world's
// optional camera 2, WorldConfig::camera2): first's intrinsics, look_at and
// up, at `distance_m` from look_at in the direction
//   (cos e cos(a0 + a), cos e sin(a0 + a), sin e)   (world frame, z vertical)
// where a0 = atan2(d_y, d_x) is the azimuth of first's viewing direction
// d = first.position - first.look_at (from the target toward the camera),
// a = azimuth_deg and e = elevation_deg. So: d is turned by azimuth_deg about
// the world vertical (+z) through look_at, counter-clockwise seen from above
// (right-handed about +z), and then set to elevation_deg above the horizontal
// plane through look_at. The elevation is absolute, not added to first's: the
// built-in camera 1 is at atan(0.3 / |d_xy|) = 10.26 degrees, so
// camera_from_view(first, 0, that, |d|) is first (to rounding). Throws
// std::invalid_argument naming the value for a non-finite argument, a distance
// not > kMinCameraDistance, an elevation outside (-90, 90) degrees (the optical
// axis would be vertical, parallel to up) or a first camera straight above or
// below its look_at (no horizontal direction to turn).
CameraParameters camera_from_view(const CameraParameters& first, double azimuth_deg, double elevation_deg,
                                  double distance_m);

// Features projected for one pose of the cube.
struct FeatureFrame {
  FeatureVector image = FeatureVector::Zero();  // [u1 v1 ... u4 v4] in metres; NaN for a point not in front
  Eigen::Matrix<double, kFeaturePoints, 1> depth = Eigen::Matrix<double, kFeaturePoints, 1>::Zero();  // Z [m]
  bool in_front = false;       // every point has depth > focal length
  bool inside_sensor = false;  // in_front and every point lies on the sensor
  // The points, taken in order 1-2-3-4, wind counter-clockwise about the
  // normal that points toward the camera: the cube face (corners ordered about
  // its outward normal, see held_cube.hpp) shows its front, not its back.
  bool facing_camera = false;
};

class PinholeCamera {
 public:
  // Throws std::invalid_argument for non-finite or non-positive intrinsics,
  // look_at == position, or an up vector parallel to the optical axis.
  explicit PinholeCamera(const CameraParameters& parameters);

  const CameraParameters& parameters() const { return parameters_; }

  // Rotation taking world-frame vectors to camera-frame vectors.
  const Eigen::Matrix3d& rotation_world_to_camera() const { return r_cw_; }
  Vector3 to_camera_frame(const Vector3& world_point) const;

  // Half sizes of the sensor [m] (the image coordinates run over +-these).
  double half_width() const;
  double half_height() const;

  // Projects the 4 world points (columns) to the feature vector.
  FeatureFrame project(const CornerMatrix& world_points) const;

  // True if every (u, v) pair lies on the sensor shrunk by margin_px on each side.
  bool inside_sensor(const FeatureVector& image, double margin_px = 0.0) const;

  // Metres on the sensor -> pixels (see the header comment) and back.
  FeatureVector to_pixels(const FeatureVector& image) const;
  FeatureVector from_pixels(const FeatureVector& pixels) const;

 private:
  CameraParameters parameters_;
  Eigen::Matrix3d r_cw_;
};

}  // namespace ilc::sim
