// The defaults the configuration takes from the simulated cell of sim/: the
// arm's joint limits (a probe pose keeps clear of them), the teacher's start
// pose and the nearest camera distance. They are written out here so that the
// application does not depend on the simulator; tests/app/test_simulated_run
// checks that they equal sim/'s. A real cell gives its own (probe.joint_lower,
// probe.joint_upper, sim.start_joints: the joints every trial starts from).
#pragma once

#include <numbers>

#include "ilc/experiment/trajectory.hpp"

namespace ilc::experiment {

// The PUMA 560's joint limits [rad] (sim::puma560_parameters().limits).
inline Joints simulated_arm_lower_limits() {
  constexpr double deg = std::numbers::pi / 180.0;
  return (Joints() << -160.0 * deg, -45.0 * deg, -225.0 * deg, -110.0 * deg, -100.0 * deg, -266.0 * deg).finished();
}
inline Joints simulated_arm_upper_limits() {
  constexpr double deg = std::numbers::pi / 180.0;
  return (Joints() << 160.0 * deg, 225.0 * deg, 45.0 * deg, 170.0 * deg, 100.0 * deg, 266.0 * deg).finished();
}
// The built-in demonstration's start pose [rad] (sim::DemonstrationPreset::kSweepAndLift).
inline Joints simulated_start_joints() { return (Joints() << 0.0, 1.0, -3.17, 0.0, 0.6, 0.0).finished(); }
// The nearest camera distance sim.camera_distance accepts [m] (sim::kMinCameraDistance).
inline constexpr double kSimulatedMinCameraDistance = 0.3;

}  // namespace ilc::experiment
