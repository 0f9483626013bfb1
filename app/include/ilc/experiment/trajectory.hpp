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

inline constexpr int kFeatures = 8;  // four image points (u, v) [m on the sensor]
inline constexpr int kJoints = 6;
using Features = Eigen::Matrix<double, kFeatures, 1>;
using Joints = Eigen::Matrix<double, kJoints, 1>;
using ImageJacobian = Eigen::Matrix<double, kFeatures, kJoints>;  // [m on the sensor / rad]

class Trajectory {
 public:
  // The desired velocity is computed from x_d as the simulator's recording
  // computes it: xdot_d(k) = (x_d(k+1) - x_d(k)) / tau, the last sample
  // repeating K-2. `estimate` empty: the controllers start from `lower`.
  // `lower` and `upper` both empty: a path without bounds yet (what a probe
  // follows to measure them); the runner refuses it.
  // Throws std::invalid_argument (naming the sample and element) for tau not
  // finite and > 0, fewer than 2 samples, a non-finite feature or joint,
  // bounds not of K samples, a bound not finite or a lower bound above its
  // upper one, an estimate not of K samples or outside its bounds.
  Trajectory(double tau, std::vector<Features> x_d, const Joints& start, std::vector<ImageJacobian> lower,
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

}  // namespace ilc::experiment
