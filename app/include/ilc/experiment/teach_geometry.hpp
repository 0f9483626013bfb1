// What a recorded demonstration and a bounds file must fit (docs/teach.md):
// the number of samples K, the sample period tau and the camera sensor whose
// pixels the files are written in. These are the cell's: the built-in values
// are the simulated cell's (K = 251, tau = 20 ms, 640 x 480 pixels of 10 um,
// principal point at the sensor centre; tests/app checks them against sim/'s
// defaults), which the experiment's settings do not change (sim.camera_distance
// moves the camera but keeps its intrinsics), so a file can be checked as soon
// as its setting is read.
#pragma once

#include "ilc/experiment/trajectory.hpp"

namespace ilc::experiment {

// The image sensor: pixels (0, 0) at the top-left corner and (width_px,
// height_px) at the bottom-right; the camera's PDOs carry metres on the
// sensor from its centre: px = width_px / 2 + u / pixel_pitch.
struct SensorGeometry {
  double pixel_pitch = 10e-6;  // [m / pixel], square pixels
  int width_px = 640;
  int height_px = 480;

  [[nodiscard]] Features to_pixels(const Features& image) const;
  [[nodiscard]] Features from_pixels(const Features& pixels) const;
  [[nodiscard]] double half_width() const { return 0.5 * width_px * pixel_pitch; }   // [m]
  [[nodiscard]] double half_height() const { return 0.5 * height_px * pixel_pitch; }  // [m]
};

struct TeachGeometry {
  int samples = 0;   // K
  double tau = 0.0;  // [s]
  SensorGeometry sensor{};
};

// The built-in geometry (above).
TeachGeometry builtin_teach_geometry();

// Tolerance on each step of a recorded demonstration's t_s column [s]:
// consecutive rows must differ by tau within this.
inline constexpr double kTimeStepTolerance = 1e-6;

}  // namespace ilc::experiment
