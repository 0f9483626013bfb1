// The scenario keys (sim.demonstration, sim.start_joints, sim.camera_distance,
// sim.drive_accel_limit, sim.transport, sim.demonstration_latency): parsed and
// refused with the reason, mapped into sim::WorldConfig, the defaults
// building today's world bit for bit, and a world whose demonstration cannot
// be executed refused before anything runs.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "ilc/experiment/simulated/simulated_cells.hpp"
#include "ilc/experiment/simulated/simulated_run.hpp"
#include "ilc/experiment/experiment_config.hpp"
#include "ilc/experiment/experiment_runner.hpp"
#include "ilc/experiment/experiment_session.hpp"
#include "ilc/sim/teacher_csv.hpp"
#include "ilc/sim/world.hpp"
#include "ilc/experiment/experiment_session.hpp"

namespace ie = ilc::experiment;
namespace sim = ilc::sim;

namespace {

std::string temp_file(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

void expect_refused(const std::string& key, const std::string& value, const std::string& needle) {
  ie::ExperimentConfig c;
  const std::string before = ie::describe(c);
  const std::string e = ie::apply_setting(c, key, value);
  EXPECT_EQ(e.rfind(key + ": ", 0), 0u) << key << "=" << value << ": " << e;
  EXPECT_NE(e.find(needle), std::string::npos) << key << "=" << value << ": " << e;
  EXPECT_EQ(ie::describe(c), before) << "a refused setting changed the configuration";
}

ie::MethodRun run_direct(const ie::ExperimentConfig& cfg, const sim::WorldConfig& wc, const std::string& method) {
  sim::World world(wc);
  ie::SimulatedRunner runner(cfg, world.demonstration(), world.model());
  return ie::run_direct(runner, method, world);
}

void expect_same_trials(const ie::MethodRun& a, const ie::MethodRun& b) {
  ASSERT_EQ(a.trials.size(), b.trials.size());
  for (std::size_t i = 0; i < a.trials.size(); ++i) {
    ASSERT_EQ(a.trials[i].samples.size(), b.trials[i].samples.size()) << "trial " << i + 1;
    EXPECT_EQ(a.trials[i].rms_mm, b.trials[i].rms_mm) << "trial " << i + 1;
    EXPECT_EQ(a.trials[i].max_feature_err, b.trials[i].max_feature_err) << "trial " << i + 1;
    for (std::size_t k = 0; k < a.trials[i].samples.size(); ++k)
      ASSERT_EQ(a.trials[i].samples[k].cartesian, b.trials[i].samples[k].cartesian) << "trial " << i + 1 << " sample " << k;
  }
}

}  // namespace

TEST(ExperimentScenario, EveryKeyIsListedForHelp) {
  const std::string help = ie::describe(ie::ExperimentConfig{});
  for (const char* line : {"  sim.demonstration = ", "  sim.start_joints = 0,1,-3.17,0,0.6,0 ", "  sim.camera_distance = 0 ",
                           "  sim.drive_accel_limit = 0 ", "  sim.transport = ideal ", "  sim.demonstration_latency = camera ",
                           "  sim.drive_lag_s = 0 "})
    EXPECT_NE(help.find(line), std::string::npos) << line;
}

TEST(ExperimentScenario, DefaultSettingsBuildTheBuiltInWorldBitForBit) {
  const ie::ExperimentConfig cfg;
  EXPECT_EQ(ie::check_world(cfg), "");
  const sim::WorldConfig wc = ie::world_config_for(cfg);
  const sim::WorldConfig built_in;
  EXPECT_EQ(wc.camera.position, built_in.camera.position);  // not recomputed through camera_at_distance
  EXPECT_EQ(wc.camera.look_at, built_in.camera.look_at);
  EXPECT_EQ(wc.demonstration.start_joints, built_in.demonstration.start_joints);
  ASSERT_EQ(wc.demonstration.submovements.size(), built_in.demonstration.submovements.size());
  for (std::size_t i = 0; i < wc.demonstration.submovements.size(); ++i)
    EXPECT_EQ(wc.demonstration.submovements[i].displacement, built_in.demonstration.submovements[i].displacement);
  EXPECT_EQ(wc.drives.acceleration_limit, built_in.drives.acceleration_limit);
  EXPECT_EQ(wc.transport, sim::Transport::kIdeal);
  EXPECT_EQ(wc.demonstration_latency, sim::DemonstrationLatency::kCamera);
  // And the trials: the default settings give what the built-in world gives.
  ie::ExperimentConfig three = cfg;
  three.trials = 3;
  for (const char* method : {"ilc", "broyden"}) {
    SCOPED_TRACE(method);
    expect_same_trials(run_direct(three, wc, method), run_direct(three, built_in, method));
  }
}

TEST(ExperimentScenario, ScenarioKeysMapIntoTheWorld) {
  ie::ExperimentConfig c;
  ASSERT_EQ(ie::apply_setting(c, "sim.start_joints", " 0.1, 1 ,-3.1,0,0.55,0.2"), "");
  ASSERT_EQ(ie::apply_setting(c, "sim.camera_distance", "2.25"), "");
  ASSERT_EQ(ie::apply_setting(c, "sim.drive_accel_limit", "12.5"), "");
  ASSERT_EQ(ie::apply_setting(c, "sim.transport", "canopen"), "");
  ASSERT_EQ(ie::apply_setting(c, "sim.demonstration_latency", "none"), "");
  const sim::WorldConfig wc = ie::world_config_for(c);
  EXPECT_EQ(wc.demonstration.start_joints, (sim::JointVector() << 0.1, 1, -3.1, 0, 0.55, 0.2).finished());
  EXPECT_NEAR((wc.camera.position - wc.camera.look_at).norm(), 2.25, 1e-12);
  EXPECT_EQ(wc.camera.position, sim::camera_at_distance(sim::CameraParameters{}, 2.25).position);
  EXPECT_EQ(wc.drives.acceleration_limit, sim::JointVector::Constant(12.5));
  EXPECT_EQ(wc.transport, sim::Transport::kCanOpen);
  EXPECT_EQ(wc.demonstration_latency, sim::DemonstrationLatency::kNone);
  EXPECT_NE(ie::describe(c).find("sim.start_joints = 0.1,1,-3.1,0,0.55,0.2 "), std::string::npos);
  // Back to the defaults.
  ASSERT_EQ(ie::apply_setting(c, "sim.camera_distance", "0"), "");
  ASSERT_EQ(ie::apply_setting(c, "sim.drive_accel_limit", "0"), "");
  EXPECT_EQ(ie::world_config_for(c).camera.position, sim::CameraParameters{}.position);
  EXPECT_TRUE(std::isinf(ie::world_config_for(c).drives.acceleration_limit(3)));
}

TEST(ExperimentScenario, BadScenarioValuesAreRefusedWithTheReason) {
  expect_refused("sim.start_joints", "0,1,-3.17,0,0.6", "expected six joint angles");
  expect_refused("sim.start_joints", "0,1,-3.17,0,0.6,0,0", "got 7");
  expect_refused("sim.start_joints", "0,1,-3.17,0,0.6,", "joint 6: empty value");
  expect_refused("sim.start_joints", "0,1,x,0,0.6,0", "joint 3: 'x' is not a number");
  expect_refused("sim.start_joints", "0,1,-3.17,inf,0.6,0", "joint 4: 'inf' is not finite");
  expect_refused("sim.start_joints", "", "got 0");
  expect_refused("sim.camera_distance", "0.3", "must be 0 (the built-in camera) or > 0.3 m");
  expect_refused("sim.camera_distance", "0.1", "> 0.3 m");
  expect_refused("sim.camera_distance", "-2", "outside");
  expect_refused("sim.camera_distance", "nan", "not finite");
  expect_refused("sim.drive_accel_limit", "-1", "outside");
  expect_refused("sim.drive_accel_limit", "inf", "not finite");
  expect_refused("sim.transport", "can", "not one of ideal, canopen");
  expect_refused("sim.demonstration_latency", "yes", "not one of camera, none");
}

// The teacher file is read by the simulator when it builds the world
// (check_world, before anything runs): its errors name the setting, the file,
// the line and the column.
void expect_teacher_refused(const std::string& path, const std::string& why) {
  ie::ExperimentConfig c;
  ASSERT_EQ(ie::apply_setting(c, "sim.demonstration", path), "");
  const std::string e = ie::check_world(c);
  EXPECT_EQ(e.rfind("sim.demonstration = " + path + ": ", 0), 0u) << e;
  EXPECT_NE(e.find(why), std::string::npos) << e;
  EXPECT_THROW((void)ie::world_config_for(c), sim::TeacherCsvError);
}

TEST(ExperimentScenario, DemonstrationFileErrorsNameFileLineAndColumn) {
  const std::string h = std::string(sim::kTeacherCsvHeader) + "\n";
  const std::string bad_cell = temp_file("bad_cell.csv", h + "0,1.6,0.3,0.35,-0.2,0.3,-0.15,0.15\n1,1.8,0,0,oops,0,0,0\n");
  expect_teacher_refused(bad_cell, bad_cell + ":3: column 5 (d3): 'oops' is not a number");
  expect_teacher_refused(temp_file("bad_header.csv", "start,duration,d1,d2,d3,d4,d5,d6\n"),
                         "bad_header.csv:1: the header must be exactly 'start_s,duration_s,d1,d2,d3,d4,d5,d6'");
  expect_teacher_refused(temp_file("nan.csv", h + "0,nan,0,0,0,0,0,0\n"), "nan.csv:2: column 2 (duration_s): 'nan' is not finite");
  expect_teacher_refused(temp_file("cells.csv", h + "0,1,0,0,0,0,0\n"), "cells.csv:2: 7 cells, expected 8");
  expect_teacher_refused(temp_file("zero.csv", h + "0,0,0,0,0,0,0,0\n"), "zero.csv:2: column 2 (duration_s): the duration must be > 0");
  expect_teacher_refused(temp_file("empty.csv", h), "empty.csv: no sub-movement rows");
  expect_teacher_refused(testing::TempDir() + "/missing_teacher.csv", "missing_teacher.csv: cannot open");
  // From a config file: the setting is taken, the world refuses the file.
  const std::string conf = temp_file("teacher.conf", "trials = 3\nsim.demonstration = " + bad_cell + "\n");
  ie::ExperimentConfig c;
  ASSERT_EQ(ie::load_config_file(c, conf), "");
  const std::string e = ie::check_world(c);
  EXPECT_EQ(e.rfind("sim.demonstration = " + bad_cell + ": " + bad_cell + ":3: column 5 (d3)", 0), 0u) << e;
}

TEST(ExperimentScenario, ThePresetAsAFileGivesThePresetsTrials) {
  const sim::DemonstrationSpec preset = sim::demonstration_preset(sim::DemonstrationPreset::kSweepAndLift);
  const std::string path = testing::TempDir() + "/preset_teacher.csv";
  sim::write_teacher_csv(path, preset.submovements);
  ie::ExperimentConfig from_file, built_in;
  ASSERT_EQ(ie::apply_setting(from_file, "sim.demonstration", path), "");
  EXPECT_EQ(from_file.demonstration_file, path);
  EXPECT_EQ(ie::world_config_for(from_file).demonstration.submovements.size(), preset.submovements.size());
  from_file.trials = built_in.trials = 2;
  expect_same_trials(run_direct(from_file, ie::world_config_for(from_file), "ilc"),
                     run_direct(built_in, ie::world_config_for(built_in), "ilc"));
  // An empty value goes back to the preset.
  ASSERT_EQ(ie::apply_setting(from_file, "sim.demonstration", ""), "");
  EXPECT_TRUE(from_file.demonstration_file.empty());
  EXPECT_EQ(ie::world_config_for(from_file).demonstration.submovements.size(), preset.submovements.size());
}

TEST(ExperimentScenario, UnexecutableWorldsAreRefusedNamingTheReason) {
  auto refused = [](const std::string& key, const std::string& value, const std::string& needle) {
    ie::ExperimentConfig c;
    ASSERT_EQ(ie::apply_setting(c, key, value), "");
    const std::string e = ie::check_world(c);
    EXPECT_NE(e.find("demonstration sample "), std::string::npos) << e;
    EXPECT_NE(e.find(needle), std::string::npos) << key << "=" << value << ": " << e;
  };
  refused("sim.drive_accel_limit", "1", "too fast for the drives: acceleration: joint 1 accelerates at");
  refused("sim.camera_distance", "0.9", "off the sensor margin");
  refused("sim.start_joints", "0,1,-3.17,0,1.9,0", "joint limit: joint 5 at 1.9 rad");
  const std::string h = std::string(sim::kTeacherCsvHeader) + "\n";
  // Joint 1 swings 1.2 rad in 0.5 s: 4.5 rad/s.
  const std::string fast = temp_file("fast.csv", h + "0,0.5,1.2,0,0,0,0,0\n");
  ie::ExperimentConfig c;
  ASSERT_EQ(ie::apply_setting(c, "sim.demonstration", fast), "");
  const std::string e = ie::check_world(c);
  EXPECT_EQ(e.rfind("sim.demonstration = " + fast + ": ", 0), 0u) << e;
  EXPECT_NE(e.find("too fast for the drives: joint 1 speed"), std::string::npos) << e;
  EXPECT_NE(e.find("exceeds the drives' velocity limit 2 rad/s"), std::string::npos) << e;
  // Bending the wrist (joint 5) from 0.6 to -0.9 rad over 4 s tilts the face away from the camera.
  const std::string turned = temp_file("turned.csv", h + "0,4,0,0,0,0,-1.5,0\n");
  ASSERT_EQ(ie::apply_setting(c, "sim.demonstration", turned), "");
  const std::string t = ie::check_world(c);
  EXPECT_NE(t.find("demonstration sample 142 (t = 2.84 s): face turned away: the camera sees the back of the feature face"),
            std::string::npos) << t;
}

TEST(ExperimentScenario, DemonstrationLatencyChoosesTheRecording) {
  ie::ExperimentConfig camera, none;
  ASSERT_EQ(ie::apply_setting(camera, "sim.latency_frames", "2"), "");
  ASSERT_EQ(ie::apply_setting(none, "sim.latency_frames", "2"), "");
  ASSERT_EQ(ie::apply_setting(none, "sim.demonstration_latency", "none"), "");
  const sim::World wc(ie::world_config_for(camera)), wn(ie::world_config_for(none)), w0{sim::WorldConfig{}};
  for (std::size_t k = 0; k < w0.demonstration().samples(); ++k) {
    ASSERT_EQ(wn.demonstration().x_d(k), w0.demonstration().x_d(k));
    ASSERT_EQ(wc.demonstration().x_d(k), w0.demonstration().x_d(k >= 2 ? k - 2 : 0));
    ASSERT_EQ(wc.demonstration().jacobian_min(k), w0.demonstration().jacobian_min(k >= 2 ? k - 2 : 0));
    ASSERT_EQ(wc.demonstration().point1(k), w0.demonstration().point1(k));  // ground truth at k
  }
}
