// The paper's qualitative claims on our scenario, on the exact in-process
// plant (the loop on sim::DirectCell; the full 25-trial experiment takes well under a second).
// tools/demo runs over the loopback bus instead: test_experiment_claims_bus.cpp
// checks the same there. See docs/experiment.md for the figures.
//  - ILC-NN never leaves Omega_M during training (every trial);
//  - with the paper's parameters its segments are cut and extended, but the
//    whole 5 s is not trained within 25 trials on our scenario;
//  - Broyden improves over the first trials and then stops improving;
//  - with improved.conf (innovation learning, F = 22) ILC-NN is cut, trains and
//    extends its segments, tracks the whole 5 s, gets all of it inside Omega_D,
//    and ends at least 10x below Broyden;
//  - and that is not a tuned point: the neighbouring gains do too.
#include <algorithm>
#include <cstdio>
#include <functional>

#include <gtest/gtest.h>

#include "ilc/experiment/simulated/simulated_cells.hpp"
#include "ilc/experiment/simulated/simulated_run.hpp"
#include "ilc/experiment/experiment_runner.hpp"
#include "ilc/core/training_events.hpp"
#include "ilc/sim/world.hpp"
#include "ilc/experiment/experiment_session.hpp"

namespace ie = ilc::experiment;

namespace {

struct Runs {
  ie::MethodRun ilc, broyden;
};

// Runs both methods on the exact plant with tools/experiment/<conf>, after
// `adjust` (if given) has changed the configuration.
Runs run(const std::string& conf, int trials, const std::function<void(ie::ExperimentConfig&)>& adjust = {}) {
  ie::ExperimentConfig cfg;
  EXPECT_EQ(ie::load_config_file(cfg, std::string(ILC_SOURCE_DIR "/tools/experiment/") + conf), "");
  cfg.trials = trials;
  if (adjust) adjust(cfg);
  ilc::sim::World world(ilc::sim::WorldConfig{});
  ie::SimulatedRunner runner(cfg, world.demonstration(), world.model());
  Runs r;
  r.ilc = ie::run_direct(runner, "ilc", world);
  r.broyden = ie::run_direct(runner, "broyden", world);
  return r;
}

}  // namespace

TEST(ExperimentClaims, ImprovedConfigurationMeetsTheHeadline) {
  const Runs r = run("improved.conf", 25);
  ASSERT_EQ(r.ilc.trials.size(), 25u);
  int cuts = 0, extensions = 0;
  for (const auto& t : r.ilc.trials) {
    EXPECT_FALSE(t.left_permitted_region) << "trial " << t.trial;
    EXPECT_FALSE(t.aborted) << t.abort_reason;
    if (t.cut_at >= 0) ++cuts;
    if (t.events & ilc::kEventSegmentExtended) ++extensions;
  }
  EXPECT_GE(r.ilc.trials.front().cut_at, 0);  // segmented training: the first trial is cut,
  EXPECT_GE(cuts, 2);                         // (measured: at 3.12 s and 3.80 s)
  EXPECT_GE(extensions, 2);                   // and the segment is extended step by step
  const auto& last = r.ilc.trials.back();
  EXPECT_EQ(last.samples_tracked, 251);  // the whole 5 s
  EXPECT_GT(r.ilc.first_trial_all_in_omega_d, 0);
  EXPECT_TRUE(last.all_in_desired_region);
  const double ratio = r.broyden.trials.back().rms_mm / last.rms_mm;
  std::printf("final RMS: ILC-NN %.3f mm (max %.3f mm), Broyden %.3f mm, ratio %.1f; whole 5 s in Omega_D at trial %d\n",
              last.rms_mm, last.max_mm, r.broyden.trials.back().rms_mm, ratio, r.ilc.first_trial_all_in_omega_d);
  EXPECT_GE(ratio, 10.0);
}

// The headline holds over a neighbourhood of improved.conf's two changes
// (measured 12.1-24.8x), so it is a property of the method, not of one setting.
TEST(ExperimentClaims, ImprovedConfigurationIsNotATunedPoint) {
  for (double pole : {0.5, 0.6})
    for (double f : {20.0, 22.0, 25.0}) {
      const Runs r = run("improved.conf", 25, [&](ie::ExperimentConfig& c) {
        c.ilc.innovation_pole = pole;
        c.ilc.f = f;
      });
      const auto& last = r.ilc.trials.back();
      const double ratio = r.broyden.trials.back().rms_mm / last.rms_mm;
      std::printf("innovation pole %.1f, F %.0f: ILC-NN %.3f mm over %d samples, ratio %.1f\n", pole, f, last.rms_mm,
                  last.samples_tracked, ratio);
      for (const auto& t : r.ilc.trials) EXPECT_FALSE(t.left_permitted_region) << "trial " << t.trial;
      EXPECT_EQ(last.samples_tracked, 251);
      EXPECT_GE(ratio, 10.0) << "pole " << pole << ", F " << f;
    }
}

// And it keeps its lead: over 60 trials, from trial 25 on, every trial tracks
// the whole 5 s at least 10x below Broyden (measured: at least 17.9x; the RMS
// stays within 0.34-0.45 mm, the image error about 3e-6).
TEST(ExperimentClaims, ImprovedConfigurationKeepsItsLeadOver60Trials) {
  const Runs r = run("improved.conf", 60);
  ASSERT_EQ(r.ilc.trials.size(), 60u);
  double worst = 1e9;
  for (std::size_t i = 0; i < r.ilc.trials.size(); ++i) {
    const auto& t = r.ilc.trials[i];
    EXPECT_FALSE(t.left_permitted_region) << "trial " << t.trial;
    if (t.trial < 25) continue;
    EXPECT_EQ(t.samples_tracked, 251) << "trial " << t.trial;
    worst = std::min(worst, r.broyden.trials[i].rms_mm / t.rms_mm);
  }
  std::printf("trials 25-60: lowest Broyden / ILC-NN ratio %.1f\n", worst);
  EXPECT_GE(worst, 10.0);
}

// Innovation learning is what makes the difference: the same configuration
// with the paper's law (pole 0) converges and then drifts away again (measured
// 0.77 mm at trial 10, 1.32 mm at trial 25; 5.4x over the bus), while with
// pole 0.6 it falls to 0.45 mm.
TEST(ExperimentClaims, InnovationLearningHalvesTheFinalError) {
  auto final_rms = [](double pole) {
    const Runs r = run("improved.conf", 25, [&](ie::ExperimentConfig& c) { c.ilc.innovation_pole = pole; });
    for (const auto& t : r.ilc.trials) EXPECT_FALSE(t.left_permitted_region) << "trial " << t.trial;
    return r.ilc.trials.back().rms_mm;
  };
  const double paper_law = final_rms(0.0), innovation = final_rms(0.6);
  std::printf("trial 25 RMS, F = 22: pole 0 (paper law) %.3f mm, pole 0.6 %.3f mm\n", paper_law, innovation);
  EXPECT_GT(paper_law, 2.0 * innovation);
}

TEST(ExperimentClaims, BroydenImprovesAtFirstThenPlateaus) {
  const Runs r = run("paper.conf", 25);
  const auto& b = r.broyden.trials;
  ASSERT_EQ(b.size(), 25u);
  double best_early = 1e9;
  for (int i = 0; i < 10; ++i) best_early = std::min(best_early, b[i].rms_mm);
  EXPECT_LT(best_early, b[0].rms_mm);  // improves over the first trials
  // then it stops improving: the last 10 trials stay within +-20 % of each other
  double lo = 1e9, hi = 0;
  for (int i = 15; i < 25; ++i) {
    lo = std::min(lo, b[i].rms_mm);
    hi = std::max(hi, b[i].rms_mm);
  }
  std::printf("Broyden: trial 1 %.2f mm, best of 1-10 %.2f mm, trials 16-25 in [%.2f, %.2f] mm\n", b[0].rms_mm,
              best_early, lo, hi);
  EXPECT_LT(hi / lo, 1.2);
  EXPECT_GT(lo, 5.0);  // and stays far from the ILC-NN's accuracy (paper: a ~9 mm plateau)
}

TEST(ExperimentClaims, PaperConfigurationTrainsSegmentBySegmentWithinThePermittedRegion) {
  const Runs r = run("paper.conf", 25);
  int cuts = 0, extensions = 0;
  for (const auto& t : r.ilc.trials) {
    EXPECT_FALSE(t.left_permitted_region) << "trial " << t.trial;
    if (t.cut_at >= 0) ++cuts;
    if (t.events & ilc::kEventSegmentExtended) ++extensions;
  }
  EXPECT_GE(r.ilc.trials.front().cut_at, 0);  // poor initial weights: the first trial is cut
  EXPECT_GE(cuts, 2);
  EXPECT_GE(extensions, 2);
  EXPECT_GT(r.ilc.trials.back().segment_end, r.ilc.trials.front().cut_at);  // segments grew
  // On our scenario the paper's parameters do not train the whole 5 s in 25
  // trials (docs/experiment.md); if that changes, the docs must change too.
  std::printf("paper.conf, trial 25: segment end %.2f s\n", r.ilc.trials.back().segment_end_s);
  EXPECT_LT(r.ilc.trials.back().samples_tracked, 251);
}

TEST(ExperimentClaims, RunsAreDeterministic) {
  const Runs a = run("improved.conf", 6), b = run("improved.conf", 6);
  for (std::size_t i = 0; i < a.ilc.trials.size(); ++i) {
    EXPECT_EQ(a.ilc.trials[i].rms_mm, b.ilc.trials[i].rms_mm);
    EXPECT_EQ(a.broyden.trials[i].max_feature_err, b.broyden.trials[i].max_feature_err);
  }
}
