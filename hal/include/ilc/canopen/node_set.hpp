// A set of CANopen node ids (0..127) in four 32-bit words: fixed size, no
// allocation, nothing that can throw (std::bitset's checked members would
// reference libstdc++'s exception helpers, which bare-metal images must not
// link). Ids beyond 127 are ignored by set() and test false.
#pragma once

#include <array>
#include <cstdint>

namespace ilc::canopen {

class NodeSet {
 public:
  static constexpr std::uint8_t kMaxNode = 127;

  constexpr void set(std::uint8_t n) noexcept {
    if (n <= kMaxNode) words_[n >> 5] |= bit(n);
  }
  constexpr void reset(std::uint8_t n) noexcept {
    if (n <= kMaxNode) words_[n >> 5] &= ~bit(n);
  }
  constexpr void clear() noexcept { words_ = {}; }
  [[nodiscard]] constexpr bool test(std::uint8_t n) const noexcept {
    return n <= kMaxNode && (words_[n >> 5] & bit(n)) != 0;
  }
  [[nodiscard]] constexpr bool any() const noexcept {
    return (words_[0] | words_[1] | words_[2] | words_[3]) != 0;
  }
  [[nodiscard]] constexpr bool none() const noexcept { return !any(); }
  [[nodiscard]] constexpr int count() const noexcept {
    int c = 0;
    for (std::uint8_t n = 0; n <= kMaxNode; ++n) c += test(n) ? 1 : 0;
    return c;
  }
  // Every node of `other` is in this set.
  [[nodiscard]] constexpr bool contains(const NodeSet& other) const noexcept {
    for (std::size_t w = 0; w < words_.size(); ++w)
      if ((other.words_[w] & ~words_[w]) != 0) return false;
    return true;
  }
  // The nodes of this set that are not in `other`.
  [[nodiscard]] constexpr NodeSet minus(const NodeSet& other) const noexcept {
    NodeSet r;
    for (std::size_t w = 0; w < words_.size(); ++w) r.words_[w] = words_[w] & ~other.words_[w];
    return r;
  }
  // The lowest node id in the set, or 0 when empty (0 is never a slave).
  [[nodiscard]] constexpr std::uint8_t first() const noexcept {
    for (std::uint8_t n = 1; n <= kMaxNode; ++n)
      if (test(n)) return n;
    return 0;
  }
  constexpr bool operator==(const NodeSet&) const = default;

 private:
  static constexpr std::uint32_t bit(std::uint8_t n) noexcept { return 1U << (n & 31U); }
  std::array<std::uint32_t, 4> words_{};
};

}  // namespace ilc::canopen
