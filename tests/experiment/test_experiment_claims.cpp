// The paper's qualitative claims on our scenario, on the exact in-process
// plant (SimPlant; the full 25-trial experiment takes well under a second).
// tools/demo runs over the loopback bus instead: test_experiment_claims_bus.cpp
// checks what holds there. See docs/experiment.md for which claims hold where.
//  - ILC-NN never leaves Omega_M during training (every trial), its segments
//    are cut and extended;
//  - Broyden improves over the first trials and then stops improving;
//  - with improved.conf, on this exact plant only, ILC-NN tracks the whole
//    5 s and ends at least 10x below Broyden (a tuned point: the codec's 1e-9 m
//    rounding is enough to lose it, docs/experiment.md).
#include <algorithm>
#include <cstdio>

#include <gtest/gtest.h>

#include "experiment_runner.hpp"
#include "ilc/core/training_events.hpp"
#include "ilc/sim/world.hpp"
#include "sim_plant.hpp"

namespace ie = ilc::experiment;

namespace {

struct Runs {
  ie::MethodRun ilc, broyden;
};

Runs run(const std::string& conf, int trials) {
  ie::ExperimentConfig cfg;
  EXPECT_EQ(ie::load_config_file(cfg, std::string(ILC_SOURCE_DIR "/tools/experiment/") + conf), "");
  cfg.trials = trials;
  ilc::sim::World world(ilc::sim::WorldConfig{});
  ie::ExperimentRunner runner(cfg, world.demonstration(), world.model());
  ie::SimPlant plant(world);
  Runs r;
  r.ilc = runner.run_ilc(plant);
  r.broyden = runner.run_broyden(plant);
  return r;
}

}  // namespace

TEST(ExperimentClaims, ImprovedConfigurationMeetsTheHeadlineOnTheExactPlant) {
  const Runs r = run("improved.conf", 25);
  ASSERT_EQ(r.ilc.trials.size(), 25u);
  int cuts = 0, extensions = 0;
  for (const auto& t : r.ilc.trials) {
    EXPECT_FALSE(t.left_permitted_region) << "trial " << t.trial;
    EXPECT_FALSE(t.aborted) << t.abort_reason;
    if (t.cut_at >= 0) ++cuts;
    if (t.events & ilc::kEventSegmentExtended) ++extensions;
  }
  EXPECT_GE(cuts, 1);
  EXPECT_GE(extensions, 1);
  const auto& last = r.ilc.trials.back();
  EXPECT_EQ(last.samples_tracked, 251);  // the whole 5 s
  EXPECT_GT(r.ilc.first_trial_all_in_omega_d, 0);
  const double ratio = r.broyden.trials.back().rms_mm / last.rms_mm;
  std::printf("final RMS: ILC-NN %.3f mm, Broyden %.3f mm, ratio %.1f; whole 5 s in Omega_D at trial %d\n",
              last.rms_mm, r.broyden.trials.back().rms_mm, ratio, r.ilc.first_trial_all_in_omega_d);
  EXPECT_GE(ratio, 10.0);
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

TEST(ExperimentClaims, PaperConfigurationTrainsWithinThePermittedRegion) {
  const Runs r = run("paper.conf", 25);
  for (const auto& t : r.ilc.trials) EXPECT_FALSE(t.left_permitted_region) << "trial " << t.trial;
  EXPECT_GE(r.ilc.trials.back().segment_end, r.ilc.trials.front().cut_at);  // segments grew
}

TEST(ExperimentClaims, RunsAreDeterministic) {
  const Runs a = run("improved.conf", 6), b = run("improved.conf", 6);
  for (std::size_t i = 0; i < a.ilc.trials.size(); ++i) {
    EXPECT_EQ(a.ilc.trials[i].rms_mm, b.ilc.trials[i].rms_mm);
    EXPECT_EQ(a.broyden.trials[i].max_feature_err, b.broyden.trials[i].max_feature_err);
  }
}
