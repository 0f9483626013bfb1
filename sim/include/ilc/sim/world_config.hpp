// Every parameter of the simulated experiment, with the defaults that
// reproduce the paper's setting (tau = 20 ms, K = 251, 16 mm camera about
// 1.7 m in front of the cube, ideal drives, no noise, no latency), and an
// optional second camera (camera2) that is off by default.
#pragma once

#include <cstdint>
#include <optional>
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

// How a set-point reaches the drives (world.hpp, "Transport").
enum class Transport {
  kIdeal,    // u computed from sample k acts over [k, k+1] (the controller and the plant in lockstep)
  kCanOpen,  // CANopen cyclic synchronous: u computed from sample k acts over [k+1, k+2]
};

// What the desired trajectory x_d is when the camera has latency
// (demonstration.hpp, "Recording latency").
enum class DemonstrationLatency {
  kCamera,  // recorded through the same camera: x_d(k) is the teacher's image of sample k - latency_frames
  kNone,    // x_d(k) is the teacher's image of sample k whatever the latency
};

struct WorldConfig {
  double tau = 0.02;  // sample period [s] (camera frame rate and control period)
  int samples = 251;  // K: demonstration samples, t = 0, tau, ..., (K-1) tau
  ArmParameters arm = puma560_parameters();
  CubeParameters cube{};
  CameraParameters camera{};  // camera 1
  // Camera 2: absent (the default) for the paper's one-camera world, which is
  // then exactly today's, bit for bit. Present: a second static, uncalibrated
  // camera watching the same cube face from another side (typically
  // camera_from_view(camera, kCamera2AzimuthDeg, kCamera2ElevationDeg,
  // kCamera2DistanceM), below), so the two images together see depth. It is
  // sampled with the same `sampling` (noise_px, latency_frames) from its own
  // noise stream (world.hpp), and the demonstration must keep every corner on
  // its sensor with view_margin_px and the face turned toward it, as for
  // camera 1 (validate()).
  std::optional<CameraParameters> camera2;
  CameraSamplingParameters sampling{};
  DriveParameters drives{};
  DemonstrationSpec demonstration = demonstration_preset(DemonstrationPreset::kSweepAndLift);
  double jacobian_bound_fraction = 0.5;  // eq. (23)
  // Every demonstrated feature must stay at least this far inside the sensor
  // edge [pixels], so the robot can deviate a little without losing a feature.
  double view_margin_px = 20.0;
  TrialResetParameters reset{};
  std::uint64_t seed = 1;  // noise and reset-perturbation streams
  Transport transport = Transport::kIdeal;
  DemonstrationLatency demonstration_latency = DemonstrationLatency::kCamera;  // no effect at latency 0
};

// The recommended pose of camera 2 around the built-in camera 1, for
// camera_from_view(WorldConfig{}.camera, azimuth, elevation, distance): 65
// degrees clockwise seen from above (azimuth -65) from camera 1 about the
// vertical through look_at, at camera 1's elevation (10.26 degrees, rounded)
// and distance (1.685 m). Along the preset demonstration (kSweepAndLift) the
// corners stay at least 32 px inside its sensor (the margin asks 20) and the
// face normal at most 64 degrees from the direction to it (90 would be edge-on).
// The other side is worse: counter-clockwise, camera 2 looks at the face ever
// more edge-on (83.6 degrees at +65) and sees its back from +75 on
// (sim/README.md, "Two cameras", lists the poses tried).
inline constexpr double kCamera2AzimuthDeg = -65.0;
inline constexpr double kCamera2ElevationDeg = 10.26;
inline constexpr double kCamera2DistanceM = 1.685;

// The camera latency the demonstration is recorded with under this
// configuration: sampling.latency_frames for kCamera, 0 for kNone.
int recording_latency_frames(const WorldConfig& config);

// Thrown for an invalid configuration; what() names the offending field.
class ConfigError : public std::invalid_argument {
 public:
  explicit ConfigError(const std::string& what) : std::invalid_argument("WorldConfig: " + what) {}
};

// Checks every field except whether the demonstration is executable: numbers
// finite and in range, components constructible, the demonstration spec well
// formed. Throws ConfigError naming the field.
void validate_fields(const WorldConfig& config);

// validate_fields(), then that the demonstration is executable
// (demonstration_check.hpp: inside the joint limits, in front of the camera,
// on the sensor with view_margin_px to spare, the feature face turned toward
// the camera, within the drives' velocity and acceleration limits), for each
// camera when there are two. Throws ConfigError; for an unexecutable
// demonstration the message names the sample, the reason, the camera (with
// two cameras) and, where there is one, the joint.
void validate(const WorldConfig& config);

}  // namespace ilc::sim
