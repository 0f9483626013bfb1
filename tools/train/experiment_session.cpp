#include "experiment_session.hpp"

#include <string>

namespace ilc::experiment {

sim::WorldConfig world_config_for(const ExperimentConfig& cfg) {
  sim::WorldConfig wc;
  wc.sampling.noise_px = cfg.noise_px;
  wc.sampling.latency_frames = cfg.latency_frames;
  wc.drives.lag_time_constant = cfg.drive_lag_s;
  wc.seed = cfg.seed;
  wc.jacobian_bound_fraction = cfg.bound_fraction;
  return wc;
}

std::vector<NamedRun> run_methods(const ExperimentRunner& runner, TrialPlant& plant, const ExperimentConfig& cfg,
                                  const std::function<void(const TrialResult&)>& on_trial) {
  std::vector<NamedRun> runs;
  for (const auto& m : cfg.methods) {
    if (runner.stop_requested()) break;
    runs.push_back({m, runner.run(m, plant, on_trial)});
  }
  return runs;
}

std::string write_outputs(OutputDirectory& out, const ExperimentConfig& cfg, const std::vector<NamedRun>& runs,
                          const sim::World& reference) {
  for (const NamedRun& nr : runs)
    for (int t : trials_to_trace(nr.run))
      out.add("errors_" + nr.method + "_" + std::to_string(t) + ".csv",
              errors_csv(nr.run.trials[static_cast<std::size_t>(t - 1)]));
  out.add("trials.csv", trials_csv(runs));
  out.add("demonstration.csv", demonstration_csv(reference.demonstration(), reference.config().camera.pixel_pitch));
  const std::string summary = summary_table(runs, cfg);
  out.add("summary.txt", summary);
  // What an earlier run left that this one does not replace: its other traced
  // trials and its plots (plot-demo draws every errors_*.csv).
  out.commit([](const std::string& name) {
    auto ends_with = [&](const char* tail) {
      const std::size_t n = std::char_traits<char>::length(tail);
      return name.size() > n && name.compare(name.size() - n, n, tail) == 0;
    };
    return (name.rfind("errors_", 0) == 0 && ends_with(".csv")) || (name.rfind("fig", 0) == 0 && ends_with(".svg"));
  });
  return summary;
}

}  // namespace ilc::experiment
