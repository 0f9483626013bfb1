// The runner and the probe on the simulated cells of sim/: the simulator
// directly (a DirectCell in simulated time, no bus) and the in-process cell
// (the CANopen master and the simulated cell on an in-process bus), and the
// teach recorded on the in-process cell.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "ilc/experiment/experiment_runner.hpp"
#include "ilc/experiment/experiment_session.hpp"
#include "ilc/experiment/jacobian_probe_run.hpp"
#include "ilc/experiment/trajectory.hpp"
#include "ilc/sim/direct_cell.hpp"
#include "ilc/sim/in_process_cell.hpp"
#include "ilc/sim/world.hpp"

namespace ilc::experiment {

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
ProbeRun run_probe_direct(const ExperimentConfig& cfg, const Trajectory& trained, sim::World& world);
ProbeRun run_probe_in_process(const ExperimentConfig& cfg, const Trajectory& trained, sim::InProcessCell& cell);

// Every method of the configuration, either way.
std::vector<NamedRun> run_methods_direct(ExperimentRunner& runner, sim::World& world, const ProgressFn& progress = {});
std::vector<NamedRun> run_methods_in_process(ExperimentRunner& runner, sim::InProcessCell& cell,
                                             const ProgressFn& progress = {});

// The teach (demonstration_recorder.hpp) on the in-process cell (brought up),
// its SYNC period and trigger.
std::vector<Features> record_demonstration_in_process(sim::InProcessCell& cell, int samples,
                                                      const std::atomic<bool>* stop_flag = nullptr);

}  // namespace ilc::experiment
