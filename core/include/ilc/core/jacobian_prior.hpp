// The paper's prior knowledge of the input matrix (section 5, eq. (23)): each
// element j of the true image Jacobian, or of an estimate of it, is bounded by
// j -+ f |j|, and the controller starts at the lower bound, j - f |j| (the
// experiment's f = 0.5). One function, so that every program and image that
// initialises a controller this way (the experiment, the timing scenario, both
// firmware images) computes the same bits.
//
// Usable at compile time (the M7 image builds its model in the compiler):
// |j| clears the sign bit without std::abs, which is not constexpr in C++20;
// -0 and +0 both give a +0 margin.
#pragma once

#include "ilc/core/row_weights.hpp"

namespace ilc {

template <typename S>
struct ElementPrior {
  S lower;
  S upper;
  S start;  // the paper's initial weight: the lower bound
};

namespace detail {
template <typename S>
constexpr S prior_magnitude(S v) noexcept {
  return v < S(0) ? -v : (v > S(0) ? v : S(0));
}
}  // namespace detail

template <typename S>
constexpr ElementPrior<S> paper_element_prior(S j, S fraction) noexcept {
  const S margin = fraction * detail::prior_magnitude(j);
  return {j - margin, j + margin, j - margin};
}

// Sets the input-matrix estimate's constant term of a row, W_l(0, c) =
// element(l, c) for every feature l and joint c: the weights that bounds (23)
// constrain. Everything else in the row stays as it is.
template <typename S, int N, int M, int L, typename Element>
void set_input_matrix(RowWeights<S, N, M, L>& row, Element&& element) {
  for (int l = 0; l < N; ++l)
    for (int c = 0; c < M; ++c) row.W_l[static_cast<std::size_t>(l)](0, c) = element(l, c);
}

}  // namespace ilc
