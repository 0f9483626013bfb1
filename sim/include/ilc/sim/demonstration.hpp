// The teacher's demonstration (paper Fig. 5).
//
// The teacher moves the cube for 5 s; the static camera records the four
// corner trajectories x_d(k), k = 0..K-1 (t = k tau). Here the teacher's hand
// motion is generated with the same arm, so every demonstrated pose is
// reachable: the joint angles are a start pose plus a superposition of
// overlapping minimum-jerk sub-movements (Flash & Hogan's model of human
// reaching): several joints move at once, the speed rises and falls, and the
// motion is C2-smooth, starting and ending at rest when all sub-movements lie
// inside [0, (K-1) tau].
//
// Besides the image trajectories the recording keeps ground truth the
// controllers do not see: joint angles and rates, the cube corners in the world
// frame, the true image Jacobian J(k) and the prior-knowledge bounds of
// eq. (23), J_min(k) and J_max(k).
#pragma once

#include <cstddef>
#include <vector>

#include "ilc/sim/image_feature_model.hpp"
#include "ilc/sim/types.hpp"

namespace ilc::sim {

// theta(t) += displacement * s((t - start) / duration), s the minimum-jerk
// profile 10 r^3 - 15 r^4 + 6 r^5 (0 before start, 1 after start + duration).
struct Submovement {
  double start = 0.0;                                // [s]
  double duration = 1.0;                             // [s], > 0
  JointVector displacement = JointVector::Zero();    // [rad]
};

struct DemonstrationSpec {
  JointVector start_joints = JointVector::Zero();  // [rad]
  std::vector<Submovement> submovements;
};

enum class DemonstrationPreset {
  kSweepAndLift,  // default: Fig.-5-like 5 s motion, cube travels ~0.4 m, features a few hundred pixels
  kSmallSlow,     // the same path at a third of the amplitude (gentler; for debugging controllers)
};

DemonstrationSpec demonstration_preset(DemonstrationPreset preset);

struct JointMotion {
  JointVector theta = JointVector::Zero();
  JointVector theta_dot = JointVector::Zero();
};

// The teacher's joint motion at time t (closed form). Throws
// std::invalid_argument if t or the spec is not finite or a duration is <= 0.
JointMotion evaluate_demonstration(const DemonstrationSpec& spec, double t);

class Demonstration {
 public:
  // Records the demonstration with the true model at K = samples samples of
  // period tau. Throws std::invalid_argument (message names the sample) if tau
  // or samples are invalid, the spec is malformed, a pose leaves the joint
  // limits, or a feature point is not in front of the camera. (Whether the
  // features stay on the sensor is checked by the world configuration, which
  // knows the required margin.)
  static Demonstration record(const DemonstrationSpec& spec, const ImageFeatureModel& model, double tau, int samples,
                              double jacobian_bound_fraction);

  std::size_t samples() const { return x_d_.size(); }  // K
  double tau() const { return tau_; }
  double time(std::size_t k) const;  // k tau

  // All accessors throw std::out_of_range for k >= K.
  const FeatureVector& x_d(std::size_t k) const;     // desired features [m]
  const FeatureVector& xdot_d(std::size_t k) const;  // (x_d(k+1) - x_d(k)) / tau; last sample repeats k = K-2
  const JointVector& theta_d(std::size_t k) const;   // teacher's joint angles [rad]
  const JointVector& theta_dot_d(std::size_t k) const;  // exact joint rates [rad/s]
  const CornerMatrix& corners(std::size_t k) const;  // cube corners, world frame [m]
  Vector3 point1(std::size_t k) const;               // corner point 1, world frame [m]
  const ImageJacobian& jacobian(std::size_t k) const;   // true J(theta_d(k))
  const ImageJacobian& jacobian_min(std::size_t k) const;  // eq. (23) lower bound
  const ImageJacobian& jacobian_max(std::size_t k) const;  // eq. (23) upper bound

  const DemonstrationSpec& spec() const { return spec_; }
  double jacobian_bound_fraction() const { return bound_fraction_; }

 private:
  Demonstration() = default;
  void check(std::size_t k) const;

  DemonstrationSpec spec_;
  double tau_ = 0.0;
  double bound_fraction_ = 0.0;
  std::vector<FeatureVector> x_d_;
  std::vector<FeatureVector> xdot_d_;
  std::vector<JointVector> theta_d_;
  std::vector<JointVector> theta_dot_d_;
  std::vector<CornerMatrix> corners_;
  std::vector<ImageJacobian> jacobian_;
  std::vector<ImageJacobian> jacobian_min_;
  std::vector<ImageJacobian> jacobian_max_;
};

}  // namespace ilc::sim
