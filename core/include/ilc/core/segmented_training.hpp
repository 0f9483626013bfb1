// Segmented training (paper section 4, steps 1-4) as a small state machine.
//
// The segment is x_d(0..E) (E = segment_end(), a sample index). It starts as
// the whole trajectory (t_e = t_f). During a trial:
//   - a sample with ||e|| > eps_M (outside the permitted region Omega_M) stops
//     the trial and cuts the segment there: E = that sample (step 2);
//   - a trial that tracks 0..E with every ||e|| <= eps_D (inside the desired
//     region Omega_D) trains the segment (step 3); if E < t_f the segment is
//     then extended to the whole trajectory (step 4) and the caller initialises
//     the new rows (the generalisation policy, ilc_controller.hpp).
// Training goes on after the trajectory is complete (more accuracy).
//
// This class only keeps the bookkeeping; it knows nothing about weights.
#pragma once

#include "ilc/core/training_events.hpp"

namespace ilc {

template <typename S>
class SegmentedTraining {
 public:
  enum class Phase : unsigned char { kIdle, kInTrial, kTrialFinished };

  // length: number of samples of the trajectory; initial_end: first segment end.
  void reset(int length, int initial_end) noexcept {
    length_ = length;
    end_ = initial_end;
    phase_ = Phase::kIdle;
    trials_ = 0;
    complete_ = false;
    clear_trial();
  }

  // Between trials: the bookkeeping a persisted learned state carries
  // (learned_state_codec.hpp, which has validated the values), idle, with the
  // per-trial counters as begin_trial() would clear them.
  void restore(int length, int end, int trials, bool complete, int next_sample) noexcept {
    length_ = length;
    end_ = end;
    phase_ = Phase::kIdle;
    trials_ = trials;
    complete_ = complete;
    clear_trial();
    next_ = next_sample;
  }

  Phase phase() const noexcept { return phase_; }
  int segment_end() const noexcept { return end_; }
  int length() const noexcept { return length_; }
  int trials() const noexcept { return trials_; }
  bool trajectory_complete() const noexcept { return complete_; }
  int next_sample() const noexcept { return next_; }

  void begin_trial() noexcept {
    clear_trial();
    phase_ = Phase::kInTrial;
  }

  // A sample inside Omega_M was tracked (and learned from).
  void record_sample(int k, S error_norm, S eps_d) noexcept {
    ++tracked_;
    if (error_norm > max_norm_) max_norm_ = error_norm;
    if (error_norm > max_before_cut_) max_before_cut_ = error_norm;
    if (error_norm > eps_d) all_in_d_ = false;
    next_ = k + 1;
    if (k == end_) phase_ = Phase::kTrialFinished;
  }

  // The sample k left Omega_M: the trial stops here.
  void record_cut(int k, S error_norm) noexcept {
    ++tracked_;
    if (error_norm > max_norm_) max_norm_ = error_norm;
    cut_at_ = k;
    all_in_d_ = false;
    phase_ = Phase::kTrialFinished;
  }

  // Close the trial and decide the next segment. Returns the summary; when
  // kEventSegmentExtended is set, rows segment_end_before+1 .. length-1 are new.
  TrialSummary<S> end_trial() noexcept {
    TrialSummary<S> s;
    s.trial = trials_;
    s.samples_tracked = tracked_;
    s.segment_end_before = end_;
    s.cut_at = cut_at_;
    s.max_error_norm = max_norm_;
    s.max_error_norm_before_cut = max_before_cut_;
    const bool finished = phase_ == Phase::kTrialFinished;
    if (!finished) {
      s.events |= kEventTrialAborted;
    } else if (cut_at_ >= 0) {
      s.events |= kEventTrialStopped;
      end_ = cut_at_;
      complete_ = false;
    } else if (all_in_d_) {
      s.all_in_desired_region = true;
      if (end_ < length_ - 1) {
        s.events |= kEventSegmentTrained | kEventSegmentExtended;
        end_ = length_ - 1;
      } else if (!complete_) {
        s.events |= kEventSegmentTrained | kEventTrajectoryComplete;
        complete_ = true;
      }
    }
    s.segment_end_after = end_;
    ++trials_;
    phase_ = Phase::kIdle;
    return s;
  }

 private:
  void clear_trial() noexcept {
    next_ = 0;
    tracked_ = 0;
    cut_at_ = -1;
    max_norm_ = S(0);
    max_before_cut_ = S(0);
    all_in_d_ = true;
  }

  int length_ = 0;
  int end_ = 0;
  Phase phase_ = Phase::kIdle;
  int trials_ = 0;
  bool complete_ = false;
  int next_ = 0;
  int tracked_ = 0;
  int cut_at_ = -1;
  S max_norm_ = S(0);
  S max_before_cut_ = S(0);
  bool all_in_d_ = true;
};

}  // namespace ilc
