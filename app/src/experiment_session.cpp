#include "ilc/experiment/experiment_session.hpp"

#include <string>

#include "ilc/canopen/describe.hpp"
#include "ilc/experiment/bounds_file.hpp"
#include "ilc/experiment/teach_geometry.hpp"
#include "ilc/experiment/training_inputs.hpp"
#include "ilc/loop/clock_trigger.hpp"
#include "ilc/loop/manual_clock.hpp"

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

namespace {

RunSetup direct_setup() {
  RunSetup setup;
  setup.executor.period = loop::milliseconds(20);
  setup.executor.start_delay = setup.executor.period;
  return setup;
}

RunSetup in_process_setup(sim::InProcessCell& cell) {
  RunSetup setup;
  setup.executor = cell.executor_config();
  setup.fault_text = [&cell] { return canopen::describe(cell.master().fault()); };
  setup.clear_fault = [&cell] { cell.master().clear_fault(); };
  return setup;
}

}  // namespace

MethodRun run_direct(ExperimentRunner& runner, const std::string& method, sim::World& world,
                     sim::Quantisation quantisation, const ProgressFn& progress) {
  canopen::CellImage image;
  sim::DirectCell cell(world, image, quantisation);
  loop::ManualClock clock;
  loop::ClockTrigger<loop::ManualClock> trigger(clock);
  return runner.run(method, cell, trigger, direct_setup(), progress);
}

MethodRun run_in_process(ExperimentRunner& runner, const std::string& method, sim::InProcessCell& cell,
                         const ProgressFn& progress) {
  return runner.run(method, cell.hardware(), cell.trigger(), in_process_setup(cell), progress);
}

ProbeRun run_probe_direct(const ExperimentConfig& cfg, const sim::Demonstration& trained, sim::World& world) {
  canopen::CellImage image;
  sim::DirectCell cell(world, image);
  loop::ManualClock clock;
  loop::ClockTrigger<loop::ManualClock> trigger(clock);
  return run_probe(cfg, trained, cell, trigger, direct_setup());
}

ProbeRun run_probe_in_process(const ExperimentConfig& cfg, const sim::Demonstration& trained, sim::InProcessCell& cell) {
  return run_probe(cfg, trained, cell.hardware(), cell.trigger(), in_process_setup(cell));
}

void adopt_probe(ExperimentConfig& cfg, const ProbeRun& run, const std::string& file, int samples) {
  auto table = std::make_shared<JacobianBoundsTable>(probe_bounds_table(*run.probe, cfg.probe, samples, file));
  OutputDirectory::write_file_atomically(file, bounds_file_text(*table, builtin_teach_geometry().camera.pixel_pitch));
  cfg.bounds_file = file;
  cfg.bounds_table = std::move(table);
}

std::vector<NamedRun> run_methods_direct(ExperimentRunner& runner, sim::World& world, const ProgressFn& progress) {
  canopen::CellImage image;
  sim::DirectCell cell(world, image);
  loop::ManualClock clock;
  loop::ClockTrigger<loop::ManualClock> trigger(clock);
  return run_methods(runner, cell, trigger, direct_setup(), progress);
}

std::vector<NamedRun> run_methods_in_process(ExperimentRunner& runner, sim::InProcessCell& cell,
                                             const ProgressFn& progress) {
  return run_methods(runner, cell.hardware(), cell.trigger(), in_process_setup(cell), progress);
}

std::string write_outputs(OutputDirectory& out, const ExperimentConfig& cfg, const std::vector<NamedRun>& runs,
                          const sim::World& reference) {
  for (const NamedRun& nr : runs)
    for (int t : trials_to_trace(nr.run))  // trial numbers; a resumed run's start after 1
      out.add("errors_" + nr.method + "_" + std::to_string(t) + ".csv",
              errors_csv(nr.run.trials[static_cast<std::size_t>(t - nr.run.trials.front().trial)]));
  out.add("trials.csv", trials_csv(runs));
  out.add("training_inputs.txt", training_inputs_text(cfg));  // which desired trajectory and bounds (docs/teach.md)
  // The desired trajectory the run trained with (a recorded one with demo.features, docs/teach.md).
  out.add("demonstration.csv", demonstration_csv(training_demonstration(cfg, reference.demonstration()),
                                                 reference.config().camera.pixel_pitch));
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
