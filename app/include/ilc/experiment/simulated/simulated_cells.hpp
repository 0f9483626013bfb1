// The runner and the probe on the simulated cells of sim/: the simulator
// directly (a DirectCell in simulated time, no bus) and the in-process cell
// (the CANopen master and the simulated cell on an in-process bus), and the
// teach recorded on the in-process cell.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "ilc/canopen/describe.hpp"
#include "ilc/experiment/demonstration_recorder.hpp"
#include "ilc/experiment/experiment_runner.hpp"
#include "ilc/experiment/experiment_session.hpp"
#include "ilc/experiment/jacobian_probe_run.hpp"
#include "ilc/experiment/trajectory.hpp"
#include "ilc/loop/clock_trigger.hpp"
#include "ilc/loop/manual_clock.hpp"
#include "ilc/sim/direct_cell.hpp"
#include "ilc/sim/in_process_cell.hpp"
#include "ilc/sim/world.hpp"

namespace ilc::experiment {

namespace detail {
// The executor's settings for the simulator directly, and for the in-process
// cell (its period; its master's fault as the abort reason).
RunSetup direct_setup();
template <typename Cell>
RunSetup in_process_setup(Cell& cell) {
  RunSetup setup;
  setup.executor = cell.executor_config();
  setup.fault_text = [&cell] { return canopen::describe(cell.master().fault()); };
  setup.clear_fault = [&cell] { cell.master().clear_fault(); };
  return setup;
}
}  // namespace detail

// The cell's cameras for N image features.
template <int N>
inline constexpr std::size_t kCamerasOf = static_cast<std::size_t>(N / kFeaturesPerCamera);

// One method on the simulator directly (no bus): the loop on a DirectCell
// in simulated time, optionally with the dictionary's rounding.
template <int N>
MethodRun run_direct(BasicExperimentRunner<N>& runner, const std::string& method, sim::World& world,
                     sim::Quantisation quantisation = sim::Quantisation::kNone, const ProgressFn& progress = {}) {
  loop::ServoImage<N, kJoints> image;
  sim::BasicDirectCell<loop::ServoImage<N, kJoints>> cell(world, image, quantisation);
  loop::ManualClock clock;
  loop::ClockTrigger<loop::ManualClock> trigger(clock);
  return runner.run(method, cell, trigger, detail::direct_setup(), progress);
}

// The same over the CANopen master and the simulated cell on the in-process
// bus (which must have been brought up). Aborted trials name the master's fault.
template <int N>
MethodRun run_in_process(BasicExperimentRunner<N>& runner, const std::string& method,
                         sim::BasicInProcessCell<kCamerasOf<N>>& cell, const ProgressFn& progress = {}) {
  return runner.run(method, cell.hardware(), cell.trigger(), detail::in_process_setup(cell), progress);
}

// The probe (jacobian_probe_run.hpp) on the simulator directly or over the
// in-process bus (brought up), before the runner exists: `trained` gives the
// start and the waypoints' desired features.
template <int N>
BasicProbeRun<N> run_probe_direct(const ExperimentConfig& cfg, const BasicTrajectory<N>& trained, sim::World& world) {
  loop::ServoImage<N, kJoints> image;
  sim::BasicDirectCell<loop::ServoImage<N, kJoints>> cell(world, image);
  loop::ManualClock clock;
  loop::ClockTrigger<loop::ManualClock> trigger(clock);
  return run_probe<N>(cfg, trained, cell, trigger, detail::direct_setup());
}
template <int N>
BasicProbeRun<N> run_probe_in_process(const ExperimentConfig& cfg, const BasicTrajectory<N>& trained,
                                      sim::BasicInProcessCell<kCamerasOf<N>>& cell) {
  return run_probe<N>(cfg, trained, cell.hardware(), cell.trigger(), detail::in_process_setup(cell));
}

// Every method of the configuration, either way.
template <int N>
std::vector<NamedRun> run_methods_direct(BasicExperimentRunner<N>& runner, sim::World& world,
                                         const ProgressFn& progress = {}) {
  loop::ServoImage<N, kJoints> image;
  sim::BasicDirectCell<loop::ServoImage<N, kJoints>> cell(world, image);
  loop::ManualClock clock;
  loop::ClockTrigger<loop::ManualClock> trigger(clock);
  return run_methods(runner, cell, trigger, detail::direct_setup(), progress);
}
template <int N>
std::vector<NamedRun> run_methods_in_process(BasicExperimentRunner<N>& runner, sim::BasicInProcessCell<kCamerasOf<N>>& cell,
                                             const ProgressFn& progress = {}) {
  return run_methods(runner, cell.hardware(), cell.trigger(), detail::in_process_setup(cell), progress);
}

// The teach (demonstration_recorder.hpp) on the in-process cell (brought up),
// its SYNC period and trigger: every camera's features, camera 1's first.
template <std::size_t Cameras>
std::vector<FeaturesOf<static_cast<int>(Cameras) * kFeaturesPerCamera>> record_demonstration_in_process(
    sim::BasicInProcessCell<Cameras>& cell, int samples, const std::atomic<bool>* stop_flag = nullptr) {
  loop::ExecutorConfig executor = cell.executor_config();
  executor.stop_flag = stop_flag;
  cell.master().clear_fault();
  return record_demonstration(cell.hardware(), cell.trigger(), executor, samples,
                              [&cell] { return canopen::describe(cell.master().fault()); });
}

}  // namespace ilc::experiment
