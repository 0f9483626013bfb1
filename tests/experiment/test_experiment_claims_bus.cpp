// What holds over the bus, the way tools/demo runs the experiment: the
// in-process loopback cell (simulated drive, camera and world nodes behind the
// CAN dictionary's fixed-point codecs), paper parameters, 25 trials.
//  - bounded training: ILC-NN never leaves Omega_M except at the cut samples;
//  - segmented training: the first trial is cut, later segments grow;
//  - Broyden improves over the first trials and then plateaus;
//  - ILC-NN ends below Broyden (measured 3.9x over its tracked 3.08 s). The
//    paper's 10x over the whole 5 s is NOT reached here (docs/experiment.md);
//    this test asserts the weaker claim that does hold, at 2x.
#include <algorithm>
#include <cstdio>

#include <gtest/gtest.h>

#include "experiment_runner.hpp"
#include "experiment_session.hpp"
#include "in_process_cell.hpp"

namespace ie = ilc::experiment;

TEST(ExperimentClaimsOverTheBus, PaperConfiguration) {
  ie::ExperimentConfig cfg;
  ASSERT_EQ(ie::load_config_file(cfg, ILC_SOURCE_DIR "/tools/experiment/paper.conf"), "");
  const ilc::sim::WorldConfig wc = ie::world_config_for(cfg);
  ilc::sim::World reference(wc);
  ie::ExperimentRunner runner(cfg, reference.demonstration(), reference.model());
  ilc::train::InProcessCell cell(wc);
  ASSERT_TRUE(cell.plant().start_network()) << cell.plant().last_error();
  const ie::MethodRun ilc = runner.run_ilc(cell.plant());
  const ie::MethodRun bro = runner.run_broyden(cell.plant());
  cell.plant().stop_network();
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
  EXPECT_LT(best_early, bro.trials[0].rms_mm);
  EXPECT_LT(hi / lo, 1.2);

  const double ratio = bro.trials.back().rms_mm / ilc.trials.back().rms_mm;
  std::printf("over the bus, trial 25: ILC-NN %.3f mm over %d samples, Broyden %.3f mm, ratio %.1f\n",
              ilc.trials.back().rms_mm, ilc.trials.back().samples_tracked, bro.trials.back().rms_mm, ratio);
  EXPECT_GE(ratio, 2.0);
}
