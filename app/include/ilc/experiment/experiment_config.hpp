// Every parameter of the paper's experiment (section 5), in one place.
//
// Sources, in order: built-in defaults (the paper's values) <- a config file
// (`key = value` lines, see paper.conf) <- command-line overrides
// (`--set key=value` or the shortcut options of ilc-demo). Unknown keys,
// malformed values and out-of-range values are errors with the file and line
// (or the option) named, reported before anything runs.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ilc/core/ilc_params.hpp"
#include "ilc/experiment/simulated_cell_defaults.hpp"
#include "ilc/experiment/trajectory.hpp"
#include "ilc/probe/probe_design.hpp"

namespace ilc::experiment {

struct RecordedDemonstration;  // demonstration_file.hpp
struct JacobianBoundsTable;    // bounds_file.hpp

enum class VelocityPrior { kZero, kDesired };

struct IlcSettings {
  double k2 = 3.0;          // K2 in (24)
  double f = 10.0;          // F, desired-velocity kernel gain, law (9)
  double f_j = 2.0;         // F_J, the W_l kernel's gain: law (20) for the bounded constant terms, law (13) for the first-order terms J'
  double eps_m = 3e-4;      // permitted region Omega_M [m on the sensor, 8-vector norm]
  double eps_d = 3e-5;      // desired region Omega_D
  double eps_f = 5e-7;      // deadzone width, every component
  bool one_step_ahead = true;
  // The core's options (ilc_params.hpp); the settings take the values a
  // shipped configuration uses (tools/experiment/*.conf), no others.
  ilc::Generalisation generalisation = ilc::Generalisation::kAverageVelocity;
  int generalisation_window = 6;  // rows averaged: t = 1.2 .. 1.3 s in the paper
  double solver_damping = 16 * 2.220446049250313e-16;  // relative damping of the least-norm solve
  double innovation_pole = 0.0;  // innovation learning, 0 = the paper's laws (ilc_params.hpp)
  // Options for a real cell (ilc_params.hpp; the defaults are the paper's law).
  int learning_lead = 0;
  ilc::LearningSignal learning_signal = ilc::LearningSignal::kInnovationPole;
  double gain_decay = 0.0;
  double correction_decay = 0.0;
  double trial_filter_hz = 0.0;  // zero-phase low-pass of each trial's increments (0: off)
  double one_step_ahead_correction = 1.0;  // scale of the F(0) e_delta term (1: paper)
  // Initial xdot_d_hat: zero (the paper) or the desired trajectory's own
  // velocity for each row (IlcController::desired_velocity).
  VelocityPrior velocity_prior = VelocityPrior::kZero;
};

// The probe that measures the Jacobian along the demonstration before
// training (--probe FILE; jacobian_probe_run.hpp, docs/experiment.md).
// Where the simulator puts camera 2 (sim.camera2, sim/pinhole_camera.hpp's
// camera_from_view): the first camera's view turned by azimuth_deg about the
// vertical through its look-at point, at elevation_deg above the horizontal,
// distance_m from the look-at point; the same lens and sensor. The default
// is sim/'s recommended pose (sim/README.md, "Two cameras"; tests/app checks
// the two agree): every corner of the preset demonstration at least 32 px
// inside its sensor.
struct SecondCameraView {
  double azimuth_deg = -65.0;
  double elevation_deg = 10.26;  // camera 1's
  double distance_m = 1.685;     // camera 1's
};

struct ProbeSettings {
  probe::DesignKind design = probe::DesignKind::kFractionalFactorial;
  double step_damping = 1e-9;        // relative damping of the Gauss-Newton steps between waypoints
  double delta = 0.03;               // [rad] the design's offset of every joint
  int frames = 14;                   // periods averaged per pose
  int settle = 0;                    // periods after standing still (a camera latency beyond two frames)
  double spacing_s = 0.34;           // [s] between waypoints along the demonstration
  int guides = 2;                    // guide waypoints between two measured ones (passed through, not measured)
  bool secant_update = true;         // Broyden's update of the probe's model along its steps
  int center_frames = 8;             // frames averaged after a step to a waypoint
  int guide_frames = 4;              // ... to a guide waypoint
  double max_velocity = 1.0;         // [rad/s] of the probe's moves
  double max_acceleration = 8.0;     // [rad/s^2]
  double margin_px = 20.0;           // every pose's features this far inside the sensor
  double slack_px = 1.0;             // kept beyond the margin (and a tenth of the excursion) when a pose is planned
  double bound_sigmas = 3.0;         // bounds (23): the estimate -+ this many standard errors ...
  double bound_floor = 0.02;         // ... and at least this fraction of the row's largest |J|
  int max_cycles = 9000;             // robot time (3 min at 20 ms); the probe stops beyond it
  // The joint limits a pose keeps 0.01 rad from; default: the simulated arm's.
  Joints joint_lower = simulated_arm_lower_limits();
  Joints joint_upper = simulated_arm_upper_limits();
};

struct BroydenSettings {
  double s = 0.01;
  double k = 13.0;
  double solver_damping = 16 * 2.220446049250313e-16;
};

struct ExperimentConfig {
  int trials = 25;
  std::vector<std::string> methods = {"ilc", "broyden"};
  IlcSettings ilc;
  BroydenSettings broyden;
  // The simulated cell (sim.*: read by the programs that build one; a run on
  // a real cell uses only sim.start_joints, the joints every trial starts from).
  double noise_px = 0.0;
  int latency_frames = 0;
  std::uint64_t seed = 1;
  double bound_fraction = 0.5;  // eq. (23)
  double drive_lag_s = 0.0;
  // the scenario (docs/experiment.md, "Scenarios"); the defaults are the built-in one
  std::string demonstration_file;  // sim.demonstration: a teacher file (read by the simulator); empty = the preset
  Joints start_joints = simulated_start_joints();
  double camera_distance = 0.0;    // [m] from the look-at point; 0 = the built-in camera as it is
  // cell.cameras: how many cameras the cell has (1, or 2: 16 features, camera
  // 1's eight then camera 2's); the simulator places camera 2 at sim.camera2.
  int cameras = 1;
  SecondCameraView camera2{};
  double drive_accel_limit = 0.0;  // [rad/s^2], every joint; 0 = no limit
  bool canopen_transport = false;         // sim.transport = canopen (false: ideal, the paper's model)
  bool demonstration_through_camera = true;  // sim.demonstration_latency = camera (false: none)
  // sim.demonstration_noise: whether the simulator's own recording of the
  // teacher has the camera's image noise (a real teach goes through it) or
  // is exact (the default, as before). training_inputs.hpp.
  bool demonstration_noise = false;
  // demo.smoothing_hz: a zero-phase low-pass of the desired trajectory (a
  // recorded or a noisy one) before training, cutoff in Hz; 0 = none.
  double demo_smoothing_hz = 0.0;
  std::string out_dir = "out/demo";
  // Teaching (docs/teach.md, training_inputs.hpp): read and checked when the key is set.
  std::string demo_features_file;  // demo.features: a recorded demonstration; empty = the simulator's recording
  std::shared_ptr<const RecordedDemonstration> recorded_demonstration;
  std::string bounds_file;  // bounds.file: the bounds (23); empty = the simulator's truth (bounds.fraction)
  std::shared_ptr<const JacobianBoundsTable> bounds_table;
  ProbeSettings probe;
};

// Apply one `key = value` setting; returns an empty string on success or the
// reason it was rejected.
std::string apply_setting(ExperimentConfig& cfg, const std::string& key, const std::string& value);

// Parse a config file into cfg (on top of what cfg holds). Returns an empty
// string or "file:line: reason".
std::string load_config_file(ExperimentConfig& cfg, const std::string& path);

// Cross-field checks (eps_d < eps_m, eps_d > ||eps_f||, ...). Empty or reason.
std::string validate(const ExperimentConfig& cfg);

// The keys with their meaning and current value, for --help and the run log.
std::string describe(const ExperimentConfig& cfg);

}  // namespace ilc::experiment
