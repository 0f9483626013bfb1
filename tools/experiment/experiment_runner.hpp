// The paper's experiment (section 5): ILC-NN and dynamic Broyden, each for
// `trials` trials on the same plant, every trial from the demonstration's
// start. One runner, used by tools/demo (in-process or over a bus) and by the
// tests. The runner measures everything it reports itself: image errors from
// the camera features it hands to the controller, Cartesian errors of feature
// point 1 from the joint positions through the simulator's kinematics (ground
// truth for reporting only; the controllers never see it).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "experiment_config.hpp"
#include "ilc/sim/demonstration.hpp"
#include "ilc/sim/image_feature_model.hpp"
#include "trial_plant.hpp"

namespace ilc::experiment {

struct SampleError {
  double t = 0;                                      // [s]
  Eigen::Vector3d cartesian = Eigen::Vector3d::Zero();  // point 1, robot minus demonstration [m]
  double image_norm = 0;                              // ||x_d(k) - x(k)|| [m on the sensor]
};

struct TrialResult {
  std::string method;  // "ilc" or "broyden"
  int trial = 0;       // 1-based
  int segment_end = 0;        // last sample of the segment this trial tracked
  double segment_end_s = 0;   // ... in seconds
  int samples_tracked = 0;
  double rms_mm = 0;          // point 1, over the tracked samples
  double max_mm = 0;
  double max_feature_err = 0;  // largest image-error norm
  bool left_permitted_region = false;  // a tracked sample other than the cut one had ||e|| > eps_M
  int cut_at = -1;
  bool all_in_desired_region = false;
  std::uint8_t events = 0;     // ilc::TrainingEvent bits (ILC only)
  bool aborted = false;
  std::string abort_reason;
  std::vector<SampleError> samples;
};

struct MethodRun {
  std::vector<TrialResult> trials;
  int first_trial_all_in_omega_d = -1;  // 1-based; whole trajectory inside Omega_D (ILC)
};

using ProgressFn = std::function<void(const TrialResult&)>;

class ExperimentRunner {
 public:
  ExperimentRunner(const ExperimentConfig& config, const sim::Demonstration& demonstration,
                   const sim::ImageFeatureModel& model);

  MethodRun run_ilc(TrialPlant& plant, const ProgressFn& progress = {}) const;
  MethodRun run_broyden(TrialPlant& plant, const ProgressFn& progress = {}) const;
  MethodRun run(const std::string& method, TrialPlant& plant, const ProgressFn& progress = {}) const;

  // A flag (set by a SIGINT/SIGTERM handler) checked after every step, before
  // its command is applied: once it is set the running trial ends as aborted
  // ("interrupted"), the plant is stopped as at any trial's end, and no further
  // trial starts.
  void set_stop_flag(const std::atomic<bool>* stop) { stop_ = stop; }
  [[nodiscard]] bool stop_requested() const { return stop_ != nullptr && stop_->load(); }

 private:
  template <typename Kernel>
  MethodRun run_ilc_with(TrialPlant& plant, const ProgressFn& progress) const;
  template <typename StepFn>
  void run_samples(TrialPlant& plant, int trial, TrialResult& r, StepFn&& step) const;
  SampleError measure(int k, const std::vector<Joints>& joints, const Features& features) const;
  void finish(TrialResult& r) const;

  ExperimentConfig config_;
  const sim::Demonstration& demo_;
  const sim::ImageFeatureModel& model_;
  const std::atomic<bool>* stop_ = nullptr;
};

// Trials whose per-sample errors are written out (paper Figs. 7-9): the first,
// the first of each new segment, and the last.
std::vector<int> trials_to_trace(const MethodRun& run);

}  // namespace ilc::experiment
