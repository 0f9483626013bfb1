// The optional second camera (WorldConfig::camera2): its placement
// (camera_from_view), that camera 1 is untouched by it bit for bit, its own
// projection, noise stream, latency and demonstration, the validation that
// names it, the random teachers it refuses, the world as a two-camera plant,
// and how much better the two cameras' stacked Jacobian is conditioned.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "ilc/sim/demonstration_check.hpp"
#include "ilc/sim/jacobian_bounds.hpp"
#include "ilc/sim/random_teacher.hpp"
#include "ilc/sim/world.hpp"
#include "ilc/sim/world_plant.hpp"

using namespace ilc::sim;  // the simulator's own names, as its code uses them

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

CameraParameters recommended_camera2() {
  return camera_from_view(CameraParameters{}, kCamera2AzimuthDeg, kCamera2ElevationDeg, kCamera2DistanceM);
}

WorldConfig two_camera_config() {
  WorldConfig c;
  c.camera2 = recommended_camera2();
  return c;
}

// Horizontal azimuth and elevation [deg] of the direction look_at -> position.
double azimuth_deg(const CameraParameters& p) {
  const Vector3 d = p.position - p.look_at;
  return std::atan2(d.y(), d.x()) / kDeg;
}
double elevation_deg(const CameraParameters& p) {
  const Vector3 d = p.position - p.look_at;
  return std::asin(d.z() / d.norm()) / kDeg;
}

// A trial with a simple joint-space tracker of the teacher: the world's output
// (both cameras, joints) depends only on the world, not on a controller here.
JointVector tracker(const World& w, std::size_t k) {
  const Demonstration& d = w.demonstration();
  const std::size_t kk = std::min(k, d.samples() - 1);
  return d.theta_dot_d(kk) + 2.0 * (d.theta_d(kk) - w.joint_positions());
}

void expect_same_bits(const FeatureVector& a, const FeatureVector& b, const std::string& what) {
  for (int i = 0; i < kFeatures; ++i) {
    // Memberwise equality is bitwise for these finite numbers (and NaN never appears in view).
    EXPECT_EQ(a(i), b(i)) << what << ", feature " << i;
  }
}

// 2-norm condition number.
template <int Rows>
double condition(const Eigen::Matrix<double, Rows, kJoints>& j) {
  const Eigen::JacobiSVD<Eigen::Matrix<double, Rows, kJoints>> svd(j);
  const auto s = svd.singularValues();
  return s(0) / s(kJoints - 1);
}

}  // namespace

// ---------------------------------------------------------------- placement

TEST(CameraFromView, AzimuthZeroAtCameraOnesElevationIsCameraOne) {
  const CameraParameters first{};
  const Vector3 d = first.position - first.look_at;
  const double elevation = std::asin(d.z() / d.norm()) / kDeg;
  const CameraParameters same = camera_from_view(first, 0.0, elevation, d.norm());
  EXPECT_LT((same.position - first.position).norm(), 1e-12);
  EXPECT_EQ(same.look_at, first.look_at);
  EXPECT_EQ(same.up, first.up);
  EXPECT_EQ(same.focal_length, first.focal_length);
  EXPECT_EQ(same.pixel_pitch, first.pixel_pitch);
  EXPECT_EQ(same.width_px, first.width_px);
  EXPECT_EQ(same.height_px, first.height_px);
  std::printf("camera 1: %.6f m from look_at, azimuth %.4f deg, elevation %.4f deg\n", d.norm(), azimuth_deg(first),
              elevation);
}

TEST(CameraFromView, PlacesAtDistanceElevationAndTurnedAzimuth) {
  const CameraParameters first{};
  for (double az : {-75.0, -65.0, -30.0, 0.0, 20.0, 60.0, 75.0, 170.0}) {
    for (double el : {-20.0, 0.0, 10.26, 45.0, 89.0}) {
      for (double dist : {0.5, 1.685, 3.0}) {
        const CameraParameters p = camera_from_view(first, az, el, dist);
        EXPECT_NEAR((p.position - p.look_at).norm(), dist, 1e-12);
        EXPECT_NEAR(elevation_deg(p), el, 1e-9) << az << " " << el;  // absolute, not camera 1's + el
        if (el < 89.0) {  // the azimuth of a nearly vertical direction is ill-conditioned
          double turned = azimuth_deg(p) - azimuth_deg(first);
          while (turned > 180.0) turned -= 360.0;
          while (turned <= -180.0) turned += 360.0;
          EXPECT_NEAR(turned, az, 1e-9) << az << " " << el;
        }
        EXPECT_NO_THROW(PinholeCamera{p});
      }
    }
  }
  // Positive azimuth is counter-clockwise seen from above: camera 1 looks
  // from about +x (azimuth 13.5 degrees); +90 moves it toward +y.
  const CameraParameters left = camera_from_view(first, 90.0 - azimuth_deg(first), 0.0, 1.0);
  EXPECT_NEAR(left.position.x(), first.look_at.x(), 1e-12);
  EXPECT_NEAR(left.position.y(), first.look_at.y() + 1.0, 1e-12);
  EXPECT_NEAR(left.position.z(), first.look_at.z(), 1e-12);
}

TEST(CameraFromView, RefusesBadInputsNamingThem) {
  const CameraParameters first{};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  auto expect_refused = [](double az, double el, double dist, const std::string& needle,
                           const CameraParameters& from = CameraParameters{}) {
    try {
      (void)camera_from_view(from, az, el, dist);
      ADD_FAILURE() << "accepted " << az << " " << el << " " << dist;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_refused(nan, 10.0, 1.7, "azimuth_deg");
  expect_refused(inf, 10.0, 1.7, "azimuth_deg");
  expect_refused(60.0, nan, 1.7, "elevation_deg");
  expect_refused(60.0, 90.0, 1.7, "elevation_deg = 90");
  expect_refused(60.0, -90.0, 1.7, "elevation_deg = -90");
  expect_refused(60.0, 120.0, 1.7, "elevation_deg");
  expect_refused(60.0, 10.0, nan, "distance_m");
  expect_refused(60.0, 10.0, -inf, "distance_m");
  expect_refused(60.0, 10.0, kMinCameraDistance, "distance_m = 0.3");
  expect_refused(60.0, 10.0, 0.0, "distance_m");
  CameraParameters above = first;
  above.position = first.look_at + Vector3(0.0, 0.0, 1.5);
  expect_refused(60.0, 10.0, 1.7, "straight above", above);
}

// -------------------------------------------------------- camera 1 unchanged

TEST(TwoCameras, DefaultWorldHasOneCamera) {
  World w{WorldConfig{}};
  EXPECT_FALSE(WorldConfig{}.camera2.has_value());
  EXPECT_EQ(w.camera_count(), 1u);
  EXPECT_EQ(&w.camera_features(0), &w.camera_features());
  EXPECT_EQ(&w.camera_measurement(0), &w.camera_measurement());
  EXPECT_EQ(&w.true_features(0), &w.true_features());
  EXPECT_EQ(&w.demonstration(0), &w.demonstration());
  EXPECT_EQ(&w.model(0), &w.model());
  EXPECT_EQ(w.true_image_jacobian(0), w.true_image_jacobian());
  EXPECT_THROW((void)w.camera_features(1), std::out_of_range);
  EXPECT_THROW((void)w.camera_measurement(1), std::out_of_range);
  EXPECT_THROW((void)w.true_features(1), std::out_of_range);
  EXPECT_THROW((void)w.demonstration(1), std::out_of_range);
  EXPECT_THROW((void)w.model(1), std::out_of_range);
  EXPECT_THROW((void)w.true_image_jacobian(1), std::out_of_range);
  const WorldPlant plant(w);
  EXPECT_EQ(plant.camera_count(), 1u);
  EXPECT_EQ(plant.features(0), plant.features());
  EXPECT_THROW((void)plant.features(1), std::out_of_range);
  EXPECT_THROW((void)plant.features_measured(1), std::out_of_range);
}

// Camera 1's features, the joints and camera 1's demonstration are the same
// bits with and without camera 2, with noise, latency, a perturbed reset and
// either transport, in trials and in teaching.
TEST(TwoCameras, CameraOneIsUnaffectedByCameraTwoBitForBit) {
  for (const Transport transport : {Transport::kIdeal, Transport::kCanOpen}) {
    WorldConfig one;
    one.sampling.noise_px = 0.5;
    one.sampling.latency_frames = 2;
    one.reset.joint_perturbation = 0.01;
    one.transport = transport;
    WorldConfig two = one;
    two.camera2 = recommended_camera2();
    World a(one);
    World b(two);
    ASSERT_EQ(b.camera_count(), 2u);
    for (std::size_t k = 0; k < a.demonstration().samples(); ++k) {
      expect_same_bits(a.demonstration().x_d(k), b.demonstration().x_d(k), "x_d");
      ASSERT_EQ(a.demonstration().jacobian_min(k), b.demonstration().jacobian_min(k)) << k;
      ASSERT_EQ(a.demonstration().jacobian_max(k), b.demonstration().jacobian_max(k)) << k;
    }
    for (std::uint64_t trial : {0u, 3u}) {
      a.reset_trial(trial);
      b.reset_trial(trial);
      for (std::size_t k = 0; k + 1 < a.demonstration().samples(); ++k) {
        expect_same_bits(a.camera_features(), b.camera_features(), "trial sample " + std::to_string(k));
        ASSERT_EQ(a.camera_measurement().captured_at_sample, b.camera_measurement().captured_at_sample);
        ASSERT_EQ(a.true_image_jacobian(), b.true_image_jacobian()) << k;
        const JointVector u = tracker(a, k);
        a.apply_joint_velocity(u);
        b.apply_joint_velocity(u);
        ASSERT_EQ(a.joint_positions(), b.joint_positions()) << k;
        ASSERT_EQ(a.joint_velocities(), b.joint_velocities()) << k;
      }
      ASSERT_EQ(a.point1_cartesian_error(10), b.point1_cartesian_error(10));
    }
    a.start_demonstration();
    b.start_demonstration();
    for (std::size_t k = 0; k < a.demonstration().samples(); ++k) {
      expect_same_bits(a.camera_features(), b.camera_features(), "teach sample " + std::to_string(k));
      a.advance_demonstration();
      b.advance_demonstration();
    }
  }
}

// ------------------------------------------------------------ camera 2 itself

TEST(TwoCameras, CameraTwoReportsItsPinholeProjection) {
  World w(two_camera_config());
  const PinholeCamera camera2(recommended_camera2());
  EXPECT_EQ(w.model(1).camera().parameters().position, camera2.parameters().position);
  for (std::size_t k = 0; k + 1 < w.demonstration().samples(); ++k) {
    const FeatureFrame expected = camera2.project(w.cube_corners());
    expect_same_bits(w.true_features(1).image, expected.image, "truth sample " + std::to_string(k));
    expect_same_bits(w.camera_features(1), expected.image, "report sample " + std::to_string(k));
    EXPECT_TRUE(w.camera_measurement(1).inside_sensor) << k;
    EXPECT_TRUE(w.camera_measurement(1).facing_camera) << k;
    EXPECT_TRUE(w.features_visible()) << k;
    EXPECT_EQ(w.true_image_jacobian(1), w.model(1).jacobian(w.joint_positions())) << k;
    w.apply_joint_velocity(tracker(w, k));
  }
  // The two images differ: camera 2 really is somewhere else.
  EXPECT_GT((w.camera_features(0) - w.camera_features(1)).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(TwoCameras, CameraTwoNoiseIsItsOwnStream) {
  WorldConfig c = two_camera_config();
  c.sampling.noise_px = 1.0;
  World w(c);
  const double pitch = c.camera.pixel_pitch;
  std::vector<double> n1, n2;
  for (std::uint64_t trial = 0; trial < 4; ++trial) {
    w.reset_trial(trial);
    for (std::size_t k = 0; k + 1 < w.demonstration().samples(); ++k) {
      const FeatureVector e1 = (w.camera_features(0) - w.true_features(0).image) / pitch;
      const FeatureVector e2 = (w.camera_features(1) - w.true_features(1).image) / pitch;
      for (int i = 0; i < kFeatures; ++i) {
        n1.push_back(e1(i));
        n2.push_back(e2(i));
      }
      w.apply_joint_velocity(tracker(w, k));
    }
  }
  const double n = static_cast<double>(n1.size());
  double s11 = 0.0, s22 = 0.0, s12 = 0.0, m2 = 0.0;
  for (std::size_t i = 0; i < n1.size(); ++i) {
    s11 += n1[i] * n1[i];
    s22 += n2[i] * n2[i];
    s12 += n1[i] * n2[i];
    m2 += n2[i];
  }
  const double correlation = s12 / std::sqrt(s11 * s22);
  std::printf("noise over %zu coordinates: camera 1 rms %.4f px, camera 2 rms %.4f px (mean %.4f), correlation %.4f\n",
              n1.size(), std::sqrt(s11 / n), std::sqrt(s22 / n), m2 / n, correlation);
  EXPECT_NEAR(std::sqrt(s22 / n), 1.0, 0.03);  // same noise_px as camera 1
  EXPECT_NEAR(m2 / n, 0.0, 0.03);
  EXPECT_LT(std::fabs(correlation), 0.03);     // about 8000 samples: |r| ~ 0.011 by chance
  // Reproducible: the same trial draws the same camera-2 noise again.
  w.reset_trial(2);
  const FeatureVector first = w.camera_features(1);
  w.reset_trial(0);
  w.reset_trial(2);
  expect_same_bits(w.camera_features(1), first, "trial 2 again");
  // Trial noise and teaching noise are different streams for camera 2 too.
  w.reset_trial(0);
  const FeatureVector trial0 = w.camera_features(1) - w.true_features(1).image;
  w.start_demonstration();
  const FeatureVector teach = w.camera_features(1) - w.true_features(1).image;
  EXPECT_GT((trial0 - teach).cwiseAbs().maxCoeff(), 0.0);
}

TEST(TwoCameras, EachCameraHasTheLatency) {
  WorldConfig c = two_camera_config();
  c.sampling.latency_frames = 3;
  World w(c);
  std::vector<FeatureVector> truth2;
  for (std::size_t k = 0; k + 1 < 40; ++k) {
    truth2.push_back(w.true_features(1).image);
    const std::size_t seen = k >= 3 ? k - 3 : 0;
    EXPECT_EQ(w.camera_measurement(1).captured_at_sample, seen) << k;
    EXPECT_EQ(w.camera_measurement(0).captured_at_sample, seen) << k;
    expect_same_bits(w.camera_features(1), truth2[seen], "sample " + std::to_string(k));
    w.apply_joint_velocity(tracker(w, k));
  }
}

TEST(TwoCameras, CameraTwoDemonstrationIsRecordedThroughIt) {
  for (int latency : {0, 2}) {
    WorldConfig c = two_camera_config();
    c.sampling.latency_frames = latency;
    World w(c);
    const Demonstration& d1 = w.demonstration(0);
    const Demonstration& d2 = w.demonstration(1);
    ASSERT_EQ(d2.samples(), d1.samples());
    EXPECT_EQ(d2.tau(), d1.tau());
    EXPECT_EQ(d2.jacobian_bound_fraction(), d1.jacobian_bound_fraction());
    EXPECT_EQ(d2.recording_latency_frames(), latency);
    for (std::size_t k = 0; k < d2.samples(); ++k) {
      const std::size_t seen = k >= static_cast<std::size_t>(latency) ? k - static_cast<std::size_t>(latency) : 0;
      EXPECT_EQ(d2.theta_d(k), d1.theta_d(k));
      EXPECT_EQ(d2.corners(k), d1.corners(k));
      expect_same_bits(d2.x_d(k), w.model(1).features(d1.theta_d(seen)).image, "x_d " + std::to_string(k));
      EXPECT_EQ(d2.jacobian(k), w.model(1).jacobian(d1.theta_d(seen))) << k;
      const JacobianBounds b = jacobian_bounds(d2.jacobian(k), c.jacobian_bound_fraction);
      EXPECT_EQ(d2.jacobian_min(k), b.lower) << k;
      EXPECT_EQ(d2.jacobian_max(k), b.upper) << k;
    }
    // Teaching: the world plays the teacher and camera 2 reports x_d of camera 2.
    w.start_demonstration();
    for (std::size_t k = 0; k < d2.samples(); ++k) {
      expect_same_bits(w.camera_features(1), d2.x_d(k), "teach " + std::to_string(k));
      expect_same_bits(w.camera_features(0), d1.x_d(k), "teach " + std::to_string(k));
      w.advance_demonstration();
    }
    // A taught recording, bounds and a prior install on camera 2's as on camera 1's.
    std::vector<FeatureVector> taught;
    std::vector<ImageJacobian> lower, upper, prior;
    for (std::size_t k = 0; k < d2.samples(); ++k) {
      taught.push_back(d2.x_d(k) + FeatureVector::Constant(1e-6));
      lower.push_back(d2.jacobian_min(k));
      upper.push_back(d2.jacobian_max(k));
      prior.push_back(d2.jacobian(k));
    }
    const Demonstration installed =
        d2.with_desired_features(taught).with_jacobian_bounds(lower, upper).with_jacobian_prior(prior);
    EXPECT_EQ(installed.x_d(7), taught[7]);
    EXPECT_TRUE(installed.has_given_bounds());
    EXPECT_EQ(installed.jacobian_start(7), d2.jacobian(7));
  }
}

// ------------------------------------------------------------------ validation

TEST(TwoCameras, RecommendedPoseKeepsThePresetInView) {
  const WorldConfig c = two_camera_config();
  EXPECT_NO_THROW(validate(c));
  EXPECT_FALSE(find_demonstration_problem(c).has_value());
  // How much room there is: the smallest distance of a corner to camera 2's
  // sensor edge and the largest angle between the face normal and the
  // direction to camera 2 along the demonstration.
  const ImageFeatureModel model2(ArmKinematics(c.arm), HeldCube(c.cube), PinholeCamera(*c.camera2));
  double margin_px = 1e300;
  double face_deg = 0.0;
  for (int k = 0; k < c.samples; ++k) {
    const JointMotion m = evaluate_demonstration(c.demonstration, k * c.tau);
    const FeatureFrame f = model2.features(m.theta);
    const PinholeCamera& cam = model2.camera();
    for (int i = 0; i < kFeaturePoints; ++i) {
      margin_px = std::min(margin_px, (cam.half_width() - std::fabs(f.image(2 * i))) / c.camera.pixel_pitch);
      margin_px = std::min(margin_px, (cam.half_height() - std::fabs(f.image(2 * i + 1))) / c.camera.pixel_pitch);
    }
    const CornerMatrix p = model2.corners_in_world(m.theta);
    const Vector3 normal = (p.col(1) - p.col(0)).cross(p.col(3) - p.col(0)).normalized();
    const Vector3 to_camera = (c.camera2->position - p.col(0)).normalized();
    face_deg = std::max(face_deg, std::acos(normal.dot(to_camera)) / kDeg);
  }
  std::printf("camera 2 at azimuth %g, elevation %g, %g m: smallest sensor margin %.1f px, face at most %.1f deg off\n",
              kCamera2AzimuthDeg, kCamera2ElevationDeg, kCamera2DistanceM, margin_px, face_deg);
  EXPECT_GT(margin_px, c.view_margin_px + 10.0);
  EXPECT_LT(face_deg, 70.0);
}

// Poses around the cube tried for camera 2 (at camera 1's distance): which
// keep the preset in view, and why the others do not.
TEST(TwoCameras, PosesThatLoseThePresetAreRefusedNamingCameraTwo) {
  struct Pose {
    double azimuth, elevation;
    std::optional<DemonstrationFault> fault;
  };
  const Pose poses[] = {
      {-60.0, 10.26, std::nullopt},
      {-70.0, 10.26, std::nullopt},
      {-75.0, 10.26, std::nullopt},
      {-75.0, 20.0, DemonstrationFault::kOffSensorMargin},
      {-90.0, 10.26, DemonstrationFault::kOffSensorMargin},
      {60.0, 10.26, std::nullopt},
      {75.0, 10.26, DemonstrationFault::kFaceTurnedAway},
      {90.0, 10.26, DemonstrationFault::kFaceTurnedAway},
      {180.0, 10.26, DemonstrationFault::kFaceTurnedAway},
  };
  for (const Pose& pose : poses) {
    WorldConfig c;
    c.camera2 = camera_from_view(c.camera, pose.azimuth, pose.elevation, kCamera2DistanceM);
    const std::optional<DemonstrationProblem> p = find_demonstration_problem(c);
    const std::string at = "azimuth " + std::to_string(pose.azimuth) + ", elevation " + std::to_string(pose.elevation);
    std::printf("camera 2 %s: %s\n", at.c_str(), p ? p->message.substr(0, 100).c_str() : "keeps the preset in view");
    if (!pose.fault) {
      EXPECT_FALSE(p.has_value()) << at << ": " << p->message;
      continue;
    }
    ASSERT_TRUE(p.has_value()) << at;
    EXPECT_EQ(p->fault, *pose.fault) << at << ": " << p->message;
    EXPECT_EQ(p->camera, 1) << at;
    const std::string named = "demonstration sample " + std::to_string(p->sample) + " (t = ";
    EXPECT_EQ(p->message.rfind(named, 0), 0u) << p->message;
    EXPECT_NE(p->message.find("s): camera 2: " + std::string(describe(*pose.fault))), std::string::npos) << p->message;
    try {
      validate(c);
      ADD_FAILURE() << at << ": validate() accepted it";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(p->message), std::string::npos) << e.what();
    }
    EXPECT_THROW(World{c}, ConfigError) << at;
  }
}

TEST(TwoCameras, CameraOneFaultsAreNamedWhenThereAreTwo) {
  WorldConfig c = two_camera_config();
  c.camera = camera_at_distance(c.camera, 0.35);  // camera 1 too close: the preset leaves its sensor
  const std::optional<DemonstrationProblem> p = find_demonstration_problem(c);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->camera, 0);
  EXPECT_NE(p->message.find("s): camera 1: "), std::string::npos) << p->message;
  c.camera2.reset();  // one camera: the message is as it always was
  const std::optional<DemonstrationProblem> q = find_demonstration_problem(c);
  ASSERT_TRUE(q.has_value());
  EXPECT_EQ(q->message.find("camera 1"), std::string::npos) << q->message;
}

TEST(TwoCameras, CameraTwoFieldsAreValidated) {
  WorldConfig c = two_camera_config();
  c.camera2->focal_length = 0.0;
  try {
    validate(c);
    ADD_FAILURE() << "accepted focal_length 0";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("camera2: "), std::string::npos) << e.what();
  }
  c = two_camera_config();
  c.camera2->position = c.camera2->look_at;
  EXPECT_THROW(validate(c), ConfigError);
  c = two_camera_config();
  c.camera2 = camera_from_view(c.camera, 180.0, 0.0, 0.31);  // behind the arm, too close: the corners pass the lens
  EXPECT_THROW(validate(c), ConfigError);
}

// Random teachers: a candidate is valid with two cameras only if both keep it
// in view; the valid ones are the one-camera valid ones camera 2 also sees.
TEST(TwoCameras, RandomTeachersAreRefusedWhenCameraTwoLosesAPoint) {
  const WorldConfig one;
  WorldConfig two = one;
  two.camera2 = recommended_camera2();
  // Seed 14's candidate 12 is the first both cameras keep (at seed 3 it is
  // candidate 917: 2 of the 33 one-camera valid teachers among its first 1500
  // survive camera 2 at the recommended pose; the others mostly leave its
  // sensor margin, moving sideways for camera 2 where camera 1 sees them
  // approach, which its check allows).
  const std::uint64_t seed = 14;
  const std::uint64_t draws = 200;
  const ValidTeachers v1 = draw_valid_teachers(one, 1000, seed, {}, draws);
  const ValidTeachers v2 = draw_valid_teachers(two, 1000, seed, {}, draws);
  ASSERT_EQ(v1.drawn, draws);
  ASSERT_EQ(v2.drawn, draws);
  const std::set<std::uint64_t> valid1(v1.candidate_index.begin(), v1.candidate_index.end());
  for (std::uint64_t i : v2.candidate_index) EXPECT_TRUE(valid1.count(i)) << "candidate " << i;
  std::size_t refused_by_camera2 = 0;
  std::array<std::size_t, kDemonstrationFaultCount> why{};
  for (std::size_t t = 0; t < v1.teachers.size(); ++t) {
    WorldConfig c = two;
    c.demonstration = v1.teachers[t];
    const std::optional<DemonstrationProblem> p = find_demonstration_problem(c);
    const bool kept = std::find(v2.candidate_index.begin(), v2.candidate_index.end(), v1.candidate_index[t]) !=
                      v2.candidate_index.end();
    EXPECT_EQ(kept, !p.has_value()) << v1.candidate_index[t];
    if (p) {
      EXPECT_EQ(p->camera, 1) << p->message;  // camera 1 saw it: only camera 2 can refuse it
      ++refused_by_camera2;
      ++why[static_cast<std::size_t>(p->fault)];
    }
  }
  std::printf("seed %llu, %llu candidates: %zu valid with camera 1, %zu with both cameras (%zu refused by camera 2)\n",
              static_cast<unsigned long long>(seed), static_cast<unsigned long long>(draws), v1.teachers.size(),
              v2.teachers.size(), refused_by_camera2);
  for (DemonstrationFault f : kAllDemonstrationFaults) {
    const std::size_t n = why[static_cast<std::size_t>(f)];
    if (n > 0) std::printf("  refused by camera 2: %zu %s\n", n, key(f));
  }
  EXPECT_GT(v2.teachers.size(), 0u);
  EXPECT_EQ(v2.teachers.size() + refused_by_camera2, v1.teachers.size());
}

// ---------------------------------------------------------------- the plant

TEST(TwoCameras, WorldPlantAnswersPerCamera) {
  WorldConfig c = two_camera_config();
  c.sampling.noise_px = 0.3;
  World w(c);
  WorldPlant plant(w);
  EXPECT_EQ(plant.camera_count(), 2u);
  for (int k = 0; k < 20; ++k) {
    EXPECT_EQ(plant.features(0), plant.features());
    EXPECT_EQ(plant.features_measured(0), plant.features_measured());
    for (std::size_t c2 = 0; c2 < 2; ++c2) {
      const std::array<double, 8> f = plant.features(c2);
      for (int i = 0; i < 8; ++i) EXPECT_EQ(f[static_cast<std::size_t>(i)], w.camera_features(c2)(i));
      EXPECT_TRUE(plant.features_measured(c2));
    }
    plant.step({0.01, -0.01, 0.0, 0.02, 0.0, 0.0});
  }
  EXPECT_THROW((void)plant.features(2), std::out_of_range);
  EXPECT_THROW((void)plant.features_measured(2), std::out_of_range);
  EXPECT_THROW((void)w.demonstration(2), std::out_of_range);
}

// ------------------------------------------------------------ conditioning

// Along the preset demonstration the two cameras' stacked 16 x 6 Jacobian is
// better conditioned than camera 1's 8 x 6 one at every sample: the second
// view adds what camera 1 sees only weakly (motion along its optical axis).
TEST(TwoCameras, StackedJacobianIsBetterConditioned) {
  World w(two_camera_config());
  const Demonstration& d = w.demonstration();
  double c1_min = 1e300, c1_max = 0.0, c2_min = 1e300, c2_max = 0.0, gain_min = 1e300, gain_max = 0.0;
  // The same with every column scaled to unit length, which takes out the
  // joints' different lever arms and leaves what the views resolve.
  double s1_max = 0.0, s2_max = 0.0;
  for (std::size_t k = 0; k < d.samples(); ++k) {
    const ImageJacobian j1 = w.model(0).jacobian(d.theta_d(k));
    Eigen::Matrix<double, 2 * kFeatures, kJoints> stacked;
    stacked << j1, w.model(1).jacobian(d.theta_d(k));
    const double c1 = condition<kFeatures>(j1);
    const double c2 = condition<2 * kFeatures>(stacked);
    c1_min = std::min(c1_min, c1);
    c1_max = std::max(c1_max, c1);
    c2_min = std::min(c2_min, c2);
    c2_max = std::max(c2_max, c2);
    gain_min = std::min(gain_min, c1 / c2);
    gain_max = std::max(gain_max, c1 / c2);
    ImageJacobian j1s = j1;
    Eigen::Matrix<double, 2 * kFeatures, kJoints> stacked_s = stacked;
    for (int m = 0; m < kJoints; ++m) {
      j1s.col(m).normalize();
      stacked_s.col(m).normalize();
    }
    s1_max = std::max(s1_max, condition<kFeatures>(j1s));
    s2_max = std::max(s2_max, condition<2 * kFeatures>(stacked_s));
  }
  std::printf("condition number along the preset: camera 1 (8 x 6) %.1f..%.1f, both cameras (16 x 6) %.1f..%.1f; "
              "per-sample improvement %.2f..%.2f x\n",
              c1_min, c1_max, c2_min, c2_max, gain_min, gain_max);
  std::printf("with unit columns, at most: camera 1 %.1f, both cameras %.1f\n", s1_max, s2_max);
  EXPECT_GT(gain_min, 1.5);
  EXPECT_LT(s2_max, 0.5 * s1_max);
  EXPECT_LT(c2_max, 0.5 * c1_max);
}
