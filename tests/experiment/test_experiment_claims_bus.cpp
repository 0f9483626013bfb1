// What holds over the bus, the way tools/demo runs the experiment: the
// controller in the cycle executor over the CANopen master, the in-process
// loopback cell (simulated drive, camera and world nodes behind the CAN
// dictionary's fixed-point codecs), 25 trials.
//  - improved.conf (tools/demo's default, out/demo): ILC-NN never leaves
//    Omega_M, its first trial is cut and its segment extended step by step,
//    it tracks the whole 5 s, gets all of it inside Omega_D and ends at least
//    10x below Broyden (measured 17.9x);
//  - paper.conf (side by side, out/demo/paper): bounded training, the first
//    trial is cut and segments grow, Broyden improves and then plateaus;
//    ILC-NN ends below Broyden over the part it tracks (measured 8.1x over
//    2.66 s), but does not train the whole 5 s in 25 trials.
#include <algorithm>
#include <cstdio>

#include <gtest/gtest.h>

#include "ilc/experiment/simulated/simulated_cells.hpp"
#include "ilc/experiment/simulated/simulated_run.hpp"
#include "ilc/experiment/experiment_runner.hpp"
#include "ilc/core/training_events.hpp"
#include "ilc/experiment/experiment_session.hpp"
#include "ilc/sim/in_process_cell.hpp"

namespace ie = ilc::experiment;

namespace {

struct Runs {
  ie::MethodRun ilc, bro;
};

Runs run_over_the_bus(const char* conf) {
  ie::ExperimentConfig cfg;
  EXPECT_EQ(ie::load_config_file(cfg, std::string(ILC_SOURCE_DIR "/tools/experiment/") + conf), "");
  const ilc::sim::WorldConfig wc = ie::world_config_for(cfg);
  ilc::sim::World reference(wc);
  ie::SimulatedRunner runner(cfg, reference.demonstration(), reference.model());
  ilc::sim::InProcessCell cell(wc);
  EXPECT_TRUE(cell.bring_up());
  Runs r;
  r.ilc = ie::run_in_process(runner, "ilc", cell);
  r.bro = ie::run_in_process(runner, "broyden", cell);
  cell.shut_down();
  return r;
}

}  // namespace

TEST(ExperimentClaimsOverTheBus, ImprovedConfigurationMeetsTheHeadline) {
  const Runs r = run_over_the_bus("improved.conf");
  ASSERT_EQ(r.ilc.trials.size(), 25u);
  int extensions = 0;
  for (const auto& t : r.ilc.trials) {
    EXPECT_FALSE(t.aborted) << t.abort_reason;
    EXPECT_FALSE(t.left_permitted_region) << "trial " << t.trial;
    if (t.events & ilc::kEventSegmentExtended) ++extensions;
  }
  EXPECT_GE(r.ilc.trials.front().cut_at, 0);
  EXPECT_GE(extensions, 2);
  const auto& last = r.ilc.trials.back();
  EXPECT_EQ(last.samples_tracked, 251);
  EXPECT_TRUE(last.all_in_desired_region);
  const double ratio = r.bro.trials.back().rms_mm / last.rms_mm;
  std::printf("over the bus, improved.conf, trial 25: ILC-NN %.3f mm (max %.3f mm), Broyden %.3f mm, ratio %.1f; "
              "whole 5 s in Omega_D at trial %d\n",
              last.rms_mm, last.max_mm, r.bro.trials.back().rms_mm, ratio, r.ilc.first_trial_all_in_omega_d);
  EXPECT_GE(ratio, 10.0);
}

TEST(ExperimentClaimsOverTheBus, PaperConfiguration) {
  const Runs r = run_over_the_bus("paper.conf");
  const ie::MethodRun& ilc = r.ilc;
  const ie::MethodRun& bro = r.bro;
  ASSERT_EQ(ilc.trials.size(), 25u);
  ASSERT_EQ(bro.trials.size(), 25u);

  for (const auto& t : ilc.trials) {
    EXPECT_FALSE(t.aborted) << t.abort_reason;
    EXPECT_FALSE(t.left_permitted_region) << "trial " << t.trial;
  }
  EXPECT_GE(ilc.trials.front().cut_at, 0);  // poor initial weights: the first trial is cut
  EXPECT_GT(ilc.trials.back().segment_end, ilc.trials.front().cut_at);  // and segments grew since

  double best_early = 1e9, lo = 1e9, hi = 0;
  for (int i = 0; i < 10; ++i) best_early = std::min(best_early, bro.trials[i].rms_mm);
  for (int i = 15; i < 25; ++i) {
    lo = std::min(lo, bro.trials[i].rms_mm);
    hi = std::max(hi, bro.trials[i].rms_mm);
  }
  std::printf("Broyden over the bus: trial 1 %.2f mm, best of 1-10 %.2f mm, trials 16-25 in [%.2f, %.2f] mm\n",
              bro.trials[0].rms_mm, best_early, lo, hi);
  EXPECT_LT(best_early, bro.trials[0].rms_mm);
  EXPECT_LT(hi / lo, 1.2);

  const double ratio = bro.trials.back().rms_mm / ilc.trials.back().rms_mm;
  std::printf("over the bus, trial 25: ILC-NN %.3f mm over %d samples, Broyden %.3f mm, ratio %.1f\n",
              ilc.trials.back().rms_mm, ilc.trials.back().samples_tracked, bro.trials.back().rms_mm, ratio);
  EXPECT_GE(ratio, 2.0);
}
