// A camera-robot system made of polynomials, the plant of the firmware
// example's simulated cell (tools/firmware): six velocity-driven joints q and
// a static camera that sees four image points of the held object,
//
//   x(q) = x0 + A q + B (q * q)        (q * q: element-wise square)
//
// so the features are a function of the pose (the arm returned to the start
// through the drives shows the start's image again), the interaction matrix
// J(q) = A + 2 B diag(q) changes along the motion, and nothing but +, -, *
// is needed: the same double operations give the same bits on the host and on
// a Cortex-M (no sin/cos, whose last bit differs between C libraries). The
// constants are small integers scaled by literals. Scales: x0 a 4 mm square
// around the optical axis, A about 1.5 mm/rad, B 0.1 mm/rad^2, so a 5 s
// demonstration stays within about 6 mm of the axis: inside what the camera
// codec carries (+-8.388607 mm). The drives clamp to +-2 rad/s and integrate
// exactly (ideal drives). Portable: no heap, no exceptions, no I/O.
//
// features_at() and jacobian_at() are constexpr: the Cortex-M7 firmware image
// records its demonstration through them at compile time (a model in flash,
// tools/firmware/src/paper_model.hpp), and constant evaluation rounds every
// double operation as the run time does (IEEE-754, no contraction).
#pragma once

#include <array>
#include <cstddef>

namespace ilc::sim {

class PolynomialServoPlant {
 public:
  static constexpr std::size_t kJoints = 6;
  static constexpr std::size_t kFeatures = 8;
  static constexpr double kTau = 0.02;          // s, the sample period
  static constexpr double kVelocityLimit = 2.0;  // rad/s, every drive
  using JointArray = std::array<double, kJoints>;
  using FeatureArray = std::array<double, kFeatures>;
  using JacobianArray = std::array<std::array<double, kJoints>, kFeatures>;

  // The start of every trial: all joints at 0.
  static constexpr JointArray start() noexcept { return {}; }

  static constexpr FeatureArray features_at(const JointArray& q) noexcept {
    FeatureArray x = x0();
    for (std::size_t i = 0; i < kFeatures; ++i)
      for (std::size_t j = 0; j < kJoints; ++j) x[i] += a(i, j) * q[j] + b(i, j) * (q[j] * q[j]);
    return x;
  }
  static constexpr JacobianArray jacobian_at(const JointArray& q) noexcept {
    JacobianArray J{};
    for (std::size_t i = 0; i < kFeatures; ++i)
      for (std::size_t j = 0; j < kJoints; ++j) J[i][j] = a(i, j) + 2.0 * b(i, j) * q[j];
    return J;
  }

  // ---- the SlaveCell's plant interface --------------------------------
  [[nodiscard]] JointArray joints() const noexcept { return q_; }
  [[nodiscard]] JointArray joint_velocities() const noexcept { return w_; }
  [[nodiscard]] FeatureArray features() const noexcept { return features_at(q_); }
  [[nodiscard]] bool features_measured() const noexcept { return true; }
  // One period with the drives' velocities; returns the joints that were clamped.
  std::array<bool, kJoints> step(const JointArray& u) noexcept {
    std::array<bool, kJoints> clamped{};
    for (std::size_t j = 0; j < kJoints; ++j) {
      double v = u[j];
      if (v > kVelocityLimit) v = kVelocityLimit;
      if (v < -kVelocityLimit) v = -kVelocityLimit;
      clamped[j] = v != u[j];
      w_[j] = v;
      q_[j] += kTau * v;
    }
    return clamped;
  }

 private:
  // Image coordinates of the four corners at q = 0 [m].
  static constexpr FeatureArray x0() noexcept {
    return {-0.002, -0.002, 0.002, -0.002, 0.002, 0.002, -0.002, 0.002};
  }
  // A: the upper 6x6 block diagonally dominant (full column rank near q = 0),
  // the last two rows a spread of the joints.
  static constexpr double a(std::size_t i, std::size_t j) noexcept {
    const double pattern = static_cast<double>(static_cast<int>((3 * i + 5 * j + 2) % 7) - 3) / 3.0;  // [-1, 1]
    const double v = i < kJoints ? (i == j ? 1.0 : 0.0) + 0.15 * pattern : 0.2 + 0.6 * pattern;
    return 0.0015 * v;
  }
  static constexpr double b(std::size_t i, std::size_t j) noexcept {
    return 0.0001 * static_cast<double>(static_cast<int>((i + 2 * j) % 5) - 2);
  }

  JointArray q_ = start();
  JointArray w_{};
};

}  // namespace ilc::sim
