// The CANopen SYNC counter: 1..240, incremented with every SYNC, wrapping from
// the overflow value (240) back to 1. A default SyncCounter is 1, the first SYNC
// after NMT start.
#pragma once

#include <cstdint>

#include "ilc/hal/codec_status.hpp"
#include "ilc/hal/dictionary.hpp"
#include "ilc/hal/result.hpp"

namespace ilc::hal {

class SyncCounter {
 public:
  constexpr SyncCounter() = default;
  [[nodiscard]] static constexpr Result<SyncCounter, CodecStatus> from_raw(std::uint8_t raw) {
    if (raw < dict::kSyncCounterMin || raw > dict::kSyncCounterMax) return CodecStatus::kOutOfRange;
    return SyncCounter(raw);
  }
  [[nodiscard]] constexpr std::uint8_t value() const { return value_; }
  [[nodiscard]] constexpr SyncCounter next() const {
    return SyncCounter(value_ == dict::kSyncCounterMax ? dict::kSyncCounterMin : static_cast<std::uint8_t>(value_ + 1));
  }
  [[nodiscard]] constexpr SyncCounter previous() const {
    return SyncCounter(value_ == dict::kSyncCounterMin ? dict::kSyncCounterMax : static_cast<std::uint8_t>(value_ - 1));
  }
  // SYNC periods from `earlier` to this counter, modulo the cycle (0..239).
  [[nodiscard]] constexpr std::uint8_t periods_since(SyncCounter earlier) const {
    const int d = static_cast<int>(value_) - static_cast<int>(earlier.value_);
    return static_cast<std::uint8_t>(d >= 0 ? d : d + dict::kSyncCounterMax);
  }
  constexpr SyncCounter& operator++() { return *this = next(); }
  constexpr bool operator==(const SyncCounter&) const = default;

 private:
  constexpr explicit SyncCounter(std::uint8_t v) : value_(v) {}
  std::uint8_t value_ = dict::kSyncCounterMin;
};

}  // namespace ilc::hal
