#include "ilc/experiment/experiment_session.hpp"

#include <string>

#include "ilc/experiment/bounds_file.hpp"
#include "ilc/experiment/teach_geometry.hpp"
#include "ilc/experiment/training_inputs.hpp"

namespace ilc::experiment {

template <int N>
void adopt_probe(ExperimentConfig& cfg, const BasicProbeRun<N>& run, const std::string& file, int samples) {
  auto table = std::make_shared<JacobianBoundsTable>(probe_bounds_table<N>(*run.probe, cfg.probe, samples, file));
  OutputDirectory::write_file_atomically(file, bounds_file_text(*table, builtin_teach_geometry().sensor.pixel_pitch));
  cfg.bounds_file = file;
  cfg.bounds_table = std::move(table);
}

template <int N>
std::string write_outputs(OutputDirectory& out, const ExperimentConfig& cfg, const std::vector<NamedRun>& runs,
                          const BasicTrajectory<N>& trained) {
  for (const NamedRun& nr : runs)
    for (int t : trials_to_trace(nr.run))  // trial numbers; a resumed run's start after 1
      out.add("errors_" + nr.method + "_" + std::to_string(t) + ".csv",
              errors_csv(nr.run.trials[static_cast<std::size_t>(t - nr.run.trials.front().trial)]));
  out.add("trials.csv", trials_csv(runs));
  out.add("training_inputs.txt", training_inputs_text(cfg));  // which desired trajectory and bounds (docs/teach.md)
  // The desired trajectory the run trained with (a recorded one with demo.features, docs/teach.md).
  out.add("demonstration.csv", demonstration_csv<N>(trained, builtin_teach_geometry().sensor.pixel_pitch));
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

template void adopt_probe<kFeatures>(ExperimentConfig&, const BasicProbeRun<kFeatures>&, const std::string&, int);
template void adopt_probe<kTwoCameraFeatures>(ExperimentConfig&, const BasicProbeRun<kTwoCameraFeatures>&,
                                              const std::string&, int);
template std::string write_outputs<kFeatures>(OutputDirectory&, const ExperimentConfig&, const std::vector<NamedRun>&,
                                              const BasicTrajectory<kFeatures>&);
template std::string write_outputs<kTwoCameraFeatures>(OutputDirectory&, const ExperimentConfig&,
                                                       const std::vector<NamedRun>&,
                                                       const BasicTrajectory<kTwoCameraFeatures>&);

}  // namespace ilc::experiment
