// The local-network table (paper Table 1): one row per sample k = 0..K-1.
//
// Storage is one fixed array inside the object (no heap, no padding):
//   sizeof(LocalNetworkTable) == K * kRowScalars * sizeof(S),
//   kRowScalars = kWeights * (1 + kKernelState),
//   kWeights    = n + n L + n L m,
// where kKernelState is the learning kernel's per-element state (0 for the
// constant kernel, 1 for the first-order kernel). Row k is laid out as
// [kWeights learned values | kWeights * kKernelState kernel states].
// Because there is no padding, hashing the object's bytes is meaningful.
//
// The object is large for the paper's sizes (n=8, m=6, L=9, K=251: 512
// weights per row, 1 MB in double): place it statically or as a member of a
// statically placed controller, never on the stack.
#pragma once

#include <array>
#include <cstddef>

#include "ilc/core/local_network_layout.hpp"
#include "ilc/core/row_weights.hpp"

namespace ilc {

template <typename S, int N, int M, int L, int K, int KernelState>
class LocalNetworkTable {
 public:
  using Layout = LocalNetworkLayout<N, M, L>;
  static_assert(K > 0, "table needs at least one row");
  static_assert(KernelState >= 0, "kernel state count must be >= 0");
  static constexpr int kRows = K;
  static constexpr int kWeights = Layout::kWeights;
  static constexpr int kKernelState = KernelState;
  static constexpr int kRowScalars = kWeights * (1 + KernelState);
  static constexpr std::size_t kBytes = static_cast<std::size_t>(K) * kRowScalars * sizeof(S);

  LocalNetworkTable() noexcept { data_.fill(S(0)); }

  S* row(int k) noexcept { return data_.data() + static_cast<std::size_t>(k) * kRowScalars; }
  const S* row(int k) const noexcept { return data_.data() + static_cast<std::size_t>(k) * kRowScalars; }
  S* kernel_state(int k) noexcept { return row(k) + kWeights; }
  const S* kernel_state(int k) const noexcept { return row(k) + kWeights; }

  // Read-only views of row k's parameters.
  Eigen::Map<const Vec<S, N>> xdot_d_hat(int k) const noexcept {
    return Eigen::Map<const Vec<S, N>>(row(k) + Layout::kVelocityOffset);
  }
  Eigen::Map<const Mat<S, N, L>> W_f(int k) const noexcept {
    return Eigen::Map<const Mat<S, N, L>>(row(k) + Layout::kWfOffset);
  }
  Eigen::Map<const Mat<S, L, M>> W_l(int k, int l) const noexcept {
    return Eigen::Map<const Mat<S, L, M>>(row(k) + Layout::wl_offset(l));
  }

  RowWeights<S, N, M, L> weights(int k) const {
    RowWeights<S, N, M, L> w;
    w.from_flat(row(k));
    return w;
  }

  const void* bytes() const noexcept { return data_.data(); }
  static constexpr std::size_t size_bytes() noexcept { return kBytes; }

 private:
  std::array<S, static_cast<std::size_t>(K) * kRowScalars> data_;
};

}  // namespace ilc
