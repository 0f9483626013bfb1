// Teach over the bus, then train from the recording (docs/teach.md), in one
// process: the controller records the demonstration from the simulated cell
// over the in-process loopback bus (the world node plays the teacher), writes
// it as a file, reads it back, and trains with it (bounds from the
// simulator's truth). Compared with today's training from the simulator's
// internal recording:
//   - desired features: the recording differs from the internal x_d(k) by at
//     most the camera PDO's half LSB (0.5e-9 m) plus the file's printed
//     precision (1e-6 px = 1e-11 m);
//   - ILC-NN, every trial: the same segment progress (segment end, samples
//     tracked, cut sample, training events, left Omega_M or not, no abort);
//     RMS and max Cartesian error within 2 % and the largest image error
//     within 1e-7 m (0.01 px) - the learning amplifies the 5e-5 px of
//     desired-trajectory difference over the trials;
//   - Broyden: its first trial within 0.1 % (later trials are chaotic in
//     improved.conf, see below), no aborts.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "ilc/experiment/simulated/simulated_cells.hpp"
#include "ilc/experiment/simulated/simulated_run.hpp"
#include "ilc/experiment/bounds_file.hpp"
#include "ilc/experiment/demonstration_recorder.hpp"
#include "ilc/experiment/experiment_runner.hpp"
#include "ilc/experiment/experiment_session.hpp"
#include "ilc/experiment/output_directory.hpp"
#include "ilc/experiment/training_inputs.hpp"
#include "ilc/hal/dictionary.hpp"
#include "ilc/sim/in_process_cell.hpp"

namespace ie = ilc::experiment;
namespace fs = std::filesystem;

namespace {

constexpr double kPdoHalfLsb = 0.5 * ilc::hal::dict::kImageCoordinateResolution;
constexpr double kCsvPrecision = 1e-11;  // 1e-6 px of 10 um

fs::path scratch(const char* name) {
  const fs::path d = fs::temp_directory_path() / ("ilc_teach_bus_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d / name;
}

double max_difference(const std::vector<ilc::sim::FeatureVector>& a, const ilc::sim::Demonstration& d) {
  double worst = 0;
  for (std::size_t k = 0; k < a.size(); ++k) worst = std::max(worst, (a[k] - d.x_d(k)).cwiseAbs().maxCoeff());
  return worst;
}

struct Differences {
  double rms_rel = 0, max_rel = 0, feature = 0;  // largest |a - b| / a of RMS and max [mm], |a - b| of the image error [m]
};

// Trials 1..`trials` of both runs: the same segment progress (segment end,
// samples tracked, cut sample, training events, whether they left Omega_M, no
// abort); returns the largest differences of their numbers.
Differences compare(const ie::MethodRun& a, const ie::MethodRun& b, const char* method, std::size_t trials) {
  Differences d;
  EXPECT_EQ(a.trials.size(), b.trials.size()) << method;
  for (std::size_t i = 0; i < std::min(a.trials.size(), b.trials.size()); ++i) {
    const ie::TrialResult& x = a.trials[i];
    const ie::TrialResult& y = b.trials[i];
    if (std::getenv("ILC_TEACH_VERBOSE") != nullptr)
      std::printf("%s %d: rms %.9f / %.9f mm, tracked %d / %d\n", method, x.trial, x.rms_mm, y.rms_mm,
                  x.samples_tracked, y.samples_tracked);
    EXPECT_FALSE(x.aborted) << method << " " << x.trial << ": " << x.abort_reason;
    EXPECT_FALSE(y.aborted) << method << " " << y.trial << ": " << y.abort_reason;
    if (i >= trials) continue;
    EXPECT_EQ(x.segment_end, y.segment_end) << method << " trial " << x.trial;
    EXPECT_EQ(x.samples_tracked, y.samples_tracked) << method << " trial " << x.trial;
    EXPECT_EQ(x.cut_at, y.cut_at) << method << " trial " << x.trial;
    EXPECT_EQ(x.events, y.events) << method << " trial " << x.trial;
    EXPECT_EQ(x.left_permitted_region, y.left_permitted_region) << method << " trial " << x.trial;
    d.rms_rel = std::max(d.rms_rel, std::fabs(x.rms_mm - y.rms_mm) / x.rms_mm);
    d.max_rel = std::max(d.max_rel, std::fabs(x.max_mm - y.max_mm) / x.max_mm);
    d.feature = std::max(d.feature, std::fabs(x.max_feature_err - y.max_feature_err));
  }
  return d;
}

}  // namespace

TEST(TeachOverTheBus, RecordedDemonstrationTrainsLikeTheInternalOne) {
  ie::ExperimentConfig cfg;
  ASSERT_EQ(ie::load_config_file(cfg, ILC_SOURCE_DIR "/tools/experiment/improved.conf"), "");
  cfg.trials = 10;
  const ilc::sim::WorldConfig wc = ie::world_config_for(cfg);
  const ilc::sim::World reference(wc);
  ilc::sim::InProcessCell cell(wc);
  ASSERT_TRUE(cell.bring_up());

  // Record over the bus: K samples at the SYNC rate.
  const std::vector<ilc::sim::FeatureVector> recorded = ie::record_demonstration_in_process(cell, wc.samples);
  ASSERT_EQ(recorded.size(), 251u);
  EXPECT_EQ(cell.slaves().counters().demonstrations, 1u);
  const double pdo = max_difference(recorded, reference.demonstration());
  EXPECT_LE(pdo, kPdoHalfLsb + 1e-15);
  EXPECT_GT(pdo, 0.0) << "the PDO quantises: some difference is expected";

  // Through the file and the setting.
  const fs::path file = scratch("demo.csv");
  ie::write_demonstration_file(file.string(), recorded, wc.tau, ie::builtin_teach_geometry().sensor);
  ie::ExperimentConfig taught = cfg;
  ASSERT_EQ(ie::apply_setting(taught, "demo.features", file.string()), "");
  const ilc::sim::Demonstration trained = ie::training_demonstration(taught, reference.demonstration());
  EXPECT_FALSE(trained.has_given_bounds());
  double desired = 0;
  for (std::size_t k = 0; k < trained.samples(); ++k)
    desired = std::max(desired, (trained.x_d(k) - reference.demonstration().x_d(k)).cwiseAbs().maxCoeff());
  EXPECT_LE(desired, kPdoHalfLsb + kCsvPrecision);

  // Train both ways on the same cell (after the demonstration it runs trials again).
  ie::SimulatedRunner internal(cfg, reference.demonstration(), reference.model());
  const ie::MethodRun a_ilc = ie::run_in_process(internal, "ilc", cell);
  const ie::MethodRun a_bro = ie::run_in_process(internal, "broyden", cell);
  ie::SimulatedRunner from_file(taught, trained, reference.model());
  const ie::MethodRun b_ilc = ie::run_in_process(from_file, "ilc", cell);
  const ie::MethodRun b_bro = ie::run_in_process(from_file, "broyden", cell);
  cell.shut_down();

  // ILC-NN: all 10 trials. Broyden (the baseline, no training) only its first
  // trial: from trial 2 on it is chaotic in improved.conf (its Jacobian,
  // carried over, sends trial 2 to 100-170 mm; a 1e-16 relative change of its
  // bounds alone moves trial 2 by 18 mm, TeachBoundsFile below).
  const Differences di = compare(a_ilc, b_ilc, "ilc", a_ilc.trials.size());
  const Differences db = compare(a_bro, b_bro, "broyden", 1);
  std::printf("recorded vs internal: desired features max |diff| %.3g m (%.3g px); ILC-NN (10 trials) rms %.3g %%, "
              "max %.3g %%, largest image error %.3g m (%.3g px); Broyden (trial 1) rms %.3g %%, max %.3g %%, "
              "image %.3g m; last ILC-NN trial %.4f vs %.4f mm\n",
              desired, desired / wc.camera.pixel_pitch, 100 * di.rms_rel, 100 * di.max_rel, di.feature,
              di.feature / wc.camera.pixel_pitch, 100 * db.rms_rel, 100 * db.max_rel, db.feature,
              a_ilc.trials.back().rms_mm, b_ilc.trials.back().rms_mm);
  // 0.5 nm (5e-5 px) of desired trajectory; the learning amplifies it over
  // the trials (measured: 0.6 % of RMS, 1.4e-8 m of image error at trial 10).
  EXPECT_LE(di.rms_rel, 0.02);
  EXPECT_LE(di.max_rel, 0.02);
  EXPECT_LE(di.feature, 1e-7);  // 0.01 px
  EXPECT_LE(db.rms_rel, 0.001);
  EXPECT_LE(db.max_rel, 0.001);
  EXPECT_LE(db.feature, 1e-8);
  fs::remove_all(file.parent_path());
}

// With camera latency the recording through the camera is what the
// simulator's recording through the same camera gives (sim.demonstration_latency = camera).
TEST(TeachOverTheBus, RecordingWithCameraLatencyMatchesTheSimulatorsRecording) {
  ie::ExperimentConfig cfg;
  cfg.latency_frames = 2;
  const ilc::sim::WorldConfig wc = ie::world_config_for(cfg);
  const ilc::sim::World reference(wc);
  ilc::sim::InProcessCell cell(wc);
  ASSERT_TRUE(cell.bring_up());
  const auto recorded = ie::record_demonstration_in_process(cell, wc.samples);
  cell.shut_down();
  EXPECT_LE(max_difference(recorded, reference.demonstration()), kPdoHalfLsb + 1e-15);
  EXPECT_EQ(recorded[0], recorded[2]) << "the first frames show the teacher's start";
}

// A cell without the world node has no teacher to play: nothing moves, so the
// recording (a real cell's teacher would move the cube) is the start image,
// and no trial control is sent.
TEST(TeachOverTheBus, WithoutTheWorldNodeTheMasterOnlyRecords) {
  ie::ExperimentConfig cfg;
  const ilc::sim::WorldConfig wc = ie::world_config_for(cfg);
  ilc::sim::InProcessCellOptions o;
  o.world_node = false;
  ilc::sim::InProcessCell cell(wc, o);
  ASSERT_TRUE(cell.bring_up());
  const auto recorded = ie::record_demonstration_in_process(cell, 20);
  cell.shut_down();
  ASSERT_EQ(recorded.size(), 20u);
  EXPECT_EQ(recorded.front(), recorded.back());
  EXPECT_EQ(cell.slaves().counters().demonstrations, 0u);
}

// Bounds from a file written from the simulator's truth train as the truth
// does (the file's px/rad round trip changes the bounds by ~1e-16 relative).
TEST(TeachBoundsFile, BoundsFileOfTheTruthTrainsLikeTheTruth) {
  ie::ExperimentConfig cfg;
  ASSERT_EQ(ie::load_config_file(cfg, ILC_SOURCE_DIR "/tools/experiment/improved.conf"), "");
  cfg.trials = 8;
  const ilc::sim::WorldConfig wc = ie::world_config_for(cfg);
  ilc::sim::World world(wc);
  const fs::path file = scratch("bounds.csv");
  ie::OutputDirectory::write_file_atomically(file.string(),
                                             ie::bounds_file_text(ie::simulator_bounds_table(world.demonstration()), wc.camera.pixel_pitch));
  ie::ExperimentConfig with_file = cfg;
  ASSERT_EQ(ie::apply_setting(with_file, "bounds.file", file.string()), "");
  const ilc::sim::Demonstration given = ie::training_demonstration(with_file, world.demonstration());
  ASSERT_TRUE(given.has_given_bounds());
  ie::SimulatedRunner truth(cfg, world.demonstration(), world.model());
  const auto a_ilc = ie::run_direct(truth, "ilc", world);
  const auto a_bro = ie::run_direct(truth, "broyden", world);
  ie::SimulatedRunner filed(with_file, given, world.model());
  const auto b_ilc = ie::run_direct(filed, "ilc", world);
  const auto b_bro = ie::run_direct(filed, "broyden", world);
  const Differences di = compare(a_ilc, b_ilc, "ilc", a_ilc.trials.size());
  const Differences db = compare(a_bro, b_bro, "broyden", 1);  // chaotic from trial 2 on (above)
  std::printf("bounds file vs truth: ILC-NN rms %.3g (relative), Broyden trial 1 rms %.3g\n", di.rms_rel, db.rms_rel);
  EXPECT_LE(di.rms_rel, 1e-8);
  EXPECT_LE(di.feature, 1e-13);
  EXPECT_LE(db.rms_rel, 1e-8);
  fs::remove_all(file.parent_path());
}
