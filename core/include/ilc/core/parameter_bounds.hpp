// Per-sample, per-element bounds of the learned parameters: the "rough
// knowledge about the range of the parameters" of section 4 that the bounded
// identification laws (18)-(20) project onto.
//
//   sizeof(ParameterBounds) == K * 2 * kWeights * sizeof(S)   (lower, upper)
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
// never make a weight non-finite by projecting.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "ilc/core/finite.hpp"
#include "ilc/core/local_network_layout.hpp"
#include "ilc/core/projection.hpp"
#include "ilc/core/row_weights.hpp"
#include "ilc/core/state_hash.hpp"
#include "ilc/core/status.hpp"

namespace ilc {

template <typename S, int N, int M, int L, int K>
class ParameterBounds {
 public:
  using Layout = LocalNetworkLayout<N, M, L>;
  static constexpr int kWeights = Layout::kWeights;
  static constexpr std::size_t kBytes = static_cast<std::size_t>(K) * 2 * kWeights * sizeof(S);

  ParameterBounds() noexcept {
    for (int k = 0; k < K; ++k) {
      S* lo = lower(k);
      S* hi = upper(k);
      for (int e = 0; e < kWeights; ++e) {
        lo[e] = -std::numeric_limits<S>::infinity();
        hi[e] = std::numeric_limits<S>::infinity();
      }
    }
  }

  // Check a pair of bound rows (flat layout) without storing them.
  static Status check(const S* lo, const S* hi) noexcept {
    for (int e = 0; e < kWeights; ++e) {
      if (!valid_bounds(lo[e], hi[e])) return Status::kBoundsInverted;
    }
    return Status::kOk;
  }

  Status set(int k, const RowWeights<S, N, M, L>& lo, const RowWeights<S, N, M, L>& hi) noexcept {
    if (k < 0 || k >= K) return Status::kSampleOutOfRange;
    std::array<S, kWeights> l{}, h{};
    lo.to_flat(l.data());
    hi.to_flat(h.data());
    const Status s = check(l.data(), h.data());
    if (!ok(s)) return s;
    for (int e = 0; e < kWeights; ++e) {
      lower(k)[e] = l[static_cast<std::size_t>(e)];
      upper(k)[e] = h[static_cast<std::size_t>(e)];
    }
    return Status::kOk;
  }

  S* lower(int k) noexcept { return data_.data() + static_cast<std::size_t>(k) * 2 * kWeights; }
  S* upper(int k) noexcept { return lower(k) + kWeights; }
  const S* lower(int k) const noexcept { return data_.data() + static_cast<std::size_t>(k) * 2 * kWeights; }
  const S* upper(int k) const noexcept { return lower(k) + kWeights; }

  std::uint64_t hash(std::uint64_t h = kFnv1a64Offset) const noexcept {
    return fnv1a64(data_.data(), sizeof(S) * data_.size(), h);
  }

  bool contains(int k, const S* w) const noexcept {
    for (int e = 0; e < kWeights; ++e)
      if (!(w[e] >= lower(k)[e] && w[e] <= upper(k)[e])) return false;
    return true;
  }

 private:
  std::array<S, static_cast<std::size_t>(K) * 2 * kWeights> data_;
};

}  // namespace ilc
