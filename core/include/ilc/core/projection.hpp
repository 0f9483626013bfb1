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
#pragma once

namespace ilc {

template <typename S>
constexpr S project_step(S w, S dw, S lo, S hi) noexcept {
  const S v = w + dw;
  return v < lo ? lo : (v > hi ? hi : v);
}

template <typename S>
constexpr S project(S w, S lo, S hi) noexcept {
  return w < lo ? lo : (w > hi ? hi : w);
}

}  // namespace ilc
