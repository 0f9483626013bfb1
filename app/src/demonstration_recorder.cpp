#include "ilc/experiment/demonstration_recorder.hpp"

#include "ilc/canopen/describe.hpp"
#include "ilc/experiment/demonstration_file.hpp"
#include "ilc/experiment/numeric_csv.hpp"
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
  const std::string text = demonstration_file_text(features, tau, camera);
  // What is written must read back (--demo): e.g. a point the camera reported
  // off the sensor is refused here, before anything is written.
  try {
    (void)parse_demonstration_file(text, path, TeachGeometry{static_cast<int>(features.size()), tau, camera});
  } catch (const InputFileError& e) {
    throw std::runtime_error(std::string("the recording is not a valid demonstration, nothing written: ") + e.what());
  }
  OutputDirectory::write_file_atomically(path, text);
}

}  // namespace ilc::experiment
