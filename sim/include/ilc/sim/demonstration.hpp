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
// controllers do not see: joint angles, rates and accelerations, the cube
// corners in the world frame, the image Jacobian J(k) and the prior-knowledge
// bounds of eq. (23), J_min(k) and J_max(k).
//
// Recording latency. A real teach is recorded through the same camera that
// later measures the robot. With a camera latency of L frames the recording at
// sample k therefore shows the teacher's pose of sample k - L (the first frame
// before that), exactly as the camera will show the robot's pose of k - L while
// the robot is at k. Recording with the same latency (record(..., L)) gives
// x_d(k), J(k), J_min(k), J_max(k) at that seen pose, so an arm that moves like
// the teacher reports x(k) = x_d(k) and the controller's image error is the
// tracking error, not one of L frames of motion. The ground truth a trial is
// judged by (theta_d, theta_dot_d, corners, point1 at k) stays the teacher's
// pose at sample k: the robot should be where the teacher was at k. L = 0 is
// the latency-free recording, identical to the old behaviour bit for bit.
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
  JointVector theta_ddot = JointVector::Zero();  // [rad/s^2]
};

// The teacher's joint motion at time t (closed form). Throws
// std::invalid_argument if t or the spec is not finite or a duration is <= 0.
JointMotion evaluate_demonstration(const DemonstrationSpec& spec, double t);

class Demonstration {
 public:
  // Records the demonstration with the true model at K = samples samples of
  // period tau, through a camera of recording_latency_frames frames of latency
  // (see the header comment; 0 = the teacher's image at k). Throws
  // std::invalid_argument (message names the sample) if tau, samples or the
  // latency (0..samples-1) are invalid, the spec is malformed, a pose leaves
  // the joint limits, or a feature point is not in front of the camera.
  // (Whether the features stay on the sensor and the motion suits the drives is
  // checked by the world configuration, demonstration_check.hpp.)
  static Demonstration record(const DemonstrationSpec& spec, const ImageFeatureModel& model, double tau, int samples,
                              double jacobian_bound_fraction, int recording_latency_frames = 0);

  // A recorded demonstration in place of the simulator's (docs/teach.md): a
  // copy of this one whose desired features x_d(k) are `x_d` (k = 0..K-1;
  // xdot_d recomputed from them the same way), the ground truth (joints,
  // corners, J) kept for reporting. Throws std::invalid_argument for another
  // number of samples or a non-finite feature (naming the sample).
  Demonstration with_desired_features(const std::vector<FeatureVector>& x_d) const;
  // A copy whose bounds (23) are the given ones (a bounds file) instead of
  // J(k) -+ fraction |J(k)|; has_given_bounds() is then true, and the
  // controllers take jacobian_min/jacobian_max as they are. Throws
  // std::invalid_argument for another number of samples, a non-finite bound
  // or a lower bound above its upper one (naming the sample and element).
  Demonstration with_jacobian_bounds(const std::vector<ImageJacobian>& lower,
                                     const std::vector<ImageJacobian>& upper) const;
  bool has_given_bounds() const { return given_bounds_; }
  // A copy whose controllers start from the measured Jacobian `estimate`
  // (a probe, docs/experiment.md) instead of the lower bound; each estimate
  // must lie inside this demonstration's bounds. Throws std::invalid_argument
  // for another number of samples, a non-finite element or one outside the
  // bounds (naming the sample and element).
  Demonstration with_jacobian_prior(const std::vector<ImageJacobian>& estimate) const;
  bool has_jacobian_prior() const { return !jacobian_prior_.empty(); }
  // The controllers' initial Jacobian of row k: the prior if there is one,
  // else jacobian_min(k) (the paper's initialisation, weights at the lower bound).
  const ImageJacobian& jacobian_start(std::size_t k) const;

  std::size_t samples() const { return x_d_.size(); }  // K
  double tau() const { return tau_; }
  double time(std::size_t k) const;  // k tau

  // All accessors throw std::out_of_range for k >= K. With recording latency
  // L, "seen pose" is theta_d(max(0, k - L)); for L = 0 it is theta_d(k).
  const FeatureVector& x_d(std::size_t k) const;     // desired features [m]: the image of the seen pose
  const FeatureVector& xdot_d(std::size_t k) const;  // (x_d(k+1) - x_d(k)) / tau; last sample repeats k = K-2
  const JointVector& theta_d(std::size_t k) const;   // teacher's joint angles at k [rad]
  const JointVector& theta_dot_d(std::size_t k) const;   // exact joint rates at k [rad/s]
  const JointVector& theta_ddot_d(std::size_t k) const;  // exact joint accelerations at k [rad/s^2]
  const CornerMatrix& corners(std::size_t k) const;  // cube corners at k, world frame [m]
  Vector3 point1(std::size_t k) const;               // corner point 1 at k, world frame [m]
  const ImageJacobian& jacobian(std::size_t k) const;   // true J at the seen pose
  const ImageJacobian& jacobian_min(std::size_t k) const;  // eq. (23) lower bound of jacobian(k)
  const ImageJacobian& jacobian_max(std::size_t k) const;  // eq. (23) upper bound of jacobian(k)

  const DemonstrationSpec& spec() const { return spec_; }
  double jacobian_bound_fraction() const { return bound_fraction_; }
  int recording_latency_frames() const { return recording_latency_; }

 private:
  Demonstration() = default;
  void check(std::size_t k) const;

  DemonstrationSpec spec_;
  double tau_ = 0.0;
  double bound_fraction_ = 0.0;
  int recording_latency_ = 0;
  bool given_bounds_ = false;
  std::vector<FeatureVector> x_d_;
  std::vector<FeatureVector> xdot_d_;
  std::vector<JointVector> theta_d_;
  std::vector<JointVector> theta_dot_d_;
  std::vector<JointVector> theta_ddot_d_;
  std::vector<CornerMatrix> corners_;
  std::vector<ImageJacobian> jacobian_;
  std::vector<ImageJacobian> jacobian_min_;
  std::vector<ImageJacobian> jacobian_max_;
  std::vector<ImageJacobian> jacobian_prior_;  // empty: none
};

}  // namespace ilc::sim
