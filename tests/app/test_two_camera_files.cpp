// The teach files and the settings of a cell with two cameras: a
// demonstration file and a bounds file of 16 features (camera 1's eight, then
// camera 2's), read back exactly, trained from, and refused where they do
// not fit the cell's camera count.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "ilc/experiment/bounds_file.hpp"
#include "ilc/experiment/demonstration_file.hpp"
#include "ilc/experiment/experiment_config.hpp"
#include "ilc/experiment/numeric_csv.hpp"
#include "ilc/experiment/teach_geometry.hpp"
#include "ilc/experiment/training_inputs.hpp"
#include "ilc/experiment/trajectory.hpp"

namespace ie = ilc::experiment;

namespace {

constexpr int kN = ie::kTwoCameraFeatures;
using Features16 = ie::FeaturesOf<kN>;
using Jacobian16 = ie::ImageJacobianOf<kN>;

const ie::TeachGeometry& geometry() {
  static const ie::TeachGeometry g = ie::builtin_teach_geometry();
  return g;
}

// Both cameras' points circling inside the sensor, camera 2's on another path.
std::vector<Features16> two_camera_path() {
  std::vector<Features16> x(static_cast<std::size_t>(geometry().samples));
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double t = static_cast<double>(k) * geometry().tau;
    for (int i = 0; i < kN; ++i) {
      const double half = (i % 2 == 0 ? 2.4e-3 : 1.8e-3);  // inside +-3.2 / +-2.4 mm
      x[k](i) = half * std::sin(0.7 * t + 0.4 * i) * (i >= 8 ? 0.8 : 1.0);
    }
  }
  return x;
}

ie::JacobianBoundsTable two_camera_table(bool estimate) {
  ie::JacobianBoundsTable t;
  t.cameras = 2;
  for (int k = 0; k < geometry().samples; ++k) {
    Jacobian16 j;
    for (int l = 0; l < kN; ++l)
      for (int c = 0; c < 6; ++c) j(l, c) = 1e-3 * std::cos(0.01 * k + l - 0.3 * c);
    const Jacobian16 h = (0.5 * j.cwiseAbs()).cwiseMax(1e-6);
    t.lower.emplace_back(j - h);
    t.upper.emplace_back(j + h);
    if (estimate) t.estimate.emplace_back(j);
  }
  return t;
}

}  // namespace

TEST(TwoCameraFiles, ADemonstrationFileOfSixteenFeaturesReadsBackWithItsCameraCount) {
  const std::vector<Features16> x = two_camera_path();
  const std::string text = ie::demonstration_file_text<kN>(x, geometry().tau, geometry().sensor);
  EXPECT_EQ(text.substr(0, text.find('\n')), ie::kTwoCameraDemonstrationFileHeader);
  const ie::RecordedDemonstration d = ie::parse_demonstration_file(text, "two.csv", geometry());
  EXPECT_EQ(d.cameras, 2);
  ASSERT_EQ(d.features.size(), x.size());
  double worst = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    ASSERT_EQ(d.features[k].rows(), kN);
    worst = std::max(worst, (d.features[k] - x[k]).cwiseAbs().maxCoeff());
  }
  EXPECT_LE(worst, 0.5e-6 * geometry().sensor.pixel_pitch + 1e-15);  // 6 decimals of a pixel
}

TEST(TwoCameraFiles, ADemonstrationFileNamesCameraTwosColumnWhenItsPointLeavesTheSensor) {
  std::vector<Features16> x = two_camera_path();
  x[40](11) = 4e-3;  // camera 2's v2 beyond the sensor's 2.4 mm
  const std::string text = ie::demonstration_file_text<kN>(x, geometry().tau, geometry().sensor);
  try {
    (void)ie::parse_demonstration_file(text, "two.csv", geometry());
    FAIL() << "accepted a point off the sensor";
  } catch (const ie::InputFileError& e) {
    EXPECT_NE(std::string(e.what()).find("c2v2_px"), std::string::npos) << e.what();
    EXPECT_EQ(e.line(), 42u);
  }
}

TEST(TwoCameraFiles, ABoundsFileOfSixteenFeaturesReadsBackExactly) {
  for (bool estimate : {false, true}) {
    const ie::JacobianBoundsTable t = two_camera_table(estimate);
    const std::string text = ie::bounds_file_text(t, geometry().sensor.pixel_pitch);
    const std::string header = text.substr(0, text.find('\n'));
    EXPECT_NE(header.find(",lo_c2u1_q1,"), std::string::npos);
    EXPECT_EQ(ie::bounds_file_columns(2).size(), 193u);
    EXPECT_EQ(ie::bounds_file_columns_with_estimate(2).size(), 289u);
    const ie::JacobianBoundsTable r = ie::parse_bounds_file(text, "b2.csv", geometry());
    EXPECT_EQ(r.cameras, 2);
    ASSERT_EQ(r.lower.size(), t.lower.size());
    EXPECT_EQ(r.estimate.empty(), !estimate);
    // 17 significant digits in pixels per radian: the file is the table's own text again.
    EXPECT_EQ(ie::bounds_file_text(r, geometry().sensor.pixel_pitch), text);
  }
}

TEST(TwoCameraFiles, ABoundsTableOfTheWrongShapeIsRefusedNotWritten) {
  ie::JacobianBoundsTable t = two_camera_table(false);
  t.cameras = 1;  // says one camera, holds 16 rows
  EXPECT_THROW((void)ie::bounds_file_text(t, geometry().sensor.pixel_pitch), std::invalid_argument);
  t.cameras = 3;
  EXPECT_THROW((void)ie::bounds_file_text(t, geometry().sensor.pixel_pitch), std::invalid_argument);
}

TEST(TwoCameraFiles, ATwoCameraTeachTrainsTheSixteenFeatureTrajectoryAndNotTheEightFeatureOne) {
  const std::vector<Features16> x = two_camera_path();
  ie::ExperimentConfig cfg;
  ASSERT_EQ(ie::apply_setting(cfg, "cell.cameras", "2"), "");
  cfg.recorded_demonstration = std::make_shared<const ie::RecordedDemonstration>(ie::parse_demonstration_file(
      ie::demonstration_file_text<kN>(x, geometry().tau, geometry().sensor), "two.csv", geometry()));
  cfg.demo_features_file = "two.csv";
  cfg.bounds_table = std::make_shared<const ie::JacobianBoundsTable>(two_camera_table(true));
  cfg.bounds_file = "b2.csv";
  EXPECT_EQ(ie::validate(cfg), "");
  const ie::TwoCameraTrajectory t = ie::trajectory_from_teach<kN>(cfg);
  ASSERT_EQ(t.samples(), x.size());
  EXPECT_TRUE(t.has_estimate());
  EXPECT_EQ(ie::AnyFeatures(t.x_d(100)), cfg.recorded_demonstration->features[100]);  // the file's, unsmoothed
  EXPECT_EQ(ie::AnyImageJacobian(t.jacobian_start(7)), cfg.bounds_table->estimate[7]);
  EXPECT_THROW((void)ie::trajectory_from_teach<ie::kFeatures>(cfg), std::invalid_argument);
  // A one-camera cell with these files is refused by name.
  ie::ExperimentConfig one = cfg;
  one.cameras = 1;
  const std::string why = ie::validate(one);
  EXPECT_NE(why.find("demo.features two.csv holds 2 camera(s)"), std::string::npos) << why;
  one.recorded_demonstration.reset();
  EXPECT_NE(ie::validate(one).find("bounds.file b2.csv"), std::string::npos);
}

TEST(TwoCameraFiles, TheCameraSettingsAreCheckedWhenRead) {
  ie::ExperimentConfig cfg;
  EXPECT_EQ(cfg.cameras, 1);  // the default cell: one camera, as before
  EXPECT_NE(ie::apply_setting(cfg, "cell.cameras", "3"), "");
  EXPECT_NE(ie::apply_setting(cfg, "cell.cameras", "0"), "");
  EXPECT_EQ(cfg.cameras, 1);
  EXPECT_EQ(ie::apply_setting(cfg, "sim.camera2", "-70, 15, 1.7"), "");
  EXPECT_EQ(cfg.camera2.azimuth_deg, -70.0);
  EXPECT_EQ(cfg.camera2.elevation_deg, 15.0);
  EXPECT_EQ(cfg.camera2.distance_m, 1.7);
  for (const char* bad : {"60,10", "60,10,1.7,2", "60,95,1.7", "60,10,0.2", "200,10,1.7", "60,nan,1.7", "x,10,1.7"})
    EXPECT_NE(ie::apply_setting(cfg, "sim.camera2", bad), "") << bad;
  EXPECT_EQ(cfg.camera2.azimuth_deg, -70.0);  // a refused value leaves the setting as it was
  // The deadzone's norm grows with the features: sqrt(16) eps_f must stay below eps_d.
  ASSERT_EQ(ie::apply_setting(cfg, "ilc.eps_f", "8.5e-6"), "");
  ASSERT_EQ(ie::apply_setting(cfg, "ilc.eps_d", "3e-5"), "");
  EXPECT_EQ(ie::validate(cfg), "");  // sqrt(8) 8.5e-6 = 2.4e-5 < 3e-5
  ASSERT_EQ(ie::apply_setting(cfg, "cell.cameras", "2"), "");
  EXPECT_NE(ie::validate(cfg).find("sqrt(16)"), std::string::npos);  // 3.4e-5 > 3e-5
}
