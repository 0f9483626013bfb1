// A first-order positive-real learning kernel:
//
//   F(z) = k (1 - a z^-1) / (1 - z^-1),   k > 0, -1 < a < 1.
//
// Impulse response: F(0) = k, F(i) = k (1 - a) for i >= 1. It keeps the pole at
// z = 1 (accumulation, so a constant unknown is learned exactly) and adds a
// zero at z = a that weights the newest sample differently from the history:
// a > 0 gives a larger "proportional" kick relative to the accumulated part
// (F(0) > F(i)), a < 0 a smaller one.
//
// Positive realness (Lemma 2): with z = e^{jw}, w != 0,
//   Re F(z) = k (1 + a) (1 - cos w) / |z - 1|^2 = k (1 + a) / 2,
// which is > 0 iff k > 0 and a > -1; |a| < 1 keeps the zero inside the unit
// circle (minimum phase, a = 1 would cancel the pole). valid() enforces both.
//
// Recursion used here (no history arrays, one scalar of state per element):
//   y_hat(i) = y_hat(i-1) + k (y(i) - a y(i-1)),   y(-1) = 0.
#pragma once

#include "ilc/core/finite.hpp"

namespace ilc {

template <typename S>
struct FirstOrderKernel {
  using Scalar = S;
  struct Params {
    S gain{0};
    S zero{0};  // a
  };
  static constexpr int kStatePerElement = 1;  // y(i-1)

  static constexpr bool valid(const Params& p) noexcept {
    return is_finite(p.gain) && is_finite(p.zero) && p.gain >= S(0) && p.zero > S(-1) && p.zero < S(1);
  }
  static constexpr S f0(const Params& p) noexcept { return p.gain; }
  static constexpr S increment(const Params& p, S y, const S* state) noexcept {
    return p.gain * (y - p.zero * state[0]);
  }
  static constexpr void advance(S* state, S y) noexcept { state[0] = y; }
  // The same kernel with its gain multiplied by f (the zero a is kept).
  static constexpr Params scaled(const Params& p, S f) noexcept { return Params{p.gain * f, p.zero}; }
};

}  // namespace ilc
