#include "experiment_session.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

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
  if (!cfg.demonstration_file.empty()) wc.demonstration.submovements = cfg.demonstration_rows;
  if (cfg.camera_distance != 0.0) wc.camera = sim::camera_at_distance(wc.camera, cfg.camera_distance);
  if (cfg.drive_accel_limit != 0.0) wc.drives.acceleration_limit.setConstant(cfg.drive_accel_limit);
  wc.transport = cfg.transport;
  wc.demonstration_latency = cfg.demonstration_latency;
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

std::vector<NamedRun> run_methods(const ExperimentRunner& runner, TrialPlant& plant, const ExperimentConfig& cfg,
                                  const std::function<void(const TrialResult&)>& on_trial) {
  std::vector<NamedRun> runs;
  for (const auto& m : cfg.methods) runs.push_back({m, runner.run(m, plant, on_trial)});
  return runs;
}

std::string write_outputs(const ExperimentConfig& cfg, const std::vector<NamedRun>& runs,
                          const sim::World& reference) {
  std::filesystem::create_directories(cfg.out_dir);
  // Remove what an earlier run left here (its traced trials and its plots), so
  // the directory describes this run only: plot-demo draws every errors_*.csv.
  for (const auto& entry : std::filesystem::directory_iterator(cfg.out_dir)) {
    const std::string name = entry.path().filename().string();
    const bool traced = name.rfind("errors_", 0) == 0 && name.size() > 4 && name.substr(name.size() - 4) == ".csv";
    const bool plot = name.rfind("fig", 0) == 0 && name.size() > 4 && name.substr(name.size() - 4) == ".svg";
    if (entry.is_regular_file() && (traced || plot)) std::filesystem::remove(entry.path());
  }
  for (const NamedRun& nr : runs)
    for (int t : trials_to_trace(nr.run))
      write_errors_csv(cfg.out_dir + "/errors_" + nr.method + "_" + std::to_string(t) + ".csv",
                       nr.run.trials[static_cast<std::size_t>(t - 1)]);
  write_trials_csv(cfg.out_dir + "/trials.csv", runs);
  write_demonstration_csv(cfg.out_dir + "/demonstration.csv", reference.demonstration(),
                          reference.config().camera.pixel_pitch);
  const std::string summary = summary_table(runs, cfg);
  const std::string path = cfg.out_dir + "/summary.txt";
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw std::runtime_error("cannot write " + path);
  const bool ok = std::fputs(summary.c_str(), f) >= 0;
  if (std::fclose(f) != 0 || !ok) throw std::runtime_error("cannot write " + path);
  return summary;
}

}  // namespace ilc::experiment
