// Finite-value checks. Written with comparisons rather than std::isfinite so
// that they keep working if a user compiles with -ffinite-math-only by mistake
// (which would make std::isfinite always true); the build also refuses
// -ffast-math, this is belt and braces.
#pragma once

#include <limits>

#include "ilc/core/types.hpp"

namespace ilc {

template <typename S>
constexpr bool is_finite(S v) noexcept {
  // NaN fails both comparisons; +-Inf fails one of them.
  return v >= -std::numeric_limits<S>::max() && v <= std::numeric_limits<S>::max();
}

template <typename Derived>
bool all_finite(const Eigen::MatrixBase<Derived>& m) noexcept {
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      if (!is_finite(m(i, j))) return false;
  return true;
}

// The same for n scalars at p, with the same work whatever the values (no
// early exit): for the per-sample path, which checks every row it commits.
template <typename S>
constexpr bool all_finite_fixed_work(const S* p, int n) noexcept {
  bool ok = true;
  for (int i = 0; i < n; ++i) ok = ok & is_finite(p[i]);
  return ok;
}

// A bound may be infinite (meaning "unbounded on that side") but never NaN.
template <typename S>
constexpr bool is_not_nan(S v) noexcept {
  return v == v;
}

}  // namespace ilc
