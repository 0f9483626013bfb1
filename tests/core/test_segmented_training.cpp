// The segmented-training state machine on its own (section 4, steps 1-4).
#include <gtest/gtest.h>

#include "ilc/core/segmented_training.hpp"

using T = ilc::SegmentedTraining<double>;

namespace {
// Track samples 0..end with the given norm; returns the summary.
ilc::TrialSummary<double> full_trial(T& t, double norm, double eps_d = 1.0) {
  t.begin_trial();
  for (int k = 0; k <= t.segment_end(); ++k) t.record_sample(k, norm, eps_d);
  return t.end_trial();
}
}  // namespace

TEST(SegmentedTrainingMachine, StartsWithTheWholeTrajectory) {
  T t;
  t.reset(100, 99);
  EXPECT_EQ(t.segment_end(), 99);
  EXPECT_EQ(t.phase(), T::Phase::kIdle);
}

TEST(SegmentedTrainingMachine, CutThenTrainThenExtendThenComplete) {
  T t;
  t.reset(100, 99);
  // trial 0: leaves Omega_M at sample 30
  t.begin_trial();
  for (int k = 0; k < 30; ++k) t.record_sample(k, 0.5, 1.0);
  t.record_cut(30, 5.0);
  EXPECT_EQ(t.phase(), T::Phase::kTrialFinished);
  auto s = t.end_trial();
  EXPECT_EQ(s.events, ilc::kEventTrialStopped);
  EXPECT_EQ(s.cut_at, 30);
  EXPECT_EQ(s.samples_tracked, 31);
  EXPECT_EQ(s.segment_end_after, 30);
  EXPECT_DOUBLE_EQ(s.max_error_norm, 5.0);
  EXPECT_DOUBLE_EQ(s.max_error_norm_before_cut, 0.5);
  // trial 1: segment tracked but not all inside Omega_D: no change
  s = full_trial(t, 2.0);
  EXPECT_EQ(s.events, ilc::kEventNone);
  EXPECT_EQ(s.segment_end_after, 30);
  // trial 2: all inside Omega_D: trained and extended to t_f
  s = full_trial(t, 0.5);
  EXPECT_EQ(s.events, ilc::kEventSegmentTrained | ilc::kEventSegmentExtended);
  EXPECT_EQ(s.segment_end_before, 30);
  EXPECT_EQ(s.segment_end_after, 99);
  // trial 3: the whole trajectory inside Omega_D: complete, once
  s = full_trial(t, 0.5);
  EXPECT_EQ(s.events, ilc::kEventSegmentTrained | ilc::kEventTrajectoryComplete);
  EXPECT_TRUE(t.trajectory_complete());
  s = full_trial(t, 0.5);
  EXPECT_EQ(s.events, ilc::kEventNone);
  EXPECT_EQ(t.trials(), 5);
}

TEST(SegmentedTrainingMachine, AbortedTrialChangesNoSegment) {
  T t;
  t.reset(50, 49);
  t.begin_trial();
  t.record_sample(0, 0.1, 1.0);
  const auto s = t.end_trial();
  EXPECT_EQ(s.events, ilc::kEventTrialAborted);
  EXPECT_EQ(s.segment_end_after, 49);
}

TEST(SegmentedTrainingMachine, CutAfterCompletionClearsCompletion) {
  T t;
  t.reset(20, 19);
  full_trial(t, 0.1);
  ASSERT_TRUE(t.trajectory_complete());
  t.begin_trial();
  t.record_cut(0 + 5, 9.0);
  const auto s = t.end_trial();
  EXPECT_EQ(s.segment_end_after, 5);
  EXPECT_FALSE(t.trajectory_complete());
}
