// A fixed-bin histogram of durations (wake-up latency, step time), after the
// cyclictest conventions: bins of a fixed width (1 us by default), bin b
// counts values in [b * width, (b + 1) * width), values beyond the last bin
// go to an overflow counter, negative values to an underflow counter; min,
// max and the sum (for the mean) are exact.
//
// record() is O(1), no heap, no floating point (usable in the loop on a
// Cortex-M without an FPU in the loop path). Percentiles are read from the
// bins, so they have the bin's resolution: percentile() returns the lower
// edge of the bin that holds the sample of rank ceil(p * count), i.e. "p99 =
// 12 us" reads "99 % of the samples were below 13 us" (how cyclictest's
// histogram is read too), raised to the exact min when the min lies in that
// bin: a bin edge below every sample would put p50 under the minimum (a
// 0.3 us step in a 1 us bin read "min 261 ns, p50 0"). So min <= p50 <= ...
// <= max always holds. A rank that falls in the underflow (overflow) part
// reports the exact min (max). Pick a bin width well below the figures of
// interest (ExecutorConfig::work_histogram_bin) for a useful resolution.
#pragma once

#include <array>
#include <cstdint>
#include <limits>

#include "ilc/loop/loop_time.hpp"

namespace ilc::loop {

template <std::uint32_t Bins>
class LatencyHistogram {
  static_assert(Bins >= 1, "at least one bin");

 public:
  static constexpr std::uint32_t kBins = Bins;

  // width must be > 0 (a zero width is replaced by 1 ns: never divide by 0).
  explicit constexpr LatencyHistogram(Nanos bin_width = kNanosPerMicro) noexcept
      : width_(bin_width > 0 ? bin_width : 1) {}

  constexpr void record(Nanos value) noexcept {
    ++count_;
    sum_ += value;
    if (value < min_) min_ = value;
    if (value > max_) max_ = value;
    if (value < 0) {
      ++underflow_;
      return;
    }
    const Nanos bin = value / width_;
    if (bin >= static_cast<Nanos>(Bins)) {
      ++overflow_;
    } else {
      ++bins_[static_cast<std::uint32_t>(bin)];
    }
  }

  constexpr void reset() noexcept { *this = LatencyHistogram(width_); }

  constexpr std::uint64_t count() const noexcept { return count_; }
  constexpr Nanos min() const noexcept { return count_ ? min_ : 0; }
  constexpr Nanos max() const noexcept { return count_ ? max_ : 0; }
  constexpr std::int64_t sum() const noexcept { return sum_; }
  // Mean rounded toward zero (0 without samples).
  constexpr Nanos mean() const noexcept { return count_ ? sum_ / static_cast<std::int64_t>(count_) : 0; }
  constexpr std::uint64_t overflow() const noexcept { return overflow_; }
  constexpr std::uint64_t underflow() const noexcept { return underflow_; }
  constexpr Nanos bin_width() const noexcept { return width_; }
  constexpr std::uint64_t bin(std::uint32_t b) const noexcept { return b < Bins ? bins_[b] : 0; }

  // Percentile in parts per 100000 (50000 = p50, 99000 = p99, 99900 = p99.9,
  // 100000 = max). See the file comment for the convention. 0 without samples.
  constexpr Nanos percentile(std::uint32_t per_100k) const noexcept {
    if (count_ == 0) return 0;
    if (per_100k >= 100000u) return max_;
    // rank in 1..count: the smallest r with r >= p * count
    std::uint64_t rank = (count_ * per_100k + 99999u) / 100000u;
    if (rank == 0) rank = 1;
    std::uint64_t seen = underflow_;
    if (rank <= seen) return min_;
    for (std::uint32_t b = 0; b < Bins; ++b) {
      seen += bins_[b];
      if (rank <= seen) {
        const Nanos edge = static_cast<Nanos>(b) * width_;
        return edge < min_ ? min_ : edge;  // edge <= every sample of the bin <= max
      }
    }
    return max_;  // in the overflow part
  }

 private:
  Nanos width_;
  std::uint64_t count_ = 0;
  std::int64_t sum_ = 0;
  Nanos min_ = std::numeric_limits<Nanos>::max();
  Nanos max_ = std::numeric_limits<Nanos>::min();
  std::uint64_t underflow_ = 0;
  std::uint64_t overflow_ = 0;
  std::array<std::uint64_t, Bins> bins_{};
};

}  // namespace ilc::loop
