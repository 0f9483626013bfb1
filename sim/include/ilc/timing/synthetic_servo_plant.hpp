// A synthetic, bit-reproducible visual-servoing plant of the paper's size
// (n = 8 image coordinates, m = 6 joint velocities, K = 251 samples of
// tau = 20 ms), for the determinism, step-cost and timing programs; with
// N = 16 (vs::two_camera::kFeatures) the same plant seen by two cameras, for
// the step cost of the two-camera controller. Every formula below is the
// same for every N (the N = 8 plant is the same bits as before it took N):
//
//   x(k+1) = x(k) + tau * (J(k, x(k)) u(k) + d(k))
//   J(k, x) = J0 + s J1 + s^2 J2 + C(x - x_d(k)),   s = k / (K - 1)
//   d(k)    = J(k) w(s)            a drift the feedforward has to learn
//   x_d(k+1) = x_d(k) + tau J(k) v(s),   v(s) = a h'(s),  h' = 30 s^2 (1 - s)^2
//
// Like a real camera looking at a rigid object, the n features can only move
// inside the 6-dimensional range of J: the desired trajectory and the drift
// are made of joint motions mapped through J, so the trajectory is exactly
// trackable (u = v - w on x = x_d) and the remaining error is what the
// controller has not learned yet.
//
// Why polynomials and no sin/cos: the figures must be the same bits on every
// architecture and at every optimisation level. +, -, *, / and sqrt are
// correctly rounded by IEEE 754; libm's transcendental functions are not, and
// glibc picks different code paths (FMA or not) on different CPUs. With
// -ffp-contract=off (ilc::eigen_config) every expression here is evaluated
// in the same order with the same roundings everywhere. The coefficients are
// small integers divided by powers of ten, formed in the scalar type S.
#pragma once

#include <array>
#include <cstdint>

#include "ilc/core/types.hpp"
#include "ilc/core/visual_servo.hpp"

namespace ilc::timing {

template <typename S, int NFeatures = ilc::vs::kFeatures>
class SyntheticServoPlant {
 public:
  static constexpr int N = NFeatures;
  static constexpr int M = ilc::vs::kJoints;
  static constexpr int K = ilc::vs::kSamples;
  using Features = Vec<S, N>;
  using Joints = Vec<S, M>;
  using Jacobian = Mat<S, N, M>;

  SyntheticServoPlant() noexcept {
    Features x;
    for (int j = 0; j < N; ++j) x(j) = S(j % 2 == 0 ? 1 : -1) * S(2 + j) / S(10);  // corners at +-0.2 .. +-0.9 (.. +-1.7 for n = 16)
    for (int k = 0; k < K; ++k) {
      desired_[static_cast<std::size_t>(k)] = x;
      Features step = jacobian(k) * joint_velocity(k);
      x += tau() * step;
    }
  }

  static constexpr S tau() noexcept { return S(2) / S(100); }
  static S phase(int k) noexcept { return S(k) / S(K - 1); }

  // x_d(k)
  const Features& desired(int k) const noexcept { return desired_[static_cast<std::size_t>(k)]; }

  // The joint velocity that produces the desired motion, v(s) = a h'(s) / T.
  static Joints joint_velocity(int k) noexcept {
    const S s = phase(k);
    const S one_minus = S(1) - s;
    const S dh = S(30) * s * s * one_minus * one_minus / (S(K - 1) * tau());  // h'(s) / T, T = 5 s
    Joints v;
    for (int c = 0; c < M; ++c) v(c) = S((c * 3) % 5 - 2) / S(20) * dh + S(c % 2) / S(100) * dh;  // |a| <= 0.11 rad
    return v;
  }

  // J(k) along the desired trajectory (x = x_d(k)): full column rank, smooth in k.
  static Jacobian jacobian(int k) noexcept {
    const S s = phase(k);
    Jacobian J;
    for (int r = 0; r < N; ++r) {
      for (int c = 0; c < M; ++c) {
        const int q = (3 * r + 5 * c) % 7;  // 0..6, an irregular pattern
        S j0 = S(q - 3) / S(20);            // -0.15 .. 0.15
        if (r % M == c) j0 += S(1);         // dominant "diagonal" (rows 6, 7, ... repeat 0, 1, ...)
        const S j1 = S((r + 2 * c) % 5 - 2) / S(10);
        const S j2 = S((2 * r + c) % 3 - 1) / S(10);
        J(r, c) = j0 + s * j1 + s * s * j2;
      }
    }
    return J;
  }

  // J(k, x): a mild dependence on the tracking error (what the Taylor basis learns).
  Jacobian jacobian(int k, const Features& x) const noexcept {
    Jacobian J = jacobian(k);
    const Features dx = x - desired(k);
    for (int r = 0; r < N; ++r) J(r, r % M) += S(1) / S(2) * dx(r);
    return J;
  }

  // w(s): the joint-space drift (an unmodelled joint motion, e.g. a
  // conveyor); d(k) = J(k) w(s) is the f of the model.
  static Joints drift_joints(int k) noexcept {
    const S s = phase(k);
    Joints w;
    for (int c = 0; c < M; ++c) w(c) = S((c % 3) - 1) / S(200) * (S(1) - s) + S(c % 2) / S(400) * s * s;
    return w;
  }

  Features advance(int k, const Features& x, const Joints& u) const noexcept {
    Features xdot = jacobian(k, x) * u;
    Features d = jacobian(k) * drift_joints(k);
    xdot += d;
    return x + tau() * xdot;
  }

  // The weak initial reset of trial i: x(0, i) = x_d(0) + r, |r_j| <= width / 2,
  // from an integer hash (no random-number library, same bits everywhere).
  Features initial_state(int trial, S width) const noexcept {
    Features x = desired(0);
    for (int j = 0; j < N; ++j) {
      std::uint32_t h = static_cast<std::uint32_t>(trial) * 2654435761u + static_cast<std::uint32_t>(j) * 40503u;
      h ^= h >> 15;
      h *= 2246822519u;
      h ^= h >> 13;
      const S unit = S(static_cast<int>(h % 2001u) - 1000) / S(1000);  // -1 .. 1 in steps of 1e-3
      x(j) += unit * width / S(2);
    }
    return x;
  }

 private:
  std::array<Features, K> desired_{};
};

}  // namespace ilc::timing
