// The return to the demonstration's start between trials, through the
// drives: a bounded joint-space move, as an update step of the cycle executor
// (the TrialSequencer's mover). Each cycle it reads the joint positions the
// drives report (TPDO1 position actual) from the process image and commands
//
//   v_j = clamp(gain * (target_j - q_j), -max_velocity_j, +max_velocity_j),
//
// its change from the last cycle limited to max_acceleration * period. It
// has arrived when every |target_j - q_j| <= tolerance for settle_cycles
// cycles in a row; then it sets `halt` (the drives hold still) and reports
// kFinished. The executor's cycle limit bounds the time it may take.
//
// With gain * period = 0.2 the law is stable with one period of actuation
// delay (the CANopen cycle: z^2 - z + 0.2 has both roots inside the unit
// circle, real, so it does not overshoot) and converges by a factor of ~0.72
// per cycle. This is the only thing the master needs to repeat a trial on a
// cell of 6 drives and a camera: no node resets the world.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "ilc/hal/dictionary.hpp"
#include "ilc/loop/cycle_status.hpp"
#include "ilc/loop/loop_time.hpp"
#include "ilc/loop/servo_image.hpp"

namespace ilc::canopen {

struct ReturnMoveConfig {
  static constexpr std::size_t kJoints = hal::dict::kDriveCount;
  std::array<double, kJoints> target{};                          // [rad] the demonstration's start
  std::array<double, kJoints> max_velocity{0.5, 0.5, 0.5, 0.5, 0.5, 0.5};  // [rad/s]
  double max_acceleration = 2.0;   // [rad/s^2] change of the commanded velocity
  double gain = 10.0;              // [1/s]
  double tolerance = 2e-6;         // [rad], every joint (2 LSB of the position codec)
  int settle_cycles = 3;           // cycles in a row within the tolerance
  loop::Nanos period = hal::dict::kControlPeriod;

  // Finite, positive where it must be.
  [[nodiscard]] bool valid() const noexcept {
    for (std::size_t j = 0; j < kJoints; ++j)
      if (!std::isfinite(target[j]) || !(max_velocity[j] > 0.0) || !std::isfinite(max_velocity[j])) return false;
    return max_acceleration > 0.0 && std::isfinite(max_acceleration) && gain > 0.0 && std::isfinite(gain) &&
           tolerance > 0.0 && std::isfinite(tolerance) && settle_cycles >= 1 && period > 0;
  }
};

template <typename Image>
class ReturnMove {
 public:
  static constexpr std::size_t kJoints = ReturnMoveConfig::kJoints;
  static_assert(Image::kJoints == kJoints, "the return move drives the cell's six joints");

  ReturnMove(Image& image, const ReturnMoveConfig& config) noexcept : image_(image), config_(config) {}

  void set_target(const std::array<double, kJoints>& target) noexcept { config_.target = target; }
  [[nodiscard]] const ReturnMoveConfig& config() const noexcept { return config_; }

  // Before the move: false if the configuration cannot be used.
  bool start() noexcept {
    settled_ = 0;
    cycles_ = 0;
    last_.fill(0.0);
    largest_error_ = 0.0;
    return config_.valid();
  }

  loop::UpdateResult update(loop::Nanos /*time*/, loop::Nanos /*period*/) noexcept {
    ++cycles_;
    const double dv_max = config_.max_acceleration * loop::to_seconds(config_.period);
    bool within = true;
    largest_error_ = 0.0;
    for (std::size_t j = 0; j < kJoints; ++j) {
      const double e = config_.target[j] - image_.joints[j];
      if (!std::isfinite(e)) {
        image_.command.fill(0.0);
        image_.halt = true;
        return loop::UpdateResult::kError;
      }
      if (std::fabs(e) > largest_error_) largest_error_ = std::fabs(e);
      within = within && std::fabs(e) <= config_.tolerance;
    }
    settled_ = within ? settled_ + 1 : 0;
    if (settled_ >= config_.settle_cycles) {
      image_.command.fill(0.0);
      image_.halt = true;
      last_.fill(0.0);
      return loop::UpdateResult::kFinished;
    }
    for (std::size_t j = 0; j < kJoints; ++j) {
      const double e = config_.target[j] - image_.joints[j];
      double v = config_.gain * e;
      const double vmax = config_.max_velocity[j];
      if (v > vmax) v = vmax;
      if (v < -vmax) v = -vmax;
      if (v > last_[j] + dv_max) v = last_[j] + dv_max;
      if (v < last_[j] - dv_max) v = last_[j] - dv_max;
      image_.command[j] = v;
      last_[j] = v;
    }
    image_.halt = false;
    return loop::UpdateResult::kContinue;
  }

  [[nodiscard]] std::uint64_t cycles() const noexcept { return cycles_; }
  // The largest |target - q| of the last cycle [rad].
  [[nodiscard]] double largest_error() const noexcept { return largest_error_; }

 private:
  Image& image_;
  ReturnMoveConfig config_;
  std::array<double, kJoints> last_{};
  int settled_ = 0;
  std::uint64_t cycles_ = 0;
  double largest_error_ = 0.0;
};

}  // namespace ilc::canopen
