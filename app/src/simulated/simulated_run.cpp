#include "ilc/experiment/simulated/simulated_run.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "ilc/experiment/demonstration_file.hpp"
#include "ilc/experiment/training_inputs.hpp"
#include "ilc/sim/pinhole_camera.hpp"
#include "ilc/sim/teacher_csv.hpp"
#include "ilc/sim/world.hpp"

namespace ilc::experiment {

sim::WorldConfig world_config_for(const ExperimentConfig& cfg) {
  sim::WorldConfig wc;
  wc.sampling.noise_px = cfg.noise_px;
  wc.sampling.latency_frames = cfg.latency_frames;
  wc.drives.lag_time_constant = cfg.drive_lag_s;
  wc.seed = cfg.seed;
  wc.jacobian_bound_fraction = cfg.bound_fraction;
  // The scenario. Each default leaves the built-in value untouched (not
  // recomputed), so the default world is today's bit for bit.
  wc.demonstration.start_joints = cfg.start_joints;
  if (!cfg.demonstration_file.empty()) wc.demonstration.submovements = sim::read_teacher_csv(cfg.demonstration_file);
  if (cfg.camera_distance != 0.0) wc.camera = sim::camera_at_distance(wc.camera, cfg.camera_distance);
  if (cfg.cameras == 2)
    wc.camera2 = sim::camera_from_view(wc.camera, cfg.camera2.azimuth_deg, cfg.camera2.elevation_deg,
                                       cfg.camera2.distance_m);
  if (cfg.drive_accel_limit != 0.0) wc.drives.acceleration_limit.setConstant(cfg.drive_accel_limit);
  wc.transport = cfg.canopen_transport ? sim::Transport::kCanOpen : sim::Transport::kIdeal;
  wc.demonstration_latency =
      cfg.demonstration_through_camera ? sim::DemonstrationLatency::kCamera : sim::DemonstrationLatency::kNone;
  return wc;
}

std::string check_world(const ExperimentConfig& cfg) {
  try {
    sim::validate(world_config_for(cfg));
  } catch (const std::exception& e) {
    const std::string what = e.what();
    return cfg.demonstration_file.empty() ? what : "sim.demonstration = " + cfg.demonstration_file + ": " + what;
  }
  return {};
}

namespace {

// The world plays the teacher through its cameras (World::start_demonstration):
// what camera `camera` records.
std::vector<Features> camera_recording(const ExperimentConfig& cfg, int camera) {
  sim::World world(world_config_for(cfg));
  const int samples = static_cast<int>(world.demonstration().samples());
  std::vector<Features> x;
  x.reserve(static_cast<std::size_t>(samples));
  world.start_demonstration();
  for (int k = 0; k < samples; ++k) {
    x.push_back(world.camera_features(static_cast<std::size_t>(camera)));
    world.advance_demonstration();
  }
  return x;
}

// Camera `camera`'s eight rows of a file's features or Jacobians.
template <typename Fixed, typename Any>
std::vector<Fixed> camera_block(const std::vector<Any>& v, int camera, const char* what) {
  std::vector<Fixed> out(v.size());
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (v[k].rows() < (camera + 1) * kFeaturesPerCamera)
      throw std::invalid_argument(std::string(what) + " has no camera " + std::to_string(camera + 1));
    out[k] = v[k].template middleRows<kFeaturesPerCamera>(camera * kFeaturesPerCamera);
  }
  return out;
}

}  // namespace

sim::Demonstration training_demonstration(const ExperimentConfig& cfg, const sim::Demonstration& simulator, int camera) {
  if (camera < 0 || camera >= cfg.cameras)
    throw std::invalid_argument("training_demonstration: no camera " + std::to_string(camera + 1));
  sim::Demonstration d = simulator;
  if (cfg.recorded_demonstration) {
    if (cfg.recorded_demonstration->cameras != cfg.cameras)
      throw std::invalid_argument("demo.features: a teach of " + std::to_string(cfg.recorded_demonstration->cameras) +
                                  " camera(s), cell.cameras is " + std::to_string(cfg.cameras));
    d = d.with_desired_features(camera_block<Features>(cfg.recorded_demonstration->features, camera, "demo.features"));
  } else if (cfg.demonstration_noise && cfg.noise_px > 0.0) {
    d = d.with_desired_features(camera_recording(cfg, camera));
  }
  if (cfg.demo_smoothing_hz > 0.0) {
    std::vector<Features> x;
    for (std::size_t k = 0; k < d.samples(); ++k) x.push_back(d.x_d(k));
    d = d.with_desired_features(smoothed_features<kFeatures>(std::move(x), cfg.demo_smoothing_hz, d.tau()));
  }
  if (cfg.bounds_table) {
    const JacobianBoundsTable& b = *cfg.bounds_table;
    if (b.cameras != cfg.cameras)
      throw std::invalid_argument("bounds.file: the Jacobians of " + std::to_string(b.cameras) +
                                  " camera(s), cell.cameras is " + std::to_string(cfg.cameras));
    d = d.with_jacobian_bounds(camera_block<ImageJacobian>(b.lower, camera, "bounds.file"),
                               camera_block<ImageJacobian>(b.upper, camera, "bounds.file"));
    if (!b.estimate.empty()) d = d.with_jacobian_prior(camera_block<ImageJacobian>(b.estimate, camera, "bounds.file"));
  }
  return d;
}

namespace {

// The cameras' demonstrations stacked, camera 1's rows first.
template <int N>
BasicTrajectory<N> stacked_trajectory(const ExperimentConfig& cfg, const std::vector<const sim::Demonstration*>& cams) {
  // Without given bounds the recording's own are the paper's, J -+ fraction |J|
  // (sim/jacobian_bounds.hpp), recorded with world_config_for(cfg)'s fraction.
  for (const sim::Demonstration* d : cams)
    if (!d->has_given_bounds() && d->jacobian_bound_fraction() != cfg.bound_fraction)
      throw std::invalid_argument("simulated_trajectory: the demonstration was recorded with bounds.fraction = " +
                                  std::to_string(d->jacobian_bound_fraction()) + ", the configuration has " +
                                  std::to_string(cfg.bound_fraction));
  const sim::Demonstration& first = *cams.front();
  const std::size_t n = first.samples();
  for (const sim::Demonstration* d : cams)
    if (d->samples() != n || d->tau() != first.tau() || d->has_jacobian_prior() != first.has_jacobian_prior())
      throw std::invalid_argument("simulated_trajectory: the cameras' demonstrations differ in length, period or prior");
  std::vector<FeaturesOf<N>> x(n);
  std::vector<ImageJacobianOf<N>> lower(n), upper(n), estimate;
  if (first.has_jacobian_prior()) estimate.resize(n);
  for (std::size_t c = 0; c < cams.size(); ++c) {
    const auto row = static_cast<Eigen::Index>(c) * kFeaturesPerCamera;
    const sim::Demonstration& d = *cams[c];
    for (std::size_t k = 0; k < n; ++k) {
      x[k].template segment<kFeaturesPerCamera>(row) = d.x_d(k);
      // a bounds file's or a probe's, or the simulator's truth -+ the fraction
      lower[k].template middleRows<kFeaturesPerCamera>(row) = d.jacobian_min(k);
      upper[k].template middleRows<kFeaturesPerCamera>(row) = d.jacobian_max(k);
      if (!estimate.empty()) estimate[k].template middleRows<kFeaturesPerCamera>(row) = d.jacobian_start(k);
    }
  }
  return BasicTrajectory<N>(first.tau(), std::move(x), first.theta_d(0), std::move(lower), std::move(upper),
                            std::move(estimate));
}

}  // namespace

Trajectory simulated_trajectory(const ExperimentConfig& cfg, const sim::Demonstration& trained) {
  return stacked_trajectory<kFeatures>(cfg, {&trained});
}

TwoCameraTrajectory simulated_trajectory(const ExperimentConfig& cfg, const sim::Demonstration& camera1,
                                         const sim::Demonstration& camera2) {
  return stacked_trajectory<kTwoCameraFeatures>(cfg, {&camera1, &camera2});
}

JacobianBoundsTable simulator_bounds_table(const sim::Demonstration& demonstration) {
  JacobianBoundsTable t;
  for (std::size_t k = 0; k < demonstration.samples(); ++k) {
    t.lower.push_back(demonstration.jacobian_min(k));
    t.upper.push_back(demonstration.jacobian_max(k));
  }
  return t;
}

Eigen::Vector3d SimulatedGroundTruth::cartesian_error(int k, const std::vector<Joints>& joints) const {
  const auto us = static_cast<std::size_t>(std::max(0, k - demo_.recording_latency_frames()));
  return model_.corners_in_world(joints[us]).col(0) - demo_.point1(us);
}

Joints SimulatedProbeTruth::seen_pose(std::size_t k) const {
  const int seen = std::max(0, static_cast<int>(k) - demo_.recording_latency_frames());
  return demo_.theta_d(static_cast<std::size_t>(seen));
}

namespace {

// The true margins and joint clearances at every pose the probe visited,
// seen by each of `models` (the cameras).
template <typename Probe>
ProbePoseTruth poses_truth(const Probe& probe, const std::vector<const sim::ImageFeatureModel*>& models) {
  ProbePoseTruth t;
  t.min_margin_px = 1e300;
  t.min_joint_clearance = 1e300;
  const auto& lim = models.front()->arm().parameters().limits;
  for (int w = 0; w < probe.waypoint_count(); ++w) {
    const auto& wp = probe.waypoint(w);
    for (int p = 0; p < wp.poses; ++p) {
      const sim::JointVector q = wp.pose_joints[static_cast<std::size_t>(p)];
      for (const sim::ImageFeatureModel* m : models) {
        const auto& cam = m->camera().parameters();
        const sim::FeatureFrame f = m->features(q);
        for (int i = 0; i < kFeaturesPerCamera; ++i) {
          const double half = 0.5 * (i % 2 == 0 ? cam.width_px : cam.height_px) * cam.pixel_pitch;
          t.min_margin_px = std::min(t.min_margin_px, (half - std::abs(f.image(i))) / cam.pixel_pitch);
        }
      }
      for (int j = 0; j < 6; ++j)
        t.min_joint_clearance = std::min(t.min_joint_clearance, std::min(q(j) - lim.lower(j), lim.upper(j) - q(j)));
      ++t.poses;
    }
  }
  return t;
}

}  // namespace

ProbePoseTruth SimulatedProbeTruth::pose_truth(const JacobianProbe& probe) const { return poses_truth(probe, {&model_}); }

TwoCameraSimulatedProbeTruth::TwoCameraSimulatedProbeTruth(const sim::Demonstration& camera1,
                                                           const sim::Demonstration& camera2,
                                                           const sim::ImageFeatureModel& model1,
                                                           const sim::ImageFeatureModel& model2)
    : demo_(camera1), model1_(model1), model2_(model2) {
  if (camera2.samples() != camera1.samples())
    throw std::invalid_argument("TwoCameraSimulatedProbeTruth: the cameras' demonstrations differ in length");
  jacobians_.resize(camera1.samples());
  for (std::size_t k = 0; k < camera1.samples(); ++k) {
    jacobians_[k].topRows<kFeaturesPerCamera>() = camera1.jacobian(k);
    jacobians_[k].bottomRows<kFeaturesPerCamera>() = camera2.jacobian(k);
  }
}

Joints TwoCameraSimulatedProbeTruth::seen_pose(std::size_t k) const {
  const int seen = std::max(0, static_cast<int>(k) - demo_.recording_latency_frames());
  return demo_.theta_d(static_cast<std::size_t>(seen));
}

ImageJacobianOf<kTwoCameraFeatures> TwoCameraSimulatedProbeTruth::jacobian_at(const Joints& q) const {
  ImageJacobianOf<kTwoCameraFeatures> j;
  j.topRows<kFeaturesPerCamera>() = model1_.jacobian(q);
  j.bottomRows<kFeaturesPerCamera>() = model2_.jacobian(q);
  return j;
}

ProbePoseTruth TwoCameraSimulatedProbeTruth::pose_truth(const JacobianProbeOf<kTwoCameraFeatures>& probe) const {
  return poses_truth(probe, {&model1_, &model2_});
}

std::vector<sim::Demonstration> training_demonstrations(const ExperimentConfig& cfg, const sim::World& world) {
  if (static_cast<int>(world.camera_count()) != cfg.cameras)
    throw std::invalid_argument("training_demonstrations: the world has " + std::to_string(world.camera_count()) +
                                " camera(s), cell.cameras is " + std::to_string(cfg.cameras));
  std::vector<sim::Demonstration> d;
  for (int c = 0; c < cfg.cameras; ++c)
    d.push_back(training_demonstration(cfg, world.demonstration(static_cast<std::size_t>(c)), c));
  return d;
}

template <>
Trajectory simulated_trajectory<kFeatures>(const ExperimentConfig& cfg, const std::vector<sim::Demonstration>& trained) {
  if (trained.size() != 1) throw std::invalid_argument("simulated_trajectory: one camera's demonstration expected");
  return simulated_trajectory(cfg, trained[0]);
}
template <>
TwoCameraTrajectory simulated_trajectory<kTwoCameraFeatures>(const ExperimentConfig& cfg,
                                                             const std::vector<sim::Demonstration>& trained) {
  if (trained.size() != 2) throw std::invalid_argument("simulated_trajectory: two cameras' demonstrations expected");
  return simulated_trajectory(cfg, trained[0], trained[1]);
}

template <>
std::unique_ptr<ProbeTruth> simulated_probe_truth<kFeatures>(const sim::World& world) {
  return std::make_unique<SimulatedProbeTruth>(world.demonstration(), world.model());
}
template <>
std::unique_ptr<BasicProbeTruth<kTwoCameraFeatures>> simulated_probe_truth<kTwoCameraFeatures>(const sim::World& world) {
  if (world.camera_count() != 2) throw std::invalid_argument("simulated_probe_truth: the world has one camera");
  return std::make_unique<TwoCameraSimulatedProbeTruth>(world.demonstration(0), world.demonstration(1), world.model(0),
                                                        world.model(1));
}

template <>
std::unique_ptr<SimulatedRunner> make_simulated_runner<kFeatures>(const ExperimentConfig& cfg,
                                                                   const std::vector<sim::Demonstration>& trained,
                                                                   const sim::World& world) {
  if (trained.size() != 1) throw std::invalid_argument("make_simulated_runner: one camera's demonstration expected");
  return std::make_unique<SimulatedRunner>(cfg, trained[0], world.model());
}
template <>
std::unique_ptr<TwoCameraSimulatedRunner> make_simulated_runner<kTwoCameraFeatures>(
    const ExperimentConfig& cfg, const std::vector<sim::Demonstration>& trained, const sim::World& world) {
  if (trained.size() != 2) throw std::invalid_argument("make_simulated_runner: two cameras' demonstrations expected");
  return std::make_unique<TwoCameraSimulatedRunner>(cfg, trained[0], trained[1], world.model(0));
}

}  // namespace ilc::experiment
