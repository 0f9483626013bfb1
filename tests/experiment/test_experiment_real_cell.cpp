// What holds on the realistic cell (tools/experiment/real-cell.conf: 0.25 px
// image noise, one frame of camera latency, the CANopen cycle, drive lag and
// acceleration limit), over the in-process loopback bus as tools/demo runs it,
// for noise seeds 1, 2 and 3 on the preset teacher, 25 trials:
//  - ILC-NN never leaves Omega_M;
//  - real-cell.conf trains at least 5x further into the demonstration than
//    improved.conf on the same cell (measured 1.20-1.64 s against 0.12-0.14 s);
//  - the decreasing gains carry that: without them it trains at most two
//    thirds as far (measured 0.28-0.60 s, 2.0-4.6x less);
//  - it does NOT reach the paper's headline here: the whole 5 s is never
//    inside Omega_D and the error stays far above 1.5 mm (docs/experiment.md,
//    "The real cell"; if that changes, the docs are wrong).
// Plus the scenario family at both camera distances on a few held-out random
// teachers: never leaving Omega_M, and still not the whole 5 s.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ilc/experiment/experiment_runner.hpp"
#include "ilc/experiment/experiment_session.hpp"
#include "ilc/sim/random_teacher.hpp"
#include "ilc/sim/in_process_cell.hpp"

namespace ie = ilc::experiment;

namespace {

ie::ExperimentConfig real_cell(std::uint64_t seed, const std::vector<std::pair<std::string, std::string>>& sets = {}) {
  ie::ExperimentConfig cfg;
  EXPECT_EQ(ie::load_config_file(cfg, ILC_SOURCE_DIR "/tools/experiment/real-cell.conf"), "");
  cfg.seed = seed;
  for (const auto& [k, v] : sets) EXPECT_EQ(ie::apply_setting(cfg, k, v), "") << k;
  return cfg;
}

// The same cell with improved.conf's controller.
ie::ExperimentConfig improved_on_the_real_cell(std::uint64_t seed) {
  ie::ExperimentConfig cell = real_cell(seed);
  ie::ExperimentConfig cfg;
  EXPECT_EQ(ie::load_config_file(cfg, ILC_SOURCE_DIR "/tools/experiment/improved.conf"), "");
  cfg.noise_px = cell.noise_px;
  cfg.latency_frames = cell.latency_frames;
  cfg.transport = cell.transport;
  cfg.drive_lag_s = cell.drive_lag_s;
  cfg.drive_accel_limit = cell.drive_accel_limit;
  cfg.seed = seed;
  return cfg;
}

ie::MethodRun run_ilc_over_the_bus(const ie::ExperimentConfig& cfg) {
  const ilc::sim::WorldConfig wc = ie::world_config_for(cfg);
  ilc::sim::World reference(wc);
  ie::ExperimentRunner runner(cfg, reference.demonstration(), reference.model());
  ilc::sim::InProcessCell cell(wc);
  EXPECT_TRUE(cell.bring_up());
  ie::MethodRun r = ie::run_in_process(runner, "ilc", cell);
  cell.shut_down();
  return r;
}

double tracked_s(const ie::MethodRun& r) { return (r.trials.back().samples_tracked - 1) * 0.02; }

void expect_bounded(const ie::MethodRun& r) {
  ASSERT_EQ(r.trials.size(), 25u);
  for (const auto& t : r.trials) {
    EXPECT_FALSE(t.aborted) << t.abort_reason;
    EXPECT_FALSE(t.left_permitted_region) << "trial " << t.trial;
  }
}

}  // namespace

TEST(ExperimentRealCell, TrainsFurtherThanImprovedConfAndStaysBoundedButMissesTheHeadline) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const ie::MethodRun rc = run_ilc_over_the_bus(real_cell(seed));
    const ie::MethodRun imp = run_ilc_over_the_bus(improved_on_the_real_cell(seed));
    expect_bounded(rc);
    expect_bounded(imp);
    std::printf("seed %llu: real-cell.conf tracks %.2f s (rms %.2f, max %.2f mm), improved.conf %.2f s\n",
                static_cast<unsigned long long>(seed), tracked_s(rc), rc.trials.back().rms_mm, rc.trials.back().max_mm,
                tracked_s(imp));
    EXPECT_GE(tracked_s(rc), 5 * tracked_s(imp)) << "seed " << seed;
    // The documented gap to the paper's headline.
    EXPECT_LT(rc.first_trial_all_in_omega_d, 0) << "seed " << seed;
    EXPECT_GT(rc.trials.back().max_mm, 1.5) << "seed " << seed;
  }
}

TEST(ExperimentRealCell, TheDecreasingGainsCarryTheProgress) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const double with = tracked_s(run_ilc_over_the_bus(real_cell(seed)));
    const double without =
        tracked_s(run_ilc_over_the_bus(real_cell(seed, {{"ilc.gain_decay", "0"}, {"ilc.correction_decay", "0"}})));
    std::printf("seed %llu: tracked at trial 25 with decreasing gains %.2f s, without %.2f s\n",
                static_cast<unsigned long long>(seed), with, without);
    EXPECT_GE(with, 1.5 * without) << "seed " << seed;
  }
}

// Three held-out random teachers (ilc-scenario seed 202, the suite of
// docs/experiment.md) at each camera distance, noise seed 2.
TEST(ExperimentRealCell, RandomTeachersStayBoundedAtBothDistances) {
  for (double distance : {0.0, 2.25}) {
    ie::ExperimentConfig base = real_cell(2);
    if (distance > 0) {
      ASSERT_EQ(ie::apply_setting(base, "sim.camera_distance", "2.25"), "");
    }
    ilc::sim::WorldConfig scenario = ie::world_config_for(base);
    const auto drawn = ilc::sim::draw_valid_teachers(scenario, 3, 202, ilc::sim::RandomTeacherParameters{}, 1000000);
    ASSERT_EQ(drawn.teachers.size(), 3u);
    for (const auto& teacher : drawn.teachers) {
      ie::ExperimentConfig cfg = base;
      cfg.demonstration_rows = teacher.submovements;
      cfg.start_joints = teacher.start_joints;
      cfg.demonstration_file = "(random teacher)";
      const ie::MethodRun r = run_ilc_over_the_bus(cfg);
      expect_bounded(r);
      std::printf("distance %.2f: tracked %.2f s, max %.2f mm\n", distance, tracked_s(r), r.trials.back().max_mm);
      EXPECT_LT(r.first_trial_all_in_omega_d, 0);
    }
  }
}
