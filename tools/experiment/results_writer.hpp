// Writes the experiment's results under out_dir (stable names and headers;
// later tools and users read them):
//   trials.csv                 one row per method and trial
//   errors_<method>_<trial>.csv per-sample errors of the traced trials
//   demonstration.csv          the desired feature trajectories (pixels), for Fig. 5
//   summary.txt                the closing summary table
#pragma once

#include <string>
#include <vector>

#include "experiment_runner.hpp"

namespace ilc::experiment {

inline constexpr const char* kTrialsHeader =
    "method,trial,segment_end_s,samples_tracked,rms_mm,max_mm,max_feature_err,left_permitted_region";
inline constexpr const char* kErrorsHeader = "time_s,ex_mm,ey_mm,ez_mm,image_err_norm";

struct NamedRun {
  std::string method;
  MethodRun run;
};

// Throws std::runtime_error when a file cannot be written.
void write_trials_csv(const std::string& path, const std::vector<NamedRun>& runs);
void write_errors_csv(const std::string& path, const TrialResult& trial);
void write_demonstration_csv(const std::string& path, const sim::Demonstration& demo, double pixel_pitch_m);
std::string summary_table(const std::vector<NamedRun>& runs, const ExperimentConfig& config);
std::string progress_line(const TrialResult& r, int trials);

}  // namespace ilc::experiment
