// Finite-value checks. Written with comparisons rather than std::isfinite so
// that they keep working if a user compiles with -ffinite-math-only by mistake
// (which would make std::isfinite always true); the build also refuses
// -ffast-math, this is belt and braces.
#pragma once

#include <bit>
#include <cstdint>
#include <limits>
#include <type_traits>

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

// The per-value part of the fixed-work check below, for loops that check the
// values they compute as they go: OR finiteness_marker(v) over the values;
// marked_non_finite(or) is true exactly when one of them was Inf or NaN. It
// tests the IEEE exponent field with integer operations: adding one unit of
// the exponent's lowest bit to the masked exponent carries into the sign bit
// exactly when the exponent is all ones (Inf or NaN). Exact, independent of
// floating-point flags, and an and/add/or the compiler can vectorise (SSE2
// has 64-bit add).
template <typename S>
using FinitenessMarker = std::conditional_t<sizeof(S) == 4, std::uint32_t, std::uint64_t>;

template <typename S>
constexpr FinitenessMarker<S> finiteness_marker(S v) noexcept {
  using U = FinitenessMarker<S>;
  static_assert(sizeof(U) == sizeof(S) && std::numeric_limits<S>::is_iec559);
  constexpr int kMantissaBits = std::numeric_limits<S>::digits - 1;  // 23 / 52
  constexpr U kExponentLsb = U(1) << kMantissaBits;
  constexpr U kSign = U(1) << (8 * sizeof(U) - 1);
  constexpr U kExponent = kSign - kExponentLsb;  // 0x7F800000 / 0x7FF0000000000000
  return (std::bit_cast<U>(v) & kExponent) + kExponentLsb;
}

template <typename S>
constexpr bool marked_non_finite(FinitenessMarker<S> ored) noexcept {
  constexpr FinitenessMarker<S> kSign = FinitenessMarker<S>(1) << (8 * sizeof(S) - 1);
  return (ored & kSign) != 0;
}

// The same for n scalars at p, with the same work whatever the values (no
// early exit): for the per-sample path, which checks every row it commits,
// so checking a row costs far less than learning it.
template <typename S>
bool all_finite_fixed_work(const S* p, int n) noexcept {
  FinitenessMarker<S> carried = 0;
  for (int i = 0; i < n; ++i) carried |= finiteness_marker(p[i]);
  return !marked_non_finite<S>(carried);
}

// A bound may be infinite (meaning "unbounded on that side") but never NaN.
template <typename S>
constexpr bool is_not_nan(S v) noexcept {
  return v == v;
}

}  // namespace ilc
