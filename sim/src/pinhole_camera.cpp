#include "ilc/sim/pinhole_camera.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <cstdio>

namespace ilc::sim {

CameraParameters camera_at_distance(const CameraParameters& parameters, double distance) {
  if (!std::isfinite(distance) || !(distance > kMinCameraDistance)) {
    char b[96];
    std::snprintf(b, sizeof b, "camera: distance from look_at must be finite and > %g m", kMinCameraDistance);
    throw std::invalid_argument(b);
  }
  const Vector3 away = parameters.position - parameters.look_at;
  if (!away.allFinite() || !(away.norm() > 1e-9)) {
    throw std::invalid_argument("camera: look_at must differ from position (no optical axis to move along)");
  }
  CameraParameters moved = parameters;
  moved.position = parameters.look_at + distance * away.normalized();
  return moved;
}

namespace {

[[noreturn]] void bad_view(const char* what, double value) {
  char b[160];
  std::snprintf(b, sizeof b, "camera_from_view: %s = %.10g %s", what, value,
                std::isfinite(value) ? "is out of range" : "is not finite");
  throw std::invalid_argument(b);
}

}  // namespace

CameraParameters camera_from_view(const CameraParameters& first, double azimuth_deg, double elevation_deg,
                                  double distance_m) {
  if (!std::isfinite(azimuth_deg)) bad_view("azimuth_deg", azimuth_deg);
  if (!std::isfinite(elevation_deg)) bad_view("elevation_deg", elevation_deg);
  if (!(elevation_deg > -90.0 && elevation_deg < 90.0)) {
    char b[160];
    std::snprintf(b, sizeof b, "camera_from_view: elevation_deg = %.10g must lie in (-90, 90) degrees", elevation_deg);
    throw std::invalid_argument(b);
  }
  if (!std::isfinite(distance_m)) bad_view("distance_m", distance_m);
  if (!(distance_m > kMinCameraDistance)) {
    char b[160];
    std::snprintf(b, sizeof b, "camera_from_view: distance_m = %.10g must be > %g m", distance_m, kMinCameraDistance);
    throw std::invalid_argument(b);
  }
  const Vector3 away = first.position - first.look_at;
  if (!away.allFinite() || !first.look_at.allFinite()) {
    throw std::invalid_argument("camera_from_view: the first camera's position and look_at must be finite");
  }
  const double horizontal = std::hypot(away.x(), away.y());
  if (!(horizontal > 1e-9 * away.norm()) || !(horizontal > 0.0)) {
    throw std::invalid_argument(
        "camera_from_view: the first camera is straight above or below its look_at (no azimuth to turn from)");
  }
  constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;
  const double azimuth = std::atan2(away.y(), away.x()) + azimuth_deg * kRadPerDeg;
  const double elevation = elevation_deg * kRadPerDeg;
  const Vector3 direction(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
                          std::sin(elevation));
  CameraParameters placed = first;
  placed.position = first.look_at + distance_m * direction;
  return placed;
}

PinholeCamera::PinholeCamera(const CameraParameters& parameters) : parameters_(parameters) {
  const CameraParameters& p = parameters_;
  if (!p.position.allFinite() || !p.look_at.allFinite() || !p.up.allFinite()) {
    throw std::invalid_argument("camera: position, look_at and up must be finite");
  }
  if (!std::isfinite(p.focal_length) || !(p.focal_length > 0.0)) {
    throw std::invalid_argument("camera: focal_length must be finite and > 0 [m]");
  }
  if (!std::isfinite(p.pixel_pitch) || !(p.pixel_pitch > 0.0)) {
    throw std::invalid_argument("camera: pixel_pitch must be finite and > 0 [m/pixel]");
  }
  if (p.width_px < 1 || p.height_px < 1) {
    throw std::invalid_argument("camera: width_px and height_px must be >= 1");
  }
  const Vector3 axis = p.look_at - p.position;
  if (!(axis.norm() > 1e-9)) {
    throw std::invalid_argument("camera: look_at must differ from position");
  }
  const Vector3 z = axis.normalized();
  const Vector3 side = z.cross(p.up);
  if (!(side.norm() > 1e-9 * p.up.norm()) || !(p.up.norm() > 0.0)) {
    throw std::invalid_argument("camera: up must be non-zero and not parallel to the optical axis");
  }
  const Vector3 x = side.normalized();  // image right
  const Vector3 y = z.cross(x);         // image down
  r_cw_.row(0) = x.transpose();
  r_cw_.row(1) = y.transpose();
  r_cw_.row(2) = z.transpose();
}

Vector3 PinholeCamera::to_camera_frame(const Vector3& world_point) const {
  return r_cw_ * (world_point - parameters_.position);
}

double PinholeCamera::half_width() const {
  return 0.5 * static_cast<double>(parameters_.width_px) * parameters_.pixel_pitch;
}
double PinholeCamera::half_height() const {
  return 0.5 * static_cast<double>(parameters_.height_px) * parameters_.pixel_pitch;
}

FeatureFrame PinholeCamera::project(const CornerMatrix& world_points) const {
  FeatureFrame f;
  f.in_front = true;
  const double focal = parameters_.focal_length;
  for (int i = 0; i < kFeaturePoints; ++i) {
    const Vector3 pc = to_camera_frame(world_points.col(i));
    f.depth(i) = pc.z();
    if (pc.z() > focal) {
      f.image(2 * i) = focal * pc.x() / pc.z();
      f.image(2 * i + 1) = focal * pc.y() / pc.z();
    } else {
      // Behind (or in the plane of) the lens: there is no image of this point.
      f.in_front = false;
      f.image(2 * i) = std::numeric_limits<double>::quiet_NaN();
      f.image(2 * i + 1) = std::numeric_limits<double>::quiet_NaN();
    }
  }
  f.inside_sensor = f.in_front && inside_sensor(f.image);
  const Vector3 p1 = world_points.col(0);
  const Vector3 normal = (world_points.col(1) - p1).cross(world_points.col(3) - p1);
  f.facing_camera = normal.dot(parameters_.position - p1) > 0.0;
  return f;
}

bool PinholeCamera::inside_sensor(const FeatureVector& image, double margin_px) const {
  const double mu = margin_px * parameters_.pixel_pitch;
  const double hw = half_width() - mu;
  const double hh = half_height() - mu;
  for (int i = 0; i < kFeaturePoints; ++i) {
    const double u = image(2 * i);
    const double v = image(2 * i + 1);
    // Written so that NaN fails the test.
    if (!(u >= -hw && u <= hw && v >= -hh && v <= hh)) return false;
  }
  return true;
}

FeatureVector PinholeCamera::to_pixels(const FeatureVector& image) const {
  FeatureVector px;
  const double cx = 0.5 * static_cast<double>(parameters_.width_px);
  const double cy = 0.5 * static_cast<double>(parameters_.height_px);
  for (int i = 0; i < kFeaturePoints; ++i) {
    px(2 * i) = cx + image(2 * i) / parameters_.pixel_pitch;
    px(2 * i + 1) = cy + image(2 * i + 1) / parameters_.pixel_pitch;
  }
  return px;
}

FeatureVector PinholeCamera::from_pixels(const FeatureVector& pixels) const {
  FeatureVector m;
  const double cx = 0.5 * static_cast<double>(parameters_.width_px);
  const double cy = 0.5 * static_cast<double>(parameters_.height_px);
  for (int i = 0; i < kFeaturePoints; ++i) {
    m(2 * i) = (pixels(2 * i) - cx) * parameters_.pixel_pitch;
    m(2 * i + 1) = (pixels(2 * i + 1) - cy) * parameters_.pixel_pitch;
  }
  return m;
}

}  // namespace ilc::sim
