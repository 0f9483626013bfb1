#include "ilc/experiment/training_inputs.hpp"

#include <sstream>

#include "ilc/experiment/bounds_file.hpp"
#include "ilc/core/zero_phase_lowpass.hpp"
#include "ilc/experiment/demonstration_file.hpp"
#include "ilc/experiment/experiment_session.hpp"
#include "ilc/sim/world.hpp"

namespace ilc::experiment {

namespace {

// The world plays the teacher through its camera (World::start_demonstration).
std::vector<sim::FeatureVector> camera_recording(const ExperimentConfig& cfg) {
  sim::World world(world_config_for(cfg));
  const int samples = static_cast<int>(world.demonstration().samples());
  std::vector<sim::FeatureVector> x;
  x.reserve(static_cast<std::size_t>(samples));
  world.start_demonstration();
  for (int k = 0; k < samples; ++k) {
    x.push_back(world.camera_features());
    world.advance_demonstration();
  }
  return x;
}

std::vector<sim::FeatureVector> smoothed(std::vector<sim::FeatureVector> x, double cutoff_hz, double tau) {
  const auto f = ButterworthLowpass2<double>::design(cutoff_hz, tau);
  const int edge = static_cast<int>(0.5 / (cutoff_hz * tau));
  const int n = static_cast<int>(x.size());
  std::vector<double> channel(static_cast<std::size_t>(n));
  for (int i = 0; i < sim::kFeatures; ++i) {
    for (int k = 0; k < n; ++k) channel[static_cast<std::size_t>(k)] = x[static_cast<std::size_t>(k)](i);
    zero_phase_lowpass(f, channel.data(), n, 1, edge);
    for (int k = 0; k < n; ++k) x[static_cast<std::size_t>(k)](i) = channel[static_cast<std::size_t>(k)];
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
    std::vector<sim::FeatureVector> x;
    for (std::size_t k = 0; k < d.samples(); ++k) x.push_back(d.x_d(k));
    d = d.with_desired_features(smoothed(std::move(x), cfg.demo_smoothing_hz, d.tau()));
  }
  if (cfg.bounds_table) {
    d = d.with_jacobian_bounds(cfg.bounds_table->lower, cfg.bounds_table->upper);
    if (!cfg.bounds_table->estimate.empty()) d = d.with_jacobian_prior(cfg.bounds_table->estimate);
  }
  return d;
}

bool bounds_from_simulator(const ExperimentConfig& cfg) { return !cfg.bounds_table; }

std::string training_inputs_text(const ExperimentConfig& cfg) {
  std::ostringstream o;
  o << "desired trajectory: ";
  if (cfg.recorded_demonstration) {
    o << "recorded demonstration " << cfg.demo_features_file << " ("
      << cfg.recorded_demonstration->features.size() << " samples)";
  } else if (cfg.demonstration_noise && cfg.noise_px > 0.0) {
    o << "the simulator's recording of the teacher through the camera (" << cfg.noise_px << " px image noise)";
  } else {
    o << "the simulator's internal recording of the teacher";
  }
  if (cfg.demo_smoothing_hz > 0.0) o << ", smoothed (zero-phase low-pass at " << cfg.demo_smoothing_hz << " Hz)";
  o << "\n";
  o << "bounds (23): ";
  if (cfg.bounds_table) {
    o << "bounds file " << cfg.bounds_file
      << (cfg.bounds_table->estimate.empty() ? " (the controllers start from the lower bound)"
                                              : " with a measured Jacobian (the controllers start from it)")
      << "\n";
  } else {
    o << "the simulator's truth, J(k) -+ " << cfg.bound_fraction << " |J(k)| (simulation only)\n";
  }
  return o.str();
}

}  // namespace ilc::experiment
