// The desired trajectory x_d(k), k = 0..length-1 (the demonstration), as a
// fixed K x n table. sizeof == K * n * sizeof(S) + K (the "row set" flags),
// rounded up to a multiple of alignof(S). Values must be finite and within
// magnitude_limit.hpp's limit.
//
// Every member except the Eigen forms of set() and at() is constexpr, so a
// trajectory known at compile time can be built into a constant-initialised
// (flash) model (ilc_model.hpp).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "ilc/core/finite.hpp"
#include "ilc/core/magnitude_limit.hpp"
#include "ilc/core/state_hash.hpp"
#include "ilc/core/status.hpp"

namespace ilc {

template <typename S, int N, int K>
class DesiredTrajectory {
 public:
  static constexpr std::size_t kBytes = static_cast<std::size_t>(K) * N * sizeof(S);

  constexpr DesiredTrajectory() noexcept : data_{}, set_{} {}

  // x: n values.
  constexpr Status set(int k, const S* x) noexcept {
    if (k < 0 || k >= K) return Status::kSampleOutOfRange;
    for (int j = 0; j < N; ++j)
      if (!is_finite(x[j])) return Status::kNonFiniteInput;
    for (int j = 0; j < N; ++j)
      if (!within_magnitude_limit(x[j])) return Status::kOutOfRange;
    for (int j = 0; j < N; ++j) data_[index(k, j)] = x[j];
    set_[static_cast<std::size_t>(k)] = 1;
    return Status::kOk;
  }
  Status set(int k, const Vec<S, N>& x) noexcept { return set(k, x.data()); }

  Eigen::Map<const Vec<S, N>> at(int k) const noexcept {
    return Eigen::Map<const Vec<S, N>>(data_.data() + index(k, 0));
  }
  // x_d(k) as n contiguous values.
  constexpr const S* row(int k) const noexcept { return data_.data() + index(k, 0); }

  std::uint64_t hash(std::uint64_t h = kFnv1a64Offset) const noexcept {
    h = fnv1a64(data_.data(), sizeof(S) * data_.size(), h);
    return fnv1a64(set_.data(), set_.size(), h);
  }

  // True when rows 0..length-1 have all been set.
  constexpr bool complete(int length) const noexcept {
    if (length < 1 || length > K) return false;
    for (int k = 0; k < length; ++k)
      if (!set_[static_cast<std::size_t>(k)]) return false;
    return true;
  }

 private:
  static constexpr std::size_t index(int k, int j) noexcept { return static_cast<std::size_t>(k) * N + j; }
  std::array<S, static_cast<std::size_t>(K) * N> data_;
  std::array<std::uint8_t, K> set_;
};

}  // namespace ilc
