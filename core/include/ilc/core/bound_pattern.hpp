// Which elements of a row (local_network_layout.hpp) can carry bounds: a
// compile-time pattern, so that the parameter bounds store only those
// elements (parameter_bounds.hpp) and their size stays a compile-time formula.
//
// A pattern is a type with
//   static constexpr int kCount;                  elements that carry a bound pair
//   static constexpr int element(int i) noexcept; flat index of the i-th, i < kCount
// with element() strictly increasing and inside [0, kWeights). Every other
// element is unbounded, (-Inf, +Inf), always: the bounded laws (18)-(20)
// project nothing there, which is exactly what the paper's laws do with an
// infinite bound. This representation is exact: for any set of bound rows
// whose finite bounds all lie on pattern elements the learning is bit for bit
// the same as with every element stored.
//
// Patterns offered:
//   AllElementsBounded     every element (the general case, the default of
//                          IlcController: 2 * kWeights scalars per row)
//   JacobianTermBounded    the n m weights W_l(0, c) that multiply phi_0: with
//                          a basis whose first function is the constant 1
//                          (TaylorBasis; GaussianRbfBasis with its bias) they
//                          are G_hat(k) at the desired point, the Jacobian the
//                          bounded identification (23) of the visual-servoing
//                          experiment bounds; everything else is unbounded
//                          there (the paper's section 5). 2 n m scalars per
//                          row: 96 instead of 1024 for n = 8, m = 6, L = 9.
#pragma once

#include "ilc/core/local_network_layout.hpp"

namespace ilc {

template <int N, int M, int L>
struct AllElementsBounded {
  static constexpr int kCount = LocalNetworkLayout<N, M, L>::kWeights;
  static constexpr int element(int i) noexcept { return i; }
};

template <int N, int M, int L>
struct JacobianTermBounded {
  using Layout = LocalNetworkLayout<N, M, L>;
  static constexpr int kCount = N * M;
  // i = l * M + c  ->  W_l(0, c) (W_l is L x M, column-major: row 0 of column c).
  static constexpr int element(int i) noexcept { return Layout::wl_offset(i / M) + (i % M) * L; }
};

// True when Pattern is a valid pattern for rows of kWeights elements.
template <typename Pattern, int kWeights>
constexpr bool valid_bound_pattern() noexcept {
  if (Pattern::kCount < 0 || Pattern::kCount > kWeights) return false;
  int previous = -1;
  for (int i = 0; i < Pattern::kCount; ++i) {
    const int e = Pattern::element(i);
    if (e <= previous || e >= kWeights) return false;
    previous = e;
  }
  return true;
}

}  // namespace ilc
