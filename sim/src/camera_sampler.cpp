#include "ilc/sim/camera_sampler.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace ilc::sim {

CameraSampler::CameraSampler(const CameraSamplingParameters& parameters, double pixel_pitch)
    : parameters_(parameters), noise_(Xoshiro256StarStar(1, 0, 0, 0)) {
  if (!std::isfinite(parameters_.noise_px) || parameters_.noise_px < 0.0) {
    throw std::invalid_argument("camera sampling: noise_px must be finite and >= 0");
  }
  if (parameters_.latency_frames < 0 || parameters_.latency_frames > kMaxLatencyFrames) {
    throw std::invalid_argument("camera sampling: latency_frames must be in 0.." + std::to_string(kMaxLatencyFrames));
  }
  if (!std::isfinite(pixel_pitch) || !(pixel_pitch > 0.0)) {
    throw std::invalid_argument("camera sampling: pixel pitch must be finite and > 0");
  }
  noise_m_ = parameters_.noise_px * pixel_pitch;
  ring_.resize(static_cast<std::size_t>(parameters_.latency_frames) + 1);
}

CameraMeasurement CameraSampler::make_measurement(const FeatureFrame& truth, std::uint64_t sample) {
  CameraMeasurement m;
  m.image = truth.image;
  m.in_front = truth.in_front;
  m.inside_sensor = truth.inside_sensor;
  m.facing_camera = truth.facing_camera;
  m.captured_at_sample = sample;
  if (noise_m_ > 0.0) {
    for (int i = 0; i < kFeatures; ++i) m.image(i) += noise_m_ * noise_.next();
  }
  return m;
}

void CameraSampler::reset(const FeatureFrame& truth, const Xoshiro256StarStar& noise_source) {
  noise_ = NormalGenerator(noise_source);
  next_sample_ = 0;
  const CameraMeasurement first = make_measurement(truth, next_sample_++);
  for (CameraMeasurement& m : ring_) m = first;
  newest_ = 0;
}

void CameraSampler::capture(const FeatureFrame& truth) {
  newest_ = (newest_ + 1) % ring_.size();
  ring_[newest_] = make_measurement(truth, next_sample_++);
}

const CameraMeasurement& CameraSampler::reported() const {
  // The oldest slot of the ring is exactly latency_frames behind the newest.
  return ring_[(newest_ + 1) % ring_.size()];
}

const CameraMeasurement& CameraSampler::newest() const { return ring_[newest_]; }

}  // namespace ilc::sim
