// The application on a simulated cell with two cameras: the trajectory is
// both cameras' recordings stacked, a run over the bus (camera 2 at node
// 0x12) equals the simulator driven directly with the dictionary's rounding
// bit for bit, a teach through both cameras trains like the simulator's
// recording, and the probe measures the 16 x 6 Jacobian.
#include <gtest/gtest.h>

#include "same_runs.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <unistd.h>
#include <string>
#include <vector>

#include "ilc/canopen/describe.hpp"
#include "ilc/experiment/demonstration_file.hpp"
#include "ilc/experiment/demonstration_recorder.hpp"
#include "ilc/experiment/experiment_config.hpp"
#include "ilc/experiment/simulated/simulated_cells.hpp"
#include "ilc/experiment/simulated/simulated_run.hpp"
#include "ilc/experiment/teach_geometry.hpp"
#include "ilc/hal/dictionary.hpp"
#include "ilc/sim/world.hpp"

namespace ie = ilc::experiment;
namespace sim = ilc::sim;
namespace fs = std::filesystem;

namespace {

constexpr int kN = ie::kTwoCameraFeatures;

ie::ExperimentConfig two_camera_config(const char* file, int trials) {
  ie::ExperimentConfig cfg;
  EXPECT_EQ(ie::load_config_file(cfg, std::string(ILC_SOURCE_DIR) + "/tools/experiment/" + file), "");
  EXPECT_EQ(ie::apply_setting(cfg, "cell.cameras", "2"), "");
  cfg.trials = trials;
  return cfg;
}

using ilc::test::expect_same_runs;

}  // namespace

TEST(TwoCameraRun, TheTrajectoryIsBothCamerasRecordingsStacked) {
  const ie::ExperimentConfig cfg = two_camera_config("real-cell-2cam.conf", 1);
  const sim::World world(ie::world_config_for(cfg));
  ASSERT_EQ(world.camera_count(), 2u);
  const ie::TwoCameraTrajectory t = ie::simulated_trajectory<kN>(cfg, ie::training_demonstrations(cfg, world));
  ASSERT_EQ(t.samples(), world.demonstration(0).samples());
  for (std::size_t k = 0; k < t.samples(); k += 10) {
    for (std::size_t c = 0; c < 2; ++c) {
      const auto row = static_cast<Eigen::Index>(8 * c);
      EXPECT_EQ(ie::Features(t.x_d(k).segment<8>(row)), world.demonstration(c).x_d(k)) << "camera " << c + 1;
      EXPECT_EQ(ie::ImageJacobian(t.lower(k).middleRows<8>(row)), world.demonstration(c).jacobian_min(k));
      EXPECT_EQ(ie::ImageJacobian(t.upper(k).middleRows<8>(row)), world.demonstration(c).jacobian_max(k));
    }
  }
  // Camera 2 sees another image of the same motion.
  EXPECT_GT((t.x_d(100).head<8>() - t.x_d(100).tail<8>()).norm(), 1e-4);
  // A one-camera runner cannot take a two-camera world's recordings.
  EXPECT_THROW((void)ie::simulated_trajectory<ie::kFeatures>(cfg, ie::training_demonstrations(cfg, world)),
               std::invalid_argument);
}

TEST(TwoCameraRun, TheBusRunEqualsTheQuantisedDirectRunBitForBit) {
  const ie::ExperimentConfig cfg = two_camera_config("improved.conf", 6);
  const sim::WorldConfig wc = ie::world_config_for(cfg);
  const sim::World reference(wc);
  const std::vector<sim::Demonstration> trained = ie::training_demonstrations(cfg, reference);
  const auto runner = ie::make_simulated_runner<kN>(cfg, trained, reference);
  sim::TwoCameraInProcessCell cell(wc);
  ASSERT_TRUE(cell.bring_up()) << ilc::canopen::describe(cell.master().fault());
  sim::World direct_world(wc);
  for (const char* method : {"ilc", "broyden"}) {
    SCOPED_TRACE(method);
    const ie::MethodRun over_bus = ie::run_in_process<kN>(*runner, method, cell);
    const ie::MethodRun quantised = ie::run_direct<kN>(*runner, method, direct_world, sim::Quantisation::kDictionary);
    expect_same_runs(over_bus, quantised);
    ASSERT_FALSE(over_bus.trials.empty());
    EXPECT_FALSE(over_bus.trials.front().aborted) << over_bus.trials.front().abort_reason;
    EXPECT_EQ(over_bus.trials.front().first_features.size(), kN);
  }
  EXPECT_EQ(cell.hardware().counters().reply_timeouts, 0u);
  EXPECT_EQ(cell.master().counters().stale_replies, 0u);
  EXPECT_EQ(cell.master().counters().syncs_sent, cell.hardware().counters().cycles_complete);
  cell.shut_down();
}

TEST(TwoCameraRun, ILCNNLearnsTheTwoCameraTrajectory) {
  const ie::ExperimentConfig cfg = two_camera_config("improved.conf", 8);
  const sim::WorldConfig wc = ie::world_config_for(cfg);
  sim::World world(wc);
  const std::vector<sim::Demonstration> trained = ie::training_demonstrations(cfg, world);
  const auto runner = ie::make_simulated_runner<kN>(cfg, trained, world);
  const ie::MethodRun run = ie::run_direct<kN>(*runner, "ilc", world);
  ASSERT_EQ(run.trials.size(), 8u);
  // Segmented training: the first trial leaves Omega_M and cuts the segment;
  // its retraining lowers the error trial by trial until the segment lies in
  // Omega_D, and the segment is extended.
  const auto& t = run.trials;
  EXPECT_GE(t[0].cut_at, 0);
  int extended_after = -1;
  for (std::size_t i = 1; i < t.size(); ++i) {
    EXPECT_FALSE(t[i].aborted) << t[i].abort_reason;
    EXPECT_TRUE(t[i].has_cartesian);
    if (extended_after < 0 && t[i].segment_end > t[i - 1].segment_end) extended_after = static_cast<int>(i) - 1;
  }
  ASSERT_GT(extended_after, 1) << "the segment was never extended";
  for (int i = 2; i <= extended_after; ++i) EXPECT_LT(t[i].rms_mm, t[i - 1].rms_mm) << "trial " << t[i].trial;
  EXPECT_LE(t[static_cast<std::size_t>(extended_after)].max_feature_err, cfg.ilc.eps_d);
}

TEST(TwoCameraRun, ATeachThroughBothCamerasReadsBackAndTrainsLikeTheRecording) {
  const ie::ExperimentConfig cfg = two_camera_config("improved.conf", 3);
  const sim::WorldConfig wc = ie::world_config_for(cfg);
  const sim::World reference(wc);
  sim::TwoCameraInProcessCell cell(wc);
  ASSERT_TRUE(cell.bring_up());
  const auto recorded = ie::record_demonstration_in_process(cell, wc.samples);
  cell.shut_down();
  ASSERT_EQ(recorded.size(), 251u);
  const double half_lsb = 0.5 * ilc::hal::dict::kImageCoordinateResolution;
  double pdo = 0;
  for (std::size_t k = 0; k < recorded.size(); ++k)
    for (std::size_t c = 0; c < 2; ++c)
      pdo = std::max(pdo, (recorded[k].segment<8>(static_cast<Eigen::Index>(8 * c)) - reference.demonstration(c).x_d(k))
                              .cwiseAbs()
                              .maxCoeff());
  EXPECT_LE(pdo, half_lsb + 1e-15);  // both cameras' frames, as the PDOs round them
  EXPECT_GT(pdo, 0.0);

  const fs::path file = fs::temp_directory_path() / ("ilc_two_camera_teach_" + std::to_string(::getpid()) + ".csv");
  ie::write_demonstration_file<kN>(file.string(), recorded, wc.tau, ie::builtin_teach_geometry().sensor);
  ie::ExperimentConfig taught = cfg;
  ASSERT_EQ(ie::apply_setting(taught, "demo.features", file.string()), "");
  fs::remove(file);
  EXPECT_EQ(taught.recorded_demonstration->cameras, 2);
  const std::vector<sim::Demonstration> trained = ie::training_demonstrations(taught, reference);
  double desired = 0;
  for (std::size_t k = 0; k < trained[1].samples(); ++k)
    desired = std::max(desired, (trained[1].x_d(k) - reference.demonstration(1).x_d(k)).cwiseAbs().maxCoeff());
  EXPECT_LE(desired, half_lsb + 1e-11);  // the file's 1e-6 px = 1e-11 m
  // A one-camera cell refuses the two-camera teach by name.
  ie::ExperimentConfig one;
  EXPECT_EQ(ie::apply_setting(one, "demo.features", ""), "");
  one.recorded_demonstration = taught.recorded_demonstration;
  one.demo_features_file = "two.csv";
  EXPECT_NE(ie::validate(one).find("holds 2 camera(s)"), std::string::npos);
}

TEST(TwoCameraRun, TheProbeMeasuresTheSixteenBySixJacobian) {
  ie::ExperimentConfig cfg = two_camera_config("real-cell-2cam.conf", 1);
  const sim::WorldConfig wc = ie::world_config_for(cfg);
  sim::World world(wc);
  const ie::TwoCameraTrajectory path = ie::simulated_trajectory<kN>(cfg, ie::training_demonstrations(cfg, world));
  const ie::BasicProbeRun<kN> probe = ie::run_probe_direct<kN>(cfg, path, world);
  ASSERT_TRUE(probe.ok) << probe.failure;
  const auto truth = ie::simulated_probe_truth<kN>(world);
  const ie::JacobianBoundsTable table =
      ie::probe_bounds_table<kN>(*probe.probe, cfg.probe, static_cast<int>(path.samples()), "p.csv");
  EXPECT_EQ(table.cameras, 2);
  ASSERT_EQ(table.estimate.size(), path.samples());
  EXPECT_EQ(table.estimate[0].rows(), kN);
  // Measured, not given: close to the truth of both cameras on most rows.
  const ie::ProbeQuality q = ie::probe_quality<kN>(table, *truth);
  EXPECT_GE(q.rows_within_02, static_cast<int>(0.9 * static_cast<double>(path.samples())));
  EXPECT_LT(q.median_weakest_error, 0.1);
  const std::string report = ie::probe_report<kN>(probe, cfg, &table, truth.get());
  EXPECT_NE(report.find("quality against the truth"), std::string::npos);
}
