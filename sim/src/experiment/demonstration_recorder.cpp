#include "ilc/experiment/demonstration_recorder.hpp"

#include "ilc/canopen/describe.hpp"
#include "ilc/experiment/demonstration_file.hpp"
#include "ilc/experiment/output_directory.hpp"
#include "ilc/sim/in_process_cell.hpp"

namespace ilc::experiment {

std::vector<sim::FeatureVector> record_demonstration_in_process(sim::InProcessCell& cell, int samples,
                                                                const std::atomic<bool>* stop_flag) {
  loop::ExecutorConfig executor = cell.executor_config();
  executor.stop_flag = stop_flag;
  cell.master().clear_fault();
  return record_demonstration(cell.hardware(), cell.trigger(), executor, samples,
                              [&cell] { return canopen::describe(cell.master().fault()); });
}

void write_demonstration_file(const std::string& path, const std::vector<sim::FeatureVector>& features, double tau,
                              const sim::CameraParameters& camera) {
  OutputDirectory::write_file_atomically(path, demonstration_file_text(features, tau, camera));
}

}  // namespace ilc::experiment
