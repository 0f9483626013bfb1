// Teach over the bus (docs/teach.md): the controller side records the
// camera's image features at the SYNC rate for the demonstration's length
// while the cell plays the teacher.
//
//   hardware.prepare_demonstration(0)   with the world node: TrialControl
//                                       PlayDemonstration -> Demonstrating (the
//                                       simulated world moves the cube along
//                                       the teacher's motion); a real cell: the
//                                       teacher moves it by hand meanwhile
//   K cycles of the cycle executor      read(): SYNC and the ten TPDOs; the
//                                       recording step keeps the four points;
//                                       write(): halt set-points (the drives
//                                       hold still, the arm is the teacher's)
//   hardware.end_trial()                StopTrial -> Idle
//
// Sample k is the camera's report answering the k-th SYNC after the command,
// in the PDOs' metres on the sensor (1e-9 m resolution). A missing reply, a
// lost point, a fault or a stop request ends the recording with an error:
// there is no partial demonstration.
#pragma once

#include <atomic>
#include <functional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "ilc/canopen/cell_hardware.hpp"
#include "ilc/hal/dictionary.hpp"
#include "ilc/loop/clock_trigger.hpp"
#include "ilc/loop/cycle_executor.hpp"
#include "ilc/loop/immediate_trigger.hpp"
#include "ilc/experiment/teach_geometry.hpp"
#include "ilc/experiment/trajectory.hpp"

namespace ilc::experiment {

// The recording's update step: sample k's features into a vector reserved
// before the loop (no allocation in it), halt set-points.
// Image: a loop::ServoImage of one camera's 8 features or two cameras' 16.
template <typename Image>
class DemonstrationRecording {
 public:
  static constexpr int kN = static_cast<int>(Image::kFeatures);
  using Features = FeaturesOf<kN>;
  DemonstrationRecording(Image& image, std::vector<Features>& out, int samples)
      : image_(image), out_(out), samples_(samples) {
    out_.clear();
    out_.reserve(static_cast<std::size_t>(samples));
  }
  loop::UpdateResult update(loop::Nanos, loop::Nanos) noexcept {
    Features x;
    for (int e = 0; e < kN; ++e) x(e) = image_.features[static_cast<std::size_t>(e)];
    out_.push_back(x);  // capacity reserved: no allocation
    image_.halt = true;
    return static_cast<int>(out_.size()) >= samples_ ? loop::UpdateResult::kFinished : loop::UpdateResult::kContinue;
  }

 private:
  Image& image_;
  std::vector<Features>& out_;
  int samples_;
};

// Records `samples` samples on `hardware` (a canopen::CellHardware, brought
// up) released by `trigger`: every camera's features, camera 1's first.
// Throws std::runtime_error naming what failed (with fault_text() if given).
template <typename Hardware, typename Trigger>
auto record_demonstration(Hardware& hardware, Trigger& trigger, const loop::ExecutorConfig& executor, int samples,
                          const std::function<std::string()>& fault_text = {}) {
  using Image = std::remove_reference_t<decltype(hardware.image())>;
  using Recording = DemonstrationRecording<Image>;
  auto why = [&](const std::string& what) {
    const std::string detail = fault_text ? fault_text() : std::string();
    return std::runtime_error("recording the demonstration: " + what + (detail.empty() ? "" : ": " + detail));
  };
  if (samples < 2) throw std::invalid_argument("recording the demonstration: needs at least 2 samples");
  std::vector<typename Recording::Features> features;
  Image& image = hardware.image();
  image.halt = true;
  if (hardware.prepare_demonstration(0) != loop::HardwareStatus::kOk)
    throw why("the cell did not start playing the demonstration");
  Recording recording(image, features, samples);
  loop::CycleExecutor<Hardware, Recording, Trigger> loop(hardware, recording, trigger, executor);
  const loop::RunResult r = loop.run(static_cast<std::uint64_t>(samples));
  if (r.exit != loop::LoopExit::kFinished || static_cast<int>(features.size()) != samples)
    throw why(std::string(loop::to_string(r.exit)) + " after " + std::to_string(features.size()) + " of " +
              std::to_string(samples) + " samples");
  if (hardware.end_trial() != loop::HardwareStatus::kOk) throw why("the cell did not stop the demonstration");
  image.halt = false;
  return features;
}

// The same paced by `clock`: period > 0, a SYNC every period (absolute
// deadlines, loop::ClockTrigger); 0, lockstep (the next SYNC as soon as a
// cycle is complete, loop::ImmediateTrigger), what ilc-train's --period selects.
template <typename Hardware, typename Clock>
auto record_demonstration_paced(Hardware& hardware, Clock& clock, loop::Nanos period, int samples,
                                const std::atomic<bool>* stop_flag, const std::function<std::string()>& fault_text = {}) {
  loop::ExecutorConfig executor;
  executor.period = period > 0 ? period : hal::dict::kControlPeriod;  // lockstep: the nominal period
  executor.start_delay = period > 0 ? period : 0;
  executor.stop_flag = stop_flag;
  if (period > 0) {
    loop::ClockTrigger<Clock> trigger(clock);
    return record_demonstration(hardware, trigger, executor, samples, fault_text);
  }
  loop::ImmediateTrigger<Clock> trigger(clock);
  return record_demonstration(hardware, trigger, executor, samples, fault_text);
}

// Writes the recording as a demonstration file (demonstration_file.hpp) at
// `path`, atomically (temporary file, checked writes, fsync, rename). Throws
// std::runtime_error, before writing, if the text would not read back as a
// demonstration file (e.g. a point off the sensor), and OutputError
// (output_directory.hpp) if the write fails (the old file is kept).
// N = 8 (one camera) or 16 (two).
template <int N>
void write_demonstration_file(const std::string& path, const std::vector<FeaturesOf<N>>& features, double tau,
                              const SensorGeometry& sensor);

}  // namespace ilc::experiment
