// What a trial reports to the user: events (a bit set, several can happen at
// the end of one trial) and a summary. Users log these; core/ prints nothing.
#pragma once

#include <cstdint>

namespace ilc {

enum TrainingEvent : std::uint8_t {
  kEventNone = 0,
  kEventTrialStopped = 1u << 0,         // the error left Omega_M; the segment was cut there
  kEventSegmentTrained = 1u << 1,       // every sample of the segment was inside Omega_D
  kEventSegmentExtended = 1u << 2,      // the segment was extended towards t_f
  kEventTrajectoryComplete = 1u << 3,   // the whole trajectory is inside Omega_D (first time)
  kEventTrialAborted = 1u << 4,         // end_trial() before the segment was finished
};

template <typename S>
struct TrialSummary {
  int trial = 0;               // 0-based index of the trial that just ended
  int samples_tracked = 0;     // samples measured in this trial (including a cut sample)
  int segment_end_before = 0;  // last sample index of the segment this trial tracked
  int segment_end_after = 0;   // ... of the segment the next trial will track
  int cut_at = -1;             // sample where the trial stopped (-1: not stopped)
  S max_error_norm = S(0);     // max ||e(k)|| over the tracked samples
  S max_error_norm_before_cut = S(0);  // ... excluding the cut sample
  bool all_in_desired_region = false;  // every tracked sample had ||e|| <= eps_D and no cut
  std::uint8_t events = kEventNone;
};

}  // namespace ilc
