// sim::World as the cycle executor's hardware without a bus (ilc-demo
// --plant direct, tests): read() takes the camera's features and the joint
// positions of the current sample, write() applies the command for one period
// (nothing once `halt` is set), prepare_trial(i) resets the world to trial i's
// start. With Quantisation::kDictionary it rounds exactly as the CAN codecs do
// (features to 1e-9 m, positions to 1e-6 rad, set-points saturated at +-32
// rad/s and rounded to 1e-6 rad/s): the bus run must equal that bit for bit,
// which proves the bus cycle adds nothing else. Image: canopen::CellImage
// (one camera), or canopen::CellImageOf<2> for a world with two cameras
// (camera 1's features, then camera 2's).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "ilc/canopen/cell_hardware.hpp"
#include "ilc/hal/dictionary.hpp"
#include "ilc/hal/fixed_point.hpp"
#include "ilc/loop/cycle_status.hpp"
#include "ilc/sim/world.hpp"

namespace ilc::sim {

enum class Quantisation : std::uint8_t { kNone, kDictionary };

template <typename Image = canopen::CellImage>
class BasicDirectCell {
 public:
  static constexpr std::size_t kCameras = Image::kFeatures / kFeatures;
  static_assert(kCameras * kFeatures == Image::kFeatures && (kCameras == 1 || kCameras == 2), "one or two cameras");

  // The world must have kCameras cameras (checked by the caller: World::camera_count()).
  BasicDirectCell(World& world, Image& image, Quantisation q = Quantisation::kNone) noexcept
      : world_(world), image_(image), quantisation_(q) {}

  loop::HardwareStatus read(loop::Nanos, loop::Nanos) noexcept {
    if (world_.camera_count() != kCameras) return loop::HardwareStatus::kError;
    for (std::size_t c = 0; c < kCameras; ++c)
      for (int i = 0; i < kFeatures; ++i)
        image_.features[c * kFeatures + static_cast<std::size_t>(i)] =
            round(world_.camera_features(c)(i), hal::dict::kImageCoordinateResolution);
    for (int j = 0; j < 6; ++j)
      image_.joints[static_cast<std::size_t>(j)] = round(world_.joint_positions()(j), hal::dict::kPositionResolution);
    return loop::HardwareStatus::kOk;
  }

  loop::HardwareStatus write(loop::Nanos, loop::Nanos) noexcept {
    if (image_.halt) return loop::HardwareStatus::kOk;  // the trial ended: the arm stays
    JointVector u;
    for (int j = 0; j < 6; ++j) {
      double v = image_.command[static_cast<std::size_t>(j)];
      if (quantisation_ == Quantisation::kDictionary) {
        v = std::clamp(v, -hal::dict::kTargetVelocityMax, hal::dict::kTargetVelocityMax);
        v = round(v, hal::dict::kTargetVelocityResolution);
      }
      u(j) = v;
    }
    try {
      world_.apply_joint_velocity(u);
    } catch (const std::exception&) {  // a non-finite set-point: the world refuses it and stays as it was
      return loop::HardwareStatus::kError;
    }
    return loop::HardwareStatus::kOk;
  }

  loop::HardwareStatus safe_stop() noexcept {
    image_.halt = true;
    return loop::HardwareStatus::kOk;
  }

  [[nodiscard]] bool needs_return_move() const noexcept { return false; }
  loop::HardwareStatus begin_return_move() noexcept { return loop::HardwareStatus::kOk; }
  loop::HardwareStatus prepare_trial(int trial) noexcept {
    if (trial < 0) return loop::HardwareStatus::kError;
    world_.reset_trial(static_cast<std::uint64_t>(trial));
    return loop::HardwareStatus::kOk;
  }
  loop::HardwareStatus end_trial() noexcept { return loop::HardwareStatus::kOk; }

  World& world() noexcept { return world_; }
  Image& image() noexcept { return image_; }

 private:
  [[nodiscard]] double round(double v, double resolution) const noexcept {
    if (quantisation_ == Quantisation::kNone) return v;
    return hal::fixed_point::to_physical(static_cast<std::int32_t>(std::round(v / resolution)), resolution);
  }

  World& world_;
  Image& image_;
  Quantisation quantisation_;
};

using DirectCell = BasicDirectCell<>;

}  // namespace ilc::sim
