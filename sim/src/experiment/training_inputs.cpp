#include "ilc/experiment/training_inputs.hpp"

#include <sstream>

#include "ilc/experiment/bounds_file.hpp"
#include "ilc/experiment/demonstration_file.hpp"

namespace ilc::experiment {

sim::Demonstration training_demonstration(const ExperimentConfig& cfg, const sim::Demonstration& simulator) {
  sim::Demonstration d = simulator;
  if (cfg.recorded_demonstration) d = d.with_desired_features(cfg.recorded_demonstration->features);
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
      << cfg.recorded_demonstration->features.size() << " samples)\n";
  } else {
    o << "the simulator's internal recording of the teacher\n";
  }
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
