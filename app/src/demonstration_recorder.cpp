#include "ilc/experiment/demonstration_recorder.hpp"

#include "ilc/experiment/demonstration_file.hpp"
#include "ilc/experiment/numeric_csv.hpp"
#include "ilc/experiment/output_directory.hpp"

namespace ilc::experiment {

template <int N>
void write_demonstration_file(const std::string& path, const std::vector<FeaturesOf<N>>& features, double tau,
                              const SensorGeometry& sensor) {
  const std::string text = demonstration_file_text<N>(features, tau, sensor);
  // What is written must read back (--demo): e.g. a point the camera reported
  // off the sensor is refused here, before anything is written.
  try {
    (void)parse_demonstration_file(text, path, TeachGeometry{static_cast<int>(features.size()), tau, sensor});
  } catch (const InputFileError& e) {
    throw std::runtime_error(std::string("the recording is not a valid demonstration, nothing written: ") + e.what());
  }
  OutputDirectory::write_file_atomically(path, text);
}

template void write_demonstration_file<kFeatures>(const std::string&, const std::vector<FeaturesOf<kFeatures>>&, double,
                                                 const SensorGeometry&);
template void write_demonstration_file<kTwoCameraFeatures>(const std::string&,
                                                          const std::vector<FeaturesOf<kTwoCameraFeatures>>&, double,
                                                          const SensorGeometry&);

}  // namespace ilc::experiment
