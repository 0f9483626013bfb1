// What the application trains on: a plain trajectory - the desired features
// x_d(k) at t = k tau, their velocity, the joints every trial starts from -
// and the bounds (23) on the Jacobian, with an optional measured estimate the
// controllers start from instead of the lower bound (the paper's start).
//
// It comes from a teach on a real cell (a recorded demonstration file and a
// bounds file or a probe: trajectory_from_teach in training_inputs.hpp) or
// from the simulator (app/include/ilc/experiment/simulated/: the simulator's
// recording copied into it). Nothing in it is ground truth: what only a
// simulator knows is in ground_truth.hpp.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace ilc::experiment {

inline constexpr int kFeaturesPerCamera = 8;  // four image points (u, v) [m on the sensor]
inline constexpr int kFeatures = kFeaturesPerCamera;  // one camera
inline constexpr int kTwoCameraFeatures = 2 * kFeaturesPerCamera;  // camera 1's eight, then camera 2's
inline constexpr int kJoints = 6;
template <int N>
using FeaturesOf = Eigen::Matrix<double, N, 1>;
template <int N>
using ImageJacobianOf = Eigen::Matrix<double, N, kJoints>;  // [m on the sensor / rad]
// The features or the Jacobian of one or two cameras, as files hold them
// (8 or 16 rows, stored in place: no heap).
using AnyFeatures = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kTwoCameraFeatures, 1>;
using AnyImageJacobian = Eigen::Matrix<double, Eigen::Dynamic, kJoints, 0, kTwoCameraFeatures, kJoints>;
// Copies of `v` as N-row matrices; std::invalid_argument (naming `what`) when
// an element does not have N rows.
template <int N>
std::vector<FeaturesOf<N>> fixed_features(const std::vector<AnyFeatures>& v, const char* what);
template <int N>
std::vector<ImageJacobianOf<N>> fixed_jacobians(const std::vector<AnyImageJacobian>& v, const char* what);
using Features = FeaturesOf<kFeatures>;
using Joints = Eigen::Matrix<double, kJoints, 1>;
using ImageJacobian = ImageJacobianOf<kFeatures>;

// N image features: 8 for one camera, 16 for two (each camera's four points,
// camera 1 first). The class is defined for those two (trajectory.cpp).
template <int N>
class BasicTrajectory {
 public:
  static constexpr int kN = N;
  using Features = FeaturesOf<N>;
  using ImageJacobian = ImageJacobianOf<N>;

  // The desired velocity is computed from x_d as the simulator's recording
  // computes it: xdot_d(k) = (x_d(k+1) - x_d(k)) / tau, the last sample
  // repeating K-2. `estimate` empty: the controllers start from `lower`.
  // `lower` and `upper` both empty: a path without bounds yet (what a probe
  // follows to measure them); the runner refuses it.
  // Throws std::invalid_argument (naming the sample and element) for tau not
  // finite and > 0, fewer than 2 samples, a non-finite feature or joint,
  // bounds not of K samples, a bound not finite or a lower bound above its
  // upper one, an estimate not of K samples or outside its bounds.
  BasicTrajectory(double tau, std::vector<Features> x_d, const Joints& start, std::vector<ImageJacobian> lower,
             std::vector<ImageJacobian> upper, std::vector<ImageJacobian> estimate = {});

  [[nodiscard]] std::size_t samples() const { return x_d_.size(); }  // K
  [[nodiscard]] double tau() const { return tau_; }
  [[nodiscard]] double time(std::size_t k) const { return static_cast<double>(k) * tau_; }
  // k < K (unchecked beyond the assertion of std::vector's operator[]).
  [[nodiscard]] const Features& x_d(std::size_t k) const { return x_d_[k]; }
  [[nodiscard]] const Features& xdot_d(std::size_t k) const { return xdot_d_[k]; }
  [[nodiscard]] const Joints& start_joints() const { return start_; }
  [[nodiscard]] bool has_bounds() const { return !lower_.empty(); }
  [[nodiscard]] const ImageJacobian& lower(std::size_t k) const { return lower_[k]; }
  [[nodiscard]] const ImageJacobian& upper(std::size_t k) const { return upper_[k]; }
  [[nodiscard]] bool has_estimate() const { return !estimate_.empty(); }
  // The controllers' initial Jacobian of row k: the estimate if there is one, else the lower bound.
  [[nodiscard]] const ImageJacobian& jacobian_start(std::size_t k) const {
    return estimate_.empty() ? lower_[k] : estimate_[k];
  }

 private:
  double tau_ = 0;
  std::vector<Features> x_d_;
  std::vector<Features> xdot_d_;
  Joints start_ = Joints::Zero();
  std::vector<ImageJacobian> lower_, upper_, estimate_;
};

using Trajectory = BasicTrajectory<kFeatures>;
using TwoCameraTrajectory = BasicTrajectory<kTwoCameraFeatures>;
extern template class BasicTrajectory<kFeatures>;
extern template class BasicTrajectory<kTwoCameraFeatures>;

}  // namespace ilc::experiment
