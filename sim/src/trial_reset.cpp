#include "ilc/sim/trial_reset.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ilc::sim {

void check_trial_reset_parameters(const TrialResetParameters& parameters) {
  if (!std::isfinite(parameters.joint_perturbation) || parameters.joint_perturbation < 0.0) {
    throw std::invalid_argument("reset.joint_perturbation must be finite and >= 0 [rad]");
  }
  if (!std::isfinite(parameters.image_deadzone) || parameters.image_deadzone < 0.0) {
    throw std::invalid_argument("reset.image_deadzone must be finite and >= 0 [m]");
  }
}

JointVector perturbed_start(const TrialResetParameters& parameters, const ImageFeatureModel& model,
                            const JointVector& nominal, Xoshiro256StarStar rng) {
  check_trial_reset_parameters(parameters);
  if (parameters.joint_perturbation == 0.0) return nominal;
  const JointLimits& lim = model.arm().parameters().limits;
  JointVector offset;
  for (int j = 0; j < kJoints; ++j) offset(j) = parameters.joint_perturbation * (2.0 * rng.uniform() - 1.0);
  auto start_for = [&](const JointVector& off) {
    JointVector t = nominal + off;
    for (int j = 0; j < kJoints; ++j) t(j) = std::clamp(t(j), lim.lower(j), lim.upper(j));
    return t;
  };
  if (parameters.image_deadzone > 0.0) {
    const FeatureVector x0 = model.features(nominal).image;
    // Halve the offset until the start image lies inside the deadzone; the
    // image moves ~linearly with small offsets, so a few halvings suffice.
    for (int i = 0; i < 200; ++i) {
      const FeatureFrame f = model.features(start_for(offset));
      if (f.in_front && (f.image - x0).cwiseAbs().maxCoeff() <= parameters.image_deadzone) break;
      offset *= 0.5;
    }
  }
  return start_for(offset);
}

}  // namespace ilc::sim
