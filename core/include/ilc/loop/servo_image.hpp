// The process image of a servo loop: what the hardware's read() fills in and
// the update step reads (the camera's features, the joint positions), and
// what the update step writes and the hardware's write() sends (the joint
// velocity command, or a halt). Hardware and update share one image, like
// ros2_control's state and command interfaces. Plain doubles: the bus
// codecs and the simulator speak double, a float controller converts.
#pragma once

#include <array>
#include <cstddef>

namespace ilc::loop {

template <std::size_t N, std::size_t M>
struct ServoImage {
  static constexpr std::size_t kFeatures = N;
  static constexpr std::size_t kJoints = M;
  std::array<double, N> features{};  // measurement of the current sample [m on the sensor]
  std::array<double, M> joints{};    // joint positions of the current sample [rad]
  std::array<double, M> command{};   // joint velocity set-points for the next period [rad/s]
  bool halt = false;                 // write(): hold zero velocity instead of `command` (the trial ended)
};

}  // namespace ilc::loop
