// The in-process SimPlant with exactly the quantisation the CAN dictionary
// applies (hal::fixed_point, the codecs' rounding): features to 1e-9 m, joint
// positions to 1e-6 rad, set-points to 1e-6 rad/s (saturated at +-32 rad/s like
// BusPlant). The bus run must equal this plant bit for bit: that proves the
// bus cycle hands the controller sample k and applies u(k) for exactly one
// period before sample k+1, with nothing else in between.
#pragma once

#include <algorithm>
#include <cmath>

#include "ilc/hal/dictionary.hpp"
#include "ilc/hal/fixed_point.hpp"
#include "ilc/sim/world.hpp"
#include "trial_plant.hpp"

namespace ilc::test {

inline double quantised(double v, double resolution) {
  return hal::fixed_point::to_physical(static_cast<std::int32_t>(std::round(v / resolution)), resolution);
}

class QuantizingSimPlant final : public experiment::TrialPlant {
 public:
  explicit QuantizingSimPlant(sim::World& world) : world_(world) {}
  bool reset_trial(int trial) override {
    world_.reset_trial(static_cast<std::uint64_t>(trial));
    return true;
  }
  experiment::PlantSample sample() override {
    experiment::PlantSample s;
    for (int i = 0; i < 8; ++i) s.features(i) = quantised(world_.camera_features()(i), hal::dict::kImageCoordinateResolution);
    for (int j = 0; j < 6; ++j) s.joints(j) = quantised(world_.joint_positions()(j), hal::dict::kPositionResolution);
    s.ok = true;
    return s;
  }
  bool apply(const experiment::Joints& u) override {
    experiment::Joints q;
    for (int j = 0; j < 6; ++j) {
      const double v = std::clamp(u(j), -hal::dict::kTargetVelocityMax, hal::dict::kTargetVelocityMax);
      q(j) = quantised(v, hal::dict::kTargetVelocityResolution);
    }
    world_.apply_joint_velocity(q);
    return true;
  }
  void stop() override {}

 private:
  sim::World& world_;
};

}  // namespace ilc::test
