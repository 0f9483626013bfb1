// What ilc-demo and ilc-train share around the ExperimentRunner: running the
// configured methods with progress lines, taking a probe's bounds, and
// writing the result files (trials.csv,
// errors_<method>_<trial>.csv, demonstration.csv, summary.txt,
// training_inputs.txt) under out_dir.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "ilc/experiment/experiment_config.hpp"
#include "ilc/experiment/experiment_runner.hpp"
#include "ilc/experiment/jacobian_probe_run.hpp"
#include "ilc/experiment/trajectory.hpp"
#include "ilc/experiment/output_directory.hpp"
#include "ilc/experiment/results_writer.hpp"

namespace ilc::experiment {

// Runs every method of cfg.methods on the cell; `on_trial` sees each finished
// trial. Stops starting methods once the runner's stop flag is set.
template <int N, typename Hardware, typename Trigger>
std::vector<NamedRun> run_methods(BasicExperimentRunner<N>& runner, Hardware& hardware, Trigger& trigger,
                                  const RunSetup& setup, const std::function<void(const TrialResult&)>& on_trial) {
  std::vector<NamedRun> runs;
  for (const auto& m : runner.config().methods) {
    if (runner.stop_requested()) break;
    runs.push_back({m, runner.run(m, hardware, trigger, setup, on_trial)});
  }
  return runs;
}

// After a finished probe: its bounds table, written atomically to `file`
// (version-2 bounds file, docs/teach.md), and set as cfg's bounds.file so
// that the trajectory made from cfg next starts the controllers from the estimate.
// Throws OutputError when the file cannot be written (cfg unchanged then).
template <int N>
void adopt_probe(ExperimentConfig& cfg, const BasicProbeRun<N>& run, const std::string& file, int samples);

// Writes every result file into `out` (cfg.out_dir, locked since the run
// began) and returns the summary table. The files of an earlier run are
// replaced only once the whole new set is written; then its other traced
// trials (errors_*.csv) and its plots (fig*.svg) are removed, so the directory
// describes this run only. demonstration.csv is `trained`, the desired
// trajectory the run trained with. Throws OutputError (output_directory.hpp).
template <int N>
std::string write_outputs(OutputDirectory& out, const ExperimentConfig& cfg, const std::vector<NamedRun>& runs,
                          const BasicTrajectory<N>& trained);

}  // namespace ilc::experiment
