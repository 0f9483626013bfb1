// The firmware experiment's configuration, shared by both images so that they configure the
// controller from the same numbers: the parameters, the teacher's demonstration played
// through the cell's true plant (sim::PolynomialServoPlant) and the bounds (23) around that
// plant's Jacobian.
//
// Everything here is constexpr: the Cortex-M4 images evaluate it at run time
// (firmware_experiment.cpp, prepare() for an IlcController), the Cortex-M7 image's builder at
// compile time for its model in flash (paper_model.hpp). Constant evaluation rounds each float
// and double operation as the run time does (IEEE-754 round to nearest, no contraction), so
// both get the same bits (tests/firmware: firmware_m7_matches_m4_paper).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "ilc/core/jacobian_prior.hpp"
#include "ilc/sim/polynomial_servo_plant.hpp"

namespace ilc::firmware {

using Plant = sim::PolynomialServoPlant;
inline constexpr int kFeatureCount = static_cast<int>(Plant::kFeatures);  // 8 image coordinates
inline constexpr int kJointCount = static_cast<int>(Plant::kJoints);      // 6 joint velocities

// The teacher's joint velocities during the demonstration: a minimum-jerk displacement of each
// joint plus a zero-mean lateral term (so the feature paths are curved), as polynomials in
// s = t / T only. The displacement grows with the duration (mean joint speeds of 0.05-0.25
// rad/s), so a short table replays a short, proportionally smaller motion.
constexpr Plant::JointArray teacher_velocity(int k, int samples) noexcept {
  constexpr float mean_speed[kJointCount] = {0.20f, -0.15f, 0.10f, 0.25f, -0.10f, 0.05f};  // rad/s
  constexpr float lateral[kJointCount] = {0.05f, 0.08f, -0.06f, 0.02f, 0.07f, -0.04f};     // rad/s
  const float s = static_cast<float>(k) / static_cast<float>(samples - 1);
  const float bell = 30.0f * s * s * (1.0f - s) * (1.0f - s);  // d/ds of 10s^3 - 15s^4 + 6s^5
  const float odd = 2.0f * bell * (1.0f - 2.0f * s);           // integrates to 0 over [0, 1]
  Plant::JointArray u{};
  for (int j = 0; j < kJointCount; ++j)
    u[static_cast<std::size_t>(j)] = static_cast<double>(mean_speed[j] * bell + lateral[j] * odd);
  return u;
}

// The paper's parameters (ilc_params.hpp) for a table of `samples`, with the regions and the
// deadzone scaled to this plant's image: its demonstration moves the features about a quarter
// as far as the paper's camera does (the CAN codec carries +-8.4 mm on the sensor), so
// Omega_M, Omega_D and the deadzone are a quarter of the paper's too. Then the first trial
// leaves Omega_M and segmented training extends the segment, as in the paper. `StoredParams`
// is the model's literal parameter type (IlcModelParams); IlcParams converts from it exactly.
inline constexpr float kRegionScale = 0.25f;
template <typename StoredParams>
constexpr StoredParams experiment_params(int samples) noexcept {
  StoredParams p;
  p.length = samples;
  p.eps_m *= kRegionScale;
  p.eps_d *= kRegionScale;
  for (int i = 0; i < kFeatureCount; ++i) p.eps_f(i) *= kRegionScale;
  return p;
}

// One sample of the demonstration: the features the camera recorded, x_d(k), and the bounds
// (23) of the zeroth-order Jacobian weights W_l(0, c), element l * m + c (the order of
// JacobianTermBounded), within +-margin_ratio |J| of the true J(q_d(t_k)). The experiment
// starts the weights at their lower bounds (paper section 5; ilc/core/jacobian_prior.hpp).
struct DemonstrationSample {
  static constexpr int kBounded = kFeatureCount * kJointCount;
  std::array<float, static_cast<std::size_t>(kFeatureCount)> desired{};
  std::array<float, static_cast<std::size_t>(kBounded)> lower{};
  std::array<float, static_cast<std::size_t>(kBounded)> upper{};
};

// The bounds' half-width relative to |J| in the paper's experiment: +-50 %.
inline constexpr float kBoundMarginRatio = 0.5f;

// The demonstration's `samples` samples (the teacher's motion played through the true plant,
// as the camera recorded it), in order: calls sink(k, sample) and stops at the first false.
// Returns whether every call returned true.
template <typename Sink>
constexpr bool for_each_demonstration_sample(int samples, float margin_ratio, Sink&& sink) {
  Plant::JointArray q = Plant::start();
  for (int k = 0; k < samples; ++k) {
    DemonstrationSample d;
    const Plant::FeatureArray x = Plant::features_at(q);
    for (std::size_t i = 0; i < Plant::kFeatures; ++i) d.desired[i] = static_cast<float>(x[i]);
    const Plant::JacobianArray J = Plant::jacobian_at(q);
    for (int l = 0; l < kFeatureCount; ++l) {
      for (int c = 0; c < kJointCount; ++c) {
        const float j = static_cast<float>(J[static_cast<std::size_t>(l)][static_cast<std::size_t>(c)]);
        const ElementPrior<float> prior = paper_element_prior(j, margin_ratio);
        const auto e = static_cast<std::size_t>(l * kJointCount + c);
        d.lower[e] = prior.lower;  // prior.start is the same: the controllers start at the lower bound
        d.upper[e] = prior.upper;
      }
    }
    if (!sink(k, d)) return false;
    const Plant::JointArray u = teacher_velocity(k, samples);
    for (std::size_t j = 0; j < Plant::kJoints; ++j) q[j] += Plant::kTau * u[j];
  }
  return true;
}

}  // namespace ilc::firmware
