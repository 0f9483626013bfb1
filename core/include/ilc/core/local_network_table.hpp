// The local-network table (paper Table 1): one row per sample k = 0..K-1,
// and one spare row that a step learns into.
//
// Storage is fixed arrays inside the object (no heap):
//   K + 1 physical rows of kRowScalars scalars, and the map from sample k to
//   the physical row that holds it (K + 1 indices, the last one the spare):
//   sizeof(LocalNetworkTable) == (K + 1) * kRowScalars * sizeof(S)
//                                + (K + 1) * sizeof(Slot), rounded up to alignof(S),
//   kRowScalars = kWeights * (1 + kKernelState),
//   kWeights    = n + n L + n L m,
// where kKernelState is the learning kernel's per-element state (0 for the
// constant kernel, 1 for the first-order kernel) and Slot the smallest
// unsigned type that counts K + 1 rows. Row k is laid out as
// [kWeights learned values | kWeights * kKernelState kernel states].
//
// Why the spare row: a step computes its new row into spare() and commits it
// with commit_spare(k), which swaps two indices; the old row becomes the next
// spare. A step that is rejected after learning (rank-deficient estimate,
// overflow) simply does not commit, so the table is unchanged without ever
// copying a row. The spare's contents are scratch, not state: hash() and
// all_finite() cover the K rows in sample order, so the hash is the same as
// that of the K rows stored one after the other (kBytes bytes).
//
// The object is large for the paper's sizes (n=8, m=6, L=9, K=251: 512
// weights per row, 1 MB in double): place it statically or as a member of a
// statically placed object, never on the stack.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "ilc/core/finite.hpp"
#include "ilc/core/local_network_layout.hpp"
#include "ilc/core/row_weights.hpp"
#include "ilc/core/state_hash.hpp"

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
  // The learned rows' bytes (what hash() covers), K * kRowScalars * sizeof(S).
  static constexpr std::size_t kBytes = static_cast<std::size_t>(K) * kRowScalars * sizeof(S);
  using Slot = std::conditional_t<(K < 255), std::uint8_t, std::conditional_t<(K < 65535), std::uint16_t, std::uint32_t>>;

  LocalNetworkTable() noexcept {
    data_.fill(S(0));
    for (int k = 0; k <= K; ++k) slot_[static_cast<std::size_t>(k)] = static_cast<Slot>(k);
  }

  S* row(int k) noexcept { return data_.data() + offset(slot_[static_cast<std::size_t>(k)]); }
  const S* row(int k) const noexcept { return data_.data() + offset(slot_[static_cast<std::size_t>(k)]); }
  S* kernel_state(int k) noexcept { return row(k) + kWeights; }
  const S* kernel_state(int k) const noexcept { return row(k) + kWeights; }

  // The spare row (scratch: its contents are not part of the table).
  S* spare() noexcept { return data_.data() + offset(slot_[static_cast<std::size_t>(K)]); }
  // Make the spare row row k; row k's old storage becomes the spare.
  void commit_spare(int k) noexcept {
    const Slot s = slot_[static_cast<std::size_t>(k)];
    slot_[static_cast<std::size_t>(k)] = slot_[static_cast<std::size_t>(K)];
    slot_[static_cast<std::size_t>(K)] = s;
  }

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

  // FNV-1a of the K rows (weights and kernel state) in sample order.
  std::uint64_t hash(std::uint64_t h = kFnv1a64Offset) const noexcept {
    for (int k = 0; k < K; ++k) h = fnv1a64(row(k), sizeof(S) * kRowScalars, h);
    return h;
  }
  // Every scalar of the K rows finite.
  bool all_finite() const noexcept {
    for (int k = 0; k < K; ++k)
      if (!all_finite_fixed_work(row(k), kRowScalars)) return false;
    return true;
  }

  static constexpr std::size_t size_bytes() noexcept { return kBytes; }

 private:
  static constexpr std::size_t offset(Slot s) noexcept { return static_cast<std::size_t>(s) * kRowScalars; }
  std::array<S, static_cast<std::size_t>(K + 1) * kRowScalars> data_;
  std::array<Slot, static_cast<std::size_t>(K) + 1> slot_;
};

}  // namespace ilc
