#include "ilc/sim/held_cube.hpp"

#include <cmath>
#include <stdexcept>

namespace ilc::sim {

HeldCube::HeldCube(const CubeParameters& parameters) : parameters_(parameters) {
  if (!std::isfinite(parameters_.edge) || !(parameters_.edge > 0.0)) {
    throw std::invalid_argument("cube: edge length must be finite and > 0");
  }
  if (!parameters_.centre_in_flange.allFinite()) {
    throw std::invalid_argument("cube: tool offset (centre_in_flange) must be finite");
  }
  const double h = 0.5 * parameters_.edge;
  const Vector3 c = parameters_.centre_in_flange;
  const double sx[kFeaturePoints] = {h, -h, -h, h};
  const double sy[kFeaturePoints] = {h, h, -h, -h};
  for (int i = 0; i < kFeaturePoints; ++i) {
    corners_in_flange_.col(i) = Vector3(c.x() + sx[i], c.y() + sy[i], c.z() + h);
  }
}

CornerMatrix HeldCube::corners_in_world(const Pose& flange_pose) const {
  CornerMatrix w;
  for (int i = 0; i < kFeaturePoints; ++i) {
    w.col(i) = flange_pose * Vector3(corners_in_flange_.col(i));
  }
  return w;
}

}  // namespace ilc::sim
