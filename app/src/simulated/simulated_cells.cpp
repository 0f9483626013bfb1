#include "ilc/experiment/simulated/simulated_cells.hpp"

#include <string>

#include "ilc/canopen/describe.hpp"
#include "ilc/experiment/demonstration_recorder.hpp"
#include "ilc/loop/clock_trigger.hpp"
#include "ilc/loop/manual_clock.hpp"

namespace ilc::experiment {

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

ProbeRun run_probe_direct(const ExperimentConfig& cfg, const Trajectory& trained, sim::World& world) {
  canopen::CellImage image;
  sim::DirectCell cell(world, image);
  loop::ManualClock clock;
  loop::ClockTrigger<loop::ManualClock> trigger(clock);
  return run_probe(cfg, trained, cell, trigger, direct_setup());
}

ProbeRun run_probe_in_process(const ExperimentConfig& cfg, const Trajectory& trained, sim::InProcessCell& cell) {
  return run_probe(cfg, trained, cell.hardware(), cell.trigger(), in_process_setup(cell));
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

std::vector<Features> record_demonstration_in_process(sim::InProcessCell& cell, int samples,
                                                                const std::atomic<bool>* stop_flag) {
  loop::ExecutorConfig executor = cell.executor_config();
  executor.stop_flag = stop_flag;
  cell.master().clear_fault();
  return record_demonstration(cell.hardware(), cell.trigger(), executor, samples,
                              [&cell] { return canopen::describe(cell.master().fault()); });
}

}  // namespace ilc::experiment
