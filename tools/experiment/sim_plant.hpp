// TrialPlant over an in-process sim::World (no bus).
#pragma once

#include "ilc/sim/world.hpp"
#include "trial_plant.hpp"

namespace ilc::experiment {

class SimPlant final : public TrialPlant {
 public:
  explicit SimPlant(sim::World& world) : world_(world) {}
  bool reset_trial(int trial) override {
    world_.reset_trial(static_cast<std::uint64_t>(trial));
    return true;
  }
  PlantSample sample() override {
    PlantSample s;
    s.features = world_.camera_features();
    s.joints = world_.joint_positions();
    s.ok = true;
    return s;
  }
  bool apply(const Joints& u) override {
    world_.apply_joint_velocity(u);
    return true;
  }
  void stop() override {}

 private:
  sim::World& world_;
};

}  // namespace ilc::experiment
