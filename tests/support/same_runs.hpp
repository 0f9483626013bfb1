// Two runs of the same trials compared bit for bit (the bus against the
// simulator driven directly with the dictionary's rounding): the trials, their
// segments and events, and every sample's image error and Cartesian error.
#pragma once

#include <gtest/gtest.h>

#include "ilc/experiment/experiment_runner.hpp"

namespace ilc::test {

inline void expect_same_runs(const experiment::MethodRun& a, const experiment::MethodRun& b) {
  ASSERT_EQ(a.trials.size(), b.trials.size());
  for (std::size_t i = 0; i < a.trials.size(); ++i) {
    const experiment::TrialResult& x = a.trials[i];
    const experiment::TrialResult& y = b.trials[i];
    EXPECT_EQ(x.aborted, y.aborted) << x.abort_reason << " / " << y.abort_reason;
    ASSERT_EQ(x.samples.size(), y.samples.size()) << "trial " << x.trial;
    EXPECT_EQ(x.segment_end, y.segment_end);
    EXPECT_EQ(x.cut_at, y.cut_at);
    EXPECT_EQ(x.events, y.events);
    EXPECT_EQ(x.rms_mm, y.rms_mm) << "trial " << x.trial;  // bit-identical, not close
    EXPECT_EQ(x.first_features, y.first_features);
    for (std::size_t k = 0; k < x.samples.size(); ++k) {
      ASSERT_EQ(x.samples[k].image_norm, y.samples[k].image_norm) << "trial " << x.trial << " sample " << k;
      ASSERT_EQ(x.samples[k].cartesian, y.samples[k].cartesian) << "trial " << x.trial << " sample " << k;
    }
  }
}

}  // namespace ilc::test
