// Where each parameter of one local network (one row of the paper's Table 1)
// lives inside a flat block of scalars.
//
// A row holds, for one sample k (n states, m inputs, L basis functions):
//   xdot_d_hat(k)   n         estimated desired velocity, law (9)/(18)
//   W_f(k)          n x L     f_hat = W_f phi, law (11)/(19), column-major
//   W_l(k), l=1..n  n blocks of L x m (column-major): row l of G_hat is
//                   phi^T W_l, law (13)/(20)
// Every element is learned by the same kind of update, so a row is stored as
// one flat array: the learning laws become one loop over kWeights elements
// with a per-element input, kernel state and bound pair.
#pragma once

namespace ilc {

template <int N, int M, int L>
struct LocalNetworkLayout {
  static_assert(N > 0 && M > 0 && L > 0, "dimensions must be positive");
  static constexpr int kStates = N;
  static constexpr int kInputs = M;
  static constexpr int kBasis = L;

  static constexpr int kVelocityOffset = 0;
  static constexpr int kVelocityCount = N;
  static constexpr int kWfOffset = kVelocityOffset + kVelocityCount;
  static constexpr int kWfCount = N * L;
  static constexpr int kWlOffset = kWfOffset + kWfCount;
  static constexpr int kWlBlock = L * M;  // one W_l
  static constexpr int kWlCount = N * kWlBlock;
  // Learned scalars per row: n + n L + n L m.
  static constexpr int kWeights = kWlOffset + kWlCount;

  static constexpr int wl_offset(int l) noexcept { return kWlOffset + l * kWlBlock; }
};

}  // namespace ilc
