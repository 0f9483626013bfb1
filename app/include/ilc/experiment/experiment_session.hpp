// What ilc-demo and ilc-train share around the ExperimentRunner: the simulated
// world's configuration taken from the experiment's, running the configured
// methods with progress lines, and writing the result files (trials.csv,
// errors_<method>_<trial>.csv, demonstration.csv, summary.txt,
// training_inputs.txt) under out_dir.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "ilc/experiment/experiment_config.hpp"
#include "ilc/experiment/experiment_runner.hpp"
#include "ilc/experiment/jacobian_probe_run.hpp"
#include "ilc/sim/direct_cell.hpp"
#include "ilc/sim/in_process_cell.hpp"
#include "ilc/sim/world.hpp"
#include "ilc/sim/world_config.hpp"
#include "ilc/experiment/output_directory.hpp"
#include "ilc/experiment/results_writer.hpp"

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

// Runs every method of cfg.methods on the cell; `on_trial` sees each finished
// trial. Stops starting methods once the runner's stop flag is set.
template <typename Hardware, typename Trigger>
std::vector<NamedRun> run_methods(ExperimentRunner& runner, Hardware& hardware, Trigger& trigger,
                                  const RunSetup& setup, const std::function<void(const TrialResult&)>& on_trial) {
  std::vector<NamedRun> runs;
  for (const auto& m : runner.config().methods) {
    if (runner.stop_requested()) break;
    runs.push_back({m, runner.run(m, hardware, trigger, setup, on_trial)});
  }
  return runs;
}

// One method on the simulator directly (no bus): the loop on a DirectCell
// in simulated time, optionally with the dictionary's rounding.
MethodRun run_direct(ExperimentRunner& runner, const std::string& method, sim::World& world,
                     sim::Quantisation quantisation = sim::Quantisation::kNone, const ProgressFn& progress = {});
// The same over the CANopen master and the simulated cell on the in-process
// bus (which must have been brought up). Aborted trials name the master's fault.
MethodRun run_in_process(ExperimentRunner& runner, const std::string& method, sim::InProcessCell& cell,
                         const ProgressFn& progress = {});
// The probe (jacobian_probe_run.hpp) on the simulator directly or over the
// in-process bus (brought up), before the runner exists: `trained` gives the
// start and the waypoints' desired features.
ProbeRun run_probe_direct(const ExperimentConfig& cfg, const sim::Demonstration& trained, sim::World& world);
ProbeRun run_probe_in_process(const ExperimentConfig& cfg, const sim::Demonstration& trained, sim::InProcessCell& cell);

// After a finished probe: its bounds table, written atomically to `file`
// (version-2 bounds file, docs/teach.md), and set as cfg's bounds.file so
// that training_demonstration() starts the controllers from the estimate.
// Throws OutputError when the file cannot be written (cfg unchanged then).
void adopt_probe(ExperimentConfig& cfg, const ProbeRun& run, const std::string& file, int samples);

// Every method of the configuration, either way.
std::vector<NamedRun> run_methods_direct(ExperimentRunner& runner, sim::World& world, const ProgressFn& progress = {});
std::vector<NamedRun> run_methods_in_process(ExperimentRunner& runner, sim::InProcessCell& cell,
                                             const ProgressFn& progress = {});

// Writes every result file into `out` (cfg.out_dir, locked since the run
// began) and returns the summary table. The files of an earlier run are
// replaced only once the whole new set is written; then its other traced
// trials (errors_*.csv) and its plots (fig*.svg) are removed, so the directory
// describes this run only. Throws OutputError (output_directory.hpp).
std::string write_outputs(OutputDirectory& out, const ExperimentConfig& cfg, const std::vector<NamedRun>& runs,
                          const sim::World& reference);

}  // namespace ilc::experiment
