// Bounded identification: the projection behind laws (18), (19), (20).
//
// The paper states the bounded laws casewise, e.g. for (18):
//   x_hat = max               if x_hat >= max and the update pushes outward,
//   x_hat = min               if x_hat <= min and the update pushes outward,
//   x_hat = sum F e_delta     otherwise.
// Reading chosen here (the recursion form of the kernels makes it exact):
//   w(i) = clamp(w(i-1) + dw(i), min, max),
// the projection of the unconstrained step onto the box [min, max]. It
// reproduces both saturated cases (an element on its bound that is pushed
// further out stays exactly on the bound), moves inward freely, and an element
// whose step would overshoot a bound lands on it, so the estimate never leaves
// its bounds, which is what the segmented-training argument needs (bounded
// weights => bounded u). The work is the same for every input (two compares).
//
// A box is valid when valid_bounds(lo, hi): lo is finite or -Inf, hi is finite
// or +Inf, neither is NaN, lo <= hi. Then the projection of a finite value is
// finite: below a finite lo it lands on lo, above a finite hi on hi, and an
// infinite side never clamps. (-Inf, +Inf) means unbounded. lo = +Inf or
// hi = -Inf (also lo == hi == +-Inf) would turn every value into an infinity
// and is no bound: the controllers reject it (parameter_bounds.hpp).
#pragma once

#include <limits>

namespace ilc {

template <typename S>
constexpr bool valid_bounds(S lo, S hi) noexcept {
  // NaN fails every comparison, so NaN on either side is rejected too.
  return lo < std::numeric_limits<S>::infinity() && hi > -std::numeric_limits<S>::infinity() && lo <= hi;
}

template <typename S>
constexpr S project_step(S w, S dw, S lo, S hi) noexcept {
  const S v = w + dw;
  return v < lo ? lo : (v > hi ? hi : v);
}

template <typename S>
constexpr S project(S w, S lo, S hi) noexcept {
  return w < lo ? lo : (w > hi ? hi : w);
}

// project(w, lo, hi) for valid bounds (lo <= hi, valid_bounds), bit for bit,
// written as t = min(hi, w), max(lo, t) in the operand order of the IEEE
// minimum/maximum instructions (x86 minss/maxss return the second operand
// unless the first is strictly smaller/larger), so it compiles without
// branches and costs the same for every w. Equal to project(): if w < lo then
// w < hi, t = w and the result is lo; if w > hi the result is hi (hi >= lo);
// otherwise, and for NaN w (every comparison false) and for zeros of either
// sign (they compare equal), it is w itself.
template <typename S>
constexpr S project_branchless(S w, S lo, S hi) noexcept {
  const S t = hi < w ? hi : w;
  return lo > t ? lo : t;
}

}  // namespace ilc
