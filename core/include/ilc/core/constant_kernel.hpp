// The constant learning kernel: F(i) = k for every i >= 0 (the paper's choice,
// F = 10 for the desired velocity and F_J = 2 for the Jacobian weights).
//
// z-transform: F(z) = k / (1 - z^-1) = k z / (z - 1): a pole at z = 1, and
//   Re F(e^{jw}) = k/2 for every w != 0,
// so F is positive real (Lemma 2 of the paper) exactly when k > 0. k = 0 is
// accepted and switches the law off (nothing is learned).
//
// The accumulation y_hat(i) = sum_{j=0..i} F(i-j) y(j) obeys the recursion
//   y_hat(i) = y_hat(i-1) + k y(i),
// so the kernel keeps no history: kStatePerElement = 0.
#pragma once

#include "ilc/core/finite.hpp"

namespace ilc {

template <typename S>
struct ConstantKernel {
  using Scalar = S;
  struct Params {
    S gain{0};
  };
  static constexpr int kStatePerElement = 0;

  static constexpr bool valid(const Params& p) noexcept { return is_finite(p.gain) && p.gain >= S(0); }

  // F(0), the weight of the current sample (used by the one-step-ahead form).
  static constexpr S f0(const Params& p) noexcept { return p.gain; }

  // The increment y_hat(i) - y_hat(i-1) for the new input y = y(i).
  // `state` points at kStatePerElement scalars (none here).
  static constexpr S increment(const Params& p, S y, const S* /*state*/) noexcept { return p.gain * y; }
  static constexpr void advance(S* /*state*/, S /*y*/) noexcept {}
  // The same kernel with its gain multiplied by f (learning_gain_schedule.hpp).
  static constexpr Params scaled(const Params& p, S f) noexcept { return Params{p.gain * f}; }
};

}  // namespace ilc
