// sim::World as the plant of a SlaveCell (canopen/slave_cell.hpp): the arm's
// joints and the camera's features in the arrays the CAN slaves speak, one
// period of integration per step with the drives' commanded velocities, and
// the trial reset and the teacher's demonstration the world node asks for.
// features() and features_measured() are camera 1's; a two-camera world
// (WorldConfig::camera2) also answers per camera, for a cell with a camera
// node per camera.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "ilc/sim/world.hpp"

namespace ilc::sim {

class WorldPlant {
 public:
  explicit WorldPlant(World& world) noexcept : world_(world) {}

  [[nodiscard]] std::array<double, 6> joints() const noexcept { return to_array(world_.joint_positions()); }
  [[nodiscard]] std::array<double, 6> joint_velocities() const noexcept { return to_array(world_.joint_velocities()); }
  [[nodiscard]] std::array<double, 8> features() const noexcept {
    std::array<double, 8> f{};
    for (int i = 0; i < 8; ++i) f[static_cast<std::size_t>(i)] = world_.camera_features()(i);
    return f;
  }
  // The camera measured the cube (in front of it).
  [[nodiscard]] bool features_measured() const noexcept { return world_.camera_measurement().in_front; }

  // 1, or 2 for a world with camera 2.
  [[nodiscard]] std::size_t camera_count() const noexcept { return world_.camera_count(); }
  // Camera `camera`'s (0: camera 1, 1: camera 2) features and whether it
  // measured the cube; camera 0 gives exactly features() and
  // features_measured(). Throw std::out_of_range for camera >= camera_count().
  [[nodiscard]] std::array<double, 8> features(std::size_t camera) const {
    const FeatureVector& x = world_.camera_features(camera);
    std::array<double, 8> f{};
    for (int i = 0; i < 8; ++i) f[static_cast<std::size_t>(i)] = x(i);
    return f;
  }
  [[nodiscard]] bool features_measured(std::size_t camera) const {
    return world_.camera_measurement(camera).in_front;
  }

  // One period with velocity set-points u (finite: they come from the drive
  // codec). Returns the joints whose set-point the drives clamped.
  std::array<bool, 6> step(const std::array<double, 6>& u) noexcept {
    JointVector v;
    for (int j = 0; j < 6; ++j) v(j) = u[static_cast<std::size_t>(j)];
    const DriveStepReport r = world_.apply_joint_velocity(v);
    std::array<bool, 6> clamped{};
    for (std::size_t j = 0; j < 6; ++j) clamped[j] = r.velocity_saturated[j];
    return clamped;
  }

  void reset_trial(std::uint16_t trial) noexcept { world_.reset_trial(trial); }

  // The world node's PlayDemonstration: the world plays the teacher (world.hpp, "Teaching").
  void start_demonstration() noexcept { world_.start_demonstration(); }
  void demonstration_step() noexcept { world_.advance_demonstration(); }

  World& world() noexcept { return world_; }

 private:
  static std::array<double, 6> to_array(const JointVector& v) noexcept {
    std::array<double, 6> a{};
    for (int j = 0; j < 6; ++j) a[static_cast<std::size_t>(j)] = v(j);
    return a;
  }
  World& world_;
};

}  // namespace ilc::sim
