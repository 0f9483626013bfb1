// The application on the simulated cell (target ilc_app_simulated, which
// links sim/; the application itself, ilc_app, does not): the world built
// from the configuration's sim.* settings, the simulator's recording of the
// teacher turned into the trajectory the controllers train on, and the ground
// truth the runner and the probe's report take their Cartesian and true
// figures from (ground_truth.hpp, jacobian_probe_run.hpp's ProbeTruth).
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "ilc/experiment/bounds_file.hpp"
#include "ilc/experiment/experiment_config.hpp"
#include "ilc/experiment/experiment_runner.hpp"
#include "ilc/experiment/ground_truth.hpp"
#include "ilc/experiment/jacobian_probe_run.hpp"
#include "ilc/experiment/trajectory.hpp"
#include "ilc/sim/demonstration.hpp"
#include "ilc/sim/image_feature_model.hpp"
#include "ilc/sim/world_config.hpp"

namespace ilc::experiment {

// The WorldConfig fields the experiment sets (noise, latency, drive lag, seed,
// bounds, and the scenario: demonstration, start pose, camera distance, drive
// acceleration limit, transport, demonstration latency). Reads the teacher
// file of sim.demonstration: throws sim::TeacherCsvError when it cannot be
// read or parsed (naming the file, the line and the column).
sim::WorldConfig world_config_for(const ExperimentConfig& cfg);

// Whether the world of cfg can be built and its demonstration executed
// (sim::validate): empty, or the reason (the sample and why: joint limit, off
// the sensor margin, face turned away, too fast for the drives, ...), with the
// teacher file named if there is one.
std::string check_world(const ExperimentConfig& cfg);

// The demonstration the controllers are configured from: `simulator` (the
// world's recording, whose ground truth stays for reporting) with the
// configured files' desired features and bounds in place of its own. Its
// desired trajectory: a recorded demonstration file (demo.features), or with
// sim.demonstration_noise = camera the world's teach through its camera
// (the noise and latency of a trial, its own noise stream: what
// --record-demo records, unquantised), else the exact recording; then, with
// demo.smoothing_hz, the trajectory's smoothing (training_inputs.hpp). Throws
// std::invalid_argument if a file does not fit (its checks normally ran when
// the setting was read).
sim::Demonstration training_demonstration(const ExperimentConfig& cfg, const sim::Demonstration& simulator);

// `trained` as the application's trajectory: its desired features and start,
// and its bounds (23) - the given ones (a bounds file or a probe, with the
// estimate) or the recording's own from the simulator's truth, J(k) -+
// bounds.fraction |J(k)|. Throws std::invalid_argument when the recording's
// fraction is not cfg's (it was not recorded with world_config_for(cfg)).
Trajectory simulated_trajectory(const ExperimentConfig& cfg, const sim::Demonstration& trained);

// The bounds (23) of `demonstration` (jacobian_min/max) as a table (version 1:
// no estimate), for bounds_file_text.
JacobianBoundsTable simulator_bounds_table(const sim::Demonstration& demonstration);

// Point 1's Cartesian error through the simulator's kinematics. When the
// demonstration was recorded through the camera (sim.demonstration_latency =
// camera, the default), x_d(k) shows the teacher's pose at sample k - L and
// the camera's frame of sample k shows the robot's pose at k - L, so those two
// poses are compared: the teacher's last L poses were never recorded, and the
// robot's last L poses are never seen. Without latency, or with an exact
// recording (none), the poses at k. L is the recording's own
// (Demonstration::recording_latency_frames), as for SimulatedProbeTruth.
// Keeps references to both arguments.
class SimulatedGroundTruth final : public GroundTruth {
 public:
  SimulatedGroundTruth(const sim::Demonstration& demonstration, const sim::ImageFeatureModel& model)
      : demo_(demonstration), model_(model) {}
  [[nodiscard]] Eigen::Vector3d cartesian_error(int k, const std::vector<Joints>& joints) const override;

 private:
  const sim::Demonstration& demo_;
  const sim::ImageFeatureModel& model_;
};

// The truth the probe's report compares with (keeps references).
class SimulatedProbeTruth final : public ProbeTruth {
 public:
  SimulatedProbeTruth(const sim::Demonstration& demonstration, const sim::ImageFeatureModel& model)
      : demo_(demonstration), model_(model) {}
  [[nodiscard]] std::size_t samples() const override { return demo_.samples(); }
  [[nodiscard]] const ImageJacobian& jacobian(std::size_t k) const override { return demo_.jacobian(k); }
  [[nodiscard]] Joints seen_pose(std::size_t k) const override;
  [[nodiscard]] ImageJacobian jacobian_at(const Joints& q) const override { return model_.jacobian(q); }
  [[nodiscard]] ProbePoseTruth pose_truth(const JacobianProbe& probe) const override;

 private:
  const sim::Demonstration& demo_;
  const sim::ImageFeatureModel& model_;
};

namespace detail {
// The trajectory and the truth of a SimulatedRunner, made before its runner.
struct SimulatedInputs {
  SimulatedInputs(const ExperimentConfig& cfg, const sim::Demonstration& trained, const sim::ImageFeatureModel& model)
      : simulated_trajectory_(simulated_trajectory(cfg, trained)), simulated_truth_(trained, model) {}
  Trajectory simulated_trajectory_;
  SimulatedGroundTruth simulated_truth_;
};
}  // namespace detail

// The runner on the simulator's demonstration `trained` (kept by reference,
// as `model`): it trains on simulated_trajectory(cfg, trained) and reports
// the Cartesian errors of SimulatedGroundTruth.
class SimulatedRunner : private detail::SimulatedInputs, public ExperimentRunner {
 public:
  SimulatedRunner(const ExperimentConfig& cfg, const sim::Demonstration& trained, const sim::ImageFeatureModel& model)
      : detail::SimulatedInputs(cfg, trained, model), ExperimentRunner(cfg, simulated_trajectory_, &simulated_truth_) {}
  SimulatedRunner(const SimulatedRunner&) = delete;
  SimulatedRunner& operator=(const SimulatedRunner&) = delete;
};

}  // namespace ilc::experiment
