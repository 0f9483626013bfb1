// Camera sampling: image noise statistics and frame latency.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "ilc/sim/camera_sampler.hpp"
#include "ilc/sim/world.hpp"

using namespace ilc::sim;  // the simulator's own names, as its code uses them

namespace {

FeatureFrame frame_with(double value) {
  FeatureFrame f;
  f.image = FeatureVector::Constant(value);
  f.in_front = true;
  f.inside_sensor = true;
  return f;
}

TEST(CameraSampler, NoiseHasRequestedStatistics) {
  CameraSamplingParameters p;
  p.noise_px = 0.5;
  CameraSampler cam(p, 10e-6);
  const FeatureFrame truth = frame_with(1e-3);
  cam.reset(truth, Xoshiro256StarStar::for_stream(9, 0, 0));
  const int frames = 10000;
  double sum = 0.0;
  double sum2 = 0.0;
  int n = 0;
  for (int k = 0; k < frames; ++k) {
    if (k > 0) cam.capture(truth);
    const FeatureVector e = (cam.reported().image - truth.image) / 10e-6;  // pixels
    for (int i = 0; i < kFeatures; ++i) {
      sum += e(i);
      sum2 += e(i) * e(i);
      ++n;
    }
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  // n = 80000: std error of the mean 0.5 / 283 = 0.0018 px, of the sd ~0.0013 px.
  EXPECT_NEAR(mean, 0.0, 0.008);
  EXPECT_NEAR(sd, 0.5, 0.008);
  std::printf("[ measured ] noise 0.5 px requested: mean %.5f px, sd %.5f px over %d coordinates\n", mean, sd, n);
}

TEST(CameraSampler, NoNoiseByDefaultAndRepeatableReads) {
  CameraSampler cam(CameraSamplingParameters{}, 10e-6);
  cam.reset(frame_with(2e-4), Xoshiro256StarStar::for_stream(1, 0, 0));
  EXPECT_EQ(cam.reported().image, FeatureVector::Constant(2e-4));
  const FeatureVector first = cam.reported().image;
  EXPECT_EQ(cam.reported().image, first);  // reading twice returns the same frame
}

TEST(CameraSampler, LatencyDelaysByExactlyOneFrame) {
  CameraSamplingParameters p;
  p.latency_frames = 1;
  CameraSampler cam(p, 10e-6);
  cam.reset(frame_with(0.0), Xoshiro256StarStar::for_stream(1, 0, 0));
  EXPECT_EQ(cam.reported().image(0), 0.0);  // before a second frame exists: the first one
  EXPECT_EQ(cam.reported().captured_at_sample, 0u);
  for (int k = 1; k < 6; ++k) {
    cam.capture(frame_with(static_cast<double>(k)));
    EXPECT_EQ(cam.reported().image(0), static_cast<double>(k - 1));
    EXPECT_EQ(cam.reported().captured_at_sample, static_cast<std::uint64_t>(k - 1));
    EXPECT_EQ(cam.newest().image(0), static_cast<double>(k));
  }
}

TEST(CameraSampler, RejectsBadParameters) {
  CameraSamplingParameters p;
  p.noise_px = -0.1;
  EXPECT_THROW(CameraSampler(p, 10e-6), std::invalid_argument);
  p = CameraSamplingParameters{};
  p.latency_frames = -1;
  EXPECT_THROW(CameraSampler(p, 10e-6), std::invalid_argument);
  p.latency_frames = kMaxLatencyFrames + 1;
  EXPECT_THROW(CameraSampler(p, 10e-6), std::invalid_argument);
  p = CameraSamplingParameters{};
  EXPECT_THROW(CameraSampler(p, 0.0), std::invalid_argument);
}

// In the world: the same trial with latency 1 reports, at sample k, exactly
// (bit for bit, noise included) what the latency-0 world reported at k-1.
TEST(CameraSampler, WorldLatencyShiftsNoisyFramesByOneSample) {
  WorldConfig c0;
  c0.sampling.noise_px = 0.3;
  WorldConfig c1 = c0;
  c1.sampling.latency_frames = 1;
  World w0(c0);
  World w1(c1);
  w0.reset_trial(5);
  w1.reset_trial(5);
  const Demonstration& d = w0.demonstration();
  std::vector<FeatureVector> reported0;
  EXPECT_EQ(w1.camera_features(), w0.camera_features());
  for (std::size_t k = 0; k + 1 < d.samples(); ++k) {
    reported0.push_back(w0.camera_features());
    if (k > 0) {
      ASSERT_EQ(w1.camera_features(), reported0[k - 1]) << "sample " << k;
    }
    // Same open-loop motion in both worlds: the teacher's joint rates.
    w0.apply_joint_velocity(d.theta_dot_d(k));
    w1.apply_joint_velocity(d.theta_dot_d(k));
  }
  // The noise really is there (the reported frame differs from the truth).
  EXPECT_GT((w0.camera_features() - w0.true_features().image).norm(), 0.0);
}

}  // namespace
