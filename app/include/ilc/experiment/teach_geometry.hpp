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

  // Of one camera's 8 features or of two cameras' 16 (the same sensor).
  template <int N>
  [[nodiscard]] FeaturesOf<N> to_pixels(const FeaturesOf<N>& image) const {
    FeaturesOf<N> px;
    const double cx = 0.5 * static_cast<double>(width_px);
    const double cy = 0.5 * static_cast<double>(height_px);
    for (int i = 0; i < N / 2; ++i) {
      px(2 * i) = cx + image(2 * i) / pixel_pitch;
      px(2 * i + 1) = cy + image(2 * i + 1) / pixel_pitch;
    }
    return px;
  }
  template <int N>
  [[nodiscard]] FeaturesOf<N> from_pixels(const FeaturesOf<N>& pixels) const {
    FeaturesOf<N> m;
    const double cx = 0.5 * static_cast<double>(width_px);
    const double cy = 0.5 * static_cast<double>(height_px);
    for (int i = 0; i < N / 2; ++i) {
      m(2 * i) = (pixels(2 * i) - cx) * pixel_pitch;
      m(2 * i + 1) = (pixels(2 * i + 1) - cy) * pixel_pitch;
    }
    return m;
  }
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
