// Where a trial starts. Iterative learning control assumes every repetition
// starts from the same state; here that is the demonstration's start pose, at
// rest. Optionally the start is perturbed, as a real re-positioning would be:
// each joint gets a uniform offset in [-joint_perturbation, +joint_perturbation]
// (seeded per trial) and, if image_deadzone > 0, the offset is shrunk until
// every image coordinate of the start differs from x_d(0) by at most
// image_deadzone (e.g. the controller's deadzone width eps_f).
#pragma once

#include <cstdint>

#include "ilc/sim/image_feature_model.hpp"
#include "ilc/sim/prng.hpp"

namespace ilc::sim {

struct TrialResetParameters {
  double joint_perturbation = 0.0;  // [rad], half-width per joint; 0 = exact start
  double image_deadzone = 0.0;      // [m] on the sensor; 0 = no image-space bound
};

// Throws std::invalid_argument for negative or non-finite parameters.
void check_trial_reset_parameters(const TrialResetParameters& parameters);

// The start pose of one trial: nominal + perturbation, clamped to the joint
// limits. Deterministic in (parameters, nominal, rng state).
JointVector perturbed_start(const TrialResetParameters& parameters, const ImageFeatureModel& model,
                            const JointVector& nominal, Xoshiro256StarStar rng);

}  // namespace ilc::sim
