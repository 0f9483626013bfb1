// What ilc-demo and ilc-train share around the ExperimentRunner: the simulated
// world's configuration taken from the experiment's, running the configured
// methods with progress lines, and writing the result files (trials.csv,
// errors_<method>_<trial>.csv, demonstration.csv, summary.txt) under out_dir.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "experiment_config.hpp"
#include "experiment_runner.hpp"
#include "ilc/sim/world.hpp"
#include "ilc/sim/world_config.hpp"
#include "output_directory.hpp"
#include "results_writer.hpp"

namespace ilc::experiment {

// The WorldConfig fields the experiment sets (noise, latency, drive lag, seed,
// bounds, and the scenario: demonstration, start pose, camera distance, drive
// acceleration limit, transport, demonstration latency). Throws
// std::invalid_argument only for values the settings' own checks refuse.
sim::WorldConfig world_config_for(const ExperimentConfig& cfg);

// Whether the world of cfg can be built and its demonstration executed
// (sim::validate): empty, or the reason (the sample and why: joint limit, off
// the sensor margin, face turned away, too fast for the drives, ...), with the
// teacher file named if there is one.
std::string check_world(const ExperimentConfig& cfg);

// Runs every method of cfg.methods on the plant; `on_trial` sees each finished trial.
std::vector<NamedRun> run_methods(const ExperimentRunner& runner, TrialPlant& plant, const ExperimentConfig& cfg,
                                  const std::function<void(const TrialResult&)>& on_trial);

// Writes every result file into `out` (cfg.out_dir, locked since the run
// began) and returns the summary table. The files of an earlier run are
// replaced only once the whole new set is written; then its other traced
// trials (errors_*.csv) and its plots (fig*.svg) are removed, so the directory
// describes this run only. Throws OutputError (output_directory.hpp).
std::string write_outputs(OutputDirectory& out, const ExperimentConfig& cfg, const std::vector<NamedRun>& runs,
                          const sim::World& reference);

}  // namespace ilc::experiment
