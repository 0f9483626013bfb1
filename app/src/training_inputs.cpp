#include "ilc/experiment/training_inputs.hpp"

#include <sstream>
#include <stdexcept>
#include <utility>

#include "ilc/core/zero_phase_lowpass.hpp"
#include "ilc/experiment/bounds_file.hpp"
#include "ilc/experiment/demonstration_file.hpp"
#include "ilc/experiment/teach_geometry.hpp"

namespace ilc::experiment {

template <int N>
std::vector<FeaturesOf<N>> smoothed_features(std::vector<FeaturesOf<N>> x, double cutoff_hz, double tau) {
  const auto f = ButterworthLowpass2<double>::design(cutoff_hz, tau);
  const int edge = static_cast<int>(0.5 / (cutoff_hz * tau));
  const int n = static_cast<int>(x.size());
  std::vector<double> channel(static_cast<std::size_t>(n));
  for (int i = 0; i < N; ++i) {
    for (int k = 0; k < n; ++k) channel[static_cast<std::size_t>(k)] = x[static_cast<std::size_t>(k)](i);
    zero_phase_lowpass(f, channel.data(), n, 1, edge);
    for (int k = 0; k < n; ++k) x[static_cast<std::size_t>(k)](i) = channel[static_cast<std::size_t>(k)];
  }
  return x;
}

template <int N>
BasicTrajectory<N> trajectory_from_teach(const ExperimentConfig& cfg, bool need_bounds) {
  if (!cfg.recorded_demonstration)
    throw std::invalid_argument("a real cell trains from a taught demonstration: give demo.features = FILE (--demo FILE; "
                                "record one with --record-demo FILE)");
  if (!cfg.bounds_table && need_bounds)
    throw std::invalid_argument("a real cell needs the bounds (23): give bounds.file = FILE (--bounds FILE) or measure "
                                "them with --probe FILE; the simulator's truth exists only in simulation");
  const double tau = builtin_teach_geometry().tau;
  std::vector<FeaturesOf<N>> x = fixed_features<N>(cfg.recorded_demonstration->features, "demo.features: a teach");
  if (cfg.demo_smoothing_hz > 0.0) x = smoothed_features<N>(std::move(x), cfg.demo_smoothing_hz, tau);
  if (!cfg.bounds_table) return BasicTrajectory<N>(tau, std::move(x), cfg.start_joints, {}, {});
  const JacobianBoundsTable& b = *cfg.bounds_table;
  return BasicTrajectory<N>(tau, std::move(x), cfg.start_joints, fixed_jacobians<N>(b.lower, "bounds.file: bounds"),
                            fixed_jacobians<N>(b.upper, "bounds.file: bounds"),
                            fixed_jacobians<N>(b.estimate, "bounds.file: an estimate"));
}

template std::vector<FeaturesOf<kFeatures>> smoothed_features<kFeatures>(std::vector<FeaturesOf<kFeatures>>, double,
                                                                         double);
template std::vector<FeaturesOf<kTwoCameraFeatures>> smoothed_features<kTwoCameraFeatures>(
    std::vector<FeaturesOf<kTwoCameraFeatures>>, double, double);
template BasicTrajectory<kFeatures> trajectory_from_teach<kFeatures>(const ExperimentConfig&, bool);
template BasicTrajectory<kTwoCameraFeatures> trajectory_from_teach<kTwoCameraFeatures>(const ExperimentConfig&, bool);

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
