// The text of the experiment's result files (stable names and headers; later
// tools and users read them). Writing them is OutputDirectory's job
// (output_directory.hpp: checked writes, replaced whole):
//   trials.csv                 one row per method and trial
//   errors_<method>_<trial>.csv per-sample errors of the traced trials
//   demonstration.csv          the desired feature trajectories (pixels), for Fig. 5
//   summary.txt                the closing summary table
// Without a ground truth (a real cell) the Cartesian figures are empty cells
// in the CSV files and "n/a" in the text, and summary.txt says why.
#pragma once

#include <string>
#include <vector>

#include "ilc/experiment/experiment_runner.hpp"
#include "ilc/experiment/trajectory.hpp"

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
template <int N>
std::string demonstration_csv(const BasicTrajectory<N>& demo, double pixel_pitch_m);
std::string summary_table(const std::vector<NamedRun>& runs, const ExperimentConfig& config);
std::string progress_line(const TrialResult& r, int trials);

}  // namespace ilc::experiment

namespace ilc::experiment {

// The loop's per-cycle records of every trial (RunSetup::keep_cycles) as CSV,
// one row per cycle, times in microseconds:
//   method,trial,sample,counter,halted,wake_latency_us,read_us,update_us,write_us,work_us,
//   sync_to_replies_us,sync_to_setpoints_us,sync_lateness_us,sync_period_jitter_us
// sync_to_replies: SYNC sent -> receive time of the cycle's last TPDO;
// sync_to_setpoints: SYNC sent -> the six RPDOs sent; sync_lateness (period >
// 0): the wake-up after the release; sync_period_jitter: |SYNC - previous SYNC
// - period| within a trial. Cells that do not apply are empty.
std::string cycles_csv(const std::vector<NamedRun>& runs, loop::Nanos period);

// The executor's statistics of a method's run: cycles, overruns, and the
// read / update / write times and wake-up latency (p50 / p99 / max, us), for
// the trials and for the return moves.
std::string loop_report(const NamedRun& run);

}  // namespace ilc::experiment
