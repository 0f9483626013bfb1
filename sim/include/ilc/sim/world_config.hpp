// Every parameter of the simulated experiment, with the defaults that
// reproduce the paper's setting (tau = 20 ms, K = 251, 16 mm camera about
// 1.7 m in front of the cube, ideal drives, no noise, no latency).
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include "ilc/sim/arm_kinematics.hpp"
#include "ilc/sim/camera_sampler.hpp"
#include "ilc/sim/demonstration.hpp"
#include "ilc/sim/held_cube.hpp"
#include "ilc/sim/joint_drives.hpp"
#include "ilc/sim/pinhole_camera.hpp"
#include "ilc/sim/trial_reset.hpp"

namespace ilc::sim {

struct WorldConfig {
  double tau = 0.02;  // sample period [s] (camera frame rate and control period)
  int samples = 251;  // K: demonstration samples, t = 0, tau, ..., (K-1) tau
  ArmParameters arm = puma560_parameters();
  CubeParameters cube{};
  CameraParameters camera{};
  CameraSamplingParameters sampling{};
  DriveParameters drives{};
  DemonstrationSpec demonstration = demonstration_preset(DemonstrationPreset::kSweepAndLift);
  double jacobian_bound_fraction = 0.5;  // eq. (23)
  // Every demonstrated feature must stay at least this far inside the sensor
  // edge [pixels], so the robot can deviate a little without losing a feature.
  double view_margin_px = 20.0;
  TrialResetParameters reset{};
  std::uint64_t seed = 1;  // noise and reset-perturbation streams
};

// Thrown for an invalid configuration; what() names the offending field.
class ConfigError : public std::invalid_argument {
 public:
  explicit ConfigError(const std::string& what) : std::invalid_argument("WorldConfig: " + what) {}
};

// Checks every field and that the demonstration is executable: inside the joint
// limits, in front of the camera with the feature face turned toward it, on the
// sensor with view_margin_px to spare, and no faster than the drives' velocity
// limits. Throws ConfigError.
void validate(const WorldConfig& config);

}  // namespace ilc::sim
