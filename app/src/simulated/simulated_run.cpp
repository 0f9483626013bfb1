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

// The world plays the teacher through its camera (World::start_demonstration).
std::vector<Features> camera_recording(const ExperimentConfig& cfg) {
  sim::World world(world_config_for(cfg));
  const int samples = static_cast<int>(world.demonstration().samples());
  std::vector<Features> x;
  x.reserve(static_cast<std::size_t>(samples));
  world.start_demonstration();
  for (int k = 0; k < samples; ++k) {
    x.push_back(world.camera_features());
    world.advance_demonstration();
  }
  return x;
}

}  // namespace

sim::Demonstration training_demonstration(const ExperimentConfig& cfg, const sim::Demonstration& simulator) {
  sim::Demonstration d = simulator;
  if (cfg.recorded_demonstration) {
    d = d.with_desired_features(cfg.recorded_demonstration->features);
  } else if (cfg.demonstration_noise && cfg.noise_px > 0.0) {
    d = d.with_desired_features(camera_recording(cfg));
  }
  if (cfg.demo_smoothing_hz > 0.0) {
    std::vector<Features> x;
    for (std::size_t k = 0; k < d.samples(); ++k) x.push_back(d.x_d(k));
    d = d.with_desired_features(smoothed_features(std::move(x), cfg.demo_smoothing_hz, d.tau()));
  }
  if (cfg.bounds_table) {
    d = d.with_jacobian_bounds(cfg.bounds_table->lower, cfg.bounds_table->upper);
    if (!cfg.bounds_table->estimate.empty()) d = d.with_jacobian_prior(cfg.bounds_table->estimate);
  }
  return d;
}

Trajectory simulated_trajectory(const ExperimentConfig& cfg, const sim::Demonstration& trained) {
  // Without given bounds the recording's own are the paper's, J -+ fraction |J|
  // (sim/jacobian_bounds.hpp), recorded with world_config_for(cfg)'s fraction.
  if (!trained.has_given_bounds() && trained.jacobian_bound_fraction() != cfg.bound_fraction)
    throw std::invalid_argument("simulated_trajectory: the demonstration was recorded with bounds.fraction = " +
                                std::to_string(trained.jacobian_bound_fraction()) + ", the configuration has " +
                                std::to_string(cfg.bound_fraction));
  const std::size_t n = trained.samples();
  std::vector<Features> x(n);
  std::vector<ImageJacobian> lower(n), upper(n), estimate;
  for (std::size_t k = 0; k < n; ++k) {
    x[k] = trained.x_d(k);
    lower[k] = trained.jacobian_min(k);  // a bounds file's or a probe's, or the simulator's truth -+ the fraction
    upper[k] = trained.jacobian_max(k);
  }
  if (trained.has_jacobian_prior()) {
    estimate.resize(n);
    for (std::size_t k = 0; k < n; ++k) estimate[k] = trained.jacobian_start(k);
  }
  return Trajectory(trained.tau(), std::move(x), trained.theta_d(0), std::move(lower), std::move(upper),
                    std::move(estimate));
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

ProbePoseTruth SimulatedProbeTruth::pose_truth(const JacobianProbe& probe) const {
  ProbePoseTruth t;
  t.min_margin_px = 1e300;
  t.min_joint_clearance = 1e300;
  const auto& cam = model_.camera().parameters();
  const auto& lim = model_.arm().parameters().limits;
  for (int w = 0; w < probe.waypoint_count(); ++w) {
    const auto& wp = probe.waypoint(w);
    for (int p = 0; p < wp.poses; ++p) {
      const sim::JointVector q = wp.pose_joints[static_cast<std::size_t>(p)];
      const sim::FeatureFrame f = model_.features(q);
      for (int i = 0; i < 8; ++i) {
        const double half = 0.5 * (i % 2 == 0 ? cam.width_px : cam.height_px) * cam.pixel_pitch;
        t.min_margin_px = std::min(t.min_margin_px, (half - std::abs(f.image(i))) / cam.pixel_pitch);
      }
      for (int j = 0; j < 6; ++j)
        t.min_joint_clearance = std::min(t.min_joint_clearance, std::min(q(j) - lim.lower(j), lim.upper(j) - q(j)));
      ++t.poses;
    }
  }
  return t;
}

}  // namespace ilc::experiment
