// The magnitude limit of measurements and desired values.
//
// core/ accepts a measurement x(k) (Broyden: also the joint positions q(k))
// and a desired value x_d(k) only when every component v satisfies
//   |v| <= magnitude_limit<S>()      float: 1e14, double: 1e150.
// Why: a step forms differences (e = x_d - x; Broyden's dq = q(k) - q(k-1),
// dx = x(k) - x(k-1)) and their norms. With every component within L, a
// difference is within 2L and a squared norm of n of them within 4 n L^2,
// which is finite for n < 8.5e9 (float) and n < 4.4e7 (double). So ||e||, the
// error_norm every step reports and compares with eps_M, is always finite and
// as exact as rounding allows, without a scaling pass. No sensor or joint
// reports such values (the experiment's are below 10 in metres and radians);
// a value beyond the limit is a broken driver or a unit mix-up, and the call
// returns Status::kOutOfRange and changes nothing. (Values that pass and still
// overflow further on, through huge gains or weights, are caught where a step
// commits its results: Status::kOverflow.)
#pragma once

#include "ilc/core/types.hpp"

namespace ilc {

template <typename S>
constexpr S magnitude_limit() noexcept {
  if constexpr (std::is_same_v<S, float>) {
    return 1e14f;
  } else {
    return 1e150;
  }
}

// False for NaN too (both comparisons fail).
template <typename S>
constexpr bool within_magnitude_limit(S v) noexcept {
  return v >= -magnitude_limit<S>() && v <= magnitude_limit<S>();
}

template <typename Derived>
bool all_within_magnitude_limit(const Eigen::MatrixBase<Derived>& m) noexcept {
  using S = typename Derived::Scalar;
  bool ok = true;
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i) ok = ok & within_magnitude_limit<S>(m(i, j));
  return ok;
}

}  // namespace ilc
