// What the camera reports each sample: the true projection of the cube face
// plus optional Gaussian image noise, optionally delayed by whole frames.
//
// A frame is captured at the start of a trial and after every sample the arm
// moves. Noise is drawn once per captured frame (8 deviates, in feature order),
// so asking for the measurement twice returns the same numbers, and frame k of a
// trial carries the same noise whatever the latency. With latency L the camera
// reports the frame captured L samples earlier; before L frames exist it
// reports the trial's first frame (the arm rested at the start state before
// the trial began, so earlier frames would show the same scene).
#pragma once

#include <cstdint>
#include <vector>

#include "ilc/sim/pinhole_camera.hpp"
#include "ilc/sim/prng.hpp"

namespace ilc::sim {

struct CameraSamplingParameters {
  double noise_px = 0.0;   // standard deviation of the image noise per coordinate [pixels]
  int latency_frames = 0;  // 0 = the current frame, 1 = the previous sample's frame, ...
};

inline constexpr int kMaxLatencyFrames = 16;

struct CameraMeasurement {
  FeatureVector image = FeatureVector::Zero();  // [m] on the sensor, noise included
  bool in_front = false;                        // every feature point was in front of the camera
  bool inside_sensor = false;                   // every (noise-free) feature point was on the sensor
  bool facing_camera = false;                   // the cube face showed its front (see FeatureFrame)
  std::uint64_t captured_at_sample = 0;         // sample index (within the trial) of the capture
};

class CameraSampler {
 public:
  // Throws std::invalid_argument for negative/non-finite noise, latency outside
  // 0..kMaxLatencyFrames or a non-positive pixel pitch.
  CameraSampler(const CameraSamplingParameters& parameters, double pixel_pitch);

  const CameraSamplingParameters& parameters() const { return parameters_; }

  // Starts a trial: captures frame 0 from `truth` with a fresh noise stream.
  void reset(const FeatureFrame& truth, const Xoshiro256StarStar& noise_source);

  // Captures the frame of the next sample.
  void capture(const FeatureFrame& truth);

  // The measurement the camera reports at the current sample.
  const CameraMeasurement& reported() const;

  // The newest captured frame regardless of latency (noise included).
  const CameraMeasurement& newest() const;

 private:
  CameraMeasurement make_measurement(const FeatureFrame& truth, std::uint64_t sample);

  CameraSamplingParameters parameters_;
  double noise_m_ = 0.0;
  NormalGenerator noise_;
  std::vector<CameraMeasurement> ring_;  // latency_frames + 1 newest frames
  std::size_t newest_ = 0;               // ring index of the newest frame
  std::uint64_t next_sample_ = 0;
};

}  // namespace ilc::sim
