// Per-sample, per-element bounds of the learned parameters: the "rough
// knowledge about the range of the parameters" of section 4 that the bounded
// identification laws (18)-(20) project onto.
//
// Only the elements of a compile-time bound pattern are stored
// (bound_pattern.hpp); every other element is unbounded, (-Inf, +Inf):
//
//   sizeof(ParameterBounds) == K * 2 * Pattern::kCount * sizeof(S)   (lower, upper)
//
// (AllElementsBounded: kCount = kWeights = n + nL + nLm; JacobianTermBounded:
// kCount = n m.) Row k is stored as [lower of the kCount elements | upper].
//
// The rule for each element e (projection.hpp, valid_bounds):
//   lower[e] is finite or -Inf, upper[e] is finite or +Inf, neither is NaN,
//   and lower[e] <= upper[e].
// -Inf/+Inf leave that side unbounded: (-Inf, +Inf) is what the experiment uses
// for xdot_d_hat and W_f, as the paper leaves them unbounded. Rejected
// (Status::kBoundsInverted, nothing changes): lower > upper, NaN, lower = +Inf,
// upper = -Inf, hence also lower == upper == +Inf or -Inf. Such a "bound"
// would project every weight onto an infinity; with the rule, the projection
// of a finite weight is always finite, so set_row_bounds and the bounded laws
// never make a weight non-finite by projecting. Also rejected
// (Status::kUnboundedElement, nothing changes): any bound other than
// (-Inf, +Inf) on an element outside the pattern, which this storage cannot
// hold.
//
// Every member is constexpr except the RowWeights (Eigen) overload of set(),
// so bounds known at compile time can be built into a constant-initialised
// (flash) model (ilc_model.hpp).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "ilc/core/bound_pattern.hpp"
#include "ilc/core/finite.hpp"
#include "ilc/core/local_network_layout.hpp"
#include "ilc/core/projection.hpp"
#include "ilc/core/row_weights.hpp"
#include "ilc/core/state_hash.hpp"
#include "ilc/core/status.hpp"

namespace ilc {

template <typename S, int N, int M, int L, int K, typename Pattern = AllElementsBounded<N, M, L>>
class ParameterBounds {
 public:
  using Layout = LocalNetworkLayout<N, M, L>;
  using BoundPattern = Pattern;
  static constexpr int kWeights = Layout::kWeights;
  static constexpr int kStored = Pattern::kCount;  // bound pairs per row
  static_assert(valid_bound_pattern<Pattern, kWeights>(), "the bound pattern must list increasing row elements");
  static constexpr std::size_t kBytes = static_cast<std::size_t>(K) * 2 * kStored * sizeof(S);

  constexpr ParameterBounds() noexcept {
    for (int k = 0; k < K; ++k)
      for (int i = 0; i < kStored; ++i) {
        data_[index(k, i)] = -std::numeric_limits<S>::infinity();
        data_[index(k, i) + kStored] = std::numeric_limits<S>::infinity();
      }
  }

  // The stored slot of row element e, or -1 when the pattern leaves e unbounded.
  static constexpr int slot_of(int e) noexcept { return kSlots.table[static_cast<std::size_t>(e)]; }

  // Check a pair of whole bound rows (flat layout) without storing them.
  static constexpr Status check(const S* lo, const S* hi) noexcept {
    for (int e = 0; e < kWeights; ++e) {
      if (!valid_bounds(lo[e], hi[e])) return Status::kBoundsInverted;
    }
    for (int e = 0; e < kWeights; ++e) {
      if (slot_of(e) >= 0) continue;
      if (!(lo[e] == -std::numeric_limits<S>::infinity() && hi[e] == std::numeric_limits<S>::infinity()))
        return Status::kUnboundedElement;
    }
    return Status::kOk;
  }

  // Row k from whole bound rows (flat layout, kWeights values each).
  constexpr Status set(int k, const S* lo, const S* hi) noexcept {
    if (k < 0 || k >= K) return Status::kSampleOutOfRange;
    const Status s = check(lo, hi);
    if (!ok(s)) return s;
    for (int i = 0; i < kStored; ++i) {
      data_[index(k, i)] = lo[Pattern::element(i)];
      data_[index(k, i) + kStored] = hi[Pattern::element(i)];
    }
    return Status::kOk;
  }

  Status set(int k, const RowWeights<S, N, M, L>& lo, const RowWeights<S, N, M, L>& hi) noexcept {
    std::array<S, kWeights> l{}, h{};
    lo.to_flat(l.data());
    hi.to_flat(h.data());
    return set(k, l.data(), h.data());
  }

  // Row k from the bounds of the stored elements only (kStored values each, in
  // pattern order).
  constexpr Status set_stored(int k, const S* lo, const S* hi) noexcept {
    if (k < 0 || k >= K) return Status::kSampleOutOfRange;
    for (int i = 0; i < kStored; ++i)
      if (!valid_bounds(lo[i], hi[i])) return Status::kBoundsInverted;
    for (int i = 0; i < kStored; ++i) {
      data_[index(k, i)] = lo[i];
      data_[index(k, i) + kStored] = hi[i];
    }
    return Status::kOk;
  }

  // The stored bounds of row k (kStored values, in pattern order).
  constexpr const S* lower_stored(int k) const noexcept { return data_.data() + index(k, 0); }
  constexpr const S* upper_stored(int k) const noexcept { return data_.data() + index(k, 0) + kStored; }

  // Element e's bounds in row k (-Inf / +Inf outside the pattern).
  constexpr S lower(int k, int e) const noexcept {
    const int i = slot_of(e);
    return i < 0 ? -std::numeric_limits<S>::infinity() : data_[index(k, i)];
  }
  constexpr S upper(int k, int e) const noexcept {
    const int i = slot_of(e);
    return i < 0 ? std::numeric_limits<S>::infinity() : data_[index(k, i) + kStored];
  }

  // Every element of the flat row w within row k's bounds (NaN never is).
  constexpr bool contains(int k, const S* w) const noexcept {
    for (int e = 0; e < kWeights; ++e)
      if (!(w[e] >= lower(k, e) && w[e] <= upper(k, e))) return false;
    return true;
  }

  // Project the flat row w onto row k's bounds, in place (the stored elements;
  // the others are unbounded). Fixed work.
  constexpr void project_row(int k, S* w) const noexcept {
    const S* lo = lower_stored(k);
    const S* hi = upper_stored(k);
    for (int i = 0; i < kStored; ++i) {
      S& v = w[Pattern::element(i)];
      v = project(v, lo[i], hi[i]);
    }
  }

  std::uint64_t hash(std::uint64_t h = kFnv1a64Offset) const noexcept {
    return fnv1a64(data_.data(), sizeof(S) * data_.size(), h);
  }

 private:
  static_assert(kWeights <= 32767, "slot indices are 16-bit");
  struct SlotTable {
    std::array<std::int16_t, static_cast<std::size_t>(kWeights)> table{};
  };
  static constexpr SlotTable make_slots() noexcept {
    SlotTable t{};
    for (int e = 0; e < kWeights; ++e) t.table[static_cast<std::size_t>(e)] = -1;
    for (int i = 0; i < kStored; ++i) t.table[static_cast<std::size_t>(Pattern::element(i))] = static_cast<std::int16_t>(i);
    return t;
  }
  static constexpr SlotTable kSlots = make_slots();

  static constexpr std::size_t index(int k, int i) noexcept {
    return static_cast<std::size_t>(k) * 2 * kStored + static_cast<std::size_t>(i);
  }
  std::array<S, static_cast<std::size_t>(K) * 2 * kStored> data_{};
};

}  // namespace ilc
