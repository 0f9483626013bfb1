// First-order Taylor basis, the paper's visual-servoing choice (section 5):
//
//   phi(t, x) = [1, (x_d(t) - x)^T]^T,   L = n + 1.
//
// With it, row l of G_hat = phi^T W_l = J_l(x_d) + (x_d - x)^T J'_l(x_d): the
// first row of W_l is the Jacobian row at the desired point, the others its
// first-order correction.
#pragma once

#include "ilc/core/types.hpp"

namespace ilc {

// Terms < N keeps the first-order terms of the first Terms features only
// (L = Terms + 1; Terms = 0: the constant basis, L = 1): a basis whose length
// does not grow with the features, so that a row's weights grow with n, not
// with n^2.
template <typename S, int N, int Terms = N>
struct TaylorBasis {
  static_assert(Terms >= 0 && Terms <= N, "the first-order terms are some of the features");
  using Scalar = S;
  static constexpr int kStateDim = N;
  static constexpr int kLength = Terms + 1;
  struct Params {};  // nothing to configure

  static constexpr bool valid(const Params&) noexcept { return true; }

  static void evaluate(const Params&, const Vec<S, N>& x_desired, const Vec<S, N>& x,
                       Vec<S, kLength>& phi) noexcept {
    phi(0) = S(1);
    for (int j = 0; j < Terms; ++j) phi(j + 1) = x_desired(j) - x(j);
  }
};

}  // namespace ilc
