// The text of the experiment's result files (stable names and headers; later
// tools and users read them). Writing them is OutputDirectory's job
// (output_directory.hpp: checked writes, replaced whole):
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

std::string trials_csv(const std::vector<NamedRun>& runs);
std::string errors_csv(const TrialResult& trial);
std::string demonstration_csv(const sim::Demonstration& demo, double pixel_pitch_m);
std::string summary_table(const std::vector<NamedRun>& runs, const ExperimentConfig& config);
std::string progress_line(const TrialResult& r, int trials);

}  // namespace ilc::experiment
