#include "ilc/experiment/teach_geometry.hpp"

namespace ilc::experiment {

Features SensorGeometry::to_pixels(const Features& image) const {
  Features px;
  const double cx = 0.5 * static_cast<double>(width_px);
  const double cy = 0.5 * static_cast<double>(height_px);
  for (int i = 0; i < kFeatures / 2; ++i) {
    px(2 * i) = cx + image(2 * i) / pixel_pitch;
    px(2 * i + 1) = cy + image(2 * i + 1) / pixel_pitch;
  }
  return px;
}

Features SensorGeometry::from_pixels(const Features& pixels) const {
  Features m;
  const double cx = 0.5 * static_cast<double>(width_px);
  const double cy = 0.5 * static_cast<double>(height_px);
  for (int i = 0; i < kFeatures / 2; ++i) {
    m(2 * i) = (pixels(2 * i) - cx) * pixel_pitch;
    m(2 * i + 1) = (pixels(2 * i + 1) - cy) * pixel_pitch;
  }
  return m;
}

TeachGeometry builtin_teach_geometry() { return TeachGeometry{251, 0.02, SensorGeometry{}}; }

}  // namespace ilc::experiment
