// The application on the simulated cell: what app/ writes out instead of
// depending on sim/ agrees with sim/, and the simulator's recording becomes
// the same trajectory a teach of the same features gives.
#include "ilc/experiment/simulated/simulated_run.hpp"

#include <gtest/gtest.h>

#include <memory>

#include "ilc/core/jacobian_prior.hpp"
#include "ilc/experiment/demonstration_file.hpp"
#include "ilc/experiment/simulated_cell_defaults.hpp"
#include "ilc/experiment/teach_geometry.hpp"
#include "ilc/experiment/training_inputs.hpp"
#include "ilc/sim/arm_kinematics.hpp"
#include "ilc/sim/demonstration.hpp"
#include "ilc/sim/pinhole_camera.hpp"
#include "ilc/sim/world.hpp"

namespace ie = ilc::experiment;
namespace sim = ilc::sim;

TEST(SimulatedRun, TheApplicationsDefaultsAreTheSimulatedCells) {
  const sim::ArmParameters arm = sim::puma560_parameters();
  EXPECT_EQ(ie::simulated_arm_lower_limits(), arm.limits.lower);
  EXPECT_EQ(ie::simulated_arm_upper_limits(), arm.limits.upper);
  EXPECT_EQ(ie::simulated_start_joints(), sim::demonstration_preset(sim::DemonstrationPreset::kSweepAndLift).start_joints);
  EXPECT_EQ(ie::kSimulatedMinCameraDistance, sim::kMinCameraDistance);
  // sim.camera2's default is sim/'s recommended second camera.
  const ie::SecondCameraView camera2{};
  EXPECT_EQ(camera2.azimuth_deg, sim::kCamera2AzimuthDeg);
  EXPECT_EQ(camera2.elevation_deg, sim::kCamera2ElevationDeg);
  EXPECT_EQ(camera2.distance_m, sim::kCamera2DistanceM);
  const sim::WorldConfig w{};
  const ie::TeachGeometry g = ie::builtin_teach_geometry();
  EXPECT_EQ(g.samples, w.samples);
  EXPECT_EQ(g.tau, w.tau);
  EXPECT_EQ(g.sensor.pixel_pitch, w.camera.pixel_pitch);
  EXPECT_EQ(g.sensor.width_px, w.camera.width_px);
  EXPECT_EQ(g.sensor.height_px, w.camera.height_px);
  // The pixel conversions of the teach files are the camera's, bit for bit.
  const sim::PinholeCamera camera(w.camera);
  const sim::World world(w);
  for (std::size_t k = 0; k < world.demonstration().samples(); k += 25) {
    const ie::Features& x = world.demonstration().x_d(k);
    EXPECT_EQ(g.sensor.to_pixels(x), camera.to_pixels(x));
    EXPECT_EQ(g.sensor.from_pixels(camera.to_pixels(x)), camera.from_pixels(camera.to_pixels(x)));
  }
}

TEST(SimulatedRun, TheSimulatorsTrajectoryHasItsRecordingAndThePapersBounds) {
  ie::ExperimentConfig cfg;
  const sim::World world(ie::world_config_for(cfg));
  const sim::Demonstration& d = world.demonstration();
  const ie::Trajectory t = ie::simulated_trajectory(cfg, d);
  ASSERT_EQ(t.samples(), d.samples());
  EXPECT_EQ(t.tau(), d.tau());
  EXPECT_EQ(t.start_joints(), d.theta_d(0));
  EXPECT_FALSE(t.has_estimate());
  for (std::size_t k = 0; k < d.samples(); ++k) {
    ASSERT_EQ(t.x_d(k), d.x_d(k)) << k;
    ASSERT_EQ(t.xdot_d(k), d.xdot_d(k)) << k;
    ASSERT_EQ(t.time(k), d.time(k)) << k;
    // (23): J -+ fraction |J|, what the Broyden baseline was always given.
    const sim::ImageJacobian& j = d.jacobian(k);
    ASSERT_EQ(t.lower(k), (j - cfg.bound_fraction * j.cwiseAbs()).eval()) << k;
    ASSERT_EQ(t.upper(k), (j + cfg.bound_fraction * j.cwiseAbs()).eval()) << k;
  }
}

TEST(SimulatedRun, ATeachGivesTheTrajectoryTheSimulatorGivesForTheSameFeatures) {
  ie::ExperimentConfig cfg;
  const sim::World world(ie::world_config_for(cfg));
  const ie::TeachGeometry g = ie::builtin_teach_geometry();
  std::vector<ie::Features> x;
  for (std::size_t k = 0; k < world.demonstration().samples(); ++k) x.push_back(world.demonstration().x_d(k));
  const std::string text = ie::demonstration_file_text(x, g.tau, g.sensor);
  cfg.recorded_demonstration =
      std::make_shared<const ie::RecordedDemonstration>(ie::parse_demonstration_file(text, "teach.csv", g));
  cfg.demo_smoothing_hz = 2.0;
  auto table = std::make_shared<ie::JacobianBoundsTable>(ie::simulator_bounds_table(world.demonstration()));
  table->estimate.assign(table->lower.begin(), table->lower.end());
  cfg.bounds_table = table;
  // Without a path's bounds the real cell is refused, naming what is missing.
  ie::ExperimentConfig no_teach;
  EXPECT_THROW((void)ie::trajectory_from_teach(no_teach), std::invalid_argument);
  const ie::Trajectory real = ie::trajectory_from_teach(cfg);
  const ie::Trajectory simulated = ie::simulated_trajectory(cfg, ie::training_demonstration(cfg, world.demonstration()));
  ASSERT_EQ(real.samples(), simulated.samples());
  EXPECT_TRUE(real.has_estimate() && simulated.has_estimate());
  for (std::size_t k = 0; k < real.samples(); ++k) {
    ASSERT_EQ(real.x_d(k), simulated.x_d(k)) << k;
    ASSERT_EQ(real.xdot_d(k), simulated.xdot_d(k)) << k;
    ASSERT_EQ(real.lower(k), simulated.lower(k)) << k;
    ASSERT_EQ(real.upper(k), simulated.upper(k)) << k;
    ASSERT_EQ(real.jacobian_start(k), simulated.jacobian_start(k)) << k;
  }
  EXPECT_EQ(real.start_joints(), simulated.start_joints());
}
