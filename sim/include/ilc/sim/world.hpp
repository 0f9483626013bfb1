// The simulated experiment of the paper's Section 5, one sample at a time:
// a PUMA 560 holding a cube in front of a static 16 mm camera, velocity-driven
// joints, and the teacher's recorded demonstration with its ground truth.
//
//   World w(config);                 // validates, records the demonstration, resets trial 0
//   w.reset_trial(i);                // start of trial i (same start every time, optional seeded perturbation)
//   for (k = 0; k < K - 1; ++k) {
//     FeatureVector x = w.camera_features();      // what the camera reports at sample k
//     JointVector u = controller(x, k);
//     w.apply_joint_velocity(u);                  // hold u for tau (ideal transport), capture frame k+1
//   }
//   w.point1_cartesian_error(k);                  // ground truth vs. the demonstration at sample k
//
// The world never ends on its own: sample_index() may exceed K-1, only the
// ground-truth comparisons need k < K. Deterministic: the same config (and seed)
// and the same calls give bit-identical results.
//
// Transport (WorldConfig::transport): when does a set-point act?
//   ideal    apply_joint_velocity(u) at sample k holds u over [k, k+1]: the
//            controller computes u from the measurement of k and the plant
//            moves with it at once (the paper's discrete-time model).
//   canopen  a CANopen cell in cyclic synchronous mode. At SYNC k the drives
//            sample their positions and the camera its frame (the TPDOs report
//            the state at SYNC k), and the drives latch the set-point received
//            during the previous cycle. The set-point computed from sample k
//            is received after SYNC k, latched at SYNC k+1 and acts over
//            [k+1, k+2]: one period of actuation delay. Here it is one queued
//            set-point: apply_joint_velocity(u) at sample k moves the arm over
//            [k, k+1] with the set-point of the previous call and keeps u for
//            the next one; reset_trial() clears the queue to zero (the drives
//            stand still over [0, 1]). The CAN slaves (canopen/slave_cell.hpp) call
//            the same World at each SYNC, so the in-process plant and the bus
//            give the same trials (docs/can.md, "The control cycle").
//
// Cameras (WorldConfig::camera2): one camera by default, the paper's world bit
// for bit. With camera2 set the world has a second static camera, same
// sampling (noise_px, latency_frames) and the same checks (on the sensor with
// the view margin, in front, facing); each camera c = 0 (camera 1) or 1
// (camera 2) has its own model, measurement, ground truth, true Jacobian and
// demonstration (x_d, J, J_min/J_max through that camera, the same teacher).
// The accessors without a camera index are camera 1's, and so is the image
// the reset perturbation's deadzone (reset.image_deadzone) is judged in.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>

#include "ilc/sim/camera_sampler.hpp"
#include "ilc/sim/demonstration.hpp"
#include "ilc/sim/image_feature_model.hpp"
#include "ilc/sim/joint_drives.hpp"
#include "ilc/sim/world_config.hpp"

namespace ilc::sim {

// Noise streams are keyed by purpose so the noise and the reset perturbation
// of a trial are independent of each other.
inline constexpr std::uint64_t kNoiseStream = 0x6e6f697365ULL;          // "noise"
inline constexpr std::uint64_t kResetStream = 0x7265736574ULL;          // "reset"
inline constexpr std::uint64_t kTeachStream = 0x7465616368ULL;          // "teach"
// Camera 2's image noise in trials and in teaching: keys of their own, so its
// noise is independent of camera 1's, and camera 1 draws exactly the numbers
// it draws in a one-camera world.
inline constexpr std::uint64_t kCamera2NoiseStream = 0x6e6f69736532ULL;  // "noise2"
inline constexpr std::uint64_t kCamera2TeachStream = 0x746561636832ULL;  // "teach2"

class World {
 public:
  // Throws ConfigError if the configuration is invalid (see validate()).
  explicit World(const WorldConfig& config);

  const WorldConfig& config() const { return config_; }
  const Demonstration& demonstration() const { return demonstration_; }
  const ImageFeatureModel& model() const { return model_; }

  // 1, or 2 with WorldConfig::camera2. The per-camera accessors below take
  // c = 0 (camera 1, the same objects as the accessors without an index) or
  // c = 1 (camera 2) and throw std::out_of_range for c >= camera_count().
  std::size_t camera_count() const { return second_ ? 2 : 1; }
  // Camera c's teacher recording: the same spec, tau, K, bound fraction and
  // recording latency as demonstration(), recorded with model(c). Its ground
  // truth (joints, corners) is camera 1's; x_d, J and the bounds are camera c's.
  // A taught recording, bounds file or probe prior for camera c is installed as
  // for camera 1: on a copy, with Demonstration::with_desired_features,
  // with_jacobian_bounds and with_jacobian_prior (the world itself keeps the
  // simulator's recording).
  const Demonstration& demonstration(std::size_t c) const;
  const ImageFeatureModel& model(std::size_t c) const;

  // Starts trial `trial_index`: arm at rest at the (perturbed) demonstration
  // start, sample index 0, camera frame 0 captured with the trial's noise
  // stream (each camera its own).
  void reset_trial(std::uint64_t trial_index);
  std::uint64_t trial_index() const { return trial_; }

  std::uint64_t sample_index() const { return sample_; }  // samples since the reset
  double time() const { return time_; }                    // seconds since the reset

  // The camera's report at the current sample (noise and latency included).
  const FeatureVector& camera_features() const { return camera_.reported().image; }
  const CameraMeasurement& camera_measurement() const { return camera_.reported(); }
  const FeatureVector& camera_features(std::size_t c) const { return sampler(c).reported().image; }
  const CameraMeasurement& camera_measurement(std::size_t c) const { return sampler(c).reported(); }
  // Every camera reports all four features on its sensor and the face turned
  // toward it.
  bool features_visible() const;

  // Teaching: the world plays the teacher (the world node's PlayDemonstration,
  // docs/teach.md). start_demonstration() puts the arm at rest at the
  // demonstration's start, exactly (no reset perturbation), sample 0, and
  // captures camera frame 0 with the teaching noise stream (kTeachStream, so a
  // recording with image noise is reproducible and independent of the
  // trials'; camera 2, if any, with kCamera2TeachStream).
  // advance_demonstration() moves the arm to the teacher's pose and rates of
  // the next sample (the last sample's pose, at rest, after K - 1) and
  // captures that frame (each camera's). The camera reports with its latency as in a
  // trial, so the recording at sample k is what Demonstration::record puts in
  // x_d(k) (recorded through the camera: the image of sample k - latency).
  void start_demonstration();
  void advance_demonstration();
  [[nodiscard]] bool demonstrating() const { return demonstrating_; }

  // Noise-free, latency-free projection of the current pose (ground truth).
  const FeatureFrame& true_features() const { return truth_; }
  const FeatureFrame& true_features(std::size_t c) const;

  // Hands the velocity set-point u [rad/s] to the drives for one sample (tau)
  // or for dt seconds, then captures the next camera frame. With the ideal
  // transport the drives hold u over this period; with canopen they hold the
  // set-point of the previous call (zero after a reset) and u acts over the
  // next one. The report describes the set-point that acted. Throws
  // std::invalid_argument (state unchanged) for a non-finite u or dt <= 0 /
  // non-finite dt.
  DriveStepReport apply_joint_velocity(const JointVector& u);
  DriveStepReport apply_joint_velocity(const JointVector& u, double dt);
  // canopen: the set-point latched for the next period (zero with ideal transport).
  const JointVector& pending_setpoint() const { return pending_setpoint_; }

  const JointVector& joint_positions() const { return drives_.positions(); }
  const JointVector& joint_velocities() const { return drives_.velocities(); }

  // Cube corners of the current pose, world frame [m].
  const CornerMatrix& cube_corners() const { return corners_; }

  // Ground truth: current corner position minus the demonstration's at sample
  // k, world frame [m]. Throw std::out_of_range for k >= K.
  Vector3 point1_cartesian_error(std::size_t k) const;
  CornerMatrix cartesian_errors(std::size_t k) const;

  // True image Jacobian at the current joint angles (for oracle controllers
  // and diagnostics; the learning controllers get only the demonstration bounds).
  ImageJacobian true_image_jacobian() const { return model_.jacobian(drives_.positions()); }
  ImageJacobian true_image_jacobian(std::size_t c) const { return model(c).jacobian(drives_.positions()); }

 private:
  // Everything camera 2 adds; camera 1's parts are the members below, as in a
  // one-camera world, so that world's arithmetic is unchanged.
  struct SecondCamera {
    ImageFeatureModel model;
    Demonstration demonstration;
    CameraSampler sampler;
    FeatureFrame truth{};
  };
  static std::optional<SecondCamera> make_second_camera(const WorldConfig& config);
  const CameraSampler& sampler(std::size_t c) const;
  void check_camera(std::size_t c) const;

  DriveStepReport advance(const JointVector& u, double dt);
  void refresh_pose();
  void capture_frames();

  WorldConfig config_;
  ImageFeatureModel model_;
  Demonstration demonstration_;
  JointDrives drives_;
  CameraSampler camera_;
  JointVector pending_setpoint_ = JointVector::Zero();
  std::uint64_t trial_ = 0;
  bool demonstrating_ = false;
  std::uint64_t sample_ = 0;
  double time_ = 0.0;
  CornerMatrix corners_ = CornerMatrix::Zero();
  FeatureFrame truth_{};
  std::optional<SecondCamera> second_;
};

}  // namespace ilc::sim
