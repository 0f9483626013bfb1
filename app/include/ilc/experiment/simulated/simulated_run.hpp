// The application on the simulated cell (target ilc_app_simulated, which
// links sim/; the application itself, ilc_app, does not): the world built
// from the configuration's sim.* settings, the simulator's recording of the
// teacher turned into the trajectory the controllers train on, and the ground
// truth the runner and the probe's report take their Cartesian and true
// figures from (ground_truth.hpp, jacobian_probe_run.hpp's ProbeTruth).
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "ilc/experiment/bounds_file.hpp"
#include "ilc/experiment/experiment_config.hpp"
#include "ilc/experiment/experiment_runner.hpp"
#include "ilc/experiment/ground_truth.hpp"
#include "ilc/experiment/jacobian_probe_run.hpp"
#include "ilc/experiment/trajectory.hpp"
#include "ilc/sim/demonstration.hpp"
#include "ilc/sim/image_feature_model.hpp"
#include "ilc/sim/world.hpp"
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
// With cell.cameras = 2 each camera has its own: `camera` (0 or 1) picks the
// camera whose recording `simulator` is, and its rows of the files.
sim::Demonstration training_demonstration(const ExperimentConfig& cfg, const sim::Demonstration& simulator,
                                          int camera = 0);

// `trained` as the application's trajectory: its desired features and start,
// and its bounds (23) - the given ones (a bounds file or a probe, with the
// estimate) or the recording's own from the simulator's truth, J(k) -+
// bounds.fraction |J(k)|. Throws std::invalid_argument when the recording's
// fraction is not cfg's (it was not recorded with world_config_for(cfg)).
Trajectory simulated_trajectory(const ExperimentConfig& cfg, const sim::Demonstration& trained);
// Two cameras: camera 1's rows, then camera 2's (the same checks for each).
TwoCameraTrajectory simulated_trajectory(const ExperimentConfig& cfg, const sim::Demonstration& camera1,
                                         const sim::Demonstration& camera2);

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

// The same for two cameras: J stacked, camera 1's rows first; the seen pose
// is camera 1's recording's (both are recorded with the same latency).
// Keeps references to the demonstration of camera 1 and to both models.
class TwoCameraSimulatedProbeTruth final : public BasicProbeTruth<kTwoCameraFeatures> {
 public:
  TwoCameraSimulatedProbeTruth(const sim::Demonstration& camera1, const sim::Demonstration& camera2,
                               const sim::ImageFeatureModel& model1, const sim::ImageFeatureModel& model2);
  [[nodiscard]] std::size_t samples() const override { return jacobians_.size(); }
  [[nodiscard]] const ImageJacobian& jacobian(std::size_t k) const override { return jacobians_[k]; }
  [[nodiscard]] Joints seen_pose(std::size_t k) const override;
  [[nodiscard]] ImageJacobian jacobian_at(const Joints& q) const override;
  [[nodiscard]] ProbePoseTruth pose_truth(const JacobianProbeOf<kTwoCameraFeatures>& probe) const override;

 private:
  const sim::Demonstration& demo_;
  const sim::ImageFeatureModel& model1_;
  const sim::ImageFeatureModel& model2_;
  std::vector<ImageJacobian> jacobians_;
};

namespace detail {
// The trajectory and the truth of a SimulatedRunner, made before its runner.
struct SimulatedInputs {
  SimulatedInputs(const ExperimentConfig& cfg, const sim::Demonstration& trained, const sim::ImageFeatureModel& model)
      : simulated_trajectory_(simulated_trajectory(cfg, trained)), simulated_truth_(trained, model) {}
  Trajectory simulated_trajectory_;
  SimulatedGroundTruth simulated_truth_;
};
struct TwoCameraSimulatedInputs {
  TwoCameraSimulatedInputs(const ExperimentConfig& cfg, const sim::Demonstration& camera1,
                           const sim::Demonstration& camera2, const sim::ImageFeatureModel& model1)
      : simulated_trajectory_(simulated_trajectory(cfg, camera1, camera2)), simulated_truth_(camera1, model1) {}
  TwoCameraTrajectory simulated_trajectory_;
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

// The same with two cameras: it trains on the stacked 16 features of both
// demonstrations and reports point 1's Cartesian errors through camera 1's
// (the same teacher: the ground truth does not depend on the camera).
class TwoCameraSimulatedRunner : private detail::TwoCameraSimulatedInputs, public TwoCameraExperimentRunner {
 public:
  TwoCameraSimulatedRunner(const ExperimentConfig& cfg, const sim::Demonstration& camera1,
                           const sim::Demonstration& camera2, const sim::ImageFeatureModel& model1)
      : detail::TwoCameraSimulatedInputs(cfg, camera1, camera2, model1),
        TwoCameraExperimentRunner(cfg, simulated_trajectory_, &simulated_truth_) {}
  TwoCameraSimulatedRunner(const TwoCameraSimulatedRunner&) = delete;
  TwoCameraSimulatedRunner& operator=(const TwoCameraSimulatedRunner&) = delete;
};

// Every camera's training demonstration of `world` (training_demonstration
// for each of cfg.cameras), camera 1's first.
std::vector<sim::Demonstration> training_demonstrations(const ExperimentConfig& cfg, const sim::World& world);

// The trajectory the runner of N features trains on for those demonstrations
// (simulated_trajectory of one or of both), the probe's truth of `world`, and
// the runner, which keeps references to `trained` and `world`.
template <int N>
BasicTrajectory<N> simulated_trajectory(const ExperimentConfig& cfg, const std::vector<sim::Demonstration>& trained);
template <int N>
std::unique_ptr<BasicProbeTruth<N>> simulated_probe_truth(const sim::World& world);
template <int N>
using SimulatedRunnerOf = std::conditional_t<N == kFeatures, SimulatedRunner, TwoCameraSimulatedRunner>;
template <int N>
std::unique_ptr<SimulatedRunnerOf<N>> make_simulated_runner(const ExperimentConfig& cfg,
                                                            const std::vector<sim::Demonstration>& trained,
                                                            const sim::World& world);

}  // namespace ilc::experiment
