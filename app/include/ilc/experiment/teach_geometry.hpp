// What a recorded demonstration and a bounds file must fit (docs/teach.md):
// the number of samples K, the sample period tau and the camera whose pixels
// the files are written in. These are the simulator's built-in values
// (sim::WorldConfig's defaults: K = 251, tau = 20 ms, 640 x 480 pixels of
// 10 um, principal point at the sensor centre); the experiment's settings do
// not change them (sim.camera_distance moves the camera but keeps its
// intrinsics), so a file can be checked as soon as its setting is read.
#pragma once

#include "ilc/sim/pinhole_camera.hpp"

namespace ilc::experiment {

struct TeachGeometry {
  int samples = 0;     // K
  double tau = 0.0;    // [s]
  sim::CameraParameters camera{};
};

// The simulator's built-in geometry (above).
TeachGeometry builtin_teach_geometry();

// Tolerance on each step of a recorded demonstration's t_s column [s]:
// consecutive rows must differ by tau within this.
inline constexpr double kTimeStepTolerance = 1e-6;

}  // namespace ilc::experiment
