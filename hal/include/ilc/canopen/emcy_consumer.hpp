// EMCY consumer: counts the emergencies the slaves report and keeps the last
// kCapacity of them (fixed ring, the oldest overwritten). An EMCY other than
// "error reset" (0x0000) is a fault of its node.
#pragma once

#include <array>
#include <cstdint>

#include "ilc/hal/emcy_codec.hpp"
#include "ilc/hal/time.hpp"

namespace ilc::canopen {

using hal::Nanos;

struct EmcyRecord {
  hal::Emcy emcy{};
  Nanos at = 0;  // receive time
};

class EmcyConsumer {
 public:
  static constexpr std::size_t kCapacity = 16;

  void on_emcy(const hal::Emcy& e, Nanos at) noexcept {
    ring_[static_cast<std::size_t>(received_ % kCapacity)] = {e, at};
    ++received_;
    if (e.code != hal::dict::emcy_code::kErrorReset) ++errors_;
  }
  [[nodiscard]] std::uint64_t received() const noexcept { return received_; }
  // EMCYs other than "error reset".
  [[nodiscard]] std::uint64_t errors() const noexcept { return errors_; }
  // The i-th most recent (0 = newest); false when fewer were received or kept.
  [[nodiscard]] bool recent(std::size_t i, EmcyRecord& out) const noexcept {
    if (i >= kCapacity || i >= received_) return false;
    out = ring_[static_cast<std::size_t>((received_ - 1 - i) % kCapacity)];
    return true;
  }

 private:
  std::array<EmcyRecord, kCapacity> ring_{};
  std::uint64_t received_ = 0;
  std::uint64_t errors_ = 0;
};

}  // namespace ilc::canopen
